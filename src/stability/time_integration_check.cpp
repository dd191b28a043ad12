#include "stability/time_integration_check.hpp"

#include "hydro/hydro_solver.hpp"
#include "kinetic/homogeneous_states.hpp"
#include "kinetic/jenkins_richman.hpp"
#include "stability/homogeneous_cooling.hpp"
#include "stability/uniform_shear.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace gs::stability {

namespace {
constexpr double pi = std::numbers::pi;
using cd = std::complex<double>;

// Fourier coefficient at wavenumber k of nodal values f on y: (2/N) |sum f_j exp(-i k y_j)|.
double fourier_amplitude(const std::vector<double>& y, const std::vector<double>& f, double k) {
    cd s = 0;
    for (std::size_t j = 0; j < y.size(); ++j)
        s += f[j] * std::exp(cd(0.0, -k * y[j]));
    return 2.0 * std::abs(s) / static_cast<double>(y.size());
}

// Least-squares slope of ln a against t over t in [t0, t1].
double log_slope(const std::vector<double>& t, const std::vector<double>& a, double t0, double t1) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] < t0 || t[i] > t1) continue;
        const double x = t[i], yv = std::log(a[i]);
        n += 1, sx += x, sy += yv, sxx += x * x, sxy += x * yv;
    }
    if (n < 3) throw std::runtime_error("growth fit: fewer than 3 points in the window");
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// The largest diffusivity of the equations at (nu, theta): momentum (eta + xi) theta^(1/2)/nu,
// heat 2 kappa theta^(1/2)/nu.
double largest_diffusivity(double nu, double theta, double e, const kinetic::Closures& cl) {
    const auto c = kinetic::jenkins_richman(nu, e, cl);
    const double st = std::sqrt(theta);
    return std::max((c.eta + c.xi) * st / nu, 2.0 * c.kappa * st / nu);
}

// RK4's time step on a grid of spacing h at (nu, theta): the explicit limits of diffusion and
// sound.
double explicit_time_step(double h, double nu, double theta, double e, const kinetic::Closures& cl,
                          const TimeIntegrationSettings& s) {
    return std::min(s.time_step_factor * h * h / largest_diffusivity(nu, theta, e, cl),
                    0.2 * h / std::sqrt(theta));
}

// The nonlinear hydro of one wavelength 2 pi / k of a periodic (or sheared-periodic) domain about
// the base state (nu, theta0), RK4 at the explicit stability limit of the grid (diffusion and
// sound); the output times are the caller's.
hydro::HydroParameters one_wavelength_run(hydro::HydroBoundary boundary, double k, double nu,
                                          double theta0, double e, const kinetic::Closures& cl,
                                          double shear_rate, const TimeIntegrationSettings& s) {
    hydro::HydroParameters p;
    p.model = hydro::HydroModel::full;
    p.grid.boundary = boundary;
    p.grid.channel_width = 2.0 * pi / k;
    p.grid.intervals = s.points_per_wavelength;
    p.physics.restitution = e;
    p.physics.closures = cl;
    p.physics.shear_rate = shear_rate;
    p.integrator.kind = hydro::IntegratorKind::rk4;
    p.integrator.time_step = explicit_time_step(p.grid.spacing(), nu, theta0, e, cl, s);
    p.start_time = 0.0;
    return p;
}

// The initial profile of a check: the base state (nu, u_x = shear_rate y, u_y = 0, theta0)
// plus the mode Re(x e^{i k y}) on the run's grid, x = (d nu, d u_x, d u_y, d theta).
hydro::FieldProfile base_plus_mode(const hydro::HydroGrid& grid, double k,
                                   const Eigen::Vector4cd& x, double nu, double shear_rate,
                                   double theta0) {
    hydro::FieldProfile init;
    for (int j = 0; j < grid.nodes(); ++j) {
        const double y = grid.y(j);
        const cd ph = std::exp(cd(0.0, k * y));
        init.y.push_back(y);
        init.nu.push_back(nu + (x(0) * ph).real());
        init.u_x.push_back(shear_rate * y + (x(1) * ph).real());
        init.u_y.push_back((x(2) * ph).real());
        init.theta.push_back(theta0 + (x(3) * ph).real());
    }
    return init;
}

