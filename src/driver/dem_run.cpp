#include "driver/dem_run.hpp"

#include "core/bytes.hpp"
#include "core/config.hpp"
#include "core/io.hpp"
#include "core/units.hpp"
#include "driver/snapshot_writers.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

namespace gs::driver {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {
constexpr char kRunMagic[8] = {'G', 'S', 'H', 'R', 'U', 'N', '0', '\0'};
constexpr std::uint32_t kRunCheckpointVersion = 4;
constexpr std::int64_t kChunk = 2500; // steps between two looks at stop()

std::vector<std::uint8_t> read_run_checkpoint(const fs::path& dir) {
    const fs::path ck = dir / "checkpoint.bin";
    std::ifstream in(ck, std::ios::binary);
    if (!in) throw std::invalid_argument(fmt::format("{}: cannot open checkpoint", ck.string()));
    const std::vector<std::uint8_t> bytes(std::istreambuf_iterator<char>(in), {});
    try {
        return core::unframe_blob(kRunMagic, kRunCheckpointVersion, bytes, "run checkpoint");
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fmt::format("{}: {}", ck.string(), e.what()));
    }
}

// The steps of output.snapshot_times and every output.snapshot_interval, sorted (a step of
// the interval that is one of the times is not repeated).  The k-th snapshot of the interval is
// the step nearest to k x interval (not k times the interval's step count, which drifts when
// dt does not divide the interval), so that it is named k x interval (core::time_label).
std::vector<std::int64_t> due_snapshots(const DemRunControl& rc, double dt) {
    std::vector<std::int64_t> s;
    for (auto st : rc.snapshot_steps)
        if (st <= rc.steps_total) s.push_back(st);
    std::sort(s.begin(), s.end());
    if (rc.snapshot_every > 0) {
        std::vector<std::int64_t> every;
        for (std::int64_t k = 0;; ++k) {
            const auto st = static_cast<std::int64_t>(
                std::llround(static_cast<double>(k) * rc.snapshot_interval / dt));
            if (st > rc.steps_total) break;
            if (!std::binary_search(s.begin(), s.end(), st)) every.push_back(st);
        }
        std::vector<std::int64_t> merged;
        std::merge(s.begin(), s.end(), every.begin(), every.end(), std::back_inserter(merged));
        s = std::move(merged);
    }
    return s;
}
} // namespace

DemRun::DemRun(std::string config_text, const dem::DemParams& params, const DemRunControl& rc,
               const BoxTheory& theory, fs::path out)
    : config_text_(std::move(config_text)), params_(params), rc_(rc), out_(std::move(out)) {
    sim_ = std::make_unique<dem::Simulation>(params_);
    observer_ = std::make_unique<RunObserver>(*sim_, rc_, theory, out_);
    snapshot_steps_ = due_snapshots(rc_, params_.dt);
    observer_->start(*sim_);
    while (next_snap_ < snapshot_steps_.size() && snapshot_steps_[next_snap_] == 0) {
        write_snapshot(0);
        ++next_snap_;
    }
}

std::string DemRun::checkpointed_config(const fs::path& dir) {
    const auto payload = read_run_checkpoint(dir);
    core::ByteReader r(payload.data(), payload.size());
    std::string text;
    try {
        r.str(text);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(
            fmt::format("{}: {}", (dir / "checkpoint.bin").string(), e.what()));
    }
    return text;
}

std::unique_ptr<DemRun> DemRun::resume(const fs::path& dir, const dem::DemParams& params,
                                       const DemRunControl& rc, const BoxTheory& theory) {
    const auto payload = read_run_checkpoint(dir);
    std::unique_ptr<DemRun> run(new DemRun());
    run->params_ = params;
    run->rc_ = rc;
    run->out_ = dir;
    try {
        core::ByteReader r(payload.data(), payload.size());
        r.str(run->config_text_);
        std::uint64_t offsets[RunObserver::kCsvFiles];
        for (auto& v : offsets)
            r.pod(v);
        std::vector<std::uint8_t> blob;
        r.vec(blob);
        run->sim_ =
            std::make_unique<dem::Simulation>(dem::Simulation::from_checkpoint(params, blob));
        std::uint64_t ns;
        r.pod(ns);
        run->next_snap_ = static_cast<std::size_t>(ns);
        r.pod(run->advance_seconds_);
        r.pod(run->max_overlap_);
        run->observer_ = std::make_unique<RunObserver>(*run->sim_, rc, theory, dir, offsets);
        run->observer_->load(r);
        if (!r.done()) throw std::invalid_argument("run checkpoint has trailing data");
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(
            fmt::format("{}: {}", (dir / "checkpoint.bin").string(), e.what()));
    }
    run->snapshot_steps_ = due_snapshots(rc, run->params_.dt);
    return run;
}

