#include "dem/engine.hpp"

#include "core/huge_pages.hpp"
#include "dem/rng.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <fmt/format.h>

namespace gs::dem {

namespace {
constexpr int kTop = 1;

DemParams validated(DemParams p) {
    auto errors = validate_and_derive(p);
    if (!errors.empty()) throw std::invalid_argument(errors.front());
    return p;
}
} // namespace

Engine::Engine(const DemParams& params) : p_(validated(params)), boundary_(make_boundary(p_)) {
    box_.lx = p_.system.box_lx;
    box_.ly = p_.system.box_ly;
    box_.periodic_y = p_.system.boundary != BoundaryKind::walls;
    box_.sheared = p_.system.boundary == BoundaryKind::lees_edwards;
    // (Polydisperse: cells and list by the largest diameter, docs/polydisperse.md.)
    cutoff_ = p_.system.max_diameter + p_.neighbor.skin;
    poly_ = p_.system.polydisperse();
    assign_sizes();
    gravity_ = p_.system.has_gravity();
    gx_ = p_.system.gravity[0];
    gy_ = p_.system.gravity[1];
    // Below parallel_min_particles the threads would spend each step moving the particle
    // arrays between the cores' caches (measured: 2 threads 2.7x slower than 1 at N = 5000,
    // 1.9x faster at N = 50000), so small systems run on one thread.
    // The lazy engine's step is the few active disks, in one record each; two threads pay
    // from about 2e4 disks too (dilute gas: 0.93 -> 0.85 ns at 2e4, 1.29 -> 1.04 at 2e5,
    // 1.64 -> 1.06 at 1e6), but not for the paper's clustered N = 5000 run (1.62 s on one
    // thread, 1.71 s on two: its rare rebuilds are too small to share).
    const std::int64_t parallel_min = p_.parallel_min_particles >= 0 ? p_.parallel_min_particles
                                      : p_.lazy_free_flight          ? DemParams::kParallelMinLazy
                                                                     : DemParams::kParallelMinSweep;
    threads_used_ = p_.system.n_particles >= parallel_min ? std::max(1, p_.threads) : 1;
    half_skin2_ = 0.25 * p_.neighbor.skin * p_.neighbor.skin;
}

void Engine::assign_sizes() {
    if (!poly_) return;
    const auto& d = p_.system.diameters;
    const std::size_t n = d.size();
    diam_.resize(n);
    mass_w_.resize(n);
    inv_mass_.resize(n);
    inv_inertia_.resize(n);
    const double sigma = p_.system.diameter;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t id = k < id_.size() ? static_cast<std::size_t>(id_[k]) : k;
        if (id >= n) throw std::invalid_argument("checkpoint: corrupt particle identities");
        const double w = mass_factor(d[id], sigma);
        diam_[k] = d[id];
        mass_w_[k] = w;
        inv_mass_[k] = 1.0 / (p_.system.mass * w);
        inv_inertia_[k] = 1.0 / (p_.system.inertia * w * w); // I (d/sigma)^4
    }
}

Box Engine::list_box() const {
    Box b = box_;
    if (const auto* le = std::get_if<LeesEdwardsBoundary>(&boundary_)) b.offset = le->offset;
    return b;
}