void finish(GrowthCheck& g) {
    g.relative_error = std::abs(g.measured - g.predicted) / std::abs(g.predicted);
    g.amplitude_start = g.amplitude.front();
    g.amplitude_end = g.amplitude.back();
}
} // namespace

const char* to_string(HcsMode m) {
    return m == HcsMode::shear ? "shear" : "heat";
}

GrowthCheck hcs_growth_by_time_integration(double nu, double e, const kinetic::Closures& cl,
                                           HcsMode mode, double k,
                                           const TimeIntegrationSettings& s) {
    if (!(k > 0)) throw std::invalid_argument("hcs growth check: k must be positive");
    const double theta0 = 1.0;
    Eigen::ComplexEigenSolver<Eigen::Matrix4cd> es(hcs_matrix(nu, e, cl, k));
    // Pick the eigenvector: the shear mode is along w_x; the heat mode is the longitudinal one
    // with the largest real part.
    int pick = -1;
    for (int i = 0; i < 4; ++i) {
        const auto v = es.eigenvectors().col(i);
        const bool shear = std::norm(v(1)) > 0.5 * v.squaredNorm();
        if (shear != (mode == HcsMode::shear)) continue;
        if (pick < 0 || es.eigenvalues()(i).real() > es.eigenvalues()(pick).real()) pick = i;
    }
    Eigen::Vector4cd x = es.eigenvectors().col(pick);
    const cd s_mode = es.eigenvalues()(pick);
    const double scale =
        std::max({std::abs(x(0)) / nu, std::abs(x(1)), std::abs(x(2)), std::abs(x(3))});
    x *= s.amplitude / scale;

    auto p = one_wavelength_run(hydro::HydroBoundary::periodic, k, nu, theta0, e, cl, 0.0, s);
    const double K = kinetic::uniform_dissipation_coefficient(nu, e, cl);
    const double t0 = kinetic::haff_time(nu, e, theta0, cl);
    const double window = s.window > 0 ? s.window : 4.0 / std::abs(s_mode.real());
    // outputs uniform in tau = (nu/K) ln(1 + t/t0) (Haff; the measurement uses the run's own
    // mean temperature)
    p.output_times.clear();
    for (int i = 0; i <= s.outputs; ++i) {
        const double tau = window * i / s.outputs;
        p.output_times.push_back(t0 * std::expm1(K * tau / nu));
    }
    p.report_interval = p.output_times.back();

    // (theta0 = 1: the mode's velocities are in units of sqrt(theta0), its theta relative)
    const hydro::FieldProfile init = base_plus_mode(p.grid, k, x, nu, 0.0, theta0);
    // The gas cools, so the diffusive limit of RK4's step grows like theta^(-1/2): the
    // integrator is restarted at every output with the step of the current mean temperature.
    hydro::HydroSystem sys(p.model, p.grid, p.physics);
    std::vector<double> state = sys.pack(init);
    struct Snapshot {
        double time;
        hydro::FieldProfile profile;
    };
    std::vector<Snapshot> profiles{{0.0, sys.unpack(state.data())}};
    long steps = 0;
    for (std::size_t i = 1; i < p.output_times.size(); ++i) {
        const auto& last = profiles.back().profile;
        double mean = 0;
        for (double th : last.theta)
            mean += th;
        mean /= static_cast<double>(last.theta.size());
        auto settings = p.integrator;
        settings.time_step = explicit_time_step(p.grid.spacing(), nu, mean, e, cl, s);
        auto integ = hydro::make_integrator(sys, settings, p.output_times[i - 1], state);
        if (integ->advance_to(p.output_times[i]) != hydro::AdvanceStatus::ok)
            throw std::runtime_error("hcs growth check: the run stopped: " + integ->message());
        state = integ->state();
        steps += integ->steps();
        profiles.push_back({p.output_times[i], sys.unpack(state.data())});
    }
    struct {
        std::vector<Snapshot> profiles;
        struct {
            long steps;
        } summary;
    } run{std::move(profiles), {steps}};

    GrowthCheck g;
    g.state = "HCS";
    g.mode = to_string(mode);
    g.nu = nu, g.e = e, g.k = k;
    g.predicted = s_mode.real();
    g.grid_points = p.grid.nodes();
    g.steps = run.summary.steps;
    double tau = 0, prev_t = 0, prev_root = 0;
    for (std::size_t i = 0; i < run.profiles.size(); ++i) {
        const auto& pr = run.profiles[i].profile;
        double mean = 0;
        for (double th : pr.theta)
            mean += th;
        mean /= static_cast<double>(pr.theta.size());
        const double root = std::sqrt(mean), t = run.profiles[i].time;
        if (i > 0) tau += 0.5 * (root + prev_root) * (t - prev_t);
        prev_t = t, prev_root = root;
        std::vector<double> f(pr.y.size());
        for (std::size_t j = 0; j < f.size(); ++j)
            f[j] = mode == HcsMode::shear ? pr.u_x[j] / root : pr.nu[j];
        g.time.push_back(tau);
        g.amplitude.push_back(fourier_amplitude(pr.y, f, k));
    }
    g.fit_start = 0.5 * g.time.back();
    g.fit_end = g.time.back();
    g.measured = log_slope(g.time, g.amplitude, g.fit_start, g.fit_end);
    finish(g);
    return g;
}