void DemRun::write_snapshot(double t) {
    // The formats of output.snapshot_format (driver/snapshot_writers.hpp), all from one frame.
    const auto frame = snapshot_frame(*sim_);
    const fs::path dir = out_ / "snapshots";
    const std::string label = "t=" + core::time_label(t, params_.dt);
    const auto& formats = rc_.snapshot_formats;
    if (formats.csv) write_snapshot_csv(dir / (label + ".csv"), frame);
    if (formats.xyz) write_snapshot_xyz(dir / (label + ".xyz"), frame);
    if (formats.vtu) {
        write_snapshot_vtu(dir / (label + ".vtu"), frame);
        // The series so far (this snapshot included): the same file whether the run was resumed
        // or not, since it follows from the schedule alone.
        std::vector<std::pair<double, std::string>> series;
        for (std::size_t k = 0; k <= next_snap_ && k < snapshot_steps_.size(); ++k) {
            if (k > 0 && snapshot_steps_[k] == snapshot_steps_[k - 1]) continue;
            const double tk = static_cast<double>(snapshot_steps_[k]) * params_.dt;
            series.emplace_back(tk, "t=" + core::time_label(tk, params_.dt) + ".vtu");
        }
        write_snapshot_series(dir / "snapshots.pvd", series);
    }
}

void DemRun::write_checkpoint() {
    core::ByteWriter w;
    w.str(config_text_);
    for (auto off : observer_->flush_offsets())
        w.pod(off);
    w.vec(sim_->checkpoint());
    w.pod(static_cast<std::uint64_t>(next_snap_));
    w.pod(advance_seconds_);
    w.pod(max_overlap_);
    observer_->save(w);
    core::write_file_atomic(out_ / "checkpoint.bin", [&] {
        const auto blob = core::frame_blob(kRunMagic, kRunCheckpointVersion, w.out);
        return std::string(blob.begin(), blob.end());
    }());
}

DemRun::Outcome DemRun::run(const std::function<bool()>& stop,
                            const std::function<void(double, double)>& progress,
                            double interrupt_at) {
    return advance_to(rc_.steps_total, stop, progress, interrupt_at);
}

DemRun::Outcome DemRun::run_until(double t, const std::function<bool()>& stop,
                                  const std::function<void(double, double)>& progress) {
    const auto target = std::min<std::int64_t>(rc_.steps_total, std::llround(t / params_.dt));
    return advance_to(target, stop, progress, -1);
}

DemRun::Outcome DemRun::advance_to(std::int64_t target_step, const std::function<bool()>& stop,
                                   const std::function<void(double, double)>& progress,
                                   double interrupt_at) {
    auto& sim = *sim_;
    const std::int64_t steps_total = rc_.steps_total;
    const auto clock0 = Clock::now();
    const std::int64_t energy_every = rc_.energy_every, sample_every = rc_.fields.sample_every;
    const std::int64_t checkpoint_every = rc_.checkpoint_every;
    const double dt = params_.dt;
    while (sim.step_count() < target_step) {
        const std::int64_t step = sim.step_count();
        std::int64_t target = std::min(target_step, (step / energy_every + 1) * energy_every);
        if (next_snap_ < snapshot_steps_.size())
            target = std::min(target, snapshot_steps_[next_snap_]);
        if (rc_.fields.enabled) target = std::min(target, (step / sample_every + 1) * sample_every);
        if (checkpoint_every > 0)
            target = std::min(target, (step / checkpoint_every + 1) * checkpoint_every);
        // Short chunks so that a stop request is answered quickly.
        target = std::min(target, step + kChunk);
        if (interrupt_at >= 0) {
            const auto is = static_cast<std::int64_t>(std::llround(interrupt_at / dt));
            if (is > step) target = std::min(target, is);
        }
        const auto a0 = Clock::now();
        if (ranks_.advance) { // (several ranks: the whole state gathered for the outputs)
            ranks_.advance(target - step);
            *sim_ = dem::Simulation::from_checkpoint(params_, ranks_.gather());
        } else {
            sim.advance(target - step);
        }
        advance_seconds_ += std::chrono::duration<double>(Clock::now() - a0).count();
        const std::int64_t now = sim.step_count();
        if (observer_->sample_due(now)) observer_->sample(sim);
        if (observer_->output_due(now)) {
            observer_->output(sim);
            // Blow-up check: stop with the outputs so far and the last checkpoint kept.
            problem_ = sim.health_problem(rc_.max_overlap);
            max_overlap_ = std::max(max_overlap_, sim.max_overlap());
            sim.clear_max_overlap();
            if (ranks_.clear_max_overlap) ranks_.clear_max_overlap();
            if (!problem_.empty()) {
                observer_->commit();
                return Outcome::blew_up;
            }
        }
        // (several ranks: the wall sums the observer took from the gathered state are taken
        // from the ranks' too, as one process's would be)
        if (ranks_.take_wall_sums && sim.wall_sum_steps() == 0) ranks_.take_wall_sums();
        while (next_snap_ < snapshot_steps_.size() && snapshot_steps_[next_snap_] == now) {
            write_snapshot(sim.time());
            ++next_snap_;
        }
        const bool interrupted =
            (interrupt_at >= 0 && sim.time() >= interrupt_at - 0.5 * dt) || (stop && stop());
        if (interrupted) {
            write_checkpoint();
            return Outcome::interrupted;
        }
        if (checkpoint_every > 0 && now % checkpoint_every == 0 && now < steps_total) {
            write_checkpoint();
            observer_->commit(); // publish the partial results as well
        }
        if (progress) progress(sim.time(), rc_.t_end);
    }
    wall_seconds_ += std::chrono::duration<double>(Clock::now() - clock0).count();
    return sim.step_count() >= steps_total ? Outcome::finished : Outcome::paused;
}

