#pragma once
// The homogeneous states of the paper's hydrodynamic equations (Section III with the chosen
// closures, kinetic/closures.hpp), in the paper's units (lengths sigma, velocities U/2, time
// 2 sigma/U, theta = T/(U^2/8), stresses rho_p U^2/4).  Derivations: docs/kinetic.md,
// "Homogeneous states".
//
// Uniform shear flow u_x = shear_rate y (Lees-Edwards): with no gradients of nu and theta the
// energy equation is (nu/2) d theta/dt = -P_yx du_x/dy - chi = (eta/2) theta^(1/2) rate^2 -
// K theta^(3/2), K = chi* / theta^(3/2) without compression
// (uniform_dissipation_coefficient).  Its steady state: theta = eta rate^2 / (2 K), the
// stresses P_xx = P_yy = p theta (P_ij as printed has no normal-stress difference) and
// P_xy = -(eta/2) theta^(1/2) rate.  Everything scales with rate^2 (Bagnold).
//
// Homogeneous cooling: (nu/2) d theta/dt = -K theta^(3/2) gives Haff's law
// theta(t) = theta_0 / (1 + t/t0)^2, t0 = nu / (K theta_0^(1/2)).
#include "kinetic/closures.hpp"

namespace gs::kinetic {

struct UniformShearState {
    // Per shear_rate^2: theta, and the stresses (P_xy < 0, the y-flux of x-momentum for a
    // positive rate).
    double theta, p_xx, p_yy, p_xy;
};
UniformShearState uniform_shear_state(double nu, double e, const Closures& c);

// Haff's time t0 of the homogeneous cooling state from theta_0 (> 0).
double haff_time(double nu, double e, double theta0, const Closures& c);

} // namespace gs::kinetic
