// `granshear dem CONFIG [--out DIR]`: the DEM run of the sheared channel (paper Section II).
#include "cli/common.hpp"
#include "cli/dem_config.hpp"
#include "cli/registry.hpp"
#include "core/bytes.hpp"
#include "core/io.hpp"
#include "core/paper_values.hpp"
#include "core/units.hpp"
#include "dem/simulation.hpp"
#include "fields/block_average.hpp"
#include "fields/cell_fields.hpp"
#include "fields/contact_statistics.hpp"
#include "fields/slab_profiles.hpp"
#include "fields/stress.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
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
    std::string resume;
    double interrupt_at = -1; // testing aid: behave as if SIGINT arrived at this time
    bool force = false;
    bool quiet = false;
};

// SIGINT / SIGTERM: the run writes a checkpoint at the next step boundary and exits with
// 128 + signal.
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int sig) {
    g_stop_signal = sig;
}

constexpr char kRunMagic[8] = {'G', 'S', 'H', 'R', 'U', 'N', '0', '\0'};
constexpr std::uint32_t kRunCheckpointVersion = 2;

std::vector<std::uint8_t> read_binary(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot open checkpoint", path.string()));
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
}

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
        w.row({static_cast<double>(sim.ids()[i]), x, s.y[i], s.vx[i], s.vy[i], s.omega[i]});
    }
    w.close();
}

// ---- coarse-grained fields, stresses and contact statistics (docs/fields.md) ----

// The paper's reported values (Section II.B, fitted p and tau of Section V), for the summary
// (data/paper_values.json).
constexpr double kPaperContactFraction = paper::contact_fraction;
constexpr double kPaperMultibodyFraction = paper::multibody_fraction;
constexpr double kPaperTau = paper::shear_stress;
constexpr double kPaperPressureFrictionless = paper::pressure_frictionless,
                 kPaperPressureFrictional = paper::pressure_frictional;
constexpr const char* kStressUnitNote =
    "P* = P / (rho_p U^2/4), rho_p = 4 m/(pi sigma^2), U = 2: rho_p U^2/4 = 4/pi in simulation "
    "units, so P* = (pi/4) P_sim (force per length)";

// FieldOptions and their parsing: dem_config.hpp (dem_run_control_from_config).

// Profiles and 2D fields averaged over the window [t_begin, t_end] around `time`.
struct ProfileWindow {
    double time, t_begin, t_end;
    fields::SlabProfileAccumulator slabs;
    fields::CellFieldAccumulator cells;
    bool written = false;
};

void add_wall_sums(dem::WallSums& a, const dem::WallSums& b) {
    a.steps += b.steps;
    for (int s = 0; s < 2; ++s) {
        a.fx[s] += b.fx[s];
        a.fy[s] += b.fy[s];
        a.power[s] += b.power[s];
    }
}

std::vector<std::string> profile_columns() {
    return {"y",
            "nu",
            "u_x",
            "u_y",
            "theta",
            "P_xx",
            "P_xy",
            "P_yy",
            "counts",
            "P_xx_kinetic",
            "P_xy_kinetic",
            "P_yy_kinetic",
            "P_xy_antisymmetric"};
}

// Profiles in the paper's units: y from the channel centre (sigma), u in U/2, theta, P*.
void write_profile(const fs::path& path, const fields::SlabProfile& pr) {
    core::CsvWriter w(path, profile_columns());
    auto ps = [](double v) { return fields::to_paper_stress(v); };
    for (std::size_t k = 0; k < pr.y.size(); ++k)
        w.row({pr.y[k], pr.nu[k], pr.u_x[k], pr.u_y[k], pr.theta[k], ps(pr.P_xx[k]), ps(pr.P_xy[k]),
               ps(pr.P_yy[k]), pr.counts[k], ps(pr.P_xx_kinetic[k]), ps(pr.P_xy_kinetic[k]),
               ps(pr.P_yy_kinetic[k]), ps(pr.P_xy_antisymmetric[k])});
    w.close();
}

