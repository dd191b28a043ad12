// The theory's solvers from Python: the steady state of Section V (granshear.steady:
// src/steady/) and the 1D hydrodynamics of Section IV (granshear.hydro: src/hydro/, with a
// Python callback per output time).  Parameters are the library's structs filled from keyword
// arguments (defaults: the paper's values, data/paper_values.json); results are numpy arrays.
#include "bindings.hpp"

#include "core/paper_values.hpp"
#include "hydro/hydro_solver.hpp"
#include "hydro/initial_profile.hpp"
#include "kinetic/closures.hpp"
#include "steady/fit.hpp"
#include "steady/steady_solver.hpp"
#include "steady/wall_conditions.hpp"

#include <cmath>
#include <numbers>
#include <optional>

#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>

namespace gs::python {

namespace {

using kinetic::Closures;

py::dict steady_summary(const steady::SteadySummary& s) {
    py::dict d;
    d["nu_center"] = s.nu_center;
    d["nu_wall"] = s.nu_wall;
    d["theta_center"] = s.theta_center;
    d["theta_wall"] = s.theta_wall;
    d["u_x_wall"] = s.u_x_wall;
    d["cluster_width"] = s.cluster_width;
    d["epsilon"] = s.epsilon;
    d["p"] = s.pressure;
    d["tau"] = s.shear_stress;
    d["e"] = s.restitution;
    d["closures"] = s.closures;
    d["mean_fraction"] = s.mean_fraction;
    d["method"] = steady::to_string(s.method);
    d["shape"] = steady::to_string(s.shape);
    d["uniform"] = s.uniform;
    d["residual"] = s.residual;
    d["residual_fd4"] = s.residual_fd4;
    d["solve_seconds"] = s.solve_seconds;
    py::dict e;
    e["heat_in_per_wall"] = s.energy.heat_in_per_wall;
    e["dissipation"] = s.energy.dissipation;
    e["viscous_heating"] = s.energy.viscous_heating;
    e["wall_work"] = s.energy.wall_work;
    e["slip_heating"] = s.energy.slip_heating;
    e["implied_wall_loss"] = s.energy.implied_wall_loss;
    e["balance_residual"] = s.energy.balance_residual;
    d["energy"] = e;
    return d;
}

py::dict steady_profile(const steady::SteadyProfile& p) {
    py::dict d;
    d["y"] = copy_array(p.y);
    d["nu"] = copy_array(p.nu);
    d["theta"] = copy_array(p.theta);
    d["u_x"] = copy_array(p.u_x);
    d["du_x_dy"] = copy_array(p.du_x_dy);
    d["dnu_dy"] = copy_array(p.dnu_dy);
    d["q_y"] = copy_array(p.heat_flux);
    d["summary"] = steady_summary(p.summary);
    return d;
}

steady::SteadyParameters steady_parameters(double p, double tau, std::optional<double> epsilon,
                                           double nu_bar, double width, double e, const Closures& c,
                                           const std::string& method, const std::string& shape,
                                           int grid_points) {
    steady::SteadyParameters sp;
    sp.pressure = p;
    sp.shear_stress = tau;
    if (epsilon) {
        if (!(*epsilon >= 0) || !std::isfinite(*epsilon))
            throw InputError(fmt::format("epsilon = {}: must be >= 0", *epsilon));
        sp.shear_stress = -p * std::sqrt(*epsilon); // top wall moves at +U/2: tau < 0
    }
    sp.mean_fraction = nu_bar;
    sp.channel_width = width;
    sp.restitution = e;
    sp.closures = c;
    sp.method = steady::parse_steady_method(method);
    sp.shape = steady::parse_cluster_shape(shape);
    sp.grid_points = grid_points;
    steady::check_parameters(sp);
    return sp;
}

// Nodal fields: a dict (or object) with arrays y, nu, u_x, theta and optionally u_y.
hydro::FieldProfile field_profile(py::handle obj) {
    auto get = [&](const char* name, bool required) -> std::vector<double> {
        if (py::isinstance<py::dict>(obj)) {
            auto d = obj.cast<py::dict>();
            if (d.contains(name)) return to_vector(d[name], name);
        } else if (py::hasattr(obj, name)) {
            return to_vector(obj.attr(name), name);
        }
        if (required) throw InputError(fmt::format("initial profile: no array '{}'", name));
        return {};
    };
    hydro::FieldProfile f;
    f.y = get("y", true);
    f.nu = get("nu", true);
    f.u_x = get("u_x", true);
    f.theta = get("theta", true);
    f.u_y = get("u_y", false);
    if (f.u_y.empty()) f.u_y.assign(f.y.size(), 0.0);
    return f;
}

py::dict field_dict(const hydro::FieldProfile& f) {
    py::dict d;
    d["y"] = copy_array(f.y);
    d["nu"] = copy_array(f.nu);
    d["u_x"] = copy_array(f.u_x);
    d["u_y"] = copy_array(f.u_y);
    d["theta"] = copy_array(f.theta);
    return d;
}

py::dict diagnostic_dict(const hydro::DiagnosticProfile& p) {
    py::dict d = field_dict(p);
    d["P_xy"] = copy_array(p.p_xy);
    d["P_yy"] = copy_array(p.p_yy);
    d["q_y"] = copy_array(p.q_y);
    return d;
}

hydro::HydroGrid grid_of(double width, int intervals) {
    if (!(width > 0)) throw InputError("channel_width: must be positive");
    if (intervals < 4 || intervals > 1'000'000)
        throw InputError(fmt::format("intervals: must lie in [4, 1000000] (got {})", intervals));
    hydro::HydroGrid g;
    g.channel_width = width;
    g.intervals = intervals;
    return g;
}

py::dict hydro_summary(const hydro::HydroSummary& s) {
    py::dict d;
    d["model"] = hydro::to_string(s.model);
    d["integrator"] = hydro::to_string(s.integrator);
    d["status"] = hydro::to_string(s.status);
    d["message"] = s.message;
    d["steps"] = s.steps;
    d["wall_seconds"] = s.wall_seconds;
    d["start_time"] = s.start_time;
    d["end_time"] = s.end_time;
    d["initial_mass"] = s.initial_mass;
    d["mass_drift"] = s.mass_drift;
    d["mean_area_fraction"] = s.mean_area_fraction;
    d["nu_center"] = s.nu_center;
    d["theta_center"] = s.theta_center;
    d["nu_peak"] = s.nu_peak;
    d["steady"] = s.steady;
    d["residual_norm"] = s.residual_norm;
    d["p_yy_mean"] = s.p_yy_mean;
    d["p_yy_spread"] = s.p_yy_spread;
    d["p_xy_mean"] = s.p_xy_mean;
    d["p_xy_spread"] = s.p_xy_spread;
    const auto& b = s.budget;
    py::dict e;
    e["wall_work"] = b.wall_work;
    e["wall_dissipation"] = b.wall_dissipation;
    e["collisional_dissipation"] = b.collisional_dissipation;
    e["slip_heating"] = b.slip_heating;
    e["delta_internal"] = b.delta_internal;
    e["delta_kinetic"] = b.delta_kinetic;
    e["residual"] = b.residual();
    d["energy_budget"] = e;
    return d;
}

} // namespace

void bind_solvers(py::module_& root) {
    auto st = root.def_submodule("steady", R"doc(
The steady state across the channel (Section V; src/steady/, docs/steady.md), in the paper's
units.  Defaults are the paper's: nu_bar = 0.121, Delta = 180, e = 0.798, p and tau fitted
without tangential forces.  Each solve returns a dict of arrays y, nu, theta, u_x, du_x_dy,
dnu_dy, q_y and a summary dict.
)doc");
    const Closures c0{};
    st.def(
        "solve",
        [](double p, double tau, std::optional<double> epsilon, double nu_bar, double width,
           double e, const Closures& c, const std::string& method, const std::string& shape,
           int grid_points) {
            auto sp =
                steady_parameters(p, tau, epsilon, nu_bar, width, e, c, method, shape, grid_points);
            steady::SteadyProfile profile;
            {
                py::gil_scoped_release release;
                profile = steady::solve_steady(sp);
            }
            return steady_profile(profile);
        },
        py::arg("p") = paper::pressure_frictionless, py::arg("tau") = paper::shear_stress,
        py::arg("epsilon") = py::none(), py::arg("nu_bar") = paper::mean_area_fraction,
        py::arg("channel_width") = paper::channel_width, py::arg("e") = paper::restitution,
        py::arg("closures") = c0, py::arg("method") = "quadrature", py::arg("shape") = "auto",
        py::arg("grid_points") = 1801,
        "The steady profile for the uniform stresses p = P_yy and tau = P_yx (or epsilon = "
        "(tau/p)^2 with tau < 0).  method: 'quadrature' or 'shooting'; shape: 'auto', "
        "'centre', 'walls'.  Raises RuntimeError when no solution of the shape exists.");
    st.def(
        "solve_johnson_jackson",
        [](double roughness, double hardness, double prefactor, double nu_bar, double width,
           double e, const Closures& c, const std::string& method, const std::string& shape,
           int grid_points) {
            auto sp = steady_parameters(1.0, -0.1, std::nullopt, nu_bar, width, e, c, method, shape,
                                        grid_points);
            kinetic::JohnsonJacksonWall w{roughness, hardness, prefactor};
            steady::JohnsonJacksonSolution jj;
            {
                py::gil_scoped_release release;
                jj = steady::solve_steady_johnson_jackson(sp, w);
            }
            auto d = steady_profile(jj.profile);
            d["momentum_residual"] = jj.momentum_residual;
            d["energy_residual"] = jj.energy_residual;
            d["epsilon_roots"] = jj.epsilon_roots;
            return d;
        },
        py::arg("roughness") = paper::roughness, py::arg("hardness") = paper::hardness,
        py::arg("prefactor") = std::numbers::pi / 4, py::arg("nu_bar") = paper::mean_area_fraction,
        py::arg("channel_width") = paper::channel_width, py::arg("e") = paper::restitution,
        py::arg("closures") = c0, py::arg("method") = "quadrature", py::arg("shape") = "auto",
        py::arg("grid_points") = 1801,
        "The steady state closed by the Johnson-Jackson wall conditions (phi = roughness, Phi "
        "= hardness): p and tau are outputs (in summary).");
    st.def(
        "fit",
        [](py::handle y, py::handle nu, py::handle theta, py::handle u_x, py::handle nu_err,
           py::handle theta_err, py::handle u_x_err, double p, double tau, double nu_bar,
           double width, double e, const Closures& c, const std::string& method, int grid_points) {
            steady::MeasuredProfile mp;
            mp.y = to_vector(y, "y");
            mp.nu = to_vector(nu, "nu");
            mp.theta = to_vector(theta, "theta");
            mp.u_x = to_vector(u_x, "u_x");
            if (!nu_err.is_none()) mp.nu_error = to_vector(nu_err, "nu_err");
            if (!theta_err.is_none()) mp.theta_error = to_vector(theta_err, "theta_err");
            if (!u_x_err.is_none()) mp.u_x_error = to_vector(u_x_err, "u_x_err");
            auto sp = steady_parameters(p, tau, std::nullopt, nu_bar, width, e, c, method, "auto",
                                        grid_points);
            steady::SteadyFit f;
            {
                py::gil_scoped_release release;
                f = steady::fit_steady_profile(mp, sp);
            }
            py::dict d;
            d["p"] = f.pressure;
            d["tau"] = f.shear_stress;
            d["p_error"] = f.pressure_error;
            d["tau_error"] = f.shear_stress_error;
            d["correlation"] = f.correlation;
            d["chi2_per_dof"] = f.chi2_per_dof;
            d["rms_nu"] = f.rms_nu;
            d["rms_theta"] = f.rms_theta;
            d["rms_u_x"] = f.rms_u_x;
            d["weighting"] = f.weighting;
            d["iterations"] = f.iterations;
            d["points"] = f.points;
            d["converged"] = f.converged;
            d["profile"] = steady_profile(f.profile);
            return d;
        },
        py::arg("y"), py::arg("nu"), py::arg("theta"), py::arg("u_x"),
        py::arg("nu_err") = py::none(), py::arg("theta_err") = py::none(),
        py::arg("u_x_err") = py::none(), py::arg("p") = paper::pressure_frictionless,
        py::arg("tau") = paper::shear_stress, py::arg("nu_bar") = paper::mean_area_fraction,
        py::arg("channel_width") = paper::channel_width, py::arg("e") = paper::restitution,
        py::arg("closures") = c0, py::arg("method") = "quadrature", py::arg("grid_points") = 1801,
        "Least-squares fit of p and tau to a measured profile (y, nu, theta, u_x; optional "
        "one-sigma errors), starting at p, tau (steady/fit.hpp).  The fitted model is "
        "'profile'.");

    auto hy = root.def_submodule("hydro", R"doc(
The 1D hydrodynamics of Section IV (src/hydro/, docs/hydro.md): the full or simplified model on
a staggered grid of `intervals` intervals across the channel, RK4 (the paper's) or CVODE, with
the Johnson-Jackson walls.  Defaults are the paper's.
)doc");
    hy.def(
        "analytic_initial_profile",
        [](double width, int intervals, double nu_bar, double perturbation, double theta0,
           double wall_velocity) {
            return field_dict(hydro::analytic_initial_profile(grid_of(width, intervals), nu_bar,
                                                              perturbation, theta0, wall_velocity));
        },
        py::arg("channel_width") = paper::channel_width, py::arg("intervals") = 180,
        py::arg("nu_bar") = paper::mean_area_fraction, py::arg("perturbation") = 0.01,
        py::arg("theta0") = 1.0, py::arg("wall_velocity") = 1.0,
        "nu = nu_bar [1 + a cos(2 pi y / Delta)], uniform theta, linear u_x, on the grid.");
    hy.def(
        "fit_dem_profile",
        [](py::handle y, py::handle nu, py::handle u_x, py::handle u_y, py::handle theta,
           double width, int intervals, int even, int odd) {
            const auto fit = hydro::fit_dem_profile(
                to_vector(y, "y"), to_vector(nu, "nu"), to_vector(u_x, "u_x"),
                u_y.is_none() ? std::vector<double>{} : to_vector(u_y, "u_y"),
                to_vector(theta, "theta"), width, even, odd);
            return field_dict(hydro::evaluate_fit(grid_of(width, intervals), fit));
        },
        py::arg("y"), py::arg("nu"), py::arg("u_x"), py::arg("u_y") = py::none(), py::arg("theta"),
        py::arg("channel_width") = paper::channel_width, py::arg("intervals") = 180,
        py::arg("even_degree") = 6, py::arg("odd_degree") = 5,
        "The paper's initial condition: parity polynomials fitted to a DEM profile (even up to "
        "y^6 for nu, theta; odd up to y^5 for u_x, u_y), evaluated on the grid.");
    hy.def(
        "run",
        [](py::handle initial, const std::string& model, const std::string& integrator,
           double width, int intervals, double e, const Closures& c, double roughness,
           double hardness, double prefactor, double wall_velocity, bool keep_gradients,
           double start_time, std::vector<double> output_times, double time_step, double rtol,
           double atol, double report_interval, double steady_tolerance, bool stop_when_steady,
           const std::function<void(double, py::dict)>& callback,
           const std::function<void(double, long, double)>& progress) {
            hydro::HydroParameters p;
            const auto hydro_model = hydro::parse_hydro_model(model);
            if (!hydro_model)
                throw InputError(fmt::format("model: '{}' is not one of full, simplified", model));
            p.model = *hydro_model;
            const auto kind = hydro::parse_integrator_kind(integrator);
            if (!kind)
                throw InputError(
                    fmt::format("integrator: '{}' is not one of rk4, cvode", integrator));
            p.integrator.kind = *kind;
            p.grid = grid_of(width, intervals);
            p.physics.restitution = e;
            p.physics.closures = c;
            p.physics.wall = {roughness, hardness, prefactor};
            p.physics.wall_velocity = wall_velocity;
            p.physics.simplified_keeps_inelastic_gradients = keep_gradients;
            p.integrator.time_step = time_step;
            p.integrator.relative_tolerance = rtol;
            p.integrator.absolute_tolerance = atol;
            p.start_time = start_time;
            p.output_times = std::move(output_times);
            p.report_interval = report_interval;
            p.steady_tolerance = steady_tolerance;
            p.stop_when_steady = stop_when_steady;
            const auto init = field_profile(initial);
            hydro::ProfileCallback on_profile;
            if (callback)
                on_profile = [&](const hydro::ProfileSnapshot& s) {
                    py::gil_scoped_acquire gil;
                    callback(s.time, diagnostic_dict(s.profile));
                };
            hydro::ProgressCallback on_progress;
            if (progress)
                on_progress = [&](double t, long steps, double r) {
                    py::gil_scoped_acquire gil;
                    progress(t, steps, r);
                };
            hydro::HydroResult r;
            {
                py::gil_scoped_release release;
                r = hydro::run_hydro(p, init, on_profile, on_progress);
            }
            py::dict d;
            py::list profiles;
            for (const auto& s : r.profiles)
                profiles.append(py::make_tuple(s.time, diagnostic_dict(s.profile)));
            d["profiles"] = profiles;
            d["summary"] = hydro_summary(r.summary);
            d["final_state"] = copy_array(r.final_state);
            return d;
        },
        py::arg("initial"), py::arg("model") = "full", py::arg("integrator") = "rk4",
        py::arg("channel_width") = paper::channel_width, py::arg("intervals") = 180,
        py::arg("e") = paper::restitution, py::arg("closures") = c0,
        py::arg("roughness") = paper::roughness, py::arg("hardness") = paper::hardness,
        py::arg("prefactor") = std::numbers::pi / 4, py::arg("wall_velocity") = 1.0,
        py::arg("simplified_keeps_inelastic_gradients") = false,
        py::arg("start_time") = paper::hydro_init_time,
        py::arg("output_times") = std::vector<double>{20.0, 60.0, 380.0},
        py::arg("time_step") = paper::hydro_time_step, py::arg("rtol") = 1e-6,
        py::arg("atol") = 1e-10, py::arg("report_interval") = 1.0,
        py::arg("steady_tolerance") = 1e-8, py::arg("stop_when_steady") = false,
        py::arg("callback") = nullptr, py::arg("progress") = nullptr,
        "Runs from `initial` (a dict of arrays y, nu, u_x, theta[, u_y] on the grid) at "
        "start_time to the last output time.  callback(t, profile) is called at each output "
        "time as the profile exists (profile: y, nu, u_x, u_y, theta, P_xy, P_yy, q_y); "
        "progress(t, steps, residual) every report_interval.  Returns profiles [(t, profile)], "
        "summary (status 'completed', 'steady', 'unstable' or 'failed', energy budget) and the "
        "final state vector.");
}

} // namespace gs::python
