// `granshear dem CONFIG [--out DIR]`: the DEM run of the sheared channel (paper Section II).
#include "cli/common.hpp"
#include "cli/dem_config.hpp"
#include "cli/registry.hpp"
#include "core/io.hpp"
#include "core/units.hpp"
#include "dem/simulation.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace gs::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct DemOptions {
    std::string config;
    std::string out = "out/dem";
    std::vector<std::string> sets;
    bool force = false;
    bool quiet = false;
};

std::string time_label(double t) {
    return fmt::format("{:g}", t);
}

void write_snapshot(const fs::path& path, const dem::Simulation& sim) {
    const auto& s = sim.particles();
    core::CsvWriter w(path, {"id", "x", "y", "vx", "vy", "omega"});
    const double lx = sim.box().lx;
    for (std::size_t i = 0; i < s.size(); ++i) {
        double x = std::fmod(s.x[i], lx);
        if (x < 0) x += lx;
        w.row({static_cast<double>(i), x, s.y[i], s.vx[i], s.vy[i], s.omega[i]});
    }
    w.close();
}

int run_dem(const DemOptions& o) {
    auto cfg = load_config(o.config, o.sets);
    auto params = dem_params_from_config(cfg);
    const double t_end = cfg.get_double("run.t_end", 380.0);
    if (!(t_end >= 0)) cfg.fail("run.t_end", "must not be negative");
    const double energy_interval = cfg.get_double("output.energy_interval", 0.1);
    if (!(energy_interval > 0)) cfg.fail("output.energy_interval", "must be positive");
    auto snapshot_times = cfg.get_double_array("output.snapshot_times", {0, 20, 60, 380});
    for (double t : snapshot_times)
        if (t < 0) cfg.fail("output.snapshot_times", "times must not be negative");
    cfg.check_all_used_in(
        {"system", "particle", "contact", "wall", "init", "neighbor", "run", "output"});

    const fs::path out = o.out;
    prepare_output_dir(out, cfg.canonical_text(), "dem", o.force);
    core::ensure_directory(out / "snapshots");

    omp_set_num_threads(params.threads);
    std::unique_ptr<dem::Simulation> simp;
    try {
        simp = std::make_unique<dem::Simulation>(params);
    } catch (const std::invalid_argument& e) {
        throw InputError(fmt::format("{}: {}", cfg.source(), e.what()));
    }
    auto& sim = *simp;
    const double dt = params.dt;
    const auto steps_total = static_cast<std::int64_t>(std::llround(t_end / dt));
    const auto energy_every = std::max<std::int64_t>(1, std::llround(energy_interval / dt));
    std::vector<std::int64_t> snapshot_steps;
    for (double t : snapshot_times) {
        auto st = static_cast<std::int64_t>(std::llround(t / dt));
        if (st <= steps_total) snapshot_steps.push_back(st);
    }
    std::sort(snapshot_steps.begin(), snapshot_steps.end());

    core::CsvWriter energy(out / "energy.csv",
                           {"t", "E_trans", "E_rot", "E_kin", "E_kin_paper", "E_spring",
                            "W_wall_bottom", "W_wall_top", "D_normal", "D_tangential", "D_sliding",
                            "balance_residual"});
    core::CsvWriter wall(out / "wall.csv",
                         {"t", "Fx_bottom", "Fy_bottom", "Fx_top", "Fy_top", "power_bottom",
                          "power_top", "c_wall_bottom", "c_wall_top"});
    const double e0 = sim.kinetic_energy().total() + sim.spring_energy();
    auto write_energy = [&] {
        const auto ke = sim.kinetic_energy();
        const auto en = sim.energetics();
        const double u = sim.spring_energy();
        const double residual =
            ke.total() + u - e0 - (en.wall_work[0] + en.wall_work[1]) + en.dissipated();
        energy.row({sim.time(), ke.translational, ke.rotational, ke.total(),
                    ke.total() / units::energy_unit_paper, u, en.wall_work[0], en.wall_work[1],
                    en.dissipated_normal, en.dissipated_tangential, en.dissipated_sliding,
                    residual});
    };
    auto write_wall = [&] {
        auto ws = sim.take_wall_sums();
        const double n = ws.steps > 0 ? static_cast<double>(ws.steps) : 1.0;
        wall.row({sim.time(), ws.fx[0] / n, ws.fy[0] / n, ws.fx[1] / n, ws.fy[1] / n,
                  ws.power[0] / n, ws.power[1] / n, sim.wall(0).velocity, sim.wall(1).velocity});
    };
    write_energy();

    const auto clock0 = std::chrono::steady_clock::now();
    auto last_progress = clock0;
    double advance_seconds = 0;
    std::size_t next_snap = 0;
    while (next_snap < snapshot_steps.size() && snapshot_steps[next_snap] == 0) {
        write_snapshot(out / "snapshots" / ("t=" + time_label(0) + ".csv"), sim);
        ++next_snap;
    }
    while (sim.step_count() < steps_total) {
        std::int64_t target =
            std::min(steps_total, (sim.step_count() / energy_every + 1) * energy_every);
        if (next_snap < snapshot_steps.size()) target = std::min(target, snapshot_steps[next_snap]);
        const auto a0 = std::chrono::steady_clock::now();
        sim.advance(target - sim.step_count());
        advance_seconds +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - a0).count();
        if (sim.step_count() % energy_every == 0 || sim.step_count() == steps_total) {
            write_energy();
            write_wall();
        }
        while (next_snap < snapshot_steps.size() && snapshot_steps[next_snap] == sim.step_count()) {
            write_snapshot(out / "snapshots" / ("t=" + time_label(sim.time()) + ".csv"), sim);
            ++next_snap;
        }
        const auto now = std::chrono::steady_clock::now();
        if (!o.quiet && std::chrono::duration<double>(now - last_progress).count() > 2.0) {
            last_progress = now;
            const double el = std::chrono::duration<double>(now - clock0).count();
            const double rate = sim.time() / el;
            std::fprintf(stderr, "\rdem: t = %.1f / %.1f  (%.2f time units/s, %.0f s left)   ",
                         sim.time(), t_end, rate, (t_end - sim.time()) / rate);
            std::fflush(stderr);
        }
    }
    if (!o.quiet) std::fprintf(stderr, "\n");
    energy.close();
    wall.close();
    const double wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
    const auto ke = sim.kinetic_energy();
    const auto en = sim.energetics();
    json j;
    j["command"] = "dem";
    j["n_particles"] = params.system.n_particles;
    j["box_lx"] = params.system.box_lx;
    j["box_ly"] = params.system.box_ly;
    j["steps"] = sim.step_count();
    j["sim_time"] = sim.time();
    j["dt"] = dt;
    j["wall_seconds"] = wall_seconds;
    j["advance_seconds"] = advance_seconds;
    const double ps =
        static_cast<double>(sim.step_count()) * static_cast<double>(params.system.n_particles);
    j["ns_per_particle_step"] = ps > 0 ? 1e9 * advance_seconds / ps : 0.0;
    j["threads"] = params.threads;
    j["seed"] = params.seed;
    j["rebuilds"] = sim.rebuilds();
    j["final_energy"] = ke.total();
    j["final_energy_paper_units"] = ke.total() / units::energy_unit_paper;
    j["final_energy_translational"] = ke.translational;
    j["final_energy_rotational"] = ke.rotational;
    j["wall_disks"] = sim.wall_disk_count();
    j["wall_disk_spacing"] = sim.wall_disk_spacing();
    j["e_bar_model"] = dem::restitution_normal(params.contact, 2.0);
    j["eta_n"] = params.contact.eta_n;
    j["contact_duration"] = dem::contact_duration(params.contact, 2.0);
    j["energy_budget"] = {{"wall_work_bottom", en.wall_work[0]},
                          {"wall_work_top", en.wall_work[1]},
                          {"dissipated_normal", en.dissipated_normal},
                          {"dissipated_tangential", en.dissipated_tangential},
                          {"dissipated_sliding", en.dissipated_sliding}};
    j["config_hash"] = core::hash_hex(cfg.canonical_text());
    j["version"] = GRANSHEAR_VERSION;
    core::write_json_atomic(out / "summary.json", j);
    if (!o.quiet)
        std::printf("dem: %lld steps of %lld particles in %.1f s (%.2f ns per particle-step, %d "
                    "thread%s); E_kin(t=%.4g) = %.6g (%.6g m U^2/2). Output in %s\n",
                    static_cast<long long>(sim.step_count()),
                    static_cast<long long>(params.system.n_particles), wall_seconds,
                    j["ns_per_particle_step"].get<double>(), params.threads,
                    params.threads == 1 ? "" : "s", sim.time(), ke.total(),
                    ke.total() / units::energy_unit_paper, out.string().c_str());
    return 0;
}

Registrar
    reg("dem", "Run the DEM simulation of the sheared channel (paper Section II)",
        [](CLI::App& sub) -> Runner {
            auto o = std::make_shared<DemOptions>();
            sub.add_option("config", o->config, "TOML configuration (default configs/paper.toml)");
            sub.add_option("--out,-o", o->out, "output directory (default out/dem)");
            sub.add_option("--set", o->sets,
                           "override a configuration key, e.g. --set contact.mu=0 "
                           "(repeatable)");
            sub.add_flag("--force", o->force,
                         "overwrite an output directory written by another configuration");
            sub.add_flag("--quiet,-q", o->quiet, "no progress line");
            sub.footer("Outputs in DIR: energy.csv (t, kinetic energies, also in m U^2/2, stored "
                       "spring energy, wall work, dissipation, balance residual), wall.csv "
                       "(forces of the gas on each wall and wall power, averaged over each "
                       "output interval), snapshots/t=<time>.csv (id,x,y,vx,vy,omega; load "
                       "with numpy.loadtxt(f, delimiter=',', skiprows=1)), summary.json.");
            return [o] { return run_dem(*o); };
        });

} // namespace
} // namespace gs::cli
