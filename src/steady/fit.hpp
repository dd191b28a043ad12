#pragma once
// Least-squares fit of the stresses p and tau of the steady theory to a measured profile
// (the paper fitted them by eye, Section V).  nu(y) depends on epsilon = (tau/p)^2 only,
// theta = p / alpha(nu) fixes p, u_x = -2 tau J(y) / sqrt(p) fixes tau / sqrt(p).
#include "steady/steady_solver.hpp"

#include <string>
#include <vector>

namespace gs::steady {

struct MeasuredProfile {
    std::vector<double> y, nu, theta, u_x;
    // Optional one-sigma errors per point (empty: estimated from the fit residuals).
    std::vector<double> nu_error, theta_error, u_x_error;
};

struct SteadyFit {
    double pressure = 0, shear_stress = 0;             // fitted p, tau
    double pressure_error = 0, shear_stress_error = 0; // one-sigma, from the covariance
    double correlation = 0;                            // corr(p, tau)
    double chi2_per_dof = 0;
    double rms_nu = 0, rms_theta = 0, rms_u_x = 0;       // residual RMS of each quantity
    double sigma_nu = 0, sigma_theta = 0, sigma_u_x = 0; // weights used (1/sigma)
    std::string weighting; // "given errors" or "per-quantity residual RMS (iterated)"
    int iterations = 0, points = 0;
    bool converged = false;
    SteadyProfile profile; // the model at the fitted values
};

// `start` supplies nu_bar, Delta, e, method and the starting p, tau.  Throws gs::InputError
// for an unusable profile (fewer than 4 points, mismatched columns, points outside the
// channel) and std::runtime_error when the model cannot be solved near the data.
SteadyFit fit_steady_profile(const MeasuredProfile& data, const SteadyParameters& start);

// The model at arbitrary y (cubic Hermite in nu and u_x with their exact derivatives,
// theta = p / alpha(nu)).  y inside [-Delta/2, Delta/2].
struct ProfileSample {
    std::vector<double> nu, theta, u_x;
};
ProfileSample sample_profile(const SteadyProfile& profile, const std::vector<double>& y);

} // namespace gs::steady
