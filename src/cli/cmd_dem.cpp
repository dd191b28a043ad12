// `granshear dem CONFIG [--out DIR]`: a DEM run (paper Section II; the homogeneous boxes of
// docs/dem.md).  Parse, run (driver/dem_run.hpp), write: the run and its measurement live in
// the driver library, which the Python module uses too.
#include "cli/common.hpp"
#include "cli/registry.hpp"
#include "core/units.hpp"
#include "driver/dem_run.hpp"
#include "setup/dem_setup.hpp"
#ifdef GRANSHEAR_HAVE_MPI
#include "parallel/ranks.hpp"
#endif

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

namespace gs::cli {
namespace {

namespace fs = std::filesystem;

struct DemOptions {
    std::string config;
    std::string out = "out/dem";
    std::vector<std::string> sets;
    std::string resume;
    double interrupt_at = -1; // testing aid: behave as if SIGINT arrived at this time
    bool force = false;
    bool quiet = false;
};

// SIGINT / SIGTERM: the run writes a checkpoint at the next chunk boundary and exits with
// 128 + signal.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) {
    g_stop_signal = sig;
}

// The measured homogeneous-state numbers beside the kinetic theory's (summary.json "box").
void print_box_summary(const nlohmann::json& s) {
    if (!s.contains("box")) return;
    const auto& b = s["box"];
    auto mean = [](const nlohmann::json& e) {
        return e.contains("mean") && e["mean"].is_number() ? e["mean"].get<double>() : NAN;
    };
    std::printf("box (window t in [%g, %g]): theta = %.5g, T_rot = %.5g, P* xx %.5g xy %.5g yy "
                "%.5g\n",
                b["window"][0].get<double>(), b["window"][1].get<double>(), mean(b["theta"]),
                mean(b["T_rot"]), mean(b["P_xx"]), mean(b["P_xy"]), mean(b["P_yy"]));
    for (const char* form : {"jenkins_richman", "printed"}) {
        const auto& t = b["theory"][form];
        if (t.contains("theta"))
            std::printf("  theory (chi %s, e = %.4g): theta = %.5g, P* xx %.5g xy %.5g\n", form,
                        b["theory"]["e"].get<double>(), t["theta"].get<double>(),
                        t["P_xx"].get<double>(), t["P_xy"].get<double>());
        if (t.contains("haff_time"))
            std::printf("  theory (chi %s, e = %.4g): Haff time t0 = %.5g\n", form,
                        b["theory"]["e"].get<double>(), t["haff_time"].get<double>());
    }
    if (b.contains("haff_fit"))
        std::printf("  measured: Haff time t0 = %.5g; d ln T / dc = %.5g (hard disks %.5g)\n",
                    b["haff_fit"]["t0"].get<double>(),
                    b["decay_per_collision"]["dlnT_dc"].get<double>(),
                    b["decay_per_collision"]["hard_disk"].get<double>());
}

int run_dem(const DemOptions& o) {
    // --resume DIR: the configuration is the one stored in the checkpoint.
    if (!o.resume.empty() && (!o.config.empty() || !o.sets.empty()))
        throw InputError("--resume: takes the configuration from the checkpoint; do not give "
                         "CONFIG or --set");
    // The configuration read and checked, the directory prepared, the run constructed or
    // resumed: the library calls the Python module's Run makes too (setup/dem_setup.hpp).
    const auto dc = o.resume.empty() ? dem_configuration(load_config(o.config, o.sets))
                                     : checkpointed_dem_configuration(o.resume);
    const auto& params = dc.params;
    const fs::path out = o.resume.empty() ? fs::path(o.out) : fs::path(o.resume);
#ifdef GRANSHEAR_HAVE_MPI
    // Under mpirun / srun: the system decomposed over the ranks (docs/mpi.md, "Runs").  Every
    // rank has read the configuration; rank 0 prepares the directory and drives the run.
    std::unique_ptr<parallel::Session> session;
    if (parallel::launched_by_mpi())
        session = std::make_unique<parallel::Session>(nullptr, nullptr);
    const bool root = !session || session->rank() == 0;
    if (session && session->size() > 1) {
        if (const auto problem = dem::decomposition_problem(params); !problem.empty())
            throw InputError(
                fmt::format("{} (this run has {} MPI ranks)", problem, session->size()));
    }
    std::unique_ptr<driver::DemRun> run;
    if (session) {
        std::string failure;
        if (root) try {
                run = open_dem_run(dc, out, !o.resume.empty(), o.force);
            } catch (const std::exception& e) {
                failure = e.what();
            }
        if (!session->agree(failure.empty())) {
            if (root) throw InputError(failure);
            return 2;
        }
    } else {
        run = open_dem_run(dc, out, !o.resume.empty(), o.force);
    }
#else
    const bool root = true;
    auto run = open_dem_run(dc, out, !o.resume.empty(), o.force);
#endif

    g_stop_signal = 0;
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);
#ifdef GRANSHEAR_HAVE_MPI
    // Every rank restores the state rank 0 set up (placed, or resumed) and keeps its part.
    std::unique_ptr<dem::Simulation> parts;
    std::unique_ptr<parallel::Commander> commander;
    if (session) {
        const auto bytes =
            session->broadcast(root ? run->simulation().checkpoint() : std::vector<std::uint8_t>{});
        parts = std::make_unique<dem::Simulation>(dem::Simulation::from_checkpoint(params, bytes));
        if (session->size() > 1) parts->distribute(session->world());
        if (!root) { // (the others carry out rank 0's commands; its signals end the run)
            parallel::serve(*session, *parts);
            return 0;
        }
        commander = std::make_unique<parallel::Commander>(*session, *parts);
        run->run_on_ranks({session->size(), [&](std::int64_t n) { commander->advance(n); },
                           [&] { return commander->gather(); },
                           [&] { commander->clear_max_overlap(); },
                           [&] { commander->take_wall_sums(); }});
    }
    struct Finish { // (rank 0 releases the others however the run ends)
        parallel::Commander* c;
        ~Finish() {
            if (c) c->finish();
        }
    } finish_ranks{commander.get()};
#endif
    (void)root;
    const auto clock0 = std::chrono::steady_clock::now();
    auto last_progress = clock0;
    auto progress = [&](double t, double t_end) {
        const auto now = std::chrono::steady_clock::now();
        if (o.quiet || std::chrono::duration<double>(now - last_progress).count() <= 2.0) return;
        last_progress = now;
        const double rate = t / std::chrono::duration<double>(now - clock0).count();
        std::fprintf(stderr, "\rdem: t = %.1f / %.1f  (%.2f time units/s, %.0f s left)   ", t,
                     t_end, rate, (t_end - t) / rate);
        std::fflush(stderr);
    };
    const auto outcome = run->run([] { return g_stop_signal != 0; }, progress, o.interrupt_at);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (!o.quiet) std::fprintf(stderr, "\n");
    const auto& sim = run->simulation();
    if (outcome == driver::DemRun::Outcome::blew_up) {
        std::fprintf(stderr,
                     "granshear dem: stopped: %s. The outputs so far and the last checkpoint (if "
                     "any) in %s are kept.\n",
                     run->problem().c_str(), out.string().c_str());
        return 3;
    }
    if (outcome == driver::DemRun::Outcome::interrupted) {
        const int sig = g_stop_signal != 0 ? g_stop_signal : SIGINT;
        std::fprintf(stderr,
                     "granshear dem: interrupted at t = %.6g; checkpoint written, continue with: "
                     "granshear dem --resume %s\n",
                     sim.time(), out.string().c_str());
        return 128 + sig;
    }
    run->finish();
    if (!o.quiet) {
        const auto s = run->summary();
        const auto ke = sim.kinetic_energy();
        std::printf("dem: %lld steps of %lld particles in %.1f s (%.2f ns per particle-step, %d "
                    "thread%s); E_kin(t=%.4g) = %.6g (%.6g m U^2/2). Output in %s\n",
                    static_cast<long long>(sim.step_count()),
                    static_cast<long long>(params.system.n_particles),
                    s["wall_seconds"].get<double>(), s["ns_per_particle_step"].get<double>(),
                    params.threads, params.threads == 1 ? "" : "s", sim.time(), ke.total(),
                    ke.total() / units::energy_unit_paper, out.string().c_str());
        print_box_summary(s);
    }
    return 0;
}