void Engine::place_random() {
    const auto n = static_cast<std::size_t>(p_.system.n_particles);
    s_.resize(n);
    Rng rng(p_.seed);
    const bool walls = p_.system.boundary == BoundaryKind::walls;
    const double d = p_.system.diameter;
    const double lx = box_.lx, ly = box_.ly;
    // (Polydisperse: the disk's own diameter d_i; contact distance (d_i + d_k) / 2.)
    const double dmax = p_.system.max_diameter;
    auto diameter_of = [&](std::size_t i) { return poly_ ? diam_[i] : d; };
    // Insertion grid with cells >= d: only the 3x3 neighbourhood can overlap.
    const int gx = std::max(1, static_cast<int>(lx / dmax));
    const int gy = std::max(1, static_cast<int>(ly / dmax));
    const double cwx = lx / gx, cwy = ly / gy;
    std::vector<std::vector<std::int32_t>> grid(static_cast<std::size_t>(gx) * gy);
    auto cell = [&](double x, double y) {
        int cx = std::clamp(static_cast<int>(x / cwx), 0, gx - 1);
        int cy = std::clamp(static_cast<int>((y + 0.5 * ly) / cwy), 0, gy - 1);
        return std::pair{cx, cy};
    };
    // (At t = 0 the Lees-Edwards offset is 0: the box is then plainly periodic.)
    for (std::size_t i = 0; i < n; ++i) {
        bool placed = false;
        const double di = diameter_of(i);
        // Centres of mobile disks must not overlap the wall disks: |y| <= Delta/2 - (R + R_w).
        const double ymax = walls ? 0.5 * ly - 0.5 * (di + p_.wall.disk_diameter) : 0.5 * ly;
        for (std::int64_t attempt = 0; attempt < p_.init.max_attempts && !placed; ++attempt) {
            const double x = rng.uniform() * lx;
            const double y =
                walls ? (2.0 * rng.uniform() - 1.0) * ymax : (rng.uniform() - 0.5) * ly;
            auto [cx, cy] = cell(x, y);
            bool ok = true;
            for (int oy = -1; oy <= 1 && ok; ++oy) {
                int yy = cy + oy;
                if (yy < 0 || yy >= gy) {
                    if (walls) continue;
                    yy = (yy + gy) % gy;
                }
                for (int ox = -1; ox <= 1 && ok; ++ox) {
                    const int xx = (cx + ox + gx) % gx;
                    for (auto k : grid[static_cast<std::size_t>(yy) * gx + xx]) {
                        double dx = x - s_.x[k], dy = y - s_.y[k];
                        dx -= lx * std::round(dx / lx);
                        if (!walls) dy -= ly * std::round(dy / ly);
                        const double dc = poly_ ? 0.5 * (di + diam_[k]) : d;
                        if (dx * dx + dy * dy < dc * dc) {
                            ok = false;
                            break;
                        }
                    }
                }
            }
            if (ok) {
                s_.x[i] = x;
                s_.y[i] = y;
                grid[static_cast<std::size_t>(cy) * gx + cx].push_back(
                    static_cast<std::int32_t>(i));
                placed = true;
            }
        }
        if (!placed)
            throw std::invalid_argument(
                "system.area_fraction: cannot place particle " + std::to_string(i) + " of " +
                std::to_string(n) + " without overlap after " +
                std::to_string(p_.init.max_attempts) +
                " random attempts (area fraction too high for random insertion)");
    }
    // Maxwellian velocities: each component has variance theta/2 (theta = <|c - v|^2>),
    // zero total momentum, then rescaled to the exact temperature.
    const double sd = std::sqrt(0.5 * p_.init.theta);
    if (poly_) {
        // Equipartition: <m_i |c_i|^2> / m = theta for every size; zero total momentum; the
        // exact temperature sum m_i |c_i|^2 / m = N theta (docs/polydisperse.md).
        double mx = 0, my = 0, mass = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double si = sd / std::sqrt(mass_w_[i]);
            s_.vx[i] = si * rng.normal();
            s_.vy[i] = si * rng.normal();
            mx += mass_w_[i] * s_.vx[i];
            my += mass_w_[i] * s_.vy[i];
            mass += mass_w_[i];
        }
        mx /= mass;
        my /= mass;
        double sum2 = 0;
        for (std::size_t i = 0; i < n; ++i) {
            s_.vx[i] -= mx;
            s_.vy[i] -= my;
            sum2 += mass_w_[i] * (s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i]);
        }
        if (n > 1 && sum2 > 0) {
            const double scale = std::sqrt(p_.init.theta * static_cast<double>(n) / sum2);
            for (std::size_t i = 0; i < n; ++i) {
                s_.vx[i] *= scale;
                s_.vy[i] *= scale;
            }
        }
    } else {
        double mx = 0, my = 0;
        for (std::size_t i = 0; i < n; ++i) {
            s_.vx[i] = sd * rng.normal();
            s_.vy[i] = sd * rng.normal();
            mx += s_.vx[i];
            my += s_.vy[i];
        }
        mx /= static_cast<double>(n);
        my /= static_cast<double>(n);
        double sum2 = 0;
        for (std::size_t i = 0; i < n; ++i) {
            s_.vx[i] -= mx;
            s_.vy[i] -= my;
            sum2 += s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i];
        }
        if (n > 1 && sum2 > 0) {
            const double scale = std::sqrt(p_.init.theta * static_cast<double>(n) / sum2);
            for (std::size_t i = 0; i < n; ++i) {
                s_.vx[i] *= scale;
                s_.vy[i] *= scale;
            }
        }
    }
    // About the shear profile: the channel's linear profile on request, the uniform shear
    // flow u_x = shear_rate y always in a Lees-Edwards box.
    if (p_.init.shear_profile && walls)
        for (std::size_t i = 0; i < n; ++i)
            s_.vx[i] += p_.wall.speed * s_.y[i] / (0.5 * ly);
    if (p_.system.boundary == BoundaryKind::lees_edwards)
        for (std::size_t i = 0; i < n; ++i)
            s_.vx[i] += p_.system.shear_rate * s_.y[i];
}

