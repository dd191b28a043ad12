#include "hydro/hydro_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace gs::hydro {

double EnergyBudget::residual() const {
    return wall_work - wall_dissipation - collisional_dissipation - delta_internal - delta_kinetic;
}

const char* to_string(RunStatus s) {
    switch (s) {
    case RunStatus::completed:
        return "completed";
    case RunStatus::steady:
        return "steady";
    case RunStatus::unstable:
        return "unstable";
    case RunStatus::failed:
        return "failed";
    }
    return "?";
}

namespace {

void check_parameters(const HydroParameters& p) {
    if (!(p.report_interval > 0.0))
        throw std::invalid_argument("hydro: report_interval must be positive");
    if (!(p.steady_tolerance > 0.0))
        throw std::invalid_argument("hydro: steady_tolerance must be positive");
    bool any = false;
    for (double t : p.output_times) {
        if (!std::isfinite(t)) throw std::invalid_argument("hydro: output time is not finite");
        if (t >= p.start_time) any = true;
    }
    if (!any) throw std::invalid_argument("hydro: no output time at or after the start time");
}

void fill_end_of_run(const HydroSystem& sys, const std::vector<double>& state,
                     const EnergyContent& e0, double mass0, HydroSummary& s) {
    const auto d = sys.diagnostics(state.data());
    const int n = sys.grid().intervals;
    const auto centre = [&](const std::vector<double>& f) {
        return n % 2 == 0 ? f[n / 2] : 0.5 * (f[n / 2] + f[n / 2 + 1]);
    };
    s.nu_center = centre(d.nu);
    s.theta_center = centre(d.theta);
    s.nu_peak = *std::max_element(d.nu.begin(), d.nu.end());
    const double m = sys.mass(state.data());
    s.mass_drift = (m - mass0) / mass0;
    const auto e1 = sys.energy(state.data());
    const std::size_t b = sys.field_size();
    s.budget.wall_work = state[b + integral_wall_work];
    s.budget.wall_dissipation = state[b + integral_wall_dissipation];
    s.budget.collisional_dissipation = state[b + integral_collisional_dissipation];
    s.budget.slip_heating = state[b + integral_slip_heating];
    s.budget.delta_internal = e1.internal - e0.internal;
    s.budget.delta_kinetic = e1.kinetic - e0.kinetic;
    auto spread = [](const std::vector<double>& f, double& mean, double& dev) {
        mean = 0.0;
        for (double v : f)
            mean += v;
        mean /= static_cast<double>(f.size());
        dev = 0.0;
        for (double v : f)
            dev = std::max(dev, std::abs(v - mean));
    };
    spread(d.p_yy, s.p_yy_mean, s.p_yy_spread);
    spread(d.p_xy, s.p_xy_mean, s.p_xy_spread);
}

} // namespace

HydroResult run_hydro(const HydroParameters& params, const FieldProfile& initial,
                      const ProfileCallback& on_profile, const ProgressCallback& on_progress) {
    check_parameters(params);
    const auto clock_start = std::chrono::steady_clock::now();
    HydroSystem sys(params.model, params.grid, params.physics);
    std::vector<double> y0 = sys.pack(initial);
    std::string why;
    if (!sys.valid(y0.data(), &why))
        throw std::domain_error("hydro: the initial profile is outside the model: " + why);

    HydroResult result;
    auto& s = result.summary;
    s.model = params.model;
    s.integrator = params.integrator.kind;
    s.start_time = params.start_time;
    s.initial_mass = sys.mass(y0.data());
    s.mean_area_fraction = s.initial_mass / params.grid.channel_width;
    const EnergyContent e0 = sys.energy(y0.data());

    std::vector<double> outputs;
    for (double t : params.output_times)
        if (t >= params.start_time) outputs.push_back(t);
    std::sort(outputs.begin(), outputs.end());
    outputs.erase(std::unique(outputs.begin(), outputs.end()), outputs.end());
    const double t_end = outputs.back();

    auto integrator = make_integrator(sys, params.integrator, params.start_time, y0);
    std::vector<double> rate(sys.state_size());
    auto residual_now = [&]() {
        if (!sys.rhs(integrator->state().data(), rate.data())) return std::nan("");
        return sys.residual_norm(rate.data());
    };
    auto snapshot = [&](double t) {
        ProfileSnapshot snap{t, sys.diagnostics(integrator->state().data())};
        if (on_profile) on_profile(snap);
        result.profiles.push_back(std::move(snap));
    };

    std::size_t next_output = 0;
    if (outputs.front() <= params.start_time) {
        snapshot(params.start_time);
        next_output = 1;
    }
    double next_check = params.start_time + params.report_interval;
    while (next_output < outputs.size()) {
        const double target = std::min(outputs[next_output], next_check);
        const AdvanceStatus st = integrator->advance_to(target);
        if (st != AdvanceStatus::ok) {
            s.status = st == AdvanceStatus::unstable ? RunStatus::unstable : RunStatus::failed;
            s.message = integrator->message();
            break;
        }
        const double t = integrator->time();
        const bool at_output = std::abs(t - outputs[next_output]) <= 1e-9 * std::max(1.0, t);
        if (at_output) {
            snapshot(outputs[next_output]);
            ++next_output;
        }
        if (t >= next_check - 1e-9 * std::max(1.0, t)) {
            next_check += params.report_interval;
            const double r = residual_now();
            if (on_progress) on_progress(t, integrator->steps(), r);
            if (params.stop_when_steady && r < params.steady_tolerance) {
                s.status = RunStatus::steady;
                if (!at_output) snapshot(t);
                break;
            }
        }
    }
    result.final_state = integrator->state();
    s.end_time = integrator->time();
    s.steps = integrator->steps();
    fill_end_of_run(sys, result.final_state, e0, s.initial_mass, s);
    s.residual_norm = residual_now();
    s.steady = s.residual_norm < params.steady_tolerance;
    s.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
    (void)t_end;
    return result;
}

} // namespace gs::hydro