Registrar reg(
    "dem",
    "Run the DEM: the paper's sheared channel (Section II), or a periodic / Lees-Edwards "
    "box",
    [](CLI::App& sub) -> Runner {
        auto o = std::make_shared<DemOptions>();
        sub.add_option("config", o->config, "TOML configuration (default configs/paper.toml)");
        sub.add_option("--out,-o", o->out, "output directory (default out/dem)");
        sub.add_option("--set", o->sets,
                       "override a configuration key, e.g. --set contact.mu=0 "
                       "(repeatable)");
        sub.add_flag("--force", o->force,
                     "overwrite an output directory written by another configuration");
        sub.add_option("--interrupt-at", o->interrupt_at,
                       "testing aid: act as if SIGINT arrived at this simulation time "
                       "(checkpoint, exit 130)");
        sub.add_option("--resume", o->resume,
                       "continue the interrupted run in DIR from DIR/checkpoint.bin (written "
                       "every run.checkpoint_interval = 20 and on SIGINT/SIGTERM)");
        sub.add_flag("--quiet,-q", o->quiet, "no progress line");
        sub.footer(
            "Boundary (system.boundary, docs/dem.md \"Boundaries\"): \"walls\" (default: the "
            "paper's channel of width system.channel_width between bumpy walls moving at "
            "+-wall.speed), \"periodic\" (a periodic box: the homogeneous cooling state; "
            "configs/hcs.toml) or \"lees_edwards\" (uniform shear flow at system.shear_rate; "
            "configs/usf.toml).  A box's size follows from system.n_particles, "
            "system.area_fraction and system.aspect_ratio (L_x / L_y, default 1); the "
            "wall keys are refused there.  wall.pressure = P (> 0, with "
            "run.free_flight = \"sweep\") makes the top row a lid at constant pressure "
            "(wall.normal_mass, wall.normal_damping; docs/pressure-wall.md); in a "
            "Lees-Edwards box system.pressure = P (> 0, sweep engine) makes the height "
            "follow P_yy (system.pressure_rate; docs/rheology.md).  "
            "system.size_distribution (bidisperse, uniform) and system.gravity = [gx, gy]: "
            "docs/polydisperse.md, docs/gravity.md.\n"
            "Several MPI ranks (docs/mpi.md): `mpirun -np R granshear dem CONFIG` (in a Slurm job "
            "too: [sweep] ranks) "
            "decomposes the system into slabs across y, one per rank, on the sweep engine "
            "(run.free_flight = \"sweep\"; the lazy engine is refused on several ranks): "
            "every file is the one-process run's, byte for byte, and the checkpoint resumes "
            "on any number of ranks.\n"
            "Outputs in DIR: energy.csv (t, kinetic energies (about the shear profile in a "
            "Lees-Edwards box), also in m U^2/2, stored spring energy, wall work or the work "
            "of the sliding boundary, dissipation, balance residual), wall.csv (channel: "
            "forces of the gas on each wall and wall power, averaged over each output "
            "interval) or box.csv (boxes: theta = <|c|^2>, T = theta/2, T_rot = I<w^2>, the "
            "whole-box stress tensor in P*, its kinetic and contact parts, collisions per "
            "disk, the work of the sliding boundary), snapshots/t=<time>.csv "
            "(id,x,y,vx,vy,omega, every disk in the box; load with numpy.loadtxt(f, "
            "delimiter=',', skiprows=1); at output.snapshot_times and every "
            "output.snapshot_interval; output.snapshot_format = \"csv\", \"vtu\" (ParaView: "
            "snapshots/t=<time>.vtu and snapshots/snapshots.pvd, with the wall disks) or "
            "\"xyz\" (extended XYZ for OVITO, with the box), or a list; `granshear movie DIR` "
            "makes a movie of them), summary.json (boxes: block averages over "
            "[fields.steady_start, t_end] beside the kinetic theory's uniform shear state "
            "or Haff time, with both forms of the dissipation).\n"
            "Coarse-grained fields (section [fields], docs/fields.md; sampled every "
            "fields.sample_interval = 0.1): profiles/t=<time>.csv (y from the channel centre, "
            "nu, u_x, u_y in U/2, theta, P_xx, P_xy, P_yy in P* = (pi/4) P_sim, counts) "
            "averaged over fields.window = 2 around fields.times = [20, 60, 380], "
            "fields/t=<time>.csv (2D sigma x sigma cells), steady_profile.csv (the window "
            "[fields.steady_start = t_end/2, t_end], block-averaging errors), stress.csv "
            "(channel: wall and bulk tau, p in P*), contacts.csv (contact and multi-body "
            "fractions, coordination).\n"
            "Engine (docs/dem.md): run.free_flight = \"lazy\" (default: disks in free flight "
            "are advanced analytically, only those near a contact are integrated) or "
            "\"sweep\" (every disk every step, the reference path); run.threads (0 = all "
            "cores) is used from run.parallel_min_particles disks on (default 2e4 for "
            "both engines); summary.json records threads_used and integrated_fraction. The "
            "lazy engine re-anchors the fastest disks instead of rebuilding the neighbour "
            "list, up to neighbor.reanchor_fraction (default 1/64) of them per interval (0: "
            "a rebuild whenever a disk has moved skin/2).");
        return [o] { return run_dem(*o); };
    });

} // namespace
} // namespace gs::cli
