#include "particles/viscous.h"

namespace qflow::particles {

ViscousCoefficients stated_viscous_coefficients(int dimension, double eta, double zeta_b) {
  const double d = dimension;
  return {(d + 2.0) * eta / d - zeta_b, (d + 2.0) * (zeta_b + (d - 2.0) * eta / d)};
}

ViscousCoefficients paper_viscous_coefficients(double eta) { return {5.0 * eta / 3.0, 5.0 * eta / 3.0}; }

double shear_viscosity(int dimension, ViscousCoefficients c) {
  return 0.5 * (c.a + c.b / (dimension + 2.0));
}

double bulk_viscosity(int dimension, ViscousCoefficients c) {
  return c.b / (dimension + 2.0) - shear_viscosity(dimension, c) * (1.0 - 2.0 / dimension);
}

}  // namespace qflow::particles
