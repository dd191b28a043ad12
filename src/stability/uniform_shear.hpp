#pragma once
// Linear stability of the uniform shear flow (USF) of the paper's hydrodynamic equations
// (Section III with the chosen closures), docs/stability.md section 3.
//
// Base state (kinetic::uniform_shear_state): u_x = gamma y, theta_0 = eta gamma^2 / (2 K).
// Every rate is proportional to gamma and no length depends on it: the functions below work
// in units gamma = 1 (rates in gamma, wavenumbers in 1/sigma; L_c is independent of gamma).
#include "kinetic/closures.hpp"

#include <array>
#include <complex>
#include <vector>

#include <Eigen/Core>

namespace gs::stability {

// The linearised USF equations for a perturbation exp(i k_x x + i k_y y) in the shearing frame
// acting on X = (delta nu, delta u_x, delta u_y, delta theta), gamma = 1: dX/dt = M X (with
// k_y = k_y(t) = k_y0 - k_x t for a shearing wave).
Eigen::Matrix4cd uniform_shear_matrix(double nu, double e, const kinetic::Closures& cl, double kx,
                                      double ky);

// Eigenvalues of M(0, k) (the modes that depend on y only: layering, shear banding), by
// decreasing real part.
std::array<std::complex<double>, 4> layering_modes(double nu, double e, const kinetic::Closures& cl,
                                                   double k);

struct LayeringCritical {
    double log_epsilon_slope =
        0;                 // (ln R)'(nu), R = K eta / (2 p^2) (steady::uniform_shear_epsilon)
    bool unstable = false; // R' > 0: unstable for k < k_c
    double k_c = 0;        // closed form, k_c^2 = p K (ln R)' / (p' kappa - p lambda)
    double size = 0;       // L_c = 2 pi / k_c (0 when stable at every size)
    double k_fastest = 0, growth_fastest = 0; // the fastest-growing layering mode (if unstable)
};
LayeringCritical layering_critical(double nu, double e, const kinetic::Closures& cl);
// k_c from the eigenvalues (largest real part of M(0, k) bisected to zero; 0 when stable).
double layering_critical_wavenumber_numerical(double nu, double e, const kinetic::Closures& cl,
                                              double rel_tol = 1e-10);

// A shearing wave k_x != 0 integrated over the strain window gamma t in [0, strain], started
// at k_y0 = (strain/2) k_x, so that it turns from leading to trailing through k_y = 0 at the
// middle (RK4, at least `steps` steps).  Amplifications in the scaled norm
// D = diag(1/nu, theta_0^(-1/2), theta_0^(-1/2), 1/theta_0): the largest singular value of the
// propagator D Phi(t2, t1) D^-1 between any two of 201 equally spaced times t1 < t2 of the
// window, and the largest |Phi_nunu(t2, t1)| (density to density).
struct ShearingWaveAmplification {
    double kx = 0, strain = 0;
    double max_gain = 0, strain_from = 0, strain_to = 0; // the best pair t1 -> t2
    double max_density_gain = 0, density_strain_from = 0, density_strain_to = 0;
    double final_gain = 0; // Phi(strain, 0)
};
ShearingWaveAmplification shearing_wave_amplification(double nu, double e,
                                                      const kinetic::Closures& cl, double kx,
                                                      double strain, int steps = 4000);

} // namespace gs::stability
