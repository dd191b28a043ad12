#include "dem/simulation.hpp"

#include "core/huge_pages.hpp"
#include "dem/periodic.hpp"

#include "dem/rng.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace gs::dem {

namespace {
constexpr int kBottom = 0, kTop = 1;
} // namespace

Simulation::Simulation(const DemParams& params) : p_(params) {
    setup();
    place_random();
    reset_history();
}

Simulation::Simulation(const DemParams& params, const Particles& initial) : p_(params) {
    setup();
    s_.resize(initial.size());
    s_.x = initial.x;
    s_.y = initial.y;
    s_.vx = initial.vx;
    s_.vy = initial.vy;
    s_.omega = initial.omega;
    reset_history();
}

void Simulation::setup() {
    auto errors = validate_and_derive(p_);
    if (!errors.empty()) throw std::invalid_argument(errors.front());
    box_.lx = p_.system.box_lx;
    box_.ly = p_.system.box_ly;
    box_.periodic_y = !p_.wall.enabled;
    cutoff_ = p_.system.diameter + p_.neighbor.skin;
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
    if (p_.wall.enabled) {
        n_wall_disks_ = std::max(1, static_cast<int>(std::lround(box_.lx / p_.wall.disk_spacing)));
        wall_spacing_ = box_.lx / n_wall_disks_;
        walls_[kBottom].y_line = -0.5 * box_.ly;
        walls_[kTop].y_line = 0.5 * box_.ly;
        walls_[kBottom].target_velocity = -p_.wall.speed;
        walls_[kTop].target_velocity = p_.wall.speed;
        // The walls start at +-U/2 (docs/paper-readings.md D11: read literally, the wall relaxation
        // time M_w / (m gamma_w) is far longer than the run).
        for (auto& w : walls_)
            w.velocity = w.velocity_prev = w.target_velocity;
        // Bottom row shifted by half a spacing: the two walls are not mirror images.
        walls_[kBottom].offset = 0.5 * wall_spacing_;
    }
}

