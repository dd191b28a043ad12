// Checkpoints of the DEM state (docs/dem.md, "Checkpoints"): magic, format version, payload
// size, FNV-1a checksum, payload.  The payload: the state both engines share (disks, pair
// histories, the boundary's own state: wall rows and contacts, or the Lees-Edwards offset),
// then the engine's.  A simulation restored from it continues bit-identically.
#include "dem/engine.hpp"
#include "dem/simulation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace gs::dem {

namespace {
constexpr char kMagic[8] = {'G', 'S', 'H', 'C', 'K', 'P', 'T', '\0'};
using Writer = core::ByteWriter;
using Reader = core::ByteReader;

void corrupt(const char* what) {
    throw std::invalid_argument(std::string("checkpoint: corrupt ") + what);
}
} // namespace

void Engine::save(Writer& w) const {
    sync_positions();
    before_save();
    w.out.reserve(s_.size() * 256 + nl_.pairs() * 48 + 4096); // (about the checkpoint's size)
    w.pod(static_cast<std::uint64_t>(s_.size()));
    w.pod(static_cast<std::uint8_t>(p_.system.boundary));
    w.pod(step_);
    w.pod(rebuilds_);
    w.pod(build_step_);
    w.pod(collisions_);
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
    if (const auto* b = std::get_if<WallsBoundary>(&boundary_)) {
        w.pod(b->rows[0]);
        w.pod(b->rows[1]);
        w.vec(b->near);
        w.vec(b->contacts);
        w.pod(b->sums);
        w.pod(b->lid);
    } else if (const auto* le = std::get_if<LeesEdwardsBoundary>(&boundary_)) {
        w.pod(le->offset); // the offset itself, never rebuilt from t (docs/dem.md)
        if (p_.system.pressure_controlled()) { // (at constant pressure: the height and P_yy)
            w.pod(box_.ly);
            w.pod(virial_yy_);
            w.pod(kinetic_yy_);
        }
    }
    w.vec(x_build_);
    w.vec(y_build_);
    w.vec(last_forced_step_);
    w.vec(id_);
    w.pod(en_);
    w.pod(power_prev_);
    w.pod(power_now_);
    w.pod(power_wall_prev_);
    w.pod(wall_power_now_);
    w.pod(spring_normal_);
    w.pod(spring_tangential_);
    w.pod(max_overlap_);
    w.pod(max_overlap_particle_);
    if (gravity_) { // (only with gravity: the other checkpoints keep their bytes)
        w.pod(gravity_work_);
        w.pod(gravity_power_prev_);
    }
    save_engine(w);
}

void Engine::load(Reader& r) {
    std::uint64_t n;
    r.pod(n);
    if (static_cast<std::int64_t>(n) != p_.system.n_particles)
        throw std::invalid_argument(fmt::format(
            "checkpoint holds {} particles, the configuration {}", n, p_.system.n_particles));
    std::uint8_t kind;
    r.pod(kind);
    if (kind != static_cast<std::uint8_t>(p_.system.boundary))
        throw std::invalid_argument(
            fmt::format("checkpoint is of a box with another boundary than the configuration's "
                        "system.boundary = \"{}\"",
                        to_string(p_.system.boundary)));
    r.pod(step_);
    r.pod(rebuilds_);
    r.pod(build_step_);
    r.pod(collisions_);
    std::uint8_t first;
    r.pod(first);
    first_step_ = first != 0;
    for (auto* v : {&s_.x, &s_.y, &s_.vx, &s_.vy, &s_.omega, &s_.vx_prev, &s_.vy_prev, &s_.ax_prev,
                    &s_.ay_prev, &s_.alpha_prev, &s_.ax, &s_.ay, &s_.alpha})
        r.vec(*v, n);
    auto& nl = nl_;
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
    if (auto* b = std::get_if<WallsBoundary>(&boundary_)) {
        r.pod(b->rows[0]);
        r.pod(b->rows[1]);
        r.vec(b->near);
        r.vec(b->contacts);
        r.pod(b->sums);
        r.pod(b->lid);
        for (auto k : b->near)
            if (k < 0 || static_cast<std::uint64_t>(k) >= n) corrupt("wall list");
    } else if (auto* le = std::get_if<LeesEdwardsBoundary>(&boundary_)) {
        r.pod(le->offset);
        if (!(le->offset >= 0 && le->offset < box_.lx)) corrupt("Lees-Edwards offset");
        if (p_.system.pressure_controlled()) {
            r.pod(box_.ly);
            r.pod(virial_yy_);
            r.pod(kinetic_yy_);
            if (!(box_.ly > 0) || !std::isfinite(box_.ly)) corrupt("box height");
            le->set_height(box_.ly);
        }
    }
    r.vec(x_build_, n);
    r.vec(y_build_, n);
    r.vec(last_forced_step_, n);
    r.vec(id_, n);
    assign_sizes(); // (polydisperse: the sizes follow the identities)
    r.pod(en_);
    r.pod(power_prev_);
    r.pod(power_now_);
    r.pod(power_wall_prev_);
    r.pod(wall_power_now_);
    r.pod(spring_normal_);
    r.pod(spring_tangential_);
    r.pod(max_overlap_);
    r.pod(max_overlap_particle_);
    if (gravity_) {
        r.pod(gravity_work_);
        r.pod(gravity_power_prev_);
    }
    // Structural sanity of the neighbour list (indices in range, CSR monotone).
    for (std::uint64_t i = 0; i < n; ++i)
        if (nl.start[i] > nl.start[i + 1]) corrupt("neighbour list");
    if (nl.start[0] != 0 || nl.start[n] < 0 ||
        static_cast<std::uint64_t>(nl.start[n]) + nl.extra_i.size() != m)
        corrupt("neighbour list");
    for (auto k : nl.j)
        if (k < 0 || static_cast<std::uint64_t>(k) >= n) corrupt("neighbour list");
    for (std::size_t e = 0; e < nl.extra_i.size(); ++e)
        if (nl.extra_i[e] < 0 || nl.extra_i[e] >= nl.j[nl.start[n] + e]) corrupt("neighbour list");
    load_engine(r);
    if (!r.done()) throw std::invalid_argument("checkpoint has trailing data");
}

std::vector<std::uint8_t> Simulation::checkpoint() const {
    Writer w;
    engine_->save(w);
    return core::frame_blob(kMagic, kCheckpointVersion, w.out);
}

std::vector<std::uint8_t> Simulation::gathered_checkpoint() const {
    if (!decomposed()) return checkpoint();
    Simulation full(params(), RestoreTag{});
    const bool root = full.engine_ && engine_->decomposition_root();
    engine_->gather_into(root ? full.engine_.get() : nullptr);
    return root ? full.checkpoint() : std::vector<std::uint8_t>{};
}

Simulation Simulation::from_checkpoint(const DemParams& params,
                                       const std::vector<std::uint8_t>& bytes) {
    const auto payload = core::unframe_blob(kMagic, kCheckpointVersion, bytes, "checkpoint");
    Simulation sim(params, RestoreTag{});
    Reader r(payload.data(), payload.size());
    sim.engine_->load(r);
    return sim;
}

} // namespace gs::dem
