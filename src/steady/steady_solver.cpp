#include "steady/steady_solver.hpp"

#include "core/error.hpp"
#include "kinetic/jenkins_richman.hpp"
#include "kinetic/radial_distribution.hpp"
#include "steady/half_channel.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace gs::steady {

std::string to_string(SteadyMethod m) {
    return m == SteadyMethod::quadrature ? "quadrature" : "shooting";
}
std::string to_string(ClusterShape s) {
    switch (s) {
    case ClusterShape::automatic:
        return "auto";
    case ClusterShape::centre:
        return "centre";
    default:
        return "walls";
    }
}
SteadyMethod parse_steady_method(const std::string& s) {
    if (s == "quadrature") return SteadyMethod::quadrature;
    if (s == "shooting") return SteadyMethod::shooting;
    throw InputError(fmt::format("steady method '{}': expected 'quadrature' or 'shooting'", s));
}
ClusterShape parse_cluster_shape(const std::string& s) {
    if (s == "auto") return ClusterShape::automatic;
    if (s == "centre" || s == "center") return ClusterShape::centre;
    if (s == "walls") return ClusterShape::walls;
    throw InputError(fmt::format("cluster shape '{}': expected 'auto', 'centre' or 'walls'", s));
}

namespace {

void validate(const SteadyParameters& p) {
    check_parameters(p);
}

} // namespace

void check_parameters(const SteadyParameters& p) {
    const double nu_c = p.closures.g.singular_fraction();
    if (!(p.mean_fraction > 0 && p.mean_fraction < nu_c))
        throw InputError(fmt::format("steady: mean area fraction nu_bar = {} must lie in (0, {})",
                                     p.mean_fraction, nu_c));
    if (!(p.channel_width > 0 && std::isfinite(p.channel_width)))
        throw InputError(
            fmt::format("steady: channel width Delta = {} must be positive", p.channel_width));
    if (!(p.restitution >= 0 && p.restitution <= 1))
        throw InputError(
            fmt::format("steady: restitution e = {} must lie in [0, 1]", p.restitution));
    if (!(p.pressure > 0 && std::isfinite(p.pressure)))
        throw InputError(fmt::format("steady: pressure p = {} must be positive", p.pressure));
    if (!std::isfinite(p.shear_stress))
        throw InputError(
            fmt::format("steady: shear stress tau = {} is not finite", p.shear_stress));
    if (p.grid_points < 11)
        throw InputError(fmt::format("steady: grid points = {} (at least 11)", p.grid_points));
}

namespace {

HalfChannel integrate(SteadyMethod m, const SteadyEquation& eq, double nu0, double half,
                      const std::vector<double>& y_out) {
    return m == SteadyMethod::quadrature ? integrate_half_channel_quadrature(eq, nu0, half, y_out)
                                         : integrate_half_channel_shooting(eq, nu0, half, y_out);
}

// nu(0) = nu_c / (1 + exp(-x)): logarithmic resolution near 0 and near nu_c, the closure's
// singular fraction.
double centre_from_x(double x, double nu_c) {
    return nu_c / (1 + std::exp(-x));
}
double x_from_centre(double nu, double nu_c) {
    return std::log(nu / (nu_c - nu));
}

struct MassPoint {
    double x = 0;
    double f = std::numeric_limits<double>::quiet_NaN(); // mean fraction - nu_bar (+inf: jams)
    bool centre = true;
    std::string failure;
    bool valid() const { return !std::isnan(f); }
};

class MassFunction {
  public:
    MassFunction(const SteadyEquation& eq, const SteadyParameters& p) : eq_(eq), p_(p) {}
    MassPoint operator()(double x) {
        ++evaluations;
        MassPoint m;
        m.x = x;
        const double nu0 = centre_from_x(x, eq_.max_fraction());
        HalfChannel h;
        try {
            h = integrate(p_.method, eq_, nu0, 0.5 * p_.channel_width, {});
        } catch (const std::domain_error& err) {
            m.failure = err.what();
            return m;
        }
        m.centre = h.centre_maximum;
        if (h.ok)
            m.f = h.mean_fraction - p_.mean_fraction;
        else if (!h.centre_maximum && h.failure.find("close packing") != std::string::npos)
            m.f = std::numeric_limits<double>::infinity(); // more mass than any profile holds
        m.failure = h.failure;
        return m;
    }
    bool shape_ok(const MassPoint& m) const {
        if (p_.shape == ClusterShape::centre) return m.centre;
        if (p_.shape == ClusterShape::walls) return !m.centre;
        return true;
    }
    int evaluations = 0;
    double nu_c() const { return eq_.max_fraction(); }

