#pragma once
// Small fixed-size vectors and tensors, templated on the space dimension D = 2 or 3.
#include <Eigen/Core>

namespace qflow::polymer {

template <int D>
using Vector = Eigen::Matrix<double, D, 1>;
template <int D>
using Tensor = Eigen::Matrix<double, D, D>;

}  // namespace qflow::polymer
