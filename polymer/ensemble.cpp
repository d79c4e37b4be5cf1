#include "polymer/ensemble.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "polymer/noise.h"

namespace qflow::polymer {

void equilibrium_configuration(int dimension, Spring spring, std::uint32_t seed, std::uint32_t i,
                               double* q) {
  const noise::Key gaussian{seed, noise::Stream::initial_configuration};
  const noise::Key acceptance{seed, noise::Stream::initial_rejection};
  for (std::uint32_t attempt = 0;; ++attempt) {
    double q2 = 0.0;
    for (int a = 0; a < dimension; ++a) {
      q[a] = noise::standard_normal(gaussian, i, attempt, 0, a);
      q2 += q[a] * q[a];
    }
    if (!spring.finitely_extensible()) return;
    if (q2 < spring.b) {
      const double log_acceptance = 0.5 * q2 - spring.potential(q2);
      if (std::log(noise::uniform_open01(acceptance, i, attempt, 0, 0)) < log_acceptance) return;
    }
    if (attempt == 100000) {
      throw std::runtime_error(std::string(display_name(spring.law)) + " equilibrium sampling did not accept a "
                               "configuration in 1e5 attempts (b = " + std::to_string(spring.b) + ")");
    }
  }
}

void pack_moments(const EnsembleMoments& moments, int dimension, double* out) {
  for (const Eigen::Matrix3d* m : {&moments.conformation, &moments.kramers})
    for (int a = 0; a < dimension; ++a)
      for (int b = 0; b < dimension; ++b) *out++ = (*m)(a, b);
  *out = moments.max_extension_fraction;
}

EnsembleMoments unpack_moments(const double* values, int dimension) {
  EnsembleMoments moments;
  for (Eigen::Matrix3d* m : {&moments.conformation, &moments.kramers})
    for (int a = 0; a < dimension; ++a)
      for (int b = 0; b < dimension; ++b) (*m)(a, b) = *values++;
  moments.max_extension_fraction = *values;
  return moments;
}

namespace {

template <int D>
class EnsembleOfDimension final : public Ensemble {
 public:
  EnsembleOfDimension(const EnsembleParameters& parameters, const ranks::Team& team)
      : Ensemble(parameters),
        stepper_(make_stepper<D>(parameters.integrator,
                                 parameters.kappa.template topLeftCorner<D, D>(),
                                 parameters.spring, parameters.dt)),
        team_(team), blocks_(team.share(block_count())),
        first_(blocks_.first * block_size), last_(std::min(parameters.dumbbells, blocks_.second * block_size)) {
    for (auto& component : q_) component.resize(last_ - first_);
#pragma omp parallel for schedule(static)
    for (std::size_t i = first_; i < last_; ++i) {
      double q[D];
      equilibrium_configuration(D, parameters.spring, parameters.seed,
                                static_cast<std::uint32_t>(i), q);
      for (int a = 0; a < D; ++a) q_[a][i - first_] = q[a];
    }
  }

  std::size_t step() override {
    const std::size_t n = parameters_.dumbbells;
    const noise::Key key{parameters_.seed, noise::Stream::dumbbell_increment};
    std::size_t overstretched = 0;
#pragma omp parallel reduction(+ : overstretched)
    {
      NoiseRows<D> xi(block_size);
#pragma omp for schedule(static)
      for (std::size_t b = blocks_.first; b < blocks_.second; ++b) {
        const std::size_t first = b * block_size;
        DumbbellBlock<D> block;
        block.count = std::min(block_size, n - first);
        for (int a = 0; a < D; ++a) block.q[a] = q_[a].data() + (first - first_);
        const noise::Draw draw = noise::ensemble_dumbbell(static_cast<std::uint32_t>(first));
        noise::standard_normals(key, draw.index, draw.sub_index, steps_taken_, block.count, D,
                                xi.rows.data());
        overstretched += std::visit(
            [&](const auto& stepper) { return stepper.advance(block, xi.rows.data()); }, stepper_);
      }
    }
    ++steps_taken_;
    return team_.sum(overstretched);  // every rank judges the step by every rank's dumbbells
  }

  EnsembleMoments moments() const override {
    const std::size_t n = parameters_.dumbbells, values = moment_values(D);
    const Spring spring = parameters_.spring;
    std::array<const double*, D> rows;
    for (int a = 0; a < D; ++a) rows[a] = q_[a].data();
    // The sums of this rank's blocks, then every block's on every rank, in block order.
    std::vector<double> local((blocks_.second - blocks_.first) * values);
#pragma omp parallel for schedule(static)
    for (std::size_t b = blocks_.first; b < blocks_.second; ++b) {
      const std::size_t first = b * block_size - first_, last = std::min(n, (b + 1) * block_size) - first_;
      pack_moments(block_moments<D>(rows, first, last, spring), D, &local[(b - blocks_.first) * values]);
    }
    const std::vector<double> all = team_.all_gather(local, block_count(), values);
    EnsembleMoments total;
    for (std::size_t b = 0; b < block_count(); ++b)
      add_block_moments(total, unpack_moments(&all[b * values], D));  // fixed order: the same bits at any R
    total.conformation /= static_cast<double>(n);
    total.kramers /= static_cast<double>(n);
    return total;
  }

  void restore(const std::vector<double>& rows, std::uint64_t steps_taken) override {
    if (rows.size() != parameters_.dumbbells * D) {
      throw std::invalid_argument("ensemble restore: " + std::to_string(rows.size()) +
                                  " values for " + std::to_string(parameters_.dumbbells) +
                                  " dumbbells in " + std::to_string(D) + "D");
    }
    for (std::size_t i = first_; i < last_; ++i)
      for (int a = 0; a < D; ++a) q_[a][i - first_] = rows[i * D + a];
    steps_taken_ = steps_taken;
  }

  std::vector<double> configurations() const override {
    std::vector<double> rows((last_ - first_) * D);
    for (std::size_t i = 0; i < last_ - first_; ++i)
      for (int a = 0; a < D; ++a) rows[i * D + a] = q_[a][i];
    return team_.gather(rows);  // the ranks' shares in rank order: dumbbell order
  }

 private:
  std::size_t block_count() const { return (parameters_.dumbbells + block_size - 1) / block_size; }

  Stepper<D> stepper_;
  ranks::Team team_;
  std::pair<std::size_t, std::size_t> blocks_;  // this rank's blocks [first, last)
  std::size_t first_, last_;                    // and their dumbbells [first_, last_)
  std::array<std::vector<double>, D> q_;        // structure of arrays: q_[a][i - first_]
};

}  // namespace

std::unique_ptr<Ensemble> Ensemble::create(const EnsembleParameters& parameters, const ranks::Team& team) {
  if (parameters.dumbbells == 0 || parameters.dumbbells > 0xffffffffull) {
    throw std::invalid_argument("ensemble size must be between 1 and 2^32 - 1 dumbbells");
  }
  switch (parameters.dimension) {
    case 2: return std::make_unique<EnsembleOfDimension<2>>(parameters, team);
    case 3: return std::make_unique<EnsembleOfDimension<3>>(parameters, team);
    default:
      throw std::invalid_argument("dimension must be 2 or 3, got " +
                                  std::to_string(parameters.dimension));
  }
}

}  // namespace qflow::polymer
