// The sweep engine (docs/dem.md, "Engines"): every disk is integrated and searched for contacts
// at every step.  The reference path, against which the lazy engine is tested.
#include "dem/simulation.hpp"

#include "dem/ab2.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gs::dem {

namespace {

class SweepEngine final : public Engine {
  public:
    explicit SweepEngine(const DemParams& p) : Engine(p) {}

    void advance(std::int64_t steps) override {
        std::visit(
            [&](auto& b) {
                using B = std::decay_t<decltype(b)>;
                for (std::int64_t k = 0; k < steps; ++k) {
                    // (the box at constant pressure: its height follows P_yy before the step)
                    if constexpr (B::sheared)
                        if (barostat_) rescale_height(b);
                    bool exceeded = gravity_ ? integrate<true>(b) : integrate<false>(b);
                    ++step_;
                    // (decomposed: the ghosts take their owners' new state; any rank's
                    // disk beyond its skin rebuilds every rank)
                    if (tr_) exceeded = dc_step_exchange(exceeded);
                    if (exceeded) rebuild(b);
                    compute_forces(b);
                }
            },
            boundary_);
    }

    void reset_history() override {
        if (tr_)
            throw std::logic_error("dem: reset_history() on a decomposed engine (restart it from "
                                   "a checkpoint instead)");
        std::visit(
            [&](auto& b) {
                reset_common();
                rebuild(b);
                first_step_ = true;
                restart(b, arrays());
                finish_reset();
            },
            boundary_);
    }

