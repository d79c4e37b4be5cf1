#pragma once
// Block averaging (Flyvbjerg and Petersen, J. Chem. Phys. 91, 461, 1989): the samples of a
// correlated time series are cut into B contiguous blocks; when the blocks are longer than the
// correlation time their means are nearly independent, and the standard error of the mean is
// sd(block means) / sqrt(B).
#include <cstddef>
#include <vector>

namespace qflow::compare {

struct BlockEstimate {
  double mean = 0.0;
  double standard_error = 0.0;
  std::size_t samples = 0;  // samples used (a remainder at the start of the window is dropped)
  std::size_t blocks = 0;
};

// Throws std::invalid_argument when there are fewer samples than blocks or blocks < 2.
BlockEstimate block_average(const std::vector<double>& samples, std::size_t blocks);

}  // namespace qflow::compare
