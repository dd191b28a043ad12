// Checkpoints of the DEM state: magic, format version, payload size, FNV-1a checksum, payload.
#include "dem/simulation.hpp"

#include "core/bytes.hpp"
#include "dem/periodic.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <fmt/format.h>

namespace gs::dem {

namespace {
constexpr char kMagic[8] = {'G', 'S', 'H', 'C', 'K', 'P', 'T', '\0'};
using Writer = core::ByteWriter;
using Reader = core::ByteReader;
} // namespace

Simulation::Simulation(const DemParams& params, RestoreTag) : p_(params) {
    setup();
}

std::vector<std::uint8_t> Simulation::checkpoint() const {
    sync_positions();
    if (p_.lazy_free_flight) // (the build positions change at every rebuild: not flushed)
        for (std::size_t i = 0; i < s_.size(); ++i) {
            x_build_[i] = free_[i].active ? records_[i].xb : free_[i].xb;
            y_build_[i] = free_[i].active ? records_[i].yb : free_[i].yb;
            last_forced_step_[i] = records_[i].forced;
        }
    Writer w;
    w.out.reserve(s_.size() * 256 + nl_.pairs() * 48 + 4096); // (about the checkpoint's size)
    w.pod(static_cast<std::uint64_t>(s_.size()));
    w.pod(step_);
    w.pod(rebuilds_);
    w.pod(static_cast<std::uint8_t>(first_step_));
    for (const auto* v : {&s_.x, &s_.y, &s_.vx, &s_.vy, &s_.omega, &s_.vx_prev, &s_.vy_prev,
                          &s_.ax_prev, &s_.ay_prev, &s_.alpha_prev, &s_.ax, &s_.ay, &s_.alpha})
        w.vec(*v);
    w.vec(nl_.start);
    w.vec(nl_.j);
    w.vec(nl_.shift_x);
    w.vec(nl_.shift_y);
    w.vec(nl_.stretch);
    w.vec(nl_.ct_prev);
    w.vec(nl_.touching);
    w.vec(nl_.fn);
    w.vec(nl_.ft);
    w.vec(nl_.extra_i);
    w.pod(walls_[0]);
    w.pod(walls_[1]);
    w.vec(near_wall_);
    w.vec(wall_contacts_);
    w.vec(x_build_);
    w.vec(y_build_);
    w.vec(last_forced_step_);
    w.vec(id_);
    w.pod(en_);
    w.pod(wall_sums_);
    w.pod(power_prev_);
    w.pod(power_now_);
    w.pod(power_wall_prev_);
    w.pod(wall_power_now_);
    w.pod(spring_normal_);
    w.pod(spring_tangential_);
    w.pod(max_overlap_);
    w.pod(max_overlap_particle_);
    // Lazy free flight (empty for the sweep); the full list is rebuilt from the half list.
    w.vec(free_);
    w.pod(calendar_base_);
    w.pod(rebuild_due_);
    w.pod(integrated_particle_steps_);
    w.pod(static_cast<std::uint64_t>(calendar_.size()));
    for (const auto& bucket : calendar_)
        w.vec(bucket);
    w.vec(reanchored_);
    w.pod(reanchor_budget_);
    w.pod(reanchors_);

    return core::frame_blob(kMagic, kCheckpointVersion, w.out);
}

Simulation Simulation::from_checkpoint(const DemParams& params,
                                       const std::vector<std::uint8_t>& bytes) {
    const auto payload = core::unframe_blob(kMagic, kCheckpointVersion, bytes, "checkpoint");
    Simulation sim(params, RestoreTag{});
    Reader r(payload.data(), payload.size());
    std::uint64_t n;
    r.pod(n);
    if (static_cast<std::int64_t>(n) != params.system.n_particles)
        throw std::invalid_argument(fmt::format(
            "checkpoint holds {} particles, the configuration {}", n, params.system.n_particles));
    r.pod(sim.step_);
    r.pod(sim.rebuilds_);
    std::uint8_t first;
    r.pod(first);
    sim.first_step_ = first != 0;
    auto& s = sim.s_;
    for (auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.omega, &s.vx_prev, &s.vy_prev, &s.ax_prev,
                    &s.ay_prev, &s.alpha_prev, &s.ax, &s.ay, &s.alpha})
        r.vec(*v, n);
    auto& nl = sim.nl_;
    r.vec(nl.start, n + 1);
    r.vec(nl.j);
    const std::uint64_t m = nl.j.size();
    r.vec(nl.shift_x, m);
    r.vec(nl.shift_y, m);
    r.vec(nl.stretch, m);
    r.vec(nl.ct_prev, m);
    r.vec(nl.touching, m);
    r.vec(nl.fn, m);
    r.vec(nl.ft, m);
    r.vec(nl.extra_i);
    r.pod(sim.walls_[0]);
    r.pod(sim.walls_[1]);
    r.vec(sim.near_wall_);
    r.vec(sim.wall_contacts_);
    r.vec(sim.x_build_, n);
    r.vec(sim.y_build_, n);
    r.vec(sim.last_forced_step_, n);
    r.vec(sim.id_, n);
    r.pod(sim.en_);
    r.pod(sim.wall_sums_);
    r.pod(sim.power_prev_);
    r.pod(sim.power_now_);
    r.pod(sim.power_wall_prev_);
    r.pod(sim.wall_power_now_);
    r.pod(sim.spring_normal_);
    r.pod(sim.spring_tangential_);
    r.pod(sim.max_overlap_);
    r.pod(sim.max_overlap_particle_);
    const std::uint64_t lazy_n = params.lazy_free_flight ? n : 0;
    r.vec(sim.free_, lazy_n);
    r.pod(sim.calendar_base_);
    r.pod(sim.rebuild_due_);
    r.pod(sim.integrated_particle_steps_);
    std::uint64_t buckets;
    r.pod(buckets);
    if (buckets > (1u << 20)) throw std::invalid_argument("checkpoint: corrupt wake calendar");
    sim.calendar_.resize(buckets);
    for (auto& bucket : sim.calendar_) {
        r.vec(bucket);
        for (const auto& wk : bucket)
            if (wk.i < 0 || wk.j < -1 || static_cast<std::uint64_t>(wk.i) >= n ||
                (wk.j >= 0 && static_cast<std::uint64_t>(wk.j) >= n))
                throw std::invalid_argument("checkpoint: corrupt wake calendar");
    }
    r.vec(sim.reanchored_);
    r.pod(sim.reanchor_budget_);
    r.pod(sim.reanchors_);
    for (auto k : sim.reanchored_)
        if (k < 0 || static_cast<std::uint64_t>(k) >= n)
            throw std::invalid_argument("checkpoint: corrupt re-anchor list");
    if (!r.done()) throw std::invalid_argument("checkpoint has trailing data");
    // Structural sanity of the neighbour list (indices in range, CSR monotone).
    for (std::uint64_t i = 0; i < n; ++i)
        if (nl.start[i] > nl.start[i + 1])
            throw std::invalid_argument("checkpoint: corrupt neighbour list");
    if (nl.start[0] != 0 || nl.start[n] < 0 ||
        static_cast<std::uint64_t>(nl.start[n]) + nl.extra_i.size() != m)
        throw std::invalid_argument("checkpoint: corrupt neighbour list");
    for (auto k : nl.j)
        if (k < 0 || static_cast<std::uint64_t>(k) >= n)
            throw std::invalid_argument("checkpoint: corrupt neighbour list");
    for (std::size_t e = 0; e < nl.extra_i.size(); ++e)
        if (nl.extra_i[e] < 0 || nl.extra_i[e] >= nl.j[nl.start[n] + e])
            throw std::invalid_argument("checkpoint: corrupt neighbour list");
    for (auto k : sim.near_wall_)
        if (k < 0 || static_cast<std::uint64_t>(k) >= n)
            throw std::invalid_argument("checkpoint: corrupt wall list");
    if (params.lazy_free_flight) {
        sim.reanchored_flag_.assign(n, 0);
        for (auto k : sim.reanchored_) {
            if (sim.reanchored_flag_[k])
                throw std::invalid_argument("checkpoint: corrupt re-anchor list");
            sim.reanchored_flag_[k] = 1;
        }
        // The list's cells, as at its build: the build positions (wrapped) of the disks not
        // re-anchored since (the re-anchored ones are not looked up there).
        std::vector<double> bx(sim.x_build_), by(sim.y_build_);
        for (std::uint64_t i = 0; i < n; ++i) {
            bx[i] = wrap(bx[i], sim.box_.lx);
            if (sim.box_.periodic_y)
                by[i] = wrap(by[i] + 0.5 * sim.box_.ly, sim.box_.ly) - 0.5 * sim.box_.ly;
        }
        sim.nl_.bin(bx, by, sim.box_, sim.cutoff_);
        sim.reanchor_head_.assign(static_cast<std::size_t>(sim.nl_.cell_count()), -1);
        sim.reanchor_next_.assign(n, -1);
        sim.reanchor_cell_.assign(n, 0);
        for (auto k : sim.reanchored_)
            sim.place_reanchored(k);
        sim.build_full_list();
        for (std::uint64_t i = 0; i < n; ++i)
            if (sim.free_[i].active) sim.active_list_.push_back(static_cast<std::int32_t>(i));
        for (std::size_t q = 0; q < nl.pairs(); ++q)
            if (nl.touching[q]) sim.touching_prev_.push_back(static_cast<std::int32_t>(q));
        sim.load_records(); // (the restored arrays hold the state)
    }
    return sim;
}