void write_cell_fields(const fs::path& path, const fields::CellFields& f) {
    core::CsvWriter w(path, {"x", "y", "nu", "u_x", "u_y", "theta", "counts"});
    for (std::size_t c = 0; c < f.x.size(); ++c)
        w.row({f.x[c], f.y[c], f.nu[c], f.u_x[c], f.u_y[c], f.theta[c], f.counts[c]});
    w.close();
}

json estimate_json(const fields::BlockEstimate& e, double scale = 1.0) {
    auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    return {{"mean", num(e.mean * scale)},
            {"standard_error", num(e.standard_error * scale)},
            {"blocks", e.blocks}};
}

// The steady-state profile: pooled over the blocks, errors from the spread of the blocks.
void write_steady_profile(const fs::path& path,
                          const std::vector<fields::SlabProfileAccumulator>& blocks) {
    fields::SlabProfileAccumulator all = blocks.front();
    for (std::size_t b = 1; b < blocks.size(); ++b)
        all += blocks[b];
    const auto pr = all.profile();
    std::vector<fields::SlabProfile> bp;
    for (const auto& b : blocks)
        if (b.samples() > 0) bp.push_back(b.profile());
    auto se = [&](auto member) {
        std::vector<std::vector<double>> v;
        for (const auto& p : bp)
            v.push_back(p.*member);
        return fields::standard_error_over_blocks(v);
    };
    using P = fields::SlabProfile;
    const auto e_nu = se(&P::nu), e_ux = se(&P::u_x), e_uy = se(&P::u_y), e_th = se(&P::theta);
    const auto e_xx = se(&P::P_xx), e_xy = se(&P::P_xy), e_yy = se(&P::P_yy);
    core::CsvWriter w(path, {"y", "nu", "nu_err", "u_x", "u_x_err", "u_y", "u_y_err", "theta",
                             "theta_err", "P_xx", "P_xx_err", "P_xy", "P_xy_err", "P_yy",
                             "P_yy_err", "counts", "P_xy_kinetic", "P_xy_antisymmetric"});
    auto ps = [](double v) { return fields::to_paper_stress(v); };
    for (std::size_t k = 0; k < pr.y.size(); ++k)
        w.row({pr.y[k], pr.nu[k], e_nu[k], pr.u_x[k], e_ux[k], pr.u_y[k], e_uy[k], pr.theta[k],
               e_th[k], ps(pr.P_xx[k]), ps(e_xx[k]), ps(pr.P_xy[k]), ps(e_xy[k]), ps(pr.P_yy[k]),
               ps(e_yy[k]), pr.counts[k], ps(pr.P_xy_kinetic[k]), ps(pr.P_xy_antisymmetric[k])});
    w.close();
}

