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

namespace {

template <int D>
class EnsembleOfDimension final : public Ensemble {
 public:
  explicit EnsembleOfDimension(const EnsembleParameters& parameters)
      : Ensemble(parameters),
        stepper_(make_stepper<D>(parameters.integrator,
                                 parameters.kappa.template topLeftCorner<D, D>(),
                                 parameters.spring, parameters.dt)) {
    const std::size_t n = parameters.dumbbells;
    for (auto& component : q_) component.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      double q[D];
      equilibrium_configuration(D, parameters.spring, parameters.seed,
                                static_cast<std::uint32_t>(i), q);
      for (int a = 0; a < D; ++a) q_[a][i] = q[a];
    }
  }

  std::size_t step() override {
    const std::size_t n = parameters_.dumbbells;
    const std::size_t blocks = (n + block_size - 1) / block_size;
    const noise::Key key{parameters_.seed, noise::Stream::dumbbell_increment};
    std::size_t overstretched = 0;
#pragma omp parallel reduction(+ : overstretched)
    {
      NoiseRows<D> xi(block_size);
#pragma omp for schedule(static)
      for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t first = b * block_size;
        DumbbellBlock<D> block;
        block.count = std::min(block_size, n - first);
        for (int a = 0; a < D; ++a) block.q[a] = q_[a].data() + first;
        const noise::Draw draw = noise::ensemble_dumbbell(static_cast<std::uint32_t>(first));
        noise::standard_normals(key, draw.index, draw.sub_index, steps_taken_, block.count, D,
                                xi.rows.data());
        overstretched += std::visit(
            [&](const auto& stepper) { return stepper.advance(block, xi.rows.data()); }, stepper_);
      }
    }
    ++steps_taken_;
    return overstretched;
  }

  EnsembleMoments moments() const override {
    const std::size_t n = parameters_.dumbbells;
    const std::size_t blocks = (n + block_size - 1) / block_size;
    std::vector<EnsembleMoments> partial(blocks);
    const Spring spring = parameters_.spring;
    std::array<const double*, D> rows;
    for (int a = 0; a < D; ++a) rows[a] = q_[a].data();
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
      const std::size_t first = b * block_size, last = std::min(n, first + block_size);
      partial[b] = block_moments<D>(rows, first, last, spring);
    }
    EnsembleMoments total;
    for (const auto& p : partial) add_block_moments(total, p);  // fixed order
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
    for (std::size_t i = 0; i < parameters_.dumbbells; ++i)
      for (int a = 0; a < D; ++a) q_[a][i] = rows[i * D + a];
    steps_taken_ = steps_taken;
  }

  std::vector<double> configurations() const override {
    std::vector<double> rows(parameters_.dumbbells * D);
    for (std::size_t i = 0; i < parameters_.dumbbells; ++i)
      for (int a = 0; a < D; ++a) rows[i * D + a] = q_[a][i];
    return rows;
  }

 private:
  Stepper<D> stepper_;
  std::array<std::vector<double>, D> q_;  // structure of arrays: q_[a][i]
};

}  // namespace

std::unique_ptr<Ensemble> Ensemble::create(const EnsembleParameters& parameters) {
  if (parameters.dumbbells == 0 || parameters.dumbbells > 0xffffffffull) {
    throw std::invalid_argument("ensemble size must be between 1 and 2^32 - 1 dumbbells");
  }
  switch (parameters.dimension) {
    case 2: return std::make_unique<EnsembleOfDimension<2>>(parameters);
    case 3: return std::make_unique<EnsembleOfDimension<3>>(parameters);
    default:
      throw std::invalid_argument("dimension must be 2 or 3, got " +
                                  std::to_string(parameters.dimension));
  }
}

}  // namespace qflow::polymer
