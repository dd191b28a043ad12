#pragma once
// Initial conditions of the hydrodynamic run (Section IV.C):
//  * analytic: uniform nu_bar with a small symmetric perturbation, theta uniform, linear u_x;
//  * a tabulated profile (y, nu, u_x, [u_y], theta) interpolated onto the grid;
//  * polynomial fits of a DEM profile (even up to y^6 for nu, theta; odd up to y^5 for u_x,
//    u_y), the paper's choice (fit at t = 20).
#include "hydro/hydro_system.hpp"
#include "hydro/polynomial_fit.hpp"

#include <vector>

namespace gs::hydro {

// nu = nu_bar [1 + a cos(2 pi y / Delta)], theta = theta0, u_x = 2 u_w y / Delta, u_y = 0.
// The cosine sums to zero under the trapezoidal rule, so the grid's mean is exactly nu_bar.
FieldProfile analytic_initial_profile(const HydroGrid& grid, double nu_bar, double perturbation,
                                      double theta0, double wall_velocity);

// Linear interpolation of tabulated fields (y increasing) onto the grid nodes; outside the
// table the end values are kept.  u_y may be empty (then zero).  Throws std::invalid_argument
// on sizes, non-increasing y, or a table that does not reach within `max_gap` of each wall.
FieldProfile interpolate_profile(const HydroGrid& grid, const std::vector<double>& y,
                                 const std::vector<double>& nu, const std::vector<double>& u_x,
                                 const std::vector<double>& u_y, const std::vector<double>& theta,
                                 double max_gap);

struct DemProfileFit {
    PolynomialFitResult nu, u_x, u_y, theta;
    int even_degree = 6, odd_degree = 5;
};

// The paper's fit of a DEM profile.  u_y may be empty (fitted as zero).
DemProfileFit fit_dem_profile(const std::vector<double>& y, const std::vector<double>& nu,
                              const std::vector<double>& u_x, const std::vector<double>& u_y,
                              const std::vector<double>& theta, double channel_width,
                              int even_degree = 6, int odd_degree = 5);

// The fitted polynomials on the grid nodes (u_y set to zero at the walls).
FieldProfile evaluate_fit(const HydroGrid& grid, const DemProfileFit& fit);

} // namespace gs::hydro
