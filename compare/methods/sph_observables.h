#pragma once
// The `sph` method's observables along the run, with their exact references. They carry the
// names of the ensemble method (extra stress, tension positive, tau = C3 (<Q f(Q)> - I)
// averaged over particles and dumbbells, <Q f(Q)> = <QQ> for Hookean springs; the thermal
// model's C3 rho_i N_i (<f(Q) QQ>_i - theta_i I)), plus the total momentum and kinetic energy
// of the particles, the rms peculiar velocity |v - gdot (y - L0/2) e_x| and the
// particle-to-particle spread of the shear rate (grad v)_yx of Eq. 28 that advects Q; with the
// thermal model also the box's temperature, entropy, energies and dumbbell number
// (FluidMoments) and the heating rate; and from the spectrum of v' (sph_velocity_spectrum.h)
// the shares of its binned kinetic energy in the box's largest modes and in its largest shear
// wave, and that wave's two amplitudes, whose integrated autocorrelation time (tau_int of their
// window averages) is the time the particles' own motion persists at the box's scale.
#include <optional>
#include <string>
#include <vector>

#include "compare/hdf5.h"
#include "compare/methods/homogeneous_observables.h"
#include "compare/methods/observable_list.h"
#include "compare/methods/sph_velocity_spectrum.h"
#include "compare/scene.h"
#include "particles/fluid.h"
#include "polymer/tensor.h"

namespace qflow::compare {

// What the observables read at one observation: the polymer's moments (<QQ> and <Q f(Q)> over
// the particles and their dumbbells), the box averages, and the heating rate since the previous
// observation, and the spectrum of the peculiar velocity.
struct SphSample {
  PolymerMoments polymer;
  particles::FluidMoments fluid;
  PeculiarSpectrum spectrum;
  double heating_rate = 0.0;
};

class SphObservables {
 public:
  // kappa = (grad v)^T of the imposed flow (the references' start-up and steady state).
  SphObservables(const Scene& scene, const particles::FluidParticleParameters& p, const Eigen::Matrix3d& kappa);

  const std::vector<std::string>& names() const { return list_.names(); }

  // Their values from the fluid, its box averages m and the spectrum of its v'; each call is an
  // observation of the heating rate (the internal energy's change since the previous one).
  std::vector<double> values(const particles::FluidParticles& fluid, const particles::FluidMoments& m,
                             const PeculiarSpectrum& spectrum) const;

  // The exact value of observable k, steady (t = nullopt) or in the start-up at time t.
  std::optional<double> reference(std::size_t k, std::optional<double> t) const { return list_.reference(k, t); }

  // The heating rate's previous observation (the thermal model), for exact checkpoints.
  void write_checkpoint(const hdf5::Group& group) const;
  void restore_checkpoint(const hdf5::Group& group);

 private:
  void register_fluid_observables();
  void register_gradient_observables();
  void register_spectrum_observables();
  Eigen::Matrix3d thermal_kramers(const particles::FluidParticles& fluid, const particles::FluidMoments& m) const;
  Eigen::Matrix3d kramers_average(const particles::FluidParticles& fluid, const Eigen::Matrix3d& conformation) const;
  double heating_rate(double time, double internal_energy) const;

  double c3_;               // the polymer stress scale C3
  int dimension_;
  bool thermal_;            // sph.energy = "ideal-gas"
  Eigen::Matrix3d imposed_kappa_;  // (grad v)^T of the imposed flow
  ObservableList<SphSample> list_;
  struct Heating {          // the previous observation, for heating_rate
    bool observed = false;
    double time = 0.0, internal_energy = 0.0, rate = 0.0;
  };
  mutable Heating heating_;
};

}  // namespace qflow::compare