int run_dem(const DemOptions& o) {
    // --resume DIR: the configuration is the one stored in the checkpoint.
    std::vector<std::uint8_t> resume_payload;
    std::string resume_config;
    std::uint64_t resume_offsets[4] = {0, 0, 0, 0}; // energy, wall, contacts, stress CSV bytes
    if (!o.resume.empty()) {
        if (!o.config.empty() || !o.sets.empty())
            throw InputError("--resume: takes the configuration from the checkpoint; do not give "
                             "CONFIG or --set");
        const fs::path ck = fs::path(o.resume) / "checkpoint.bin";
        try {
            resume_payload = core::unframe_blob(kRunMagic, kRunCheckpointVersion, read_binary(ck),
                                                "run checkpoint");
            core::ByteReader r(resume_payload.data(), resume_payload.size());
            r.str(resume_config);
            for (auto& v : resume_offsets)
                r.pod(v);
        } catch (const std::invalid_argument& e) {
            throw InputError(fmt::format("{}: {}", ck.string(), e.what()));
        }
    }
    auto cfg =
        o.resume.empty()
            ? load_config(o.config, o.sets)
            : core::Config::parse(resume_config, (fs::path(o.resume) / "checkpoint.bin").string());
    auto params = dem_params_from_config(cfg);
    // run control, every count range-checked (dem_config.hpp)
    const auto rc =
        dem_run_control_from_config(cfg, params.dt, params.system.box_lx, params.system.box_ly);
    const double t_end = rc.t_end, energy_interval = rc.energy_interval;
    const double checkpoint_interval = rc.checkpoint_interval, max_overlap = rc.max_overlap;
    const auto& snapshot_times = rc.snapshot_times;
    const auto& fopt = rc.fields;
    cfg.check_all_used_in(
        {"system", "particle", "contact", "wall", "init", "neighbor", "run", "output", "fields"});

    const fs::path out = o.resume.empty() ? fs::path(o.out) : fs::path(o.resume);
    const std::string config_text = o.resume.empty() ? cfg.canonical_text() : resume_config;
    if (o.resume.empty()) prepare_output_dir(out, config_text, "dem", o.force);
    // CSV outputs: new, or on resume continued from the checkpoint's byte offsets.
    auto open_csv = [&](const fs::path& path, int slot, const std::vector<std::string>& columns) {
        return o.resume.empty()
                   ? core::CsvWriter(path, columns)
                   : core::CsvWriter::reopen(path, columns.size(), resume_offsets[slot]);
    };
    core::ensure_directory(out / "snapshots");
    if (fopt.enabled) {
        core::ensure_directory(out / "profiles");
        core::ensure_directory(out / "fields");
    }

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

    // Sampling of fields, stresses and contacts every sample_every steps (step 0 included).
    const auto sample_every = std::max<std::int64_t>(1, std::llround(fopt.sample_interval / dt));
    const double lx = sim.box().lx, ly = sim.box().ly;
    const auto slab_grid =
        fields::SlabGrid::spanning(-ly / 2, ly, fopt.slab_width, sim.box().periodic_y);
    const auto cell_grid = fields::CellGrid::spanning(
        lx, fopt.cell_size,
        fields::SlabGrid::spanning(-ly / 2, ly, fopt.cell_size, sim.box().periodic_y));
    const double diameter = params.system.diameter, mass = params.system.mass;
    std::vector<ProfileWindow> windows;
    for (double t : fopt.times) {
        if (!fopt.enabled || t > t_end + 0.5 * dt) continue;
        windows.push_back({t, std::max(0.0, t - fopt.window / 2),
                           std::min(t_end, t + fopt.window / 2),
                           fields::SlabProfileAccumulator(slab_grid, lx, diameter, mass),
                           fields::CellFieldAccumulator(cell_grid, diameter), false});
    }
    const double steady_begin = std::min(fopt.steady_start, t_end);
    std::vector<fields::SlabProfileAccumulator> steady_blocks(
        fopt.enabled ? fopt.steady_blocks : 0,
        fields::SlabProfileAccumulator(slab_grid, lx, diameter, mass));
    // Steady-window series (one entry per sample).
    std::vector<double> s_contact, s_contact_mobile, s_multibody, s_contacts, s_coordination;
    std::vector<double> s_tau[2], s_p[2], s_tau_bulk, s_p_bulk;
    core::CsvWriter contacts_csv, stress_csv;
    if (fopt.enabled) {
        contacts_csv =
            open_csv(out / "contacts.csv", 2,
                     {"t", "contact_fraction", "contact_fraction_mobile", "multibody_fraction",
                      "coordination", "contacts", "wall_contacts", "multibody_contacts"});
        stress_csv = open_csv(out / "stress.csv", 3,
                              {"t", "tau_bottom", "tau_top", "p_bottom", "p_top", "tau_bulk",
                               "p_bulk", "tau_bulk_contact", "p_bulk_contact"});
    }
    // Wall sums are taken from the engine at every output and every sample and shared by
    // wall.csv (energy intervals) and stress.csv (sample intervals).
    dem::WallSums wall_pending, stress_pending;
    auto drain_wall_sums = [&] {
        const auto ws = sim.take_wall_sums();
        add_wall_sums(wall_pending, ws);
        add_wall_sums(stress_pending, ws);
    };
    const double eps_t = 0.25 * dt;
    auto write_window = [&](ProfileWindow& w) {
        if (w.written) return;
        w.written = true;
        if (w.slabs.samples() == 0) return;
        write_profile(out / "profiles" / ("t=" + time_label(w.time) + ".csv"), w.slabs.profile());
        write_cell_fields(out / "fields" / ("t=" + time_label(w.time) + ".csv"), w.cells.fields());
        w.slabs.clear();
        w.cells.clear();
    };
    auto sample = [&] {
        const double t = sim.time();
        const auto contacts = sim.contacts();
        const auto& ps = sim.particles();
        for (auto& w : windows)
            if (!w.written && t >= w.t_begin - eps_t && t <= w.t_end + eps_t) {
                w.slabs.add_sample(ps, contacts);
                w.cells.add_sample(ps);
            }
        const bool steady = t >= steady_begin - eps_t && t_end > steady_begin;
        if (steady) {
            const auto nb = static_cast<int>(steady_blocks.size());
            const int b = std::clamp(
                static_cast<int>(std::floor((t - steady_begin) / (t_end - steady_begin) * nb)), 0,
                nb - 1);
            steady_blocks[b].add_sample(ps, contacts);
        }
        const auto cs = fields::contact_statistics(ps.size(), contacts);
        contacts_csv.row({t, cs.contact_fraction(), cs.contact_fraction_mobile(),
                          cs.multibody_fraction(), cs.coordination(),
                          static_cast<double>(cs.contacts), static_cast<double>(cs.wall_contacts),
                          static_cast<double>(cs.multibody_contacts)});
        drain_wall_sums();
        const auto flux = fields::bulk_momentum_flux(ps, contacts, lx * ly, mass);
        if (stress_pending.steps > 0) {
            const double n = static_cast<double>(stress_pending.steps);
            const auto ws =
                fields::wall_stress(stress_pending.fx[0] / n, stress_pending.fy[0] / n,
                                    stress_pending.fx[1] / n, stress_pending.fy[1] / n, lx);
            auto P = [](double v) { return fields::to_paper_stress(v); };
            stress_csv.row({t, P(ws.tau[0]), P(ws.tau[1]), P(ws.p[0]), P(ws.p[1]), P(flux.xy()),
                            P(flux.yy()), P(flux.contact_xy), P(flux.contact_yy)});
            if (steady && t > steady_begin + eps_t) { // interval inside the window
                for (int side = 0; side < 2; ++side) {
                    s_tau[side].push_back(ws.tau[side]);
                    s_p[side].push_back(ws.p[side]);
                }
            }
            stress_pending = {};
        }
        if (steady) {
            s_contact.push_back(cs.contact_fraction());
            s_contact_mobile.push_back(cs.contact_fraction_mobile());
            s_multibody.push_back(static_cast<double>(cs.multibody_contacts));
            s_contacts.push_back(static_cast<double>(cs.contacts));
            s_coordination.push_back(cs.coordination());
            s_tau_bulk.push_back(flux.xy());
            s_p_bulk.push_back(flux.yy());
        }
        for (auto& w : windows)
            if (!w.written && t >= w.t_end - eps_t) write_window(w);
    };

    core::CsvWriter energy =
        open_csv(out / "energy.csv", 0,
                 {"t", "E_trans", "E_rot", "E_kin", "E_kin_paper", "E_spring", "W_wall_bottom",
                  "W_wall_top", "D_normal", "D_tangential", "D_sliding", "balance_residual"});
    core::CsvWriter wall = open_csv(out / "wall.csv", 1,
                                    {"t", "Fx_bottom", "Fy_bottom", "Fx_top", "Fy_top",
                                     "power_bottom", "power_top", "c_wall_bottom", "c_wall_top"});
    double e0 = sim.kinetic_energy().total() + sim.spring_energy(); // restored on resume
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
        drain_wall_sums();
        const auto ws = wall_pending;
        wall_pending = {};
        const double n = ws.steps > 0 ? static_cast<double>(ws.steps) : 1.0;
        wall.row({sim.time(), ws.fx[0] / n, ws.fy[0] / n, ws.fx[1] / n, ws.fy[1] / n,
                  ws.power[0] / n, ws.power[1] / n, sim.wall(0).velocity, sim.wall(1).velocity});
    };
    double advance_seconds = 0;
    std::size_t next_snap = 0;
    // A run checkpoint: the engine state, everything accumulated for the outputs, and how far
    // each CSV file had been written (files are truncated back to that point on resume, so a
    // resumed run writes the same bytes as an uninterrupted one).
    auto save_checkpoint = [&] {
        core::ByteWriter w;
        w.str(config_text);
        for (auto* csv : {&energy, &wall, &contacts_csv, &stress_csv})
            w.pod(csv->flush_offset());
        w.vec(sim.checkpoint());
        w.pod(static_cast<std::uint64_t>(next_snap));
        w.pod(e0);
        w.pod(advance_seconds);
        // Only windows holding samples carry their accumulators (a 2D cell map is MBs).
        for (auto& win : windows) {
            w.pod(static_cast<std::uint8_t>(win.written));
            const std::uint8_t active = win.slabs.samples() > 0 || win.cells.samples() > 0;
            w.pod(active);
            if (active) {
                win.slabs.save(w);
                win.cells.save(w);
            }
        }
        for (auto& b : steady_blocks)
            b.save(w);
        for (auto* v : {&s_contact, &s_contact_mobile, &s_multibody, &s_contacts, &s_coordination,
                        &s_tau[0], &s_tau[1], &s_p[0], &s_p[1], &s_tau_bulk, &s_p_bulk})
            w.vec(*v);
        w.pod(wall_pending);
        w.pod(stress_pending);
        core::write_file_atomic(out / "checkpoint.bin", [&] {
            const auto blob = core::frame_blob(kRunMagic, kRunCheckpointVersion, w.out);
            return std::string(blob.begin(), blob.end());
        }());
    };
    if (!resume_payload.empty()) {
        try {
            core::ByteReader r(resume_payload.data(), resume_payload.size());
            std::string text;
            r.str(text);
            std::uint64_t offsets[4];
            for (auto& v : offsets)
                r.pod(v);
            std::vector<std::uint8_t> blob;
            r.vec(blob);
            // move-assign: the output lambdas hold a reference to *simp
            *simp = dem::Simulation::from_checkpoint(params, blob);
            std::uint64_t ns;
            r.pod(ns);
            next_snap = static_cast<std::size_t>(ns);
            r.pod(e0);
            r.pod(advance_seconds);
            for (auto& win : windows) {
                std::uint8_t written;
                r.pod(written);
                win.written = written != 0;
                std::uint8_t active;
                r.pod(active);
                if (active) {
                    win.slabs.load(r);
                    win.cells.load(r);
                }
            }
            for (auto& b : steady_blocks)
                b.load(r);
            for (auto* v :
                 {&s_contact, &s_contact_mobile, &s_multibody, &s_contacts, &s_coordination,
                  &s_tau[0], &s_tau[1], &s_p[0], &s_p[1], &s_tau_bulk, &s_p_bulk})
                r.vec(*v);
            r.pod(wall_pending);
            r.pod(stress_pending);
            if (!r.done()) throw std::invalid_argument("run checkpoint has trailing data");
        } catch (const std::invalid_argument& e) {
            throw InputError(fmt::format("{}: {}", (out / "checkpoint.bin").string(), e.what()));
        }
    } else {
        write_energy();
        if (fopt.enabled) sample();
        while (next_snap < snapshot_steps.size() && snapshot_steps[next_snap] == 0) {
            write_snapshot(out / "snapshots" / ("t=" + time_label(0) + ".csv"), sim);
            ++next_snap;
        }
    }
    const auto checkpoint_every =
        checkpoint_interval > 0 ? std::max<std::int64_t>(1, std::llround(checkpoint_interval / dt))
                                : 0;
    g_stop_signal = 0;
    std::signal(SIGINT, on_stop_signal);
    std::signal(SIGTERM, on_stop_signal);

    const auto clock0 = std::chrono::steady_clock::now();
    auto last_progress = clock0;
    while (sim.step_count() < steps_total) {
        std::int64_t target =
            std::min(steps_total, (sim.step_count() / energy_every + 1) * energy_every);
        if (next_snap < snapshot_steps.size()) target = std::min(target, snapshot_steps[next_snap]);
        if (fopt.enabled)
            target = std::min(target, (sim.step_count() / sample_every + 1) * sample_every);
        if (checkpoint_every > 0)
            target = std::min(target, (sim.step_count() / checkpoint_every + 1) * checkpoint_every);
        // Short chunks so that a signal is answered quickly.
        target = std::min(target, sim.step_count() + 2500);
        if (o.interrupt_at >= 0) {
            const auto is = static_cast<std::int64_t>(std::llround(o.interrupt_at / dt));
            if (is > sim.step_count()) target = std::min(target, is);
        }
        const auto a0 = std::chrono::steady_clock::now();
        sim.advance(target - sim.step_count());
        advance_seconds +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - a0).count();
        if (fopt.enabled && sim.step_count() % sample_every == 0) sample();
        if (sim.step_count() % energy_every == 0 || sim.step_count() == steps_total) {
            write_energy();
            write_wall();
            // Blow-up check: stop with the outputs so far and the last checkpoint kept.
            const auto problem = sim.health_problem(max_overlap);
            sim.clear_max_overlap();
            if (!problem.empty()) {
                energy.commit();
                wall.commit();
                if (fopt.enabled) {
                    contacts_csv.commit();
                    stress_csv.commit();
                }
                std::fprintf(stderr,
                             "\ngranshear dem: stopped: %s. The outputs so far and the last "
                             "checkpoint (if any) in %s are kept.\n",
                             problem.c_str(), out.string().c_str());
                return 3;
            }
        }
        while (next_snap < snapshot_steps.size() && snapshot_steps[next_snap] == sim.step_count()) {
            write_snapshot(out / "snapshots" / ("t=" + time_label(sim.time()) + ".csv"), sim);
            ++next_snap;
        }
        if (o.interrupt_at >= 0 && sim.time() >= o.interrupt_at - 0.5 * dt) g_stop_signal = SIGINT;
        if (g_stop_signal) {
            save_checkpoint();
            const int sig = g_stop_signal;
            std::fprintf(stderr,
                         "\ngranshear dem: interrupted at t = %.6g; checkpoint written, continue "
                         "with: granshear dem --resume %s\n",
                         sim.time(), out.string().c_str());
            std::signal(SIGINT, SIG_DFL);
            std::signal(SIGTERM, SIG_DFL);
            return 128 + sig;
        }
        if (checkpoint_every > 0 && sim.step_count() % checkpoint_every == 0 &&
            sim.step_count() < steps_total) {
            save_checkpoint();
            energy.commit(); // publish the partial results as well
            wall.commit();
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
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (!o.quiet) std::fprintf(stderr, "\n");
    energy.close();
    wall.close();
    for (auto& w : windows)
        write_window(w);
    if (fopt.enabled) {
        contacts_csv.close();
        stress_csv.close();
        if (std::any_of(steady_blocks.begin(), steady_blocks.end(),
                        [](const auto& b) { return b.samples() > 0; }))
            write_steady_profile(out / "steady_profile.csv", steady_blocks);
    }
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
    j["threads_used"] = sim.threads_used(); // 1 below run.parallel_min_particles
    j["free_flight"] = params.lazy_free_flight ? "lazy" : "sweep";
    // Fraction of the particle-steps integrated step by step (lazy); the rest were free.
    j["integrated_fraction"] = params.lazy_free_flight && ps > 0
                                   ? static_cast<double>(sim.integrated_particle_steps()) / ps
                                   : 1.0;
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
    if (fopt.enabled) {
        const int nb = fopt.steady_blocks;
        json win = json::array();
        for (const auto& w : windows)
            win.push_back({{"time", w.time}, {"t_begin", w.t_begin}, {"t_end", w.t_end}});
        j["fields"] = {{"sample_interval", static_cast<double>(sample_every) * dt},
                       {"window", fopt.window},
                       {"profile_windows", win},
                       {"steady_window", {steady_begin, t_end}},
                       {"steady_blocks", nb},
                       {"slabs", slab_grid.n},
                       {"slab_width", slab_grid.width},
                       {"cells", {cell_grid.nx, cell_grid.y.n}},
                       {"stress_unit", kStressUnitNote}};
        const auto cf = fields::block_average(s_contact, nb);
        const auto mb = fields::block_ratio(s_multibody, s_contacts, nb);
        j["contact_fraction"] = estimate_json(cf)["mean"];
        j["multibody_fraction"] = estimate_json(mb)["mean"];
        j["contact_statistics"] = {
            {"contact_fraction", estimate_json(cf)},
            {"contact_fraction_paper", kPaperContactFraction},
            {"contact_fraction_mobile", estimate_json(fields::block_average(s_contact_mobile, nb))},
            {"multibody_fraction", estimate_json(mb)},
            {"multibody_fraction_paper", kPaperMultibodyFraction},
            {"coordination_number", estimate_json(fields::block_average(s_coordination, nb))},
            {"window", {steady_begin, t_end}}};
        // Steady stresses in P*; the bulk is the box-averaged momentum flux (docs/fields.md).
        const double u = 1.0 / fields::paper_stress_unit;
        std::vector<double> tau_mean, p_mean;
        for (std::size_t k = 0; k < s_tau[0].size(); ++k) {
            tau_mean.push_back(0.5 * (s_tau[0][k] + s_tau[1][k]));
            p_mean.push_back(0.5 * (s_p[0][k] + s_p[1][k]));
        }
        j["steady_stress"] = {
            {"unit", kStressUnitNote},
            {"tau_wall_bottom", estimate_json(fields::block_average(s_tau[0], nb), u)},
            {"tau_wall_top", estimate_json(fields::block_average(s_tau[1], nb), u)},
            {"tau_wall", estimate_json(fields::block_average(tau_mean, nb), u)},
            {"p_wall_bottom", estimate_json(fields::block_average(s_p[0], nb), u)},
            {"p_wall_top", estimate_json(fields::block_average(s_p[1], nb), u)},
            {"p_wall", estimate_json(fields::block_average(p_mean, nb), u)},
            {"tau_bulk", estimate_json(fields::block_average(s_tau_bulk, nb), u)},
            {"p_bulk", estimate_json(fields::block_average(s_p_bulk, nb), u)},
            {"tau_paper_fitted", kPaperTau},
            {"p_paper_fitted",
             params.contact.tangential ? kPaperPressureFrictional : kPaperPressureFrictionless},
            {"window", {steady_begin, t_end}}};
    }
    j["config_hash"] = core::hash_hex(cfg.canonical_text());
    j["version"] = GRANSHEAR_VERSION;
    core::write_json_atomic(out / "summary.json", j);
    std::error_code ec;
    fs::remove(out / "checkpoint.bin", ec); // the run is complete: nothing to resume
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
            sub.add_option("--interrupt-at", o->interrupt_at,
                           "testing aid: act as if SIGINT arrived at this simulation time "
                           "(checkpoint, exit 130)");
            sub.add_option("--resume", o->resume,
                           "continue the interrupted run in DIR from DIR/checkpoint.bin (written "
                           "every run.checkpoint_interval = 20 and on SIGINT/SIGTERM)");
            sub.add_flag("--quiet,-q", o->quiet, "no progress line");
            sub.footer(
                "Outputs in DIR: energy.csv (t, kinetic energies, also in m U^2/2, stored "
                "spring energy, wall work, dissipation, balance residual), wall.csv "
                "(forces of the gas on each wall and wall power, averaged over each "
                "output interval), snapshots/t=<time>.csv (id,x,y,vx,vy,omega; load "
                "with numpy.loadtxt(f, delimiter=',', skiprows=1)), summary.json.\n"
                "Coarse-grained fields (section [fields], docs/fields.md; sampled every "
                "fields.sample_interval = 0.1): profiles/t=<time>.csv (y from the channel centre, "
                "nu, u_x, u_y in U/2, theta, P_xx, P_xy, P_yy in P* = (pi/4) P_sim, counts) "
                "averaged over fields.window = 2 around fields.times = [20, 60, 380], "
                "fields/t=<time>.csv (2D sigma x sigma cells), steady_profile.csv (the window "
                "[fields.steady_start = t_end/2, t_end], block-averaging errors), stress.csv "
                "(wall and bulk tau, p in P*), contacts.csv (contact and multi-body fractions, "
                "coordination).\n"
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