  private:
    // Lees-Edwards at constant pressure (docs/rheology.md): after each step the height is
    // scaled by s = 1 + pressure_rate dt (P_yy / pressure - 1) (|s - 1| <= 1e-5), every y with it
    // and u_x by shear_rate (s - 1) y so that the velocity about the shear profile is kept.
    // P_yy is the last force pass's.  The list stays valid while every disk is within skin/2
    // less half the images' own shift since the rebuild (|L_y - L_y,build| in y and the drift of
    // the offset, shear_rate int (L_y - L_y,build) dt, in x): baro_margin_.
    static constexpr double kMaxRescale = 1e-5; // |s - 1| per step
    bool barostat_ =
        p_.system.pressure_controlled() && p_.system.boundary == BoundaryKind::lees_edwards;
    void rescale_height(LeesEdwardsBoundary& b) {
        const double area = box_.lx * box_.ly;
        const double p_yy = (kinetic_yy_ + virial_yy_) / area;
        double g = p_.system.pressure_rate * p_.dt * (p_yy / p_.system.pressure - 1.0);
        g = std::clamp(g, -kMaxRescale, kMaxRescale);
        const double s = 1.0 + g;
        // The work of the remap: the change of the normal springs' energy of the touching pairs
        // (their separation (dx, dy) becomes (dx, s dy), across the boundary too: the images
        // scale with the box), exactly; the tangential springs keep their stretch.
        const double d = p_.system.diameter;
        // (decomposed: the owned disks' rows, folded across the ranks in global order)
        auto fold_du = [&](std::int32_t i0, std::int32_t i1, double du) {
            for (std::int32_t i = i0; i < i1; ++i)
                for (std::int32_t q = nl_.start[i]; q < nl_.start[i + 1]; ++q) {
                    if (!nl_.touching[q]) continue;
                    const std::int32_t k = nl_.j[q];
                    double dx = s_.x[i] - s_.x[k], dy = s_.y[i] - s_.y[k];
                    b.min_image(dx, dy);
                    const double c = poly_ ? std::sqrt(contact_distance2(i, k)) : d;
                    const double before = std::max(0.0, c - std::sqrt(dx * dx + dy * dy));
                    const double after = std::max(0.0, c - std::sqrt(dx * dx + s * s * dy * dy));
                    du += normal_spring_energy(p_.contact, after) -
                          normal_spring_energy(p_.contact, before);
                }
            return du;
        };
        double du = 0;
        if (tr_) {
            std::vector<double> run(1, 0.0);
            tr_->chain(
                run, [&](std::vector<double>& r) { r[0] = fold_du(owned_lo(), owned_hi(), r[0]); });
            du = run[0];
        } else {
            du = fold_du(0, static_cast<std::int32_t>(s_.size()), 0.0);
        }
        en_.barostat_work += du;
        // (the images' shift since the rebuild: the offset advances at shear_rate L_y now)
        offset_drift_ += std::fabs(b.shear_rate * (s * box_.ly - ly_build_) * p_.dt);
        const auto n = s_.size();
        for (std::size_t i = 0; i < n; ++i) {
            const double y0 = s_.y[i];
            s_.y[i] = s * y0;
            const double du = b.shear_rate * (s_.y[i] - y0);
            s_.vx[i] += du;
            s_.vx_prev[i] += du;
        }
        box_.ly *= s;
        b.set_height(box_.ly);
        baro_margin_ = 0.5 * (std::fabs(box_.ly - ly_build_) + offset_drift_);
    }
    double ly_build_ = p_.system.box_ly, offset_drift_ = 0, baro_margin_ = 0;
    // Gravity: every disk takes the full AB2 step (its acceleration is never zero), and the
    // force pass starts from a = g.
    template <bool Gravity, class B>
    bool integrate(B& b);
    template <class B>
    void pair_forces(const B& b) {
        if (tr_)
            poly_ ? pair_forces_sized<B, true, true>(b) : pair_forces_sized<B, false, true>(b);
        else
            poly_ ? pair_forces_sized<B, true, false>(b) : pair_forces_sized<B, false, false>(b);
    }
    // Poly: unequal disks (docs/polydisperse.md); else the monodisperse loop as it was.
    // Decomposed: the rows of the ghosts skipped but for their owned partners (one process:
    // the loop as it was).
    template <class B, bool Poly, bool Decomposed>
    void pair_forces_sized(const B& b);
    template <class B>
    void rebuild(B& b);
    template <class B>
    void compute_forces(B& b) {
        begin_force_pass();
        pair_forces(b);
        if (tr_) { // (decomposed: the sums folded across the ranks in global order)
            double sums[8] = {0, 0, 0, 0, 0, 0, 0, 0};
            // The sums over the disks, as below: Lees-Edwards sum c_x c_y [0] and at constant
            // pressure sum m_i v_y^2 [1]; with gravity sum (m_i / m) v_i [1, 2].
            const std::int32_t lo = owned_lo(), hi = owned_hi();
            auto disks = [&](double* r) {
                if constexpr (B::sheared) {
                    r[0] = kinetic_shear_sum(b, arrays(), hi, nullptr, lo, r[0]);
                    if (barostat_) {
                        double k = r[1];
                        for (std::int32_t i = lo; i < hi; ++i)
                            k += (poly_ ? mass_w_[i] : 1.0) * s_.vy[i] * s_.vy[i];
                        r[1] = k;
                    }
                }
                if (gravity_) {
                    double m0 = r[1], m1 = r[2];
                    for (std::int32_t i = lo; i < hi; ++i) {
                        const double w = poly_ ? mass_w_[i] : 1.0;
                        m0 += w * s_.vx[i];
                        m1 += w * s_.vy[i];
                    }
                    r[1] = m0;
                    r[2] = m1;
                }
            };
            double disk[3] = {0, 0, 0};
            double wall[kDcWallSums];
            if constexpr (B::kind == BoundaryKind::walls) {
                dc_fold_sums(
                    sums, disks, [&](double* r) { dc_wall_pass(b, arrays(), r); }, disk, wall);
                add_pair_sums(sums);
                dc_apply_wall(b, wall);
            } else {
                dc_fold_sums(sums, disks, {}, disk, nullptr);
                add_pair_sums(sums);
            }
            if constexpr (B::sheared)
                if (barostat_) kinetic_yy_ = p_.system.mass * disk[1];
            const double momentum[2] = {disk[1], disk[2]};
            end_force_pass(b, disk[0], gravity_ ? momentum : nullptr);
            return;
        }
        boundary_forces(b, arrays(), [](std::int32_t) { return true; });
        double kinetic_shear = 0;
        if constexpr (B::sheared) {
            kinetic_shear = kinetic_shear_sum(b, arrays(), static_cast<std::int32_t>(s_.size()));
            if (barostat_) { // sum m_i v_y^2, for P_yy
                double k = 0;
                for (std::size_t i = 0; i < s_.size(); ++i)
                    k += (poly_ ? mass_w_[i] : 1.0) * s_.vy[i] * s_.vy[i];
                kinetic_yy_ = p_.system.mass * k;
            }
        }
        if (gravity_) { // sum (m_i / m) v_i, in disk order
            double momentum[2] = {0, 0};
            const std::size_t n = s_.size();
            for (std::size_t i = 0; i < n; ++i) {
                const double w = poly_ ? mass_w_[i] : 1.0;
                momentum[0] += w * s_.vx[i];
                momentum[1] += w * s_.vy[i];
            }
            end_force_pass(b, kinetic_shear, momentum);
            return;
        }
        end_force_pass(b, kinetic_shear);
    }
    template <class B, class Access>
    void restart(B& b, const Access& v) {
        const auto n = static_cast<std::int32_t>(s_.size());
        for (std::int32_t i = 0; i < n; ++i) {
            v.ax(i) = gx_;
            v.ay(i) = gy_;
            v.alpha(i) = 0.0;
        }
        compute_forces(b);
        save_ab2_history(v);
    }
    void permute_engine(const std::vector<std::int32_t>& perm) override {
        for (auto* v : {&s_.x, &s_.y, &s_.vx, &s_.vy, &s_.omega, &s_.vx_prev, &s_.vy_prev,
                        &s_.ax_prev, &s_.ay_prev, &s_.alpha_prev, &s_.ax, &s_.ay, &s_.alpha})
            permute_into(*v, perm, sort_done_);
        permute_into(last_forced_step_, perm, sort_done_);
    }
    void save_engine(core::ByteWriter& w) const override {
        if (barostat_) { // (the box at constant pressure: the images' shift since the rebuild)
            w.pod(ly_build_);
            w.pod(offset_drift_);
            w.pod(baro_margin_);
        }
    }
    void load_engine(core::ByteReader& r) override {
        if (barostat_) {
            r.pod(ly_build_);
            r.pod(offset_drift_);
            r.pod(baro_margin_);
        }
    }
};

template <bool Gravity, class B>
bool SweepEngine::integrate(B& b) {
    const double dt = p_.dt;
    const Ab2 ab2(dt);
    // (decomposed: the owned disks; the ghosts take their owners' state afterwards)
    const std::int32_t i0 = owned_lo(), i1 = owned_hi();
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
    // = 0 and v_{n-1} = v_n exactly, so the AB2 update reduces to its free increment with
    // every history array unchanged: the branch below is bit-identical to the full update
    // and touches a third of the memory.
    const std::int64_t quiet_before = step_ - 2;
    // The Verlet test at step n + 1 (under shear about the sheared build positions).
    double half_skin = half_skin_now(b, step_ + 1);
    if constexpr (B::sheared) half_skin -= baro_margin_; // (0 but at constant pressure)
    const double half_skin2 = B::sheared ? half_skin * half_skin : half_skin2_;
    double shear_shift = 0; // shear_rate (n + 1 - n_build) dt: x drift per unit y_build
    if constexpr (B::sheared)
        shear_shift = b.shear_rate * static_cast<double>(step_ + 1 - build_step_) * dt;
    bool exceeded = B::sheared && half_skin <= 0;
    const double gx = gx_, gy = gy_;
#pragma omp parallel for schedule(static) reduction(|| : exceeded) num_threads(threads_used_)
    for (std::int32_t i = i0; i < i1; ++i) {
        if (!Gravity && forced[i] < quiet_before) {
            x[i] += ab2.free_increment(vx[i]);
            y[i] += ab2.free_increment(vy[i]);
        } else {
            ab2.step(x[i], vx[i], vxp[i]);
            ab2.step(y[i], vy[i], vyp[i]);
            ab2.step(vx[i], ax[i], axp[i]);
            ab2.step(vy[i], ay[i], ayp[i]);
            ab2.step(om[i], al[i], alp[i]);
            // The force pass accumulates into arrays zeroed (or holding g).
            if constexpr (Gravity) {
                ax[i] = gx;
                ay[i] = gy;
                al[i] = 0.0;
            } else {
                ax[i] = ay[i] = al[i] = 0.0;
            }
        }
        double dx = x[i] - xb[i];
        if constexpr (B::sheared) dx -= shear_shift * yb[i];
        const double dy = y[i] - yb[i];
        exceeded = exceeded || dx * dx + dy * dy > half_skin2;
    }
    b.advance(dt);
    if constexpr (B::kind == BoundaryKind::walls)
        if (b.lid_moves() && b.lid_drift() > half_skin) exceeded = true; // (the lid moved)
    return exceeded;
}

template <class B, bool Poly, bool Decomposed>
void SweepEngine::pair_forces_sized(const B& b) {
    const double d = p_.system.diameter, d2 = d * d;
    const auto n = static_cast<std::int32_t>(s_.size());
    const double* __restrict x = s_.x.data();
    const double* __restrict y = s_.y.data();
    const std::int32_t* __restrict start = nl_.start.data();
    const std::int32_t* __restrict nj = nl_.j.data();
    std::uint8_t* __restrict touching = nl_.touching.data();
    double* __restrict stretch = nl_.stretch.data();
    const int nthreads = threads_used_;
    if (static_cast<int>(thread_buffers_.size()) < nthreads)
        thread_buffers_.resize(static_cast<std::size_t>(nthreads));
    const ArraysAccess v = arrays();
    // (Decomposed: the pairs of an owned disk; a ghost's row only for its owned partners,
    // the rows of the ghosts after the owned range not at all.)
    const std::int32_t lo = owned_lo(), hi = owned_hi();

    // Phase 1 (parallel over i, contiguous blocks): distance checks and the contact law.
    // Everything written here belongs to one pair; the forces go to per-thread records.
#pragma omp parallel num_threads(nthreads)
    {
        const int t = nthreads > 1 ? omp_get_thread_num() : 0;
        auto& rec = thread_buffers_[static_cast<std::size_t>(t)].records;
        rec.clear();
#pragma omp for schedule(static)
        for (std::int32_t i = 0; i < n; ++i) {
            bool ghost_row = false;
            if constexpr (Decomposed) {
                if (i >= hi) continue;
                ghost_row = i < lo;
            }
            const double xi = x[i], yi = y[i];
            for (std::int32_t q = start[i]; q < start[i + 1]; ++q) {
                const std::int32_t k = nj[q];
                if constexpr (Decomposed)
                    if (ghost_row && (k < lo || k >= hi)) continue;
                // Minimum image by branch (the same value as adding the stored image shift,
                // without reading it: the distance loop is memory-bound).
                double dx = xi - x[k];
                double dy = yi - y[k];
                const int image = b.min_image(dx, dy);
                const double r2 = dx * dx + dy * dy;
                if (r2 >= (Poly ? contact_distance2(i, k) : d2)) {
                    if (touching[q]) {
                        touching[q] = 0;
                        stretch[q] = 0;
                    }
                    continue;
                }
                if constexpr (Poly)
                    rec.push_back(pair_contact_poly(b, v, i, k, q, dx, dy, r2, image));
                else
                    rec.push_back(pair_contact(b, v, i, k, q, dx, dy, r2, image));
            }
        }
    }
    // Phase 2 (serial, few contacts): apply the forces in pair order.  The threads' blocks
    // are contiguous and ordered, so this order, and with it every sum, is the serial one:
    // results do not depend on the thread count.
    if (tr_) { // (decomposed: the sums are folded across the ranks by compute_forces)
        for (int t = 0; t < nthreads; ++t)
            apply_pair_forces(v, thread_buffers_[static_cast<std::size_t>(t)].records);
        return;
    }
    double sums[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (int t = 0; t < nthreads; ++t)
        apply_pair_records(v, thread_buffers_[static_cast<std::size_t>(t)].records, sums);
    add_pair_sums(sums);
}

template <class B>
void SweepEngine::rebuild(B& b) {
    const std::size_t n = s_.size();
    const ArraysAccess v = arrays();
    // The lid at constant pressure: the sort and the list bin the extent that holds both rows.
    if constexpr (B::kind == BoundaryKind::walls)
        if (b.lid_moves()) box_.ly = b.list_height();
    for (std::size_t i = 0; i < n; ++i) {
        const auto ii = static_cast<std::int32_t>(i);
        if constexpr (B::sheared) {
            if (tr_ && ii >= dc_.lo && ii < dc_.hi && b.image_of(s_.y[i]) != 0)
                ++dc_.counts.seam_wraps; // (decomposed: the evidence the seam was crossed)
            wrap_sheared(b, v, ii);
        }
        s_.x[i] = wrap(s_.x[i], box_.lx);
        if constexpr (B::periodic_y && !B::sheared) s_.y[i] = b.wrap_y(s_.y[i]);
    }
    // Sorted at the first build too: random insertion leaves neighbours far apart in memory.
    // (Decomposed: the sort is global, the disks migrate to the ranks of their rows; the ghosts
    // are chosen again at every rebuild.)
    const bool sort_due = p_.system.n_particles >= p_.neighbor.sort_min_particles &&
                          rebuilds_ % p_.neighbor.sort_interval == 0;
    if (tr_)
        dc_relocal(sort_due);
    else if (sort_due)
        spatial_sort();
    x_build_ = s_.x;
    y_build_ = s_.y;
    nl_.build(s_.x, s_.y, list_box(), cutoff_);
    if (tr_) { // (the touching pairs across the ranks' boundaries, for the counts)
        for (std::int32_t i = 0; i < static_cast<std::int32_t>(s_.size()); ++i)
            for (std::int32_t q = nl_.start[i]; q < nl_.start[i + 1]; ++q) {
                const std::int32_t k = nl_.j[q];
                const bool oi = i >= dc_.lo && i < dc_.hi, ok = k >= dc_.lo && k < dc_.hi;
                if (nl_.touching[q] && oi != ok) ++dc_.counts.cross_touching;
            }
    }
    if constexpr (B::kind == BoundaryKind::walls) {
        b.near.clear();
        const double reach = b.reach + p_.neighbor.skin;
        // (decomposed: the owned disks; the ghosts' wall forces are their owners')
        const auto i0 = static_cast<std::size_t>(owned_lo());
        const auto i1 = static_cast<std::size_t>(owned_hi());
        if (b.lid_moves()) {
            const double y0 = b.rows[0].y_line, y1 = b.rows[1].y_line;
            for (std::size_t i = i0; i < i1; ++i)
                if (s_.y[i] - y0 < reach || y1 - s_.y[i] < reach)
                    b.near.push_back(static_cast<std::int32_t>(i));
            b.rows[1].y_build = y1;
        } else {
            for (std::size_t i = i0; i < i1; ++i)
                if (std::fabs(s_.y[i]) > 0.5 * box_.ly - reach)
                    b.near.push_back(static_cast<std::int32_t>(i));
        }
    }
    build_step_ = step_;
    ++rebuilds_;
    ly_build_ = box_.ly; // (the box at constant pressure: the images' shift restarts)
    offset_drift_ = baro_margin_ = 0;
}

} // namespace

std::unique_ptr<Engine> make_sweep_engine(const DemParams& params) {
    return std::make_unique<SweepEngine>(params);
}

} // namespace gs::dem