std::string Simulation::health_problem(double max_overlap) const {
    sync_positions();
    const std::size_t n = s_.size();
    const double ylim = 0.5 * box_.ly;
    for (std::size_t i = 0; i < n; ++i) {
        const double vals[5] = {s_.x[i], s_.y[i], s_.vx[i], s_.vy[i], s_.omega[i]};
        for (double v : vals)
            if (!std::isfinite(v))
                return fmt::format(
                    "particle {} has a non-finite position or velocity at t = {:.6g} "
                    "(likely cause: dt too large for the stiffness, or a blow-up)",
                    i, time());
        if (!box_.periodic_y && std::fabs(s_.y[i]) > ylim)
            return fmt::format(
                "particle {} left the channel (y = {:.6g}) at t = {:.6g} (likely cause: dt "
                "too large or k_n too low for the impact speeds: it passed a wall row)",
                i, s_.y[i], time());
    }
    if (max_overlap_ > max_overlap * p_.system.diameter)
        return fmt::format(
            "particle {} overlaps by {:.4g} diameters at t = {:.6g}, more than the "
            "allowed {:.4g} (likely cause: k_n too low for the speeds, or dt too large)",
            max_overlap_particle_, max_overlap_, time(), max_overlap);
    return {};
}

} // namespace gs::dem