void Engine::set_state(const Particles& initial) {
    s_.resize(initial.size());
    s_.x = initial.x;
    s_.y = initial.y;
    s_.vx = initial.vx;
    s_.vy = initial.vy;
    s_.omega = initial.omega;
}

void Engine::reset_common() {
    sync_positions();
    nl_ = NeighborList{};
    if (id_.size() != s_.size()) {
        id_.resize(s_.size());
        for (std::size_t i = 0; i < id_.size(); ++i)
            id_[i] = static_cast<std::int64_t>(i);
    }
    if (auto* w = std::get_if<WallsBoundary>(&boundary_)) w->contacts.clear();
    // Every particle takes the full AB2 path for the first steps (set before the build,
    // which may reorder the particles).
    last_forced_step_.assign(s_.size(), step_);
}

void Engine::finish_reset() {
    if (auto* w = std::get_if<WallsBoundary>(&boundary_))
        for (auto& row : w->rows) {
            row.velocity_prev = row.velocity;
            row.accel_prev = row.accel;
        }
}

void Engine::sum_pair_records(const std::vector<PairRecord>& records, double sums[8]) {
    fold_pair_records(
        records, sums, max_overlap_, max_overlap_particle_, [](const PairRecord&) { return true; },
        [](std::int32_t i) { return i; });
}

void Engine::add_pair_sums(const double sums[8]) {
    power_now_[0] += sums[0];
    power_now_[1] += sums[1];
    power_now_[2] += sums[2];
    spring_normal_ += sums[3];
    spring_tangential_ += sums[4];
    power_now_[3] += sums[5];
    collisions_ += static_cast<std::int64_t>(sums[6]);
    virial_yy_ += sums[7];
}

void Engine::begin_force_pass() {
    // (The integration leaves ax, ay, alpha zeroed; free particles have zero force already.)
    power_now_[0] = power_now_[1] = power_now_[2] = power_now_[3] = 0;
    wall_power_now_[0] = wall_power_now_[1] = 0;
    spring_normal_ = spring_tangential_ = 0;
    virial_yy_ = 0;
}

