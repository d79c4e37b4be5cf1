#pragma once
// An ensemble of independent dumbbells in an imposed, constant, homogeneous velocity gradient:
// the limit to which CONNFFESSIT and Brownian configuration fields reduce in homogeneous flow,
// and the reference the other methods are held against. Dumbbell units (spring.h, stepper.h).
//
// Noise keying (noise.h): dumbbell i at step n draws its increment from
// (seed, dumbbell_increment, index = i, sub_index = 0, step = n); its initial configuration
// from (seed, initial_configuration, i, attempt, 0). Each dumbbell's path depends on nothing
// else, and ensemble averages are summed over fixed blocks of `block_size` dumbbells in a
// fixed order, so every result is bit-identical at any thread count.
//
// Over the ranks of a team (ranks/team.h; DESIGN.md "One run over ranks") each rank holds
// and steps a contiguous share of those blocks, drawing its dumbbells' numbers by their
// global index; the blocks' sums are gathered on every rank and added in block order, the
// order of a single process, so the results are also the same bits at any rank count.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "polymer/dumbbell_settings.h"
#include "polymer/spring.h"
#include "polymer/stepper.h"
#include "polymer/tensor.h"
#include "ranks/team.h"

namespace qflow::polymer {

struct EnsembleParameters : DumbbellSettings {
  Eigen::Matrix3d kappa = Eigen::Matrix3d::Zero();  // (grad v)^T in 1/lambda_H; top-left D x D used
};

// Ensemble averages at one time (entries beyond D are zero).
struct EnsembleMoments {
  Eigen::Matrix3d conformation = Eigen::Matrix3d::Zero();  // <Q Q>, in kT/H
  Eigen::Matrix3d kramers = Eigen::Matrix3d::Zero();       // <Q f(Q)>: extra stress = kramers - I
  double max_extension_fraction = 0.0;                     // max_i Q_i^2 / b (0 for Hookean)
};

// Adds dumbbell Q to the running sums of a block: Q Q, Q f(Q) and the largest Q^2/b.
template <int D>
inline void add_to_moments(EnsembleMoments& sum, const Vector<D>& q, const Spring& spring) {
  const double q2 = q.squaredNorm();
  const Tensor<D> qq = q * q.transpose();
  sum.conformation.template topLeftCorner<D, D>() += qq;
  sum.kramers.template topLeftCorner<D, D>() += spring.force_factor(q2) * qq;
  sum.max_extension_fraction = std::max(sum.max_extension_fraction, spring.extension_fraction(q2));
}

// The sums of add_to_moments over dumbbells first .. last - 1 of the component rows q[a] (one
// block of an ensemble's moments; polymer::Ensemble and the grid's cells sum with it).
template <int D>
EnsembleMoments block_moments(const std::array<const double*, D>& q, std::size_t first, std::size_t last,
                              const Spring& spring) {
  EnsembleMoments sum;
  for (std::size_t i = first; i < last; ++i) {
    Vector<D> dumbbell;
    for (int a = 0; a < D; ++a) dumbbell[a] = q[a][i];
    add_to_moments<D>(sum, dumbbell, spring);
  }
  return sum;
}

// Adds the sums of one block to a total; done in a fixed block order, it gives the same bits
// at any thread count.
inline void add_block_moments(EnsembleMoments& total, const EnsembleMoments& block) {
  total.conformation += block.conformation;
  total.kramers += block.kramers;
  total.max_extension_fraction = std::max(total.max_extension_fraction, block.max_extension_fraction);
}

// EnsembleMoments as moment_values(D) doubles, for the ranks of a run to exchange: the
// top-left D x D of conformation, then of kramers, then max_extension_fraction. Unpacking
// gives back the same bits (entries beyond D zero).
inline std::size_t moment_values(int dimension) { return static_cast<std::size_t>(2 * dimension * dimension + 1); }
void pack_moments(const EnsembleMoments& moments, int dimension, double* out);
EnsembleMoments unpack_moments(const double* values, int dimension);

class Ensemble {
 public:
  static constexpr std::size_t block_size = 1024;

  virtual ~Ensemble() = default;
  // Builds the ensemble with every dumbbell drawn from the spring's equilibrium distribution:
  // this rank's share of the blocks of dumbbells (the whole ensemble on a team of one).
  static std::unique_ptr<Ensemble> create(const EnsembleParameters& parameters,
                                          const ranks::Team& team = ranks::Team::alone());

  // On a team of several ranks, every call below is a collective: every rank makes it, in
  // the same order, and gets the same result (configurations(): the leader).

  // Advances every dumbbell by one time step. Returns how many dumbbells (of every rank)
  // ended it at or beyond the limit Q0 of a finitely extensible spring (the caller decides
  // that the run is unstable).
  virtual std::size_t step() = 0;
  virtual EnsembleMoments moments() const = 0;

  // Q of every dumbbell, row-major N x D, on the team's leader; the other ranks get none.
  virtual std::vector<double> configurations() const = 0;
  // Puts the ensemble back to a stored state: configurations() and steps_taken() of a
  // checkpoint (every row; each rank takes its share). The noise is keyed by the step, so the
  // continued run draws what an uninterrupted one would have.
  virtual void restore(const std::vector<double>& rows, std::uint64_t steps_taken) = 0;

  std::uint64_t steps_taken() const { return steps_taken_; }
  double time() const { return static_cast<double>(steps_taken_) * parameters_.dt; }
  const EnsembleParameters& parameters() const { return parameters_; }

 protected:
  explicit Ensemble(const EnsembleParameters& parameters) : parameters_(parameters) {}
  EnsembleParameters parameters_;
  std::uint64_t steps_taken_ = 0;
};

// Draws dumbbell i's equilibrium Q (D components into q) for the spring law: Gaussian with
// unit variance per component (Hookean); for a finitely extensible law, rejection from that
// Gaussian with acceptance exp(Q^2/2 - V(Q)/kT) <= 1, which samples the equilibrium density
// proportional to exp(-V/kT) exactly: [(1 - x) e^x]^(b/2) for FENE and [(1 - x) e^x]^(b/3)
// for Cohen's law, x = Q^2/b (both <= 1: V/kT >= Q^2/2 for both laws).
void equilibrium_configuration(int dimension, Spring spring, std::uint32_t seed, std::uint32_t i,
                               double* q);

}  // namespace qflow::polymer
