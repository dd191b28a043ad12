#pragma once
// Shared set-ups of the hydro tests: the paper's channel (Delta = 180, nu_bar = 0.121,
// the paper's e, phi, Phi: the defaults) on a grid of spacing h.
#include "hydro/hydro_solver.hpp"
#include "hydro/initial_profile.hpp"

namespace gs::hydro::test {

inline HydroParameters paper_parameters(HydroModel model, IntegratorKind kind, double h) {
    HydroParameters p;
    p.model = model;
    p.integrator.kind = kind;
    p.grid.channel_width = 180.0;
    p.grid.intervals = static_cast<int>(180.0 / h + 0.5);
    return p;
}

// The analytic initial state; shear = 0 starts the gas at rest between the moving walls
// (large slip: the walls do much work), shear = 1 with the linear profile.
inline FieldProfile analytic_start(const HydroParameters& p, double shear) {
    return analytic_initial_profile(p.grid, 0.121, 0.01, 1.0, shear * p.physics.wall_velocity);
}

// Long CVODE run to the steady state (t = 1e6 is ~50 thermal diffusion times of the channel;
// the colder state of Jenkins-Richman's chi converges to round-off by t = 4e6).
inline HydroResult
steady_run(HydroModel model, double h, double shear, double t_end = 1e6,
           kinetic::DissipationModel chi = kinetic::DissipationModel::jenkins_richman) {
    auto p = paper_parameters(model, IntegratorKind::cvode, h);
    p.physics.closures.chi.model = chi;
    p.output_times = {t_end};
    p.report_interval = t_end / 20;
    return run_hydro(p, analytic_start(p, shear));
}

} // namespace gs::hydro::test
