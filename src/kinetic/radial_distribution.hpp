#pragma once
// Radial distribution function at contact, g(nu), of Volfson et al. as used by the paper:
// eq. (CS-f), a logistic blend of the Carnahan-Starling-like g_c (dilute/moderate) and the
// free-volume g_f (dense, diverges at nu_c).  PAPER-NOTES 3.  Derivation notes: docs/kinetic.md.
//
// Every function takes the area fraction nu and the (hydrodynamic) restitution e; nu must lie
// in (0, nu_c) and e in [0, 1], otherwise std::domain_error is thrown (never a NaN).

namespace gs::kinetic {

// Constants of eq. (CS-f).
inline constexpr double close_packing_fraction = 0.82;  // nu_c
inline constexpr double blend_centre_fraction = 0.7006; // nu_0
inline constexpr double blend_width = 0.0111;           // m_0

// Throws std::domain_error unless 0 < nu < nu_c and 0 <= e <= 1.  `who` names the caller.
void check_kinetic_domain(double nu, double e, const char* who);

// g_c(nu) = (1 - 7 nu / 16) / (1 - nu)^2 (below eq. CS-f), and its nu-derivatives.
double radial_distribution_dilute(double nu);
double radial_distribution_dilute_derivative(double nu);
double radial_distribution_dilute_second_derivative(double nu);

// g_f(nu) = [(1 + e) nu (sqrt(nu_c / nu) - 1)]^(-1) (below eq. CS-f), and its nu-derivatives.
double radial_distribution_dense(double nu, double e);
double radial_distribution_dense_derivative(double nu, double e);
double radial_distribution_dense_second_derivative(double nu, double e);

// Logistic weight w(nu) = 1 / (1 + exp[-(nu - nu_0)/m_0]) of g_f in eq. (CS-f).
double radial_distribution_blend_weight(double nu);

// g(nu) = g_c + (g_f - g_c) w, eq. (CS-f); evaluated as (1 - w) g_c + w g_f with 1 - w
// computed directly, so that 0 * inf never occurs (PAPER-NOTES 3).
double radial_distribution(double nu, double e);
// dg/dnu, analytic.
double radial_distribution_derivative(double nu, double e);
// d^2 g / dnu^2, analytic (needed for d lambda / d nu).  Note: the g_f tail makes it grow as
// w(nu) nu^(-5/2) for nu -> 0 (it exceeds g_c'' below nu ~ 1e-11); this is the model's.
double radial_distribution_second_derivative(double nu, double e);

} // namespace gs::kinetic
