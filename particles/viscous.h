#pragma once
// The viscous pair force's two coefficients and what they give in the continuum limit
// (MODEL.md section 9).

namespace qflow::particles {

// The two coefficients of the viscous pair force a v_ij + b e_ij (e_ij . v_ij), in
// rho0 L0 v0 (MODEL.md section 9).
struct ViscousCoefficients {
  double a = 0.0, b = 0.0;
};

// a = (D+2) eta/D - zeta_b, b = (D+2) (zeta_b + (D-2) eta/D): shear viscosity eta and bulk
// viscosity zeta_b in D dimensions (MODEL.md section 9). D = 3, zeta_b = 0: a = b = 5 eta/3.
ViscousCoefficients stated_viscous_coefficients(int dimension, double eta, double zeta_b);
// The seed paper's a = b = 5 eta/3 in any dimension (its 2D runs: shear viscosity 25/24 eta).
ViscousCoefficients paper_viscous_coefficients(double eta);
// What a pair of coefficients gives in the continuum limit (MODEL.md section 9):
// shear viscosity (a + b/(D+2))/2, bulk viscosity b/(D+2) - eta (1 - 2/D).
double shear_viscosity(int dimension, ViscousCoefficients c);
double bulk_viscosity(int dimension, ViscousCoefficients c);

}  // namespace qflow::particles