void Engine::spatial_sort() {
    const auto n = static_cast<std::int32_t>(s_.size());
    const int ncx = std::max(1, static_cast<int>(std::floor(box_.lx / cutoff_)));
    const int ncy = std::max(1, static_cast<int>(std::floor(box_.ly / cutoff_)));
    const double cwx = box_.lx / ncx, cwy = box_.ly / ncy;
    // Counting sort by cell (row-major): perm[new] = old.
    std::vector<std::int32_t> key(n), count(static_cast<std::size_t>(ncx) * ncy + 1, 0);
    for (std::int32_t i = 0; i < n; ++i) {
        const int cx = std::clamp(static_cast<int>(s_.x[i] / cwx), 0, ncx - 1);
        const int cy = std::clamp(static_cast<int>((s_.y[i] + 0.5 * box_.ly) / cwy), 0, ncy - 1);
        key[i] = cy * ncx + cx;
        ++count[key[i] + 1];
    }
    for (std::size_t c = 1; c < count.size(); ++c)
        count[c] += count[c - 1];
    std::vector<std::int32_t> perm(n), inv(n);
    for (std::int32_t i = 0; i < n; ++i)
        perm[count[key[i]]++] = i;
    bool identity = true;
    for (std::int32_t i = 0; i < n; ++i) {
        inv[perm[i]] = i;
        identity = identity && perm[i] == i;
    }
    if (identity) return;
    // The contact history of touching pairs, in the new numbering.  The scalars (stretch,
    // c_t, F_n, F_t) do not change when the roles of i and j swap (docs/dem.md).
    if (!nl_.start.empty()) { // (empty at the first build: no history yet)
        std::vector<CarriedPair> carried;
        const std::size_t rows = nl_.row_pairs();
        auto carry = [&](std::int32_t i, std::size_t q) {
            if (!nl_.touching[q]) return;
            std::int32_t a = inv[i], b = inv[nl_.j[q]];
            if (a > b) std::swap(a, b);
            carried.push_back({a, b, nl_.stretch[q], nl_.ct_prev[q], nl_.fn[q], nl_.ft[q]});
        };
        for (std::int32_t i = 0; i < n; ++i)
            for (std::int32_t q = nl_.start[i]; q < nl_.start[i + 1]; ++q)
                carry(i, static_cast<std::size_t>(q));
        for (std::size_t e = 0; e < nl_.extra_i.size(); ++e) // (pairs of re-anchored disks)
            carry(nl_.extra_i[e], rows + e);
        std::sort(carried.begin(), carried.end(), [](const CarriedPair& u, const CarriedPair& v) {
            return u.a != v.a ? u.a < v.a : u.b < v.b;
        });
        // Refilled in place (its buffers keep their capacity: no page faults at the build).
        nl_.assign_carried(carried, static_cast<std::size_t>(n));
    }
    permute_engine(perm);
    permute_into(id_, perm, sort_done_);
    assign_sizes(); // (the sizes follow the identities)
    // Wall contact keys carry the particle index.
    if (auto* w = std::get_if<WallsBoundary>(&boundary_)) {
        const std::int64_t nw = w->disk_count;
        for (auto& c : w->contacts) {
            const std::int64_t i = c.key / (2 * nw), rest = c.key % (2 * nw);
            c.key = static_cast<std::int64_t>(inv[i]) * 2 * nw + rest;
        }
        std::sort(w->contacts.begin(), w->contacts.end(),
                  [](const WallContact& u, const WallContact& v) { return u.key < v.key; });
    }
}

Energetics Engine::energetics() const {
    Energetics e = en_;
    e.dissipated_sliding = -e.tangential_work - spring_tangential_ - e.dissipated_tangential;
    return e;
}