json DemRun::summary() const {
    const auto& sim = *sim_;
    const auto& p = params_;
    const auto ke = sim.kinetic_energy();
    const auto en = sim.energetics();
    json j = observer_->summary(sim);
    j["command"] = "dem";
    j["boundary"] = dem::to_string(p.system.boundary);
    j["n_particles"] = p.system.n_particles;
    j["box_lx"] = p.system.box_lx;
    j["box_ly"] = p.system.box_ly;
    j["steps"] = sim.step_count();
    j["sim_time"] = sim.time();
    j["dt"] = p.dt;
    j["wall_seconds"] = wall_seconds_;
    j["advance_seconds"] = advance_seconds_;
    const double ps =
        static_cast<double>(sim.step_count()) * static_cast<double>(p.system.n_particles);
    j["ns_per_particle_step"] = ps > 0 ? 1e9 * advance_seconds_ / ps : 0.0;
    j["threads"] = p.threads;
    j["ranks"] = ranks_.count; // (MPI ranks the system was decomposed over, docs/mpi.md)
    j["threads_used"] = sim.threads_used(); // 1 below run.parallel_min_particles
    j["free_flight"] = p.lazy_free_flight ? "lazy" : "sweep";
    // Fraction of the particle-steps integrated step by step (lazy); the rest were free.
    j["integrated_fraction"] = p.lazy_free_flight && ps > 0
                                   ? static_cast<double>(sim.integrated_particle_steps()) / ps
                                   : 1.0;
    j["seed"] = p.seed;
    j["rebuilds"] = sim.rebuilds();
    // The largest overlap seen (at the output steps' checks), in diameters.
    j["max_overlap"] = max_overlap_ / p.system.diameter;
    j["final_energy"] = ke.total();
    j["final_energy_paper_units"] = ke.total() / units::energy_unit_paper;
    j["final_energy_translational"] = ke.translational;
    j["final_energy_rotational"] = ke.rotational;
    j["wall_disks"] = sim.wall_disk_count();
    j["wall_disk_spacing"] = sim.wall_disk_spacing();
    j["e_bar_model"] = dem::restitution_normal(p.contact, 2.0);
    j["eta_n"] = p.contact.eta_n;
    j["contact_duration"] = dem::contact_duration(p.contact, 2.0);
    j["energy_budget"] = {{"wall_work_bottom", en.wall_work[0]},
                          {"wall_work_top", en.wall_work[1]},
                          {"boundary_work", en.boundary_work},
                          {"dissipated_normal", en.dissipated_normal},
                          {"dissipated_tangential", en.dissipated_tangential},
                          {"dissipated_sliding", en.dissipated_sliding}};
    // (gravity: its work; the lid at constant pressure: its own balance, docs/pressure-wall.md)
    if (p.system.has_gravity()) j["energy_budget"]["gravity_work"] = sim.gravity_work();
    if (sim.lid_moves()) {
        j["energy_budget"]["lid_kinetic_energy"] = sim.lid_kinetic_energy();
        j["energy_budget"]["lid_pressure_work"] = sim.lid_pressure_work();
        j["energy_budget"]["lid_damping_work"] = sim.lid_damping_work();
    }
    if (p.system.boundary == dem::BoundaryKind::lees_edwards) {
        j["shear_rate"] = p.system.shear_rate;
        j["image_offset"] = sim.image_offset();
    }
    j["config_hash"] = core::hash_hex(config_text_);
    j["version"] = GRANSHEAR_VERSION;
    return j;
}

void DemRun::finish() {
    observer_->finish(*sim_);
    core::write_json_atomic(out_ / "summary.json", summary());
    std::error_code ec;
    fs::remove(out_ / "checkpoint.bin", ec); // the run is complete: nothing to resume
}

} // namespace gs::driver