  private:
    const SteadyEquation& eq_;
    const SteadyParameters& p_;
};

// Illinois regula falsi on x, bisection where f is infinite.
double refine_root(MassFunction& mass, MassPoint a, MassPoint b, double nu_bar) {
    int side = 0;
    for (int it = 0; it < 300; ++it) {
        double x;
        if (std::isinf(a.f) || std::isinf(b.f))
            x = 0.5 * (a.x + b.x);
        else
            x = (a.x * b.f - b.x * a.f) / (b.f - a.f);
        if (!(x > std::min(a.x, b.x) && x < std::max(a.x, b.x))) x = 0.5 * (a.x + b.x);
        const MassPoint m = mass(x);
        if (!m.valid())
            throw std::runtime_error(fmt::format(
                "steady: no solution between nu(0) = {:.10g} and {:.10g}: {}",
                centre_from_x(a.x, mass.nu_c()), centre_from_x(b.x, mass.nu_c()), m.failure));
        if (std::abs(m.f) <= 1e-14 * nu_bar) return x;
        if ((m.f > 0) == (a.f > 0)) {
            a = m;
            if (side == -1 && std::isfinite(b.f)) b.f *= 0.5;
            side = -1;
        } else {
            b = m;
            if (side == 1 && std::isfinite(a.f)) a.f *= 0.5;
            side = 1;
        }
        if (std::abs(a.x - b.x) < 4e-16 * std::max(1.0, std::abs(x))) return x;
    }
    return 0.5 * (a.x + b.x);
}

int shape_rank(const MassPoint& a, const MassPoint& b) {
    return (a.centre ? 0 : 1) + (b.centre ? 0 : 1); // 0: both dense centre
}

} // namespace

CentreSolution solve_centre_fraction(double epsilon, const SteadyParameters& params) {
    validate(params);
    const SteadyEquation eq(params.restitution, epsilon, params.closures);
    const double nu_c = eq.max_fraction();
    MassFunction mass(eq, params);
    const double nu_bar = params.mean_fraction;
    auto finish = [&](double x) {
        // A bracket against a jammed profile (f = +inf) converges onto the jamming threshold
        // without a root: check.
        const MassPoint at = mass(x);
        if (!at.valid() || !(std::abs(at.f) <= 1e-9 * nu_bar))
            throw std::runtime_error(fmt::format(
                "steady: no {} profile with mean area fraction {} for epsilon = {:.6g}: {}",
                to_string(params.shape), nu_bar, epsilon,
                at.failure.empty() ? "the profile reaches close packing at the walls before "
                                     "it holds the mass"
                                   : at.failure));
        const double nu0 = centre_from_x(x, nu_c);
        return CentreSolution{nu0, eq.source(nu0) <= 0, mass.evaluations};
    };
    auto usable = [&](const MassPoint& m) { return m.valid() && mass.shape_ok(m); };
    auto brackets = [&](const MassPoint& a, const MassPoint& b) {
        return usable(a) && usable(b) && ((a.f > 0) != (b.f > 0));
    };
    // Warm start: search outwards from the guess.
    if (params.centre_fraction_guess > 0 && params.centre_fraction_guess < nu_c) {
        const double xg = x_from_centre(params.centre_fraction_guess, nu_c);
        const MassPoint g = mass(xg);
        if (usable(g)) {
            if (g.f == 0) return finish(xg);
            for (double step = 0.02; step < 4; step *= 2) {
                const MassPoint lo = mass(xg - step), hi = mass(xg + step);
                if (brackets(lo, g)) return finish(refine_root(mass, lo, g, nu_bar));
                if (brackets(g, hi)) return finish(refine_root(mass, g, hi, nu_bar));
            }
        }
    }
    // Scan nu(0) over (5e-6, nu_c - 1.2e-8) and take the best-ranked bracket.  Closer to
    // nu_c the area fraction as a double no longer resolves nu_c - nu (relative rounding
    // 1e-16 nu_c / (nu_c - nu)).
    std::vector<MassPoint> scan;
    for (double x = -12; x <= 18.0001; x += 0.5)
        scan.push_back(mass(x));
    const MassPoint* best_a = nullptr;
    const MassPoint* best_b = nullptr;
    for (std::size_t i = 0; i + 1 < scan.size(); ++i) {
        if (usable(scan[i]) && scan[i].f == 0) return finish(scan[i].x);
        if (!brackets(scan[i], scan[i + 1])) continue;
        if (!best_a || shape_rank(scan[i], scan[i + 1]) < shape_rank(*best_a, *best_b)) {
            best_a = &scan[i];
            best_b = &scan[i + 1];
        }
    }
    if (!best_a) {
        std::string why;
        for (const auto& m : scan)
            if (!m.failure.empty()) {
                why = ": e.g. " + m.failure;
                break;
            }
        double fmin = std::numeric_limits<double>::infinity(), fmax = -fmin;
        for (const auto& m : scan)
            if (usable(m)) {
                fmin = std::min(fmin, m.f + nu_bar);
                fmax = std::max(fmax, m.f + nu_bar);
            }
        throw std::runtime_error(fmt::format(
            "steady: no {} profile with mean area fraction {} for epsilon = {:.6g}, e = {} "
            "(monotone profiles found hold mean fractions in [{:.6g}, {:.6g}]){}",
            params.shape == ClusterShape::automatic ? "monotone" : to_string(params.shape), nu_bar,
            epsilon, params.restitution, fmin, fmax, why));
    }
    return finish(refine_root(mass, *best_a, *best_b, nu_bar));
}