KineticEnergy Engine::kinetic_energy() const {
    sync_positions();
    KineticEnergy e;
    const std::size_t n = s_.size();
    double t = 0, r = 0;
    if (const auto* le = std::get_if<LeesEdwardsBoundary>(&boundary_)) {
        // About the shear profile: the velocity c = u - shear_rate y e_x is the same for a
        // disk and its images.
        for (std::size_t i = 0; i < n; ++i) {
            const double cx = s_.vx[i] - le->shear_rate * s_.y[i];
            const double w = poly_ ? mass_w_[i] : 1.0;
            t += w * (cx * cx + s_.vy[i] * s_.vy[i]);
            r += w * w * (s_.omega[i] * s_.omega[i]);
        }
    } else if (poly_) { // (m_i / m and I_i / I weights)
        for (std::size_t i = 0; i < n; ++i) {
            t += mass_w_[i] * (s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i]);
            r += mass_w_[i] * mass_w_[i] * (s_.omega[i] * s_.omega[i]);
        }
    } else {
        for (std::size_t i = 0; i < n; ++i) {
            t += s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i];
            r += s_.omega[i] * s_.omega[i];
        }
    }
    e.translational = 0.5 * p_.system.mass * t;
    e.rotational = 0.5 * p_.system.inertia * r;
    return e;
}

WallSums Engine::take_wall_sums() {
    WallSums out;
    if (auto* w = std::get_if<WallsBoundary>(&boundary_)) {
        out = w->sums;
        w->sums = WallSums{};
    }
    return out;
}

std::vector<ContactRecord> Engine::contacts() const {
    sync_positions();
    std::vector<ContactRecord> out;
    const auto n = static_cast<std::int32_t>(s_.size());
    std::visit(
        [&](const auto& b) {
            auto add = [&](std::int32_t i, std::size_t q) {
                if (!nl_.touching[q]) return;
                const std::int32_t k = nl_.j[q];
                double dx = s_.x[i] - s_.x[k], dy = s_.y[i] - s_.y[k];
                b.min_image(dx, dy);
                const double r = std::sqrt(dx * dx + dy * dy);
                out.push_back({i, k, nl_.fn[q], nl_.ft[q], dx / r, dy / r, dx, dy});
            };
            for (std::int32_t i = 0; i < n; ++i)
                for (std::int32_t q = nl_.start[i]; q < nl_.start[i + 1]; ++q)
                    add(i, static_cast<std::size_t>(q));
            const std::size_t rows = nl_.row_pairs(); // (pairs added for re-anchored disks)
            for (std::size_t e = 0; e < nl_.extra_i.size(); ++e)
                add(nl_.extra_i[e], rows + e);
        },
        boundary_);
    if (const auto* w = std::get_if<WallsBoundary>(&boundary_)) {
        for (const auto& c : w->contacts) {
            const auto i = static_cast<std::int32_t>(c.key / (2 * w->disk_count));
            const int side = static_cast<int>((c.key / w->disk_count) % 2);
            const double r = poly_ ? 0.5 * (diam_[i] + w->disk_diameter) : w->reach;
            out.push_back({i, side == kTop ? -2 : -1, c.fn, c.ft, c.nx, c.ny, c.nx * r, c.ny * r});
        }
    }
    return out;
}

std::string Engine::health_problem(double max_overlap) const {
    sync_positions();
    const std::size_t n = s_.size();
    // The channel's extent: the rows' lines (the lid at constant pressure moves), else +-L_y/2.
    const auto* walls = std::get_if<WallsBoundary>(&boundary_);
    const bool lid = walls && walls->lid_moves();
    const double y_lo = lid ? walls->rows[0].y_line : -0.5 * box_.ly;
    const double y_hi = lid ? walls->rows[1].y_line : 0.5 * box_.ly;
    for (std::size_t i = 0; i < n; ++i) {
        const double vals[5] = {s_.x[i], s_.y[i], s_.vx[i], s_.vy[i], s_.omega[i]};
        for (double v : vals)
            if (!std::isfinite(v))
                return fmt::format(
                    "particle {} has a non-finite position or velocity at t = {:.6g} "
                    "(likely cause: dt too large for the stiffness, or a blow-up)",
                    i, time());
        if (!box_.periodic_y && (s_.y[i] < y_lo || s_.y[i] > y_hi))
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
