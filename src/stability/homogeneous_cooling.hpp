#pragma once
// Linear modes of the homogeneous cooling state (HCS) of the paper's hydrodynamic equations
// (Section III with the chosen closures), docs/stability.md section 2.
//
// Time variable in which the base state is steady: d tau = theta_H(t)^(1/2) dt / sigma, with
// velocities scaled by theta_H^(1/2) (w = u / theta_H^(1/2)) and the temperature by theta_H
// (delta T = delta theta / theta_H); theta_H(t) is Haff's law (kinetic::haff_time).  Growth
// rates are per unit tau.  Wavenumbers in 1/sigma; a periodic box of side L is unstable to a
// mode unstable for k < k_c when L > L_c = 2 pi / k_c.
#include "kinetic/closures.hpp"

#include <array>
#include <complex>

#include <Eigen/Core>

namespace gs::stability {

// The linearised HCS equations for a wavevector (0, k) (along y) acting on
// X = (delta nu, w_x, w_y, delta T): dX/dtau = M X.  w_x is the shear (vortex) mode, (delta nu,
// w_y, delta T) the longitudinal ones.
Eigen::Matrix4cd hcs_matrix(double nu, double e, const kinetic::Closures& cl, double k);

struct HcsModes {
    double shear = 0; // s_perp(k) = (K - eta k^2 / 2) / nu
    // The three longitudinal eigenvalues (heat/clustering and two sound-like ones), by
    // decreasing real part.
    std::array<std::complex<double>, 3> longitudinal{};
};
// From the eigenvalues of hcs_matrix (each classified by its eigenvector).
HcsModes hcs_modes(double nu, double e, const kinetic::Closures& cl, double k);

struct HcsCriticalSizes {
    double k_shear = 0, k_heat = 0; // critical wavenumbers (unstable below)
    double shear = 0, heat = 0;     // L_c = 2 pi / k_c of the shear and the heat mode
};
// Closed forms (docs/stability.md): k_perp^2 = 2 K / eta,
// k_par^2 = (p K' - p K / nu - p' K / 2) / (p' kappa - p lambda).  e < 1.
HcsCriticalSizes hcs_critical_sizes(double nu, double e, const kinetic::Closures& cl);
// The same from the eigenvalues of hcs_matrix: the largest real part of the shear and of the
// longitudinal eigenvalues bisected to zero (relative tolerance `rel_tol` in k).
HcsCriticalSizes hcs_critical_sizes_numerical(double nu, double e, const kinetic::Closures& cl,
                                              double rel_tol = 1e-10);

} // namespace gs::stability