SteadyProfile solve_steady(const SteadyParameters& params) {
    const auto start = std::chrono::steady_clock::now();
    validate(params);
    const double p = params.pressure, tau = params.shear_stress, e = params.restitution;
    const double epsilon = (tau / p) * (tau / p);
    const SteadyEquation eq(e, epsilon, params.closures);
    const CentreSolution cs = solve_centre_fraction(epsilon, params);
    const double half = 0.5 * params.channel_width;

    // Output grid and its non-negative half.
    const int n = params.grid_points;
    SteadyProfile out;
    out.y.resize(n);
    std::vector<double> abs_y;
    for (int i = 0; i < n; ++i)
        out.y[i] = -half + params.channel_width * i / (n - 1);
    for (int i = 0; i < n / 2; ++i)
        out.y[n - 1 - i] = -out.y[i]; // exactly symmetric
    if (n % 2 == 1) out.y[n / 2] = 0;
    for (int i = 0; i < n; ++i)
        abs_y.push_back(std::abs(out.y[i]));
    std::vector<double> half_y = abs_y;
    std::sort(half_y.begin(), half_y.end());
    half_y.erase(std::unique(half_y.begin(), half_y.end()), half_y.end());
    // Five Gauss-Legendre points inside each half-grid cell, for the cell-balance residual.
    static const double gl5_x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                    0.5384693101056831, 0.9061798459386640};
    static const double gl5_w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                    0.4786286704993665, 0.2369268850561891};
    std::vector<double> request = half_y;
    for (std::size_t k = 0; k + 1 < half_y.size(); ++k)
        for (double xg : gl5_x)
            request.push_back(0.5 * (half_y[k] + half_y[k + 1]) +
                              0.5 * (half_y[k + 1] - half_y[k]) * xg);
    std::sort(request.begin(), request.end());
    const HalfChannel h = integrate(params.method, eq, cs.nu_center, half, request);
    if (!h.ok) throw std::runtime_error("steady: final integration failed: " + h.failure);
    auto index_of = [&](double y) {
        return std::size_t(std::lower_bound(request.begin(), request.end(), y) - request.begin());
    };

    const double sqrt_p = std::sqrt(p);
    out.nu.resize(n);
    out.theta.resize(n);
    out.u_x.resize(n);
    out.du_x_dy.resize(n);
    out.dnu_dy.resize(n);
    out.heat_flux.resize(n);
    std::vector<double> w(n), G(n);
    for (int i = 0; i < n; ++i) {
        const std::size_t k = index_of(abs_y[i]);
        const double sgn = out.y[i] < 0 ? -1.0 : 1.0;
        const double nu = h.nu[k];
        const auto c = kinetic::jenkins_richman(nu, e, params.closures);
        out.nu[i] = nu;
        out.theta[i] = p / c.p;                                        // eq. (du/dy-theta)
        out.du_x_dy[i] = -2 * tau * std::sqrt(c.p) / (c.eta * sqrt_p); // eq. (du/dy-theta)
        out.u_x[i] = sgn * (-2 * tau * h.shear[k] / sqrt_p);
        w[i] = sgn * h.flux[k];
        out.dnu_dy[i] = w[i] / eq.diffusivity(nu);
        out.heat_flux[i] = p * sqrt_p * w[i];
        G[i] = eq.source(nu);
    }

    SteadySummary& s = out.summary;
    s.nu_center = cs.nu_center;
    s.nu_wall = h.nu_wall;
    s.theta_center = p / eq.alpha(cs.nu_center);
    s.theta_wall = p / eq.alpha(h.nu_wall);
    s.u_x_wall = -2 * tau * h.shear_integral / sqrt_p;
    s.epsilon = epsilon;
    s.pressure = p;
    s.shear_stress = tau;
    s.restitution = e;
    s.closures = params.closures;
    s.mean_fraction = h.mean_fraction;
    s.method = params.method;
    s.shape = cs.centre_maximum ? ClusterShape::centre : ClusterShape::walls;
    s.uniform = std::abs(h.nu_wall - cs.nu_center) <= 1e-9 * cs.nu_center;
    s.mass_iterations = cs.evaluations;

    // Width where nu > nu_bar, crossings located by linear interpolation on the grid.
    const double dy = params.channel_width / (n - 1);
    double width = 0;
    for (int i = 0; i + 1 < n; ++i) {
        const double a = out.nu[i] - params.mean_fraction, b = out.nu[i + 1] - params.mean_fraction;
        if (a > 0 && b > 0)
            width += dy;
        else if (a > 0 || b > 0)
            width += dy * std::max(a, b) / std::abs(b - a);
    }
    s.cluster_width = s.uniform ? 0.0 : width;

    // Residual of the ODE on the grid, cell by cell in integral form:
    //   w(y_k+1) - w(y_k) = int G(nu) dy   and   nu(y_k+1) - nu(y_k) = int w / F dy,
    // the integrals by 5-point Gauss-Legendre on the solution's own values inside the cell;
    // scaled by h max|G| and h max|dnu/dy|.
    double gmax = 0, nupmax = 0, r_flux = 0, r_nu = 0;
    for (int i = 0; i < n; ++i) {
        gmax = std::max(gmax, std::abs(G[i]));
        nupmax = std::max(nupmax, std::abs(out.dnu_dy[i]));
    }
    for (std::size_t k = 0; k + 1 < half_y.size(); ++k) {
        const std::size_t a = index_of(half_y[k]), b = index_of(half_y[k + 1]);
        const double hk = half_y[k + 1] - half_y[k];
        double intG = 0, intNu = 0;
        for (int j = 0; j < 5; ++j) {
            const std::size_t m = a + 1 + j;
            intG += 0.5 * hk * gl5_w[j] * eq.source(h.nu[m]);
            intNu += 0.5 * hk * gl5_w[j] * h.flux[m] / eq.diffusivity(h.nu[m]);
        }
        r_flux = std::max(r_flux, std::abs(h.flux[b] - h.flux[a] - intG) / (hk * gmax));
        r_nu =
            std::max(r_nu, std::abs(h.nu[b] - h.nu[a] - intNu) / (hk * std::max(nupmax, 1e-300)));
    }
    s.residual = gmax > 0 ? std::max(r_flux, r_nu) : 0.0;
    // The same with 4th-order central differences at the grid points (truncation O(h^4)).
    double fd_flux = 0, fd_nu = 0;
    auto d4 = [&](const std::vector<double>& f, int i) {
        return (f[i - 2] - 8 * f[i - 1] + 8 * f[i + 1] - f[i + 2]) / (12 * dy);
    };
    for (int i = 2; i + 2 < n; ++i) {
        fd_flux = std::max(fd_flux, std::abs(d4(w, i) - G[i]));
        fd_nu = std::max(fd_nu, std::abs(d4(out.nu, i) - out.dnu_dy[i]));
    }
    s.residual_fd4 =
        std::max(gmax > 0 ? fd_flux / gmax : fd_flux, nupmax > 0 ? fd_nu / nupmax : fd_nu);

    // Energy budget of a half channel (docs/paper-readings.md S2).
    EnergyBudget& en = s.energy;
    const double p32 = p * sqrt_p;
    en.heat_in_per_wall = -p32 * h.flux_wall;
    en.dissipation = p32 * h.dissipation_integral;
    en.viscous_heating = -tau * s.u_x_wall;
    en.wall_work = std::abs(tau) * 1.0;
    en.slip_heating = -tau * (1.0 - s.u_x_wall);
    en.implied_wall_loss = en.slip_heating - en.heat_in_per_wall;
    en.balance_residual = (en.heat_in_per_wall - (en.dissipation - en.viscous_heating)) /
                          std::max(en.dissipation + en.viscous_heating, 1e-300);

    s.solve_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

} // namespace gs::steady
