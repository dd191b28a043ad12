#include "hydro/initial_profile.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace gs::hydro {

FieldProfile analytic_initial_profile(const HydroGrid& grid, double nu_bar, double perturbation,
                                      double theta0, double wall_velocity) {
    FieldProfile p;
    const double delta = grid.channel_width;
    for (int j = 0; j < grid.nodes(); ++j) {
        const double y = grid.y(j);
        p.y.push_back(y);
        p.nu.push_back(nu_bar *
                       (1.0 + perturbation * std::cos(2.0 * std::numbers::pi * y / delta)));
        p.u_x.push_back(2.0 * wall_velocity * y / delta);
        p.u_y.push_back(0.0);
        p.theta.push_back(theta0);
    }
    return p;
}

FieldProfile interpolate_profile(const HydroGrid& grid, const std::vector<double>& y,
                                 const std::vector<double>& nu, const std::vector<double>& u_x,
                                 const std::vector<double>& u_y, const std::vector<double>& theta,
                                 double max_gap) {
    const std::size_t n = y.size();
    if (n < 2) throw std::invalid_argument("profile: needs at least two rows");
    if (nu.size() != n || u_x.size() != n || theta.size() != n || (!u_y.empty() && u_y.size() != n))
        throw std::invalid_argument("profile: columns differ in length");
    for (std::size_t i = 1; i < n; ++i)
        if (!(y[i] > y[i - 1])) throw std::invalid_argument("profile: y must increase strictly");
    const double lo = grid.y(0), hi = grid.y(grid.intervals);
    if (y.front() > lo + max_gap || y.back() < hi - max_gap)
        throw std::invalid_argument(
            fmt::format("profile: y covers [{}, {}], the channel [{}, {}] (allowed gap {})",
                        y.front(), y.back(), lo, hi, max_gap));
    auto interp = [&](const std::vector<double>& f, double x) {
        if (f.empty()) return 0.0;
        if (x <= y.front()) return f.front();
        if (x >= y.back()) return f.back();
        const auto it = std::upper_bound(y.begin(), y.end(), x);
        const std::size_t i = static_cast<std::size_t>(it - y.begin());
        const double w = (x - y[i - 1]) / (y[i] - y[i - 1]);
        return (1.0 - w) * f[i - 1] + w * f[i];
    };
    FieldProfile p;
    for (int j = 0; j < grid.nodes(); ++j) {
        const double x = grid.y(j);
        p.y.push_back(x);
        p.nu.push_back(interp(nu, x));
        p.u_x.push_back(interp(u_x, x));
        p.u_y.push_back(j == 0 || j == grid.intervals ? 0.0 : interp(u_y, x));
        p.theta.push_back(interp(theta, x));
    }
    return p;
}

DemProfileFit fit_dem_profile(const std::vector<double>& y, const std::vector<double>& nu,
                              const std::vector<double>& u_x, const std::vector<double>& u_y,
                              const std::vector<double>& theta, double channel_width,
                              int even_degree, int odd_degree) {
    const double scale = 0.5 * channel_width;
    DemProfileFit fit;
    fit.even_degree = even_degree;
    fit.odd_degree = odd_degree;
    fit.nu = fit_parity_polynomial(y, nu, Parity::even, even_degree, scale);
    fit.theta = fit_parity_polynomial(y, theta, Parity::even, even_degree, scale);
    fit.u_x = fit_parity_polynomial(y, u_x, Parity::odd, odd_degree, scale);
    const std::vector<double> zeros(y.size(), 0.0);
    fit.u_y = fit_parity_polynomial(y, u_y.empty() ? zeros : u_y, Parity::odd, odd_degree, scale);
    return fit;
}

FieldProfile evaluate_fit(const HydroGrid& grid, const DemProfileFit& fit) {
    FieldProfile p;
    for (int j = 0; j < grid.nodes(); ++j) {
        const double y = grid.y(j);
        p.y.push_back(y);
        p.nu.push_back(fit.nu.polynomial(y));
        p.u_x.push_back(fit.u_x.polynomial(y));
        p.u_y.push_back(j == 0 || j == grid.intervals ? 0.0 : fit.u_y.polynomial(y));
        p.theta.push_back(fit.theta.polynomial(y));
    }
    return p;
}

} // namespace gs::hydro