void Simulation::place_random() {
    const auto n = static_cast<std::size_t>(p_.system.n_particles);
    s_.resize(n);
    Rng rng(p_.seed);
    const double d = p_.system.diameter;
    const double lx = box_.lx, ly = box_.ly;
    // Centres of mobile disks must not overlap the wall disks: |y| <= Delta/2 - (R + R_w).
    const double ymax = p_.wall.enabled ? 0.5 * ly - 0.5 * (d + p_.wall.disk_diameter) : 0.5 * ly;
    // Insertion grid with cells >= d: only the 3x3 neighbourhood can overlap.
    const int gx = std::max(1, static_cast<int>(lx / d));
    const int gy = std::max(1, static_cast<int>(ly / d));
    const double cwx = lx / gx, cwy = ly / gy;
    std::vector<std::vector<std::int32_t>> grid(static_cast<std::size_t>(gx) * gy);
    auto cell = [&](double x, double y) {
        int cx = std::clamp(static_cast<int>(x / cwx), 0, gx - 1);
        int cy = std::clamp(static_cast<int>((y + 0.5 * ly) / cwy), 0, gy - 1);
        return std::pair{cx, cy};
    };
    for (std::size_t i = 0; i < n; ++i) {
        bool placed = false;
        for (std::int64_t attempt = 0; attempt < p_.init.max_attempts && !placed; ++attempt) {
            const double x = rng.uniform() * lx;
            const double y =
                p_.wall.enabled ? (2.0 * rng.uniform() - 1.0) * ymax : (rng.uniform() - 0.5) * ly;
            auto [cx, cy] = cell(x, y);
            bool ok = true;
            for (int oy = -1; oy <= 1 && ok; ++oy) {
                int yy = cy + oy;
                if (yy < 0 || yy >= gy) {
                    if (p_.wall.enabled) continue;
                    yy = (yy + gy) % gy;
                }
                for (int ox = -1; ox <= 1 && ok; ++ox) {
                    const int xx = (cx + ox + gx) % gx;
                    for (auto k : grid[static_cast<std::size_t>(yy) * gx + xx]) {
                        double dx = x - s_.x[k], dy = y - s_.y[k];
                        dx -= lx * std::round(dx / lx);
                        if (!p_.wall.enabled) dy -= ly * std::round(dy / ly);
                        if (dx * dx + dy * dy < d * d) {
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
    if (p_.init.shear_profile && p_.wall.enabled)
        for (std::size_t i = 0; i < n; ++i)
            s_.vx[i] += p_.wall.speed * s_.y[i] / (0.5 * ly);
}

void Simulation::reset_history() {
    sync_positions();
    nl_ = NeighborList{};
    if (id_.size() != s_.size()) {
        id_.resize(s_.size());
        for (std::size_t i = 0; i < id_.size(); ++i)
            id_[i] = static_cast<std::int64_t>(i);
    }
    wall_contacts_.clear();
    // Every particle takes the full AB2 path for the first steps (set before the build,
    // which may reorder the particles).
    last_forced_step_.assign(s_.size(), step_);
    if (p_.lazy_free_flight) reset_lazy(); // (the state moves into the records)
    rebuild();
    first_step_ = true;
    const auto n = static_cast<std::int32_t>(s_.size());
    auto restart = [&](const auto& v) {
        for (std::int32_t i = 0; i < n; ++i)
            v.ax(i) = v.ay(i) = v.alpha(i) = 0.0;
        compute_forces();
        for (std::int32_t i = 0; i < n; ++i) {
            v.vx_prev(i) = v.vx(i);
            v.vy_prev(i) = v.vy(i);
            v.ax_prev(i) = v.ax(i);
            v.ay_prev(i) = v.ay(i);
            v.alpha_prev(i) = v.alpha(i);
        }
    };
    if (p_.lazy_free_flight) {
        restart(records());
        full_flush_ = true;
        flush_records();
        sync_positions();
    } else {
        restart(arrays());
    }
    for (auto& w : walls_) {
        w.velocity_prev = w.velocity;
        w.accel_prev = w.accel;
    }
}

double Simulation::min_image_x(double dx) const {
    return dx - box_.lx * std::round(dx / box_.lx);
}

void Simulation::spatial_sort() {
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
    struct Carried {
        std::int32_t a, b;
        double stretch, ct_prev, fn, ft;
    };
    if (!nl_.start.empty()) { // (empty at the first build: no history yet)
        std::vector<Carried> carried;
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
        std::sort(carried.begin(), carried.end(), [](const Carried& u, const Carried& v) {
            return u.a != v.a ? u.a < v.a : u.b < v.b;
        });
        // Refilled in place (its buffers keep their capacity: no page faults at the build).
        NeighborList& kept = nl_;
        kept.start.assign(static_cast<std::size_t>(n) + 1, 0);
        for (auto* v :
             {&kept.shift_x, &kept.shift_y, &kept.stretch, &kept.ct_prev, &kept.fn, &kept.ft})
            v->clear();
        kept.j.clear();
        kept.touching.clear();
        kept.extra_i.clear();
        for (const auto& c : carried) {
            ++kept.start[c.a + 1];
            kept.j.push_back(c.b);
            kept.shift_x.push_back(0);
            kept.shift_y.push_back(0);
            kept.stretch.push_back(c.stretch);
            kept.ct_prev.push_back(c.ct_prev);
            kept.touching.push_back(1);
            kept.fn.push_back(c.fn);
            kept.ft.push_back(c.ft);
        }
        for (std::int32_t i = 0; i < n; ++i)
            kept.start[i + 1] += kept.start[i];
    }
    // (Through reused scratch arrays: fresh copies of every array cost page faults.)
    auto permute = [&](auto& v) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        std::vector<T>* tmp;
        if constexpr (std::is_same_v<T, double>)
            tmp = &sort_scratch_double_;
        else if constexpr (std::is_same_v<T, std::int64_t>)
            tmp = &sort_scratch_int64_;
        else if constexpr (std::is_same_v<T, DiskRecord>)
            tmp = &sort_scratch_records_;
        else
            tmp = &sort_scratch_free_;
        core::reserve_huge_pages(*tmp, v.size());
        tmp->resize(v.size());
        for (std::int32_t k = 0; k < n; ++k)
            (*tmp)[k] = v[perm[k]];
        v.swap(*tmp);
    };
    if (p_.lazy_free_flight) {
        // The state is in the records; the arrays hold only the positions, for the build
        // (the rest is copied from the records at the end of advance()).
        permute(records_);
        permute(free_);
        permute(s_.x);
        permute(s_.y);
        full_flush_ = true;
    } else {
        for (auto* v : {&s_.x, &s_.y, &s_.vx, &s_.vy, &s_.omega, &s_.vx_prev, &s_.vy_prev,
                        &s_.ax_prev, &s_.ay_prev, &s_.alpha_prev, &s_.ax, &s_.ay, &s_.alpha})
            permute(*v);
        permute(last_forced_step_);
    }
    permute(id_);
    // Wall contact keys carry the particle index.
    const std::int64_t nw = n_wall_disks_;
    for (auto& c : wall_contacts_) {
        const std::int64_t i = c.key / (2 * nw), rest = c.key % (2 * nw);
        c.key = static_cast<std::int64_t>(inv[i]) * 2 * nw + rest;
    }
    std::sort(wall_contacts_.begin(), wall_contacts_.end(),
              [](const WallContact& u, const WallContact& v) { return u.key < v.key; });
}

void Simulation::rebuild() {
    if (p_.lazy_free_flight) {
        rebuild_lazy();
        return;
    }
    const std::size_t n = s_.size();
    for (std::size_t i = 0; i < n; ++i) {
        s_.x[i] = wrap(s_.x[i], box_.lx);
        if (box_.periodic_y) s_.y[i] = wrap(s_.y[i] + 0.5 * box_.ly, box_.ly) - 0.5 * box_.ly;
    }
    // Sorted at the first build too: random insertion leaves neighbours far apart in memory.
    if (static_cast<std::int64_t>(n) >= p_.neighbor.sort_min_particles &&
        rebuilds_ % p_.neighbor.sort_interval == 0)
        spatial_sort();
    x_build_ = s_.x;
    y_build_ = s_.y;
    nl_.build(s_.x, s_.y, box_, cutoff_);
    near_wall_.clear();
    if (p_.wall.enabled) {
        const double reach = 0.5 * (p_.system.diameter + p_.wall.disk_diameter) + p_.neighbor.skin;
        for (std::size_t i = 0; i < n; ++i)
            if (std::fabs(s_.y[i]) > 0.5 * box_.ly - reach)
                near_wall_.push_back(static_cast<std::int32_t>(i));
    }
    ++rebuilds_;
}

void Simulation::advance(std::int64_t steps) {
    if (p_.lazy_free_flight) {
        if (arrays_changed_ || records_.size() != s_.size())
            load_records(); // (where the arrays were changed from outside)
        for (const std::int32_t i : active_list_)
            mark_dirty(i);
        for (std::int64_t k = 0; k < steps; ++k)
            advance_lazy();
        flush_records();
        return;
    }
    for (std::int64_t k = 0; k < steps; ++k) {
        integrate();
        ++step_;
        compute_forces();
    }
}

void Simulation::integrate() {
    const double dt = p_.dt;
    const double c1 = 1.5 * dt, c0 = 0.5 * dt;
    const auto n = static_cast<std::int32_t>(s_.size());
    double* __restrict x = s_.x.data();
    double* __restrict y = s_.y.data();
    double* __restrict vx = s_.vx.data();
    double* __restrict vy = s_.vy.data();
    double* __restrict om = s_.omega.data();
    double* __restrict vxp = s_.vx_prev.data();
    double* __restrict vyp = s_.vy_prev.data();
    double* __restrict axp = s_.ax_prev.data();
    double* __restrict ayp = s_.ay_prev.data();
    double* __restrict alp = s_.alpha_prev.data();
    double* __restrict ax = s_.ax.data();
    double* __restrict ay = s_.ay.data();
    double* __restrict al = s_.alpha.data();
    const double* __restrict xb = x_build_.data();
    const double* __restrict yb = y_build_.data();
    const std::int64_t* __restrict forced = last_forced_step_.data();
    // A particle without force at steps n, n-1 and n-2 ("in free flight") has a_n = a_{n-1}
    // = 0 and v_{n-1} = v_n exactly, so the AB2 update reduces to x += c1 v - c0 v with
    // every history array unchanged: the branch below is bit-identical to the full update
    // and touches a third of the memory.
    const std::int64_t quiet_before = step_ - 2;
    const double half_skin2 = half_skin2_;
    bool exceeded = false;
#pragma omp parallel for schedule(static) reduction(|| : exceeded) num_threads(threads_used_)
    for (std::int32_t i = 0; i < n; ++i) {
        if (forced[i] < quiet_before) {
            x[i] += c1 * vx[i] - c0 * vx[i];
            y[i] += c1 * vy[i] - c0 * vy[i];
        } else {
            // Adams-Bashforth 2: y_{n+1} = y_n + dt (3/2 f_n - 1/2 f_{n-1}).
            x[i] += c1 * vx[i] - c0 * vxp[i];
            y[i] += c1 * vy[i] - c0 * vyp[i];
            vxp[i] = vx[i];
            vyp[i] = vy[i];
            vx[i] += c1 * ax[i] - c0 * axp[i];
            vy[i] += c1 * ay[i] - c0 * ayp[i];
            om[i] += c1 * al[i] - c0 * alp[i];
            axp[i] = ax[i];
            ayp[i] = ay[i];
            alp[i] = al[i];
            ax[i] = ay[i] = al[i] = 0.0; // the force pass accumulates into zeroed arrays
        }
        const double dx = x[i] - xb[i], dy = y[i] - yb[i];
        exceeded = exceeded || dx * dx + dy * dy > half_skin2;
    }
    advance_walls();
    if (exceeded) rebuild();
}

// Wall positions and velocities, AB2 like the disks (the wall equation of motion).
void Simulation::advance_walls() {
    const double c1 = 1.5 * p_.dt, c0 = 0.5 * p_.dt;
    for (auto& w : walls_) {
        w.offset += c1 * w.velocity - c0 * w.velocity_prev;
        w.offset = wrap(w.offset, box_.lx);
        w.velocity_prev = w.velocity;
        w.velocity += c1 * w.accel - c0 * w.accel_prev;
        w.accel_prev = w.accel;
    }
}

void Simulation::compute_forces() {
    // integrate() leaves ax, ay, alpha zeroed (free particles have zero force already).
    power_now_[0] = power_now_[1] = power_now_[2] = 0;
    wall_power_now_[0] = wall_power_now_[1] = 0;
    spring_normal_ = spring_tangential_ = 0;
    if (p_.lazy_free_flight)
        pair_forces_active();
    else
        pair_forces();
    if (p_.wall.enabled) {
        if (p_.lazy_free_flight)
            wall_forces(records());
        else
            wall_forces(arrays());
    }
    // Energy bookkeeping: trapezoidal rule between the previous force pass and this one.
    const double dt = p_.dt;
    if (!first_step_) {
        en_.dissipated_normal += 0.5 * dt * (power_prev_[0] + power_now_[0]);
        en_.dissipated_tangential += 0.5 * dt * (power_prev_[1] + power_now_[1]);
        en_.tangential_work += 0.5 * dt * (power_prev_[2] + power_now_[2]);
        for (int s = 0; s < 2; ++s)
            en_.wall_work[s] += 0.5 * dt * (power_wall_prev_[s] + wall_power_now_[s]);
    }
    first_step_ = false;
    for (int k = 0; k < 3; ++k)
        power_prev_[k] = power_now_[k];
    power_wall_prev_[0] = wall_power_now_[0];
    power_wall_prev_[1] = wall_power_now_[1];
    // Wall equation of motion (x): M_w dc_W/dt = -m gamma_w (c_W - U/2) + F_ex.
    if (p_.wall.enabled) {
        wall_sums_.steps += 1;
        for (int s = 0; s < 2; ++s) {
            auto& w = walls_[s];
            w.accel =
                (-p_.system.mass * p_.wall.relaxation_rate * (w.velocity - w.target_velocity) +
                 w.force_x) /
                p_.wall.mass;
            w.power = wall_power_now_[s];
            wall_sums_.fx[s] += w.force_x;
            wall_sums_.fy[s] += w.force_y;
            wall_sums_.power[s] += w.power;
        }
    }
}

void Simulation::pair_forces() {
    const double d = p_.system.diameter, d2 = d * d;
    const auto n = static_cast<std::int32_t>(s_.size());
    const double* __restrict x = s_.x.data();
    const double* __restrict y = s_.y.data();
    const std::int32_t* __restrict start = nl_.start.data();
    const std::int32_t* __restrict nj = nl_.j.data();
    const double lx = box_.lx, ly = box_.ly, half_lx = 0.5 * lx, half_ly = 0.5 * ly;
    const bool periodic_y = box_.periodic_y;
    std::uint8_t* __restrict touching = nl_.touching.data();
    double* __restrict stretch = nl_.stretch.data();
    const int nthreads = threads_used_;
    if (static_cast<int>(thread_buffers_.size()) < nthreads)
        thread_buffers_.resize(static_cast<std::size_t>(nthreads));
    const ArraysAccess v = arrays();

    // Phase 1 (parallel over i, contiguous blocks): distance checks and the contact law.
    // Everything written here belongs to one pair; the forces go to per-thread records.
#pragma omp parallel num_threads(nthreads)
    {
        const int t = nthreads > 1 ? omp_get_thread_num() : 0;
        auto& rec = thread_buffers_[static_cast<std::size_t>(t)].records;
        rec.clear();
#pragma omp for schedule(static)
        for (std::int32_t i = 0; i < n; ++i) {
            const double xi = x[i], yi = y[i];
            for (std::int32_t q = start[i]; q < start[i + 1]; ++q) {
                const std::int32_t k = nj[q];
                // Minimum image by branch (the same value as adding the stored image shift,
                // without reading it: the distance loop is memory-bound).
                double dx = xi - x[k];
                if (dx > half_lx)
                    dx += -lx;
                else if (dx < -half_lx)
                    dx += lx;
                double dy = yi - y[k];
                if (periodic_y) {
                    if (dy > half_ly)
                        dy += -ly;
                    else if (dy < -half_ly)
                        dy += ly;
                }
                const double r2 = dx * dx + dy * dy;
                if (r2 >= d2) {
                    if (touching[q]) {
                        touching[q] = 0;
                        stretch[q] = 0;
                    }
                    continue;
                }
                rec.push_back(pair_contact(v, i, k, q, dx, dy, r2));
            }
        }
    }
    // Phase 2 (serial, few contacts): apply the forces in pair order.  The threads' blocks
    // are contiguous and ordered, so this order, and with it every sum, is the serial one:
    // results do not depend on the thread count.
    double sums[5] = {0, 0, 0, 0, 0};
    for (int t = 0; t < nthreads; ++t)
        apply_pair_records(v, thread_buffers_[static_cast<std::size_t>(t)].records, sums);
    add_pair_sums(sums);
}

template <class Access>
PairRecord Simulation::pair_contact(const Access& v, std::int32_t i, std::int32_t k, std::int32_t q,
                                    double dx, double dy, double r2) {
    const ContactParams& cp = p_.contact;
    const double d = p_.system.diameter, dt = p_.dt;
    std::uint8_t& touching = nl_.touching[q];
    double& stretch = nl_.stretch[q];
    double& ctp = nl_.ct_prev[q];
    const double r = std::sqrt(r2);
    const double nx = dx / r, ny = dy / r; // n_ij from j to i
    const double tx = -ny, ty = nx;        // t_ij
    const double overlap = d - r;
    // Lever arm: centre to contact point (mid-overlap), sigma/2 - overlap/2 = r/2.
    // The paper writes sigma/2; the difference is O(overlap) ~ 1e-3 and with r/2
    // the pair's angular momentum is conserved exactly (docs/dem.md).
    const double arm = 0.5 * r;
    const double dvx = v.vx(i) - v.vx(k), dvy = v.vy(i) - v.vy(k);
    const double v_n = dvx * nx + dvy * ny;
    // c_ij . t_ij with c_ij = c_i - c_j + (sigma/2) n_ij x (w_i + w_j), docs/paper-readings.md D4
    const double c_t = dvx * tx + dvy * ty - arm * (v.omega(i) + v.omega(k));
    if (!touching) { // new contact
        touching = 1;
        stretch = initial_tangential_stretch(overlap, v_n, c_t, dt);
        ctp = c_t; // AB2 history started with the current rate (Euler start)
    }
    const ContactOutcome o = linear_spring_dashpot(cp, overlap, v_n, c_t, stretch);
    PairRecord pr;
    pr.i = i;
    pr.k = k;
    pr.q = q;
    pr.fx = o.fn * nx + o.ft * tx;
    pr.fy = o.fn * ny + o.ft * ty;
    // Torque on both partners: -arm F_t (contact point at -arm n from i, +arm n from j).
    pr.torque = -arm * o.ft;
    pr.power_normal = o.power_normal_damping;
    pr.power_tangential = o.power_tangential_damping;
    pr.tangential_work_rate = o.ft * c_t;
    pr.spring_normal = normal_spring_energy(cp, overlap);
    pr.spring_tangential = tangential_spring_energy(cp, o.stretch);
    pr.overlap = overlap;
    nl_.fn[q] = o.fn;
    nl_.ft[q] = o.ft;
    // AB2 for the stretch, dw_t/dt = c_t, from the reset value.
    stretch = o.stretch + dt * (1.5 * c_t - 0.5 * ctp);
    ctp = c_t;
    return pr;
}

void Simulation::sum_pair_records(const std::vector<PairRecord>& records, double sums[5]) {
    double pdn = sums[0], pdt = sums[1], pwt = sums[2], spring_n = sums[3], spring_t = sums[4];
    for (const PairRecord& pr : records) {
        if (pr.overlap > max_overlap_) {
            max_overlap_ = pr.overlap;
            max_overlap_particle_ = pr.i;
        }
        pdn += pr.power_normal;
        pdt += pr.power_tangential;
        pwt += pr.tangential_work_rate;
        spring_n += pr.spring_normal;
        spring_t += pr.spring_tangential;
    }
    sums[0] = pdn;
    sums[1] = pdt;
    sums[2] = pwt;
    sums[3] = spring_n;
    sums[4] = spring_t;
}

void Simulation::add_pair_sums(const double sums[5]) {
    power_now_[0] += sums[0];
    power_now_[1] += sums[1];
    power_now_[2] += sums[2];
    spring_normal_ += sums[3];
    spring_tangential_ += sums[4];
}

template <class Access>
void Simulation::apply_pair_records(const Access& v, const std::vector<PairRecord>& records,
                                    double sums[5]) {
    const double inv_m = 1.0 / p_.system.mass, inv_i = 1.0 / p_.system.inertia;
    const std::int64_t step = step_;
    for (const PairRecord& pr : records) {
        v.ax(pr.i) += pr.fx * inv_m;
        v.ay(pr.i) += pr.fy * inv_m;
        v.ax(pr.k) -= pr.fx * inv_m;
        v.ay(pr.k) -= pr.fy * inv_m;
        v.alpha(pr.i) += pr.torque * inv_i;
        v.alpha(pr.k) += pr.torque * inv_i;
        v.forced(pr.i) = v.forced(pr.k) = step;
    }
    sum_pair_records(records, sums);
}

template <class Access>
void Simulation::wall_forces(const Access& v) {
    const ContactParams& cp = p_.contact;
    const double d = p_.system.diameter, radius = 0.5 * d;
    const double rw = 0.5 * p_.wall.disk_diameter;
    const double reach = radius + rw, reach2 = reach * reach;
    const double inv_m = 1.0 / p_.system.mass, inv_i = 1.0 / p_.system.inertia;
    const double dt = p_.dt;
    const double lx = box_.lx;
    const int nw = n_wall_disks_;
    for (auto& w : walls_)
        w.force_x = w.force_y = 0;
    wall_contacts_next_.clear();
    std::size_t old = 0;
    double pdn = 0, pdt = 0, pwt = 0, spring_n = 0, spring_t = 0;
    const std::size_t active_before = active_list_.size();
    for (const std::int32_t i : near_wall_) {
        if (p_.lazy_free_flight && !free_[i].active) {
            // A free disk within reach of a row starts being integrated now.
            const double yf = free_y(i, step_);
            const double d0 = yf - walls_[0].y_line, d1 = yf - walls_[1].y_line;
            if (d0 * d0 >= reach2 && d1 * d1 >= reach2) continue;
            wake(i, step_);
        }
        const double xi = v.x(i), yi = v.y(i);
        for (int side = 0; side < 2; ++side) {
            Wall& w = walls_[side];
            const double dy = yi - w.y_line;
            if (dy * dy >= reach2) continue;
            double rel = std::fmod(xi - w.offset, lx);
            if (rel < 0) rel += lx;
            const int k0 = static_cast<int>(std::floor(rel / wall_spacing_));
            int ks[4];
            int nk = 0;
            for (int o = -1; o <= 2; ++o)
                ks[nk++] = ((k0 + o) % nw + nw) % nw;
            std::sort(ks, ks + nk);
            for (int a = 0; a < nk; ++a) {
                const int k = ks[a];
                if (a > 0 && ks[a - 1] == k) continue;
                double dx = xi - (w.offset + k * wall_spacing_);
                dx -= lx * std::round(dx / lx);
                const double r2 = dx * dx + dy * dy;
                if (r2 >= reach2) continue;
                const std::int64_t key = (static_cast<std::int64_t>(i) * 2 + side) * nw + k;
                while (old < wall_contacts_.size() && wall_contacts_[old].key < key)
                    ++old;
                const double r = std::sqrt(r2);
                const double nx = dx / r, ny = dy / r; // from the wall disk to the particle
                const double tx = -ny, ty = nx;
                const double dvx = v.vx(i) - w.velocity, dvy = v.vy(i);
                const double v_n = dvx * nx + dvy * ny;
                const double overlap = reach - r;
                const double arm = radius - 0.5 * overlap; // centre to contact point
                const double c_t = dvx * tx + dvy * ty - arm * v.omega(i);
                WallContact c{key, initial_tangential_stretch(overlap, v_n, c_t, dt), c_t, 0, 0, nx,
                              ny};
                if (old < wall_contacts_.size() && wall_contacts_[old].key == key) {
                    c.stretch = wall_contacts_[old].stretch;
                    c.ct_prev = wall_contacts_[old].ct_prev;
                }
                const ContactOutcome o = linear_spring_dashpot(cp, overlap, v_n, c_t, c.stretch);
                if (overlap > max_overlap_) {
                    max_overlap_ = overlap;
                    max_overlap_particle_ = i;
                }
                const double fx = o.fn * nx + o.ft * tx, fy = o.fn * ny + o.ft * ty;
                v.ax(i) += fx * inv_m;
                v.ay(i) += fy * inv_m;
                v.forced(i) = step_;
                v.alpha(i) += -arm * o.ft * inv_i;
                w.force_x -= fx;
                w.force_y -= fy;
                wall_power_now_[side] += fx * w.velocity;
                pdn += o.power_normal_damping;
                pdt += o.power_tangential_damping;
                pwt += o.ft * c_t;
                spring_n += normal_spring_energy(cp, overlap);
                spring_t += tangential_spring_energy(cp, o.stretch);
                c.fn = o.fn;
                c.ft = o.ft;
                c.stretch = o.stretch + dt * (1.5 * c_t - 0.5 * c.ct_prev);
                c.ct_prev = c_t;
                wall_contacts_next_.push_back(c);
            }
        }
    }
    wall_contacts_.swap(wall_contacts_next_);
    if (p_.lazy_free_flight) merge_woken(active_before);
    power_now_[0] += pdn;
    power_now_[1] += pdt;
    power_now_[2] += pwt;
    spring_normal_ += spring_n;
    spring_tangential_ += spring_t;
}

Energetics Simulation::energetics() const {
    Energetics e = en_;
    e.dissipated_sliding = -e.tangential_work - spring_tangential_ - e.dissipated_tangential;
    return e;
}

KineticEnergy Simulation::kinetic_energy() const {
    KineticEnergy e;
    const std::size_t n = s_.size();
    double t = 0, r = 0;
    for (std::size_t i = 0; i < n; ++i) {
        t += s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i];
        r += s_.omega[i] * s_.omega[i];
    }
    e.translational = 0.5 * p_.system.mass * t;
    e.rotational = 0.5 * p_.system.inertia * r;
    return e;
}

WallSums Simulation::take_wall_sums() {
    WallSums out = wall_sums_;
    wall_sums_ = WallSums{};
    return out;
}

std::vector<ContactRecord> Simulation::contacts() const {
    std::vector<ContactRecord> out;
    const auto n = static_cast<std::int32_t>(s_.size());
    auto add = [&](std::int32_t i, std::size_t q) {
        if (!nl_.touching[q]) return;
        const std::int32_t k = nl_.j[q];
        const double dx = s_.x[i] - s_.x[k] + nl_.shift_x[q];
        const double dy = s_.y[i] - s_.y[k] + nl_.shift_y[q];
        const double r = std::sqrt(dx * dx + dy * dy);
        out.push_back({i, k, nl_.fn[q], nl_.ft[q], dx / r, dy / r, dx, dy});
    };
    for (std::int32_t i = 0; i < n; ++i)
        for (std::int32_t q = nl_.start[i]; q < nl_.start[i + 1]; ++q)
            add(i, static_cast<std::size_t>(q));
    const std::size_t rows = nl_.row_pairs(); // (pairs added for re-anchored disks)
    for (std::size_t e = 0; e < nl_.extra_i.size(); ++e)
        add(nl_.extra_i[e], rows + e);
    for (const auto& c : wall_contacts_) {
        const auto i = static_cast<std::int32_t>(c.key / (2 * n_wall_disks_));
        const int side = static_cast<int>((c.key / n_wall_disks_) % 2);
        const double r = 0.5 * (p_.system.diameter + p_.wall.disk_diameter);
        out.push_back({i, side == kTop ? -2 : -1, c.fn, c.ft, c.nx, c.ny, c.nx * r, c.ny * r});
    }
    return out;
}

// The two state layouts (dem/state_access.hpp): the sweep's arrays, the lazy engine's records.
template PairRecord Simulation::pair_contact(const ArraysAccess&, std::int32_t, std::int32_t,
                                             std::int32_t, double, double, double);
template PairRecord Simulation::pair_contact(const RecordsAccess&, std::int32_t, std::int32_t,
                                             std::int32_t, double, double, double);
template void Simulation::apply_pair_records(const ArraysAccess&, const std::vector<PairRecord>&,
                                             double[5]);
template void Simulation::apply_pair_records(const RecordsAccess&, const std::vector<PairRecord>&,
                                             double[5]);
template void Simulation::wall_forces(const ArraysAccess&);
template void Simulation::wall_forces(const RecordsAccess&);

} // namespace gs::dem
