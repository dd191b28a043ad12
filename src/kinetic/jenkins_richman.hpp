#pragma once
// Jenkins-Richman transport coefficients of a 2D dense granular gas in the paper's
// dimensionless form (Section III, table "Subfunction"), and the collisional energy loss chi*.
// Units: lengths sigma, velocities U/2, temperature theta = T / (U^2/8), stresses rho_p U^2/4.
// All functions take the area fraction nu in (0, nu_c) and the hydrodynamic restitution e in
// [0, 1] and throw std::domain_error outside.  See docs/kinetic.md.

namespace gs::kinetic {

// The table's coefficient functions of nu:
//   pressure P_yy = p(nu) theta, bulk viscosity xi(nu) theta^(1/2),
//   shear viscosity eta(nu) theta^(1/2), conductivity kappa(nu) theta^(1/2),
//   and the density-gradient heat flux coefficient lambda(nu) theta^(3/2):
//   q = -kappa theta^(1/2) grad theta - lambda theta^(3/2) grad nu.
struct TransportCoefficients {
    double p, xi, eta, kappa, lambda;
};

// Table "Subfunction" as printed (PAPER-NOTES 3: at e = 1, kappa reduces to
// kappa_0 [1/g + 3 nu + (9/4 + 8/pi) nu^2 g], kept as printed).
TransportCoefficients jenkins_richman(double nu, double e);
// d/dnu of each coefficient, analytic (uses g, g', g'').
TransportCoefficients jenkins_richman_derivative(double nu, double e);

// The prefactor of chi*: (1 - e^2) / (4 sqrt(2 pi)) nu^2 g(nu).
double collisional_dissipation_coefficient(double nu, double e);
// chi* = coefficient * theta^(1/2) [4 theta - 3 sqrt(pi/2) theta^(1/2) div u]  (Section III,
// chi* as printed).  theta >= 0.
double collisional_dissipation(double nu, double theta, double div_u, double e);

} // namespace gs::kinetic