GrowthCheck usf_growth_by_time_integration(double nu, double e, const kinetic::Closures& cl,
                                           double k, const TimeIntegrationSettings& s) {
    if (!(k > 0)) throw std::invalid_argument("usf growth check: k must be positive");
    const double gamma = 1.0;
    const double theta0 = kinetic::uniform_shear_state(nu, e, cl).theta * gamma * gamma;
    const double st = std::sqrt(theta0);
    Eigen::ComplexEigenSolver<Eigen::Matrix4cd> es(uniform_shear_matrix(nu, e, cl, 0.0, k));
    int pick = 0;
    for (int i = 1; i < 4; ++i)
        if (es.eigenvalues()(i).real() > es.eigenvalues()(pick).real()) pick = i;
    Eigen::Vector4cd x = es.eigenvectors().col(pick);
    const cd s_mode = es.eigenvalues()(pick);
    const double scale = std::max(
        {std::abs(x(0)) / nu, std::abs(x(1)) / st, std::abs(x(2)) / st, std::abs(x(3)) / theta0});
    x *= s.amplitude / scale;
    const bool use_density = std::abs(x(0)) / nu > 1e-3 * s.amplitude;

    auto p =
        one_wavelength_run(hydro::HydroBoundary::sheared_periodic, k, nu, theta0, e, cl, gamma, s);
    const double window = s.window > 0 ? s.window : 4.0 / std::abs(s_mode.real());
    p.output_times.clear();
    for (int i = 0; i <= s.outputs; ++i)
        p.output_times.push_back(window * i / s.outputs);
    p.report_interval = window;

    const hydro::FieldProfile init = base_plus_mode(p.grid, k, x, nu, gamma, theta0);
    const auto run = hydro::run_hydro(p, init);
    if (run.summary.status != hydro::RunStatus::completed)
        throw std::runtime_error("usf growth check: the run stopped: " + run.summary.message);

    GrowthCheck g;
    g.state = "USF";
    g.mode = "layering";
    g.nu = nu, g.e = e, g.k = k;
    g.predicted = s_mode.real();
    g.grid_points = p.grid.nodes();
    g.steps = run.summary.steps;
    for (const auto& snap : run.profiles) {
        const auto& pr = snap.profile;
        g.time.push_back(gamma * snap.time);
        g.amplitude.push_back(fourier_amplitude(pr.y, use_density ? pr.nu : pr.theta, k));
    }
    g.fit_start = 0.5 * g.time.back();
    g.fit_end = g.time.back();
    g.measured = log_slope(g.time, g.amplitude, g.fit_start, g.fit_end);
    finish(g);
    return g;
}

} // namespace gs::stability
