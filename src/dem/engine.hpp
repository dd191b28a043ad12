#pragma once
// What both DEM engines share (docs/dem.md, "Engines"): the state of the disks, the neighbour
// list with the pair histories, the boundary (dem/boundary.hpp), the energy bookkeeping, and
// the physics of one force pass that does not depend on how the disks are stored: the pair
// contact (through the one contact evaluator), the application of pair forces in pair order,
// the walls.  The two engines derive from it:
//  - SweepEngine (sweep_engine.cpp): every disk integrated every step (the reference path);
//  - LazyEngine (lazy_engine.cpp): disks in free flight advanced analytically, only those
//    near a contact integrated.
// Both are templates on the boundary type inside (one std::visit per advance()).
// No I/O: the facade dem::Simulation (simulation.hpp) is what callers use.
#include "core/bytes.hpp"
#include "core/huge_pages.hpp"
#include "dem/boundary.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/params.hpp"
#include "dem/particles.hpp"
#include "dem/polydisperse.hpp"
#include "dem/state_access.hpp"
#include "dem/transport.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace gs::dem {

// Energy bookkeeping (docs/dem.md): powers integrated with the trapezoidal rule (second
// order, like AB2).  The balance E_kin + E_spring - E(0) = W - D holds up to the integration
// error, W the work of the walls or of the sliding boundary.
struct Energetics {
    double wall_work[2] = {0, 0};     // work done on the gas by the bottom [0] and top [1] walls
    double dissipated_normal = 0;     // normal damping, integral of m eta_n v_n^2
    double dissipated_tangential = 0; // tangential damping of sticking contacts, m eta_t c_t^2
    // Coulomb sliding and the tangential spring energy lost when a contact opens: the rest of
    // the tangential work, -W_t - E_spring,t - dissipated_tangential.
    double dissipated_sliding = 0;
    double tangential_work = 0; // W_t: integral of sum F_t c_t over contacts
    // Lees-Edwards (docs/dem.md, "Energy under Lees-Edwards"): the work of the sliding
    // boundary on the motion about the shear profile, the integral of -shear_rate A P_xy
    // (P_xy the whole-box stress, kinetic sum m c_x c_y / A plus contacts sum F_x d_y / A).
    double boundary_work = 0;
    // Lees-Edwards at constant pressure: the work of the box's height changes, the change of the
    // normal springs' energy at each affine remap of y (the velocities about the shear profile
    // are kept, so the kinetic energy is untouched).
    double barostat_work = 0;
    double dissipated() const {
        return dissipated_normal + dissipated_tangential + dissipated_sliding;
    }
};

struct KineticEnergy {
    double translational = 0, rotational = 0;
    double total() const { return translational + rotational; }
};

// One contact for statistics and stresses: forces on i along n and t, n from j to i.
struct ContactRecord {
    std::int32_t i, j; // j < 0: wall disk (-1 bottom, -2 top)
    double fn, ft, nx, ny;
    double branch_x, branch_y; // x_i - x_j (minimum image; for a wall disk, from the disk centre)
};

// One evaluated pair contact, as handed from the parallel contact pass to the serial
// force accumulation.
struct PairRecord {
    std::int32_t i, k;
    std::int32_t q;     // slot of the pair in the half neighbour list
    std::int32_t fresh; // 1: the pair started touching at this step (a collision)
    double fx, fy, torque;
    double torque_k; // on k (unequal disks; equal disks: torque)
    double power_normal, power_tangential, tangential_work_rate;
    double spring_normal, spring_tangential;
    double overlap;
    double boundary_power; // Lees-Edwards: -shear_rate F_x d_y (else 0)
    double virial_yy;      // F_y d_y (the contact part of A P_yy)
};

// v in the order perm[new] = old, in place, cycle by cycle: no copy of the array (a sort's
// memory is one byte per disk, `done`, reused for every array; docs/mpi.md "Memory per disk").
// The same values as a gather into a copy, moved rather than computed: no bit changes.
template <class T>
void permute_into(std::vector<T>& v, const std::vector<std::int32_t>& perm,
                  std::vector<std::uint8_t>& done) {
    const std::size_t n = perm.size();
    done.assign(n, 0);
    for (std::size_t start = 0; start < n; ++start) {
        if (done[start]) continue;
        T first = std::move(v[start]);
        std::size_t k = start;
        for (;;) {
            done[k] = 1;
            const auto from = static_cast<std::size_t>(perm[k]);
            if (from == start) {
                v[k] = std::move(first);
                break;
            }
            v[k] = std::move(v[from]);
            k = from;
        }
    }
}

// Why a system with these parameters cannot run on several ranks yet (empty: it can), naming
// the key (docs/mpi.md, "Status").
std::string decomposition_problem(const DemParams& p);

class Engine {
  public:
    virtual ~Engine() = default;
    Engine(const Engine&) = delete;
    Engine& operator=(const Engine&) = delete;

    // Random initial state (seeded), or a given one (history arrays reset).
    void place_random();
    void set_state(const Particles& initial);

    virtual void advance(std::int64_t steps) = 0;
    // Recomputes forces for the current state without advancing (AB2 start).
    virtual void reset_history() = 0;
    // The lazy engine brings the positions of the disks in free flight up to date in s_.
    virtual void sync_positions() const {}
    // s_ is handed out for changes from outside (tests): the lazy engine reads it again.
    virtual void arrays_changed() {}
    virtual std::int64_t active_count() const { return static_cast<std::int64_t>(s_.size()); }
    virtual std::int64_t integrated_particle_steps() const {
        return step_ * static_cast<std::int64_t>(s_.size());
    }
    virtual std::int64_t reanchors() const { return 0; }
    virtual std::int64_t reanchored_since_rebuild() const { return 0; }

    void save(core::ByteWriter& w) const;
    void load(core::ByteReader& r); // throws std::invalid_argument on a corrupt payload

    const DemParams& params() const { return p_; }
    const Box& box() const { return box_; }
    const Particles& particles() const {
        sync_positions();
        return s_;
    }
    Particles& mutable_particles() {
        sync_positions();
        arrays_changed();
        return s_;
    }
    const std::vector<std::int64_t>& ids() const { return id_; }
    // Polydisperse disks: the diameter of the disk in each slot (empty when monodisperse).
    const std::vector<double>& diameters() const { return diam_; }
    // m_i / m of the disk in slot i (1 when monodisperse).
    double mass_factor_of(std::int32_t i) const { return poly_ ? mass_w_[i] : 1.0; }
    const BoundaryState& boundary() const { return boundary_; }
    const NeighborList& neighbor_list() const { return nl_; }
    std::int64_t step_count() const { return step_; }
    double time() const { return static_cast<double>(step_) * p_.dt; }
    std::int64_t rebuilds() const { return rebuilds_; }
    int threads_used() const { return threads_used_; }
    std::int64_t collisions() const { return collisions_; }
    Energetics energetics() const;
    KineticEnergy kinetic_energy() const;
    double spring_energy() const { return spring_normal_ + spring_tangential_; }
    // The work of gravity on the disks since t = 0, integral of sum m_i g . v_i (0 without).
    double gravity_work() const { return gravity_work_; }
    std::vector<ContactRecord> contacts() const;
    WallSums take_wall_sums();
    double max_overlap() const { return max_overlap_; }
    std::int32_t max_overlap_particle() const { return max_overlap_particle_; }
    void clear_max_overlap() {
        max_overlap_ = 0;
        max_overlap_particle_ = -1;
    }
    std::string health_problem(double max_overlap) const;

    // ---- domain decomposition over ranks (docs/mpi.md) ----
    // Collective: every rank holds the same whole state (constructed or restored alike);
    // afterwards each keeps the disks it owns (a contiguous range of the global slot order)
    // and, as ghosts, the disks of the other ranks within reach of them, and advance() runs
    // the one system across the ranks with the bits of one process.  Throws
    // std::invalid_argument naming the key for what is not decomposed yet.
    void distribute(Transport& t);
    bool decomposed() const { return tr_ != nullptr; }
    bool decomposition_root() const { return !tr_ || tr_->rank() == 0; }
    // Collective: the whole state on rank 0 as one process holds it (`full`, a fresh engine
    // of the same parameters; nullptr on the other ranks).
    void gather_into(Engine* full) const;
    // What the decomposition did so far (this rank; the test's evidence that disks and
    // contacts crossed between ranks).
    struct DecompositionCounts {
        std::int64_t owned = 0, ghosts = 0;
        std::int64_t migrated_in = 0;       // disks received from another rank at a sort
        std::int64_t cross_touching = 0;    // touching pairs of an owned disk and a ghost, summed
        std::int64_t seam_wraps = 0;        // owned disks wrapped across the y boundary
        std::int64_t halo_doubles_sent = 0; // the per-step halo's volume
        std::int64_t steps = 0;
    };
    DecompositionCounts decomposition_counts() const { return dc_.counts; }

  protected:
    explicit Engine(const DemParams& params);

    // ---- physics shared by the engines ----
    // The contact of the listed pair q = (i, k), i < k, separation (dx, dy) = x_i - x_k with
    // r2 = |dx|^2 < sigma^2 through the image `image` of k: the contact law on it, its
    // history advanced.  Templates on the state layout (dem/state_access.hpp).
    template <class B, class Access>
    PairRecord pair_contact(const B& b, const Access& v, std::int32_t i, std::int32_t k,
                            std::int32_t q, double dx, double dy, double r2, int image);
    // ... of unequal disks (docs/polydisperse.md): the contact distance (d_i + d_k)/2, the
    // lever arms of each, the damping of the pair's reduced mass.
    template <class B, class Access>
    PairRecord pair_contact_poly(const B& b, const Access& v, std::int32_t i, std::int32_t k,
                                 std::int32_t q, double dx, double dy, double r2, int image);
    // Both laws' end: the pair's history kept and its record for apply_pair_records.
    template <class B>
    PairRecord pair_record(const B& b, std::int32_t i, std::int32_t k, std::int32_t q,
                           const ContactForces& f, const ContactHistory& h, double overlap,
                           double dy, double torque_k, bool fresh);
    // The contact distance squared of the pair (i, k) (polydisperse systems).
    double contact_distance2(std::int32_t i, std::int32_t k) const {
        const double c = 0.5 * (diam_[i] + diam_[k]);
        return c * c;
    }
    // The per-slot sizes from the drawn diameters and the identities (after a reorder or a
    // restore).
    void assign_sizes();
    // Applies the records' forces and sums their powers and energies, in the given order.
    template <class Access>
    void apply_pair_records(const Access& v, const std::vector<PairRecord>& records,
                            double sums[8]);
    // The records' powers and energies added to sums, and the largest overlap, in order.
    void sum_pair_records(const std::vector<PairRecord>& records, double sums[8]);
    // ... of the records keep(pr) says, the particle of the largest overlap as particle_of(i)
    // (the decomposition: its owned pairs, the global slot).
    template <class Keep, class ParticleOf>
    static void fold_pair_records(const std::vector<PairRecord>& records, double sums[8],
                                  double& max_overlap, std::int32_t& max_particle, Keep&& keep,
                                  ParticleOf&& particle_of);
    // The records' forces, torques and forced steps (no sums), in order.
    template <class Access>
    void apply_pair_forces(const Access& v, const std::vector<PairRecord>& records);
    // Adds the sums of apply_pair_records to this step's powers and spring energies.
    void add_pair_sums(const double sums[8]);
    // The wall pass (walls only) and the bookkeeping at the end of a force pass.
    template <class B, class Access, class Take>
    void boundary_forces(B& b, const Access& v, Take&& take);
    void begin_force_pass();
    // kinetic_shear: Lees-Edwards, sum m c_x c_y over the disks at this step (c the velocity
    // about the shear profile): its part of the work of the sliding boundary.
    // momentum: with gravity, sum (m_i / m) v_i over the disks at this step (its power).
    template <class B>
    void end_force_pass(B& b, double kinetic_shear = 0, const double* momentum = nullptr);
    // sum c_x c_y (c = u - shear_rate y e_x) over the disks `list` (all: nullptr), in order.
    // (first, start: the decomposition's owned range [first, count) and the running sum.)
    template <class Access>
    double kinetic_shear_sum(const LeesEdwardsBoundary& b, const Access& v, std::int32_t count,
                             const std::int32_t* list = nullptr, std::int32_t first = 0,
                             double start = 0.0) const {
        double sum = start;
        if (poly_) { // (m_i / m c_x c_y)
            for (std::int32_t a = first; a < count; ++a) {
                const std::int32_t i = list ? list[a] : a;
                sum += mass_w_[i] * ((v.vx(i) - b.shear_rate * v.y(i)) * v.vy(i));
            }
            return sum;
        }
        for (std::int32_t a = first; a < count; ++a) {
            const std::int32_t i = list ? list[a] : a;
            sum += (v.vx(i) - b.shear_rate * v.y(i)) * v.vy(i);
        }
        return sum;
    }
    // Lees-Edwards: particle i (layout v) replaced by its image inside the box, if it left
    // it (y, x, u_x and the AB2 history of u_x).
    template <class Access>
    void wrap_sheared(const LeesEdwardsBoundary& b, const Access& v, std::int32_t i);
    // The allowed distance of a disk from its build position now: skin/2, less the shear of
    // the build positions since the rebuild (docs/dem.md, "Verlet list under shear").
    template <class B>
    double half_skin_now(const B& b, std::int64_t step) const;
    // reset_history(): the parts both engines share, before the rebuild (the list, the wall
    // contacts and the forced steps cleared) and after the first force pass (the AB2 history
    // of the disks and the walls started from the current rates).
    void reset_common();
    template <class Access>
    void save_ab2_history(const Access& v) {
        const auto n = static_cast<std::int32_t>(s_.size());
        for (std::int32_t i = 0; i < n; ++i) {
            v.vx_prev(i) = v.vx(i);
            v.vy_prev(i) = v.vy(i);
            v.ax_prev(i) = v.ax(i);
            v.ay_prev(i) = v.ay(i);
            v.alpha_prev(i) = v.alpha(i);
        }
    }
    void finish_reset();
    // Reordering of the disks by cell (large systems), the pair histories carried along.
    void spatial_sort();
    // The engine's own arrays in the new order perm[new] = old (lazy: records, free states).
    virtual void permute_engine(const std::vector<std::int32_t>& perm) = 0;
    // Checkpoints: the engine's own state after the shared one (the lazy engine first puts
    // its records' build positions and forced steps into the shared arrays).
    virtual void before_save() const {}
    virtual void save_engine(core::ByteWriter& w) const = 0;
    virtual void load_engine(core::ByteReader& r) = 0;
    Box list_box() const; // the box as the neighbour list is built in now (offset)

    ArraysAccess arrays() { return {&s_, last_forced_step_.data()}; }

    DemParams p_;
    Box box_;
    BoundaryState boundary_;
    mutable Particles s_; // mutable: sync_positions() fills in free-flight positions
    NeighborList nl_;
    // (mutable: save() fills them from the lazy engine's records)
    mutable std::vector<double> x_build_, y_build_;
    mutable std::vector<std::int64_t> last_forced_step_; // last step with a force on a particle
    std::vector<std::int64_t> id_;                       // identity of the particle in each slot
    // Polydisperse disks (docs/polydisperse.md), per slot, empty when monodisperse: diameter,
    // m_i / m, 1 / m_i, 1 / I_i.  The monodisperse paths never read them (their bits are
    // those of the code before polydispersity).
    bool poly_ = false;
    std::vector<double> diam_, mass_w_, inv_mass_, inv_inertia_;
    // Gravity (docs/gravity.md): the acceleration, its work and power (trapezoidal rule).
    bool gravity_ = false;
    double gx_ = 0.0, gy_ = 0.0;
    double gravity_work_ = 0, gravity_power_prev_ = 0;
    // What each thread of a parallel pass produces, reused every step; a cache line or more
    // apart (vectors side by side would bounce the line holding their ends between the cores
    // at every push_back).
    struct Wake {
        std::int32_t i, j;    // the pair predicted to touch; j < 0: re-anchor the free disk i
        std::uint32_t gi, gj; // their generations when predicted (stale when changed)
    };
    struct alignas(64) ThreadBuffers {
        std::vector<PairRecord> records;
        std::vector<std::int32_t> woken; // (lazy engine) free partners found touching
        // (lazy rebuild) disks near a wall row, active disks, skin/2 steps counted
        std::vector<std::int32_t> near_wall, active, trigger_count;
        std::vector<std::pair<Wake, std::int64_t>> predicted; // (lazy full list) touches
    };
    std::vector<ThreadBuffers> thread_buffers_;
    double cutoff_ = 0, half_skin2_ = 0;
    int threads_used_ = 1;
    std::int64_t step_ = 0, rebuilds_ = 0;
    std::int64_t build_step_ = 0; // step of the last rebuild (Lees-Edwards skin)
    std::int64_t collisions_ = 0; // pairs that started touching
    bool first_step_ = true;
    Energetics en_;
    // Powers at the previous and the current force pass: normal damping, tangential damping
    // (sticking), tangential work rate sum F_t c_t, sliding-boundary power.
    double power_prev_[4] = {0, 0, 0, 0}, power_now_[4] = {0, 0, 0, 0};
    double power_wall_prev_[2] = {0, 0};
    double wall_power_now_[2] = {0, 0};                // power of each wall on the gas at this step
    double spring_normal_ = 0, spring_tangential_ = 0; // stored contact energy at this step
    double virial_yy_ = 0;  // sum F_y d_y over the pair contacts at this step
    double kinetic_yy_ = 0; // Lees-Edwards at constant pressure: sum m_i v_y^2 at this step
    double max_overlap_ = 0;
    std::int32_t max_overlap_particle_ = -1;
    std::vector<std::uint8_t> sort_done_; // spatial_sort's in-place permutation (a byte a disk)

    // ---- the domain decomposition (decomposed.cpp, docs/mpi.md) ----
    // The local arrays hold the owned disks [lo, hi) and the ghosts, all in ascending global
    // slot g: the ghosts of each other rank form one block, blocks in rank order.
    Transport* tr_ = nullptr;
    struct LocalSet {
        std::vector<std::int64_t> g;                 // global slot of each local slot
        std::int32_t lo = 0, hi = 0;                 // the owned range
        std::vector<std::vector<std::int32_t>> send; // per rank: owned slots it holds as ghosts
        std::vector<std::int32_t> recv_first, recv_count; // per rank: its block of ghosts
        std::vector<std::vector<double>> send_buf, recv_buf;
        // At a sort: the touching pairs received with the migrated disks, by old slot.
        struct Pair {
            std::int64_t a, b;
            double stretch, ct_prev, fn, ft;
        };
        std::vector<Pair> pending;
        std::vector<std::int64_t> g_old; // (at a sort: each owned disk's slot before it)
        DecompositionCounts counts;
    } dc_;
    std::int32_t owned_lo() const { return tr_ ? dc_.lo : 0; }
    std::int32_t owned_hi() const { return tr_ ? dc_.hi : static_cast<std::int32_t>(s_.size()); }
    // After the integration: the ghosts brought to the owners' new state; whether any rank's
    // disk left its skin.
    bool dc_step_exchange(bool exceeded);
    // At a rebuild, after the wrap: the global sort (migration) when due, then the ghosts
    // chosen again and the histories carried to the new local slots.
    void dc_relocal(bool sort_due);
    void dc_migrate();
    void dc_select_halo(bool after_sort);
    // The force pass's order-sensitive sums folded across the ranks in global order:
    // the pair sums, the largest overlap, the sums over the disks.
    // The walls: their pass over this rank's disks near a row, from the running values
    // (wall(r): kDcWallSums doubles, dc_wall_pass), the totals into wall_out.
    // disks(r): the sums over the owned disks (3 running values, into disk_out).
    void dc_fold_sums(double sums[8], const std::function<void(double*)>& disks,
                      const std::function<void(double*)>& wall, double* disk_out, double* wall_out);
    // The running values of the walls' pass: the contact sums (5), each row's power (2), the
    // rows' forces (4), the pass sums of each row (6), the largest overlap and its disk (2).
    static constexpr int kDcWallSums = 19;
    template <class Access>
    void dc_wall_pass(WallsBoundary& b, const Access& v, double* r);
    void dc_apply_wall(WallsBoundary& b, const double* r);
    // The rows' forces and pass sums from the running values r.
    static void set_wall_running(WallsBoundary& b, const double* r) {
        for (int s = 0; s < 2; ++s) {
            b.rows[s].force_x = r[7 + 2 * s];
            b.rows[s].force_y = r[8 + 2 * s];
            b.pass_damping_normal[s] = r[11 + s];
            b.pass_damping_tangential[s] = r[13 + s];
            b.pass_tangential_work[s] = r[15 + s];
        }
    }
};

// ---- templates shared by the engines ----

template <class B, class Access>
PairRecord Engine::pair_contact(const B& b, const Access& v, std::int32_t i, std::int32_t k,
                                std::int32_t q, double dx, double dy, double r2, int image) {
    std::uint8_t& touching = nl_.touching[q];
    const bool fresh = !touching;
    touching = 1;
    ContactHistory h{nl_.stretch[q], nl_.ct_prev[q]};
    const double r = std::sqrt(r2);
    // Lever arm: centre to contact point (mid-overlap), sigma/2 - overlap/2 = r/2.  The paper
    // writes sigma/2; the difference is O(overlap) ~ 1e-3 and with r/2 the pair's angular
    // momentum is conserved exactly (docs/dem.md).
    const ContactGeometry g{dx, dy, r, p_.system.diameter - r, 0.5 * r};
    // The partner seen through its image moves with it (Lees-Edwards: + b U in x).
    double dvx = v.vx(i) - v.vx(k);
    if constexpr (B::sheared) dvx -= b.image_velocity(image);
    const ContactForces f = evaluate_contact(p_.contact, p_.dt, g, dvx, v.vy(i) - v.vy(k),
                                             v.omega(i) + v.omega(k), fresh, h);
    return pair_record(b, i, k, q, f, h, g.overlap, dy, f.torque, fresh);
}

template <class B, class Access>
PairRecord Engine::pair_contact_poly(const B& b, const Access& v, std::int32_t i, std::int32_t k,
                                     std::int32_t q, double dx, double dy, double r2, int image) {
    std::uint8_t& touching = nl_.touching[q];
    const bool fresh = !touching;
    touching = 1;
    ContactHistory h{nl_.stretch[q], nl_.ct_prev[q]};
    const double r = std::sqrt(r2);
    const double ri = 0.5 * diam_[i], rk = 0.5 * diam_[k];
    // Lever arms: each centre to the contact point (mid-overlap), R_i - overlap/2 and
    // R_k - overlap/2; they sum to r, so the torques balance the orbital torque of F_t.
    const double arm_i = 0.5 * (r + ri - rk), arm_k = r - arm_i;
    const ContactGeometry g{dx, dy, r, ri + rk - r, arm_i};
    ContactParams cp = p_.contact;
    cp.eta_n = contact_eta_n(cp, pair_mass_ratio(mass_w_[i], mass_w_[k]), 2.0);
    double dvx = v.vx(i) - v.vx(k);
    if constexpr (B::sheared) dvx -= b.image_velocity(image);
    const ContactForces f = evaluate_contact_spin(
        cp, p_.dt, g, dvx, v.vy(i) - v.vy(k), arm_i * v.omega(i) + arm_k * v.omega(k), fresh, h);
    return pair_record(b, i, k, q, f, h, g.overlap, dy, -arm_k * f.ft, fresh);
}

template <class B>
PairRecord Engine::pair_record(const B& b, std::int32_t i, std::int32_t k, std::int32_t q,
                               const ContactForces& f, const ContactHistory& h, double overlap,
                               double dy, double torque_k, bool fresh) {
    nl_.stretch[q] = h.stretch;
    nl_.ct_prev[q] = h.ct_prev;
    nl_.fn[q] = f.fn;
    nl_.ft[q] = f.ft;
    PairRecord pr;
    pr.i = i;
    pr.k = k;
    pr.q = q;
    pr.fx = f.fx;
    pr.fy = f.fy;
    pr.torque = f.torque;
    pr.torque_k = torque_k;
    pr.power_normal = f.power_normal;
    pr.power_tangential = f.power_tangential;
    pr.tangential_work_rate = f.tangential_work_rate;
    pr.spring_normal = f.spring_normal;
    pr.spring_tangential = f.spring_tangential;
    pr.overlap = overlap;
    // Its part of the work of the sliding boundary, -shear_rate F_x d_y (docs/dem.md), and of
    // A P_yy (the box at constant pressure).
    pr.boundary_power = 0.0;
    if constexpr (B::sheared) pr.boundary_power = -b.shear_rate * f.fx * dy;
    pr.virial_yy = f.fy * dy;
    pr.fresh = fresh;
    return pr;
}

template <class Access>
void Engine::apply_pair_forces(const Access& v, const std::vector<PairRecord>& records) {
    const double inv_m = 1.0 / p_.system.mass, inv_i = 1.0 / p_.system.inertia;
    const std::int64_t step = step_;
    if (poly_) {
        for (const PairRecord& pr : records) {
            const double mi = inv_mass_[pr.i], mk = inv_mass_[pr.k];
            v.ax(pr.i) += pr.fx * mi;
            v.ay(pr.i) += pr.fy * mi;
            v.ax(pr.k) -= pr.fx * mk;
            v.ay(pr.k) -= pr.fy * mk;
            v.alpha(pr.i) += pr.torque * inv_inertia_[pr.i];
            v.alpha(pr.k) += pr.torque_k * inv_inertia_[pr.k];
            v.forced(pr.i) = v.forced(pr.k) = step;
        }
        return;
    }
    for (const PairRecord& pr : records) {
        v.ax(pr.i) += pr.fx * inv_m;
        v.ay(pr.i) += pr.fy * inv_m;
        v.ax(pr.k) -= pr.fx * inv_m;
        v.ay(pr.k) -= pr.fy * inv_m;
        v.alpha(pr.i) += pr.torque * inv_i;
        v.alpha(pr.k) += pr.torque * inv_i;
        v.forced(pr.i) = v.forced(pr.k) = step;
    }
}

template <class Access>
void Engine::apply_pair_records(const Access& v, const std::vector<PairRecord>& records,
                                double sums[8]) {
    apply_pair_forces(v, records);
    sum_pair_records(records, sums);
}

template <class Keep, class ParticleOf>
void Engine::fold_pair_records(const std::vector<PairRecord>& records, double sums[8],
                               double& max_overlap, std::int32_t& max_particle, Keep&& keep,
                               ParticleOf&& particle_of) {
    double pdn = sums[0], pdt = sums[1], pwt = sums[2], spring_n = sums[3], spring_t = sums[4];
    double pb = sums[5], fresh = sums[6], vyy = sums[7];
    for (const PairRecord& pr : records) {
        if (!keep(pr)) continue;
        if (pr.overlap > max_overlap) {
            max_overlap = pr.overlap;
            max_particle = particle_of(pr.i);
        }
        pdn += pr.power_normal;
        pdt += pr.power_tangential;
        pwt += pr.tangential_work_rate;
        spring_n += pr.spring_normal;
        spring_t += pr.spring_tangential;
        pb += pr.boundary_power;
        fresh += pr.fresh;
        vyy += pr.virial_yy;
    }
    sums[0] = pdn;
    sums[1] = pdt;
    sums[2] = pwt;
    sums[3] = spring_n;
    sums[4] = spring_t;
    sums[5] = pb;
    sums[6] = fresh;
    sums[7] = vyy;
}

template <class B, class Access, class Take>
void Engine::boundary_forces(B& b, const Access& v, Take&& take) {
    if constexpr (B::kind == BoundaryKind::walls) {
        ContactSums sums;
        const PolySizes sizes{poly_ ? diam_.data() : nullptr, mass_w_.data(), inv_mass_.data(),
                              inv_inertia_.data()};
        b.contact_pass(v, p_.contact, 0.5 * p_.system.diameter, 1.0 / p_.system.mass,
                       1.0 / p_.system.inertia, p_.dt, step_, take, sums, wall_power_now_,
                       max_overlap_, max_overlap_particle_, sizes);
        power_now_[0] += sums.power_normal;
        power_now_[1] += sums.power_tangential;
        power_now_[2] += sums.tangential_work;
        spring_normal_ += sums.spring_normal;
        spring_tangential_ += sums.spring_tangential;
    }
}

template <class Access>
void Engine::dc_wall_pass(WallsBoundary& b, const Access& v, double* r) {
    ContactSums cs{r[0], r[1], r[2], r[3], r[4]};
    double wp[2] = {r[5], r[6]};
    set_wall_running(b, r);
    double mo = r[17];
    std::int32_t mp = -1;
    const PolySizes sizes{poly_ ? diam_.data() : nullptr, mass_w_.data(), inv_mass_.data(),
                          inv_inertia_.data()};
    b.contact_pass(
        v, p_.contact, 0.5 * p_.system.diameter, 1.0 / p_.system.mass, 1.0 / p_.system.inertia,
        p_.dt, step_, [](std::int32_t) { return true; }, cs, wp, mo, mp, sizes, false);
    const double out[5] = {cs.power_normal, cs.power_tangential, cs.tangential_work,
                           cs.spring_normal, cs.spring_tangential};
    std::copy(out, out + 5, r);
    r[5] = wp[0];
    r[6] = wp[1];
    for (int s = 0; s < 2; ++s) {
        r[7 + 2 * s] = b.rows[s].force_x;
        r[8 + 2 * s] = b.rows[s].force_y;
        r[11 + s] = b.pass_damping_normal[s];
        r[13 + s] = b.pass_damping_tangential[s];
        r[15 + s] = b.pass_tangential_work[s];
    }
    if (mo > r[17]) { // (the disk of the largest overlap: its global slot)
        r[17] = mo;
        r[18] = static_cast<double>(dc_.g[static_cast<std::size_t>(mp)]);
    }
}

template <class B>
void Engine::end_force_pass(B& b, double kinetic_shear, const double* momentum) {
    if constexpr (B::sheared) power_now_[3] += -b.shear_rate * p_.system.mass * kinetic_shear;
    if (momentum) { // the power of gravity, m g . sum (m_i / m) v_i
        const double pg = p_.system.mass * (gx_ * momentum[0] + gy_ * momentum[1]);
        if (!first_step_) gravity_work_ += 0.5 * p_.dt * (gravity_power_prev_ + pg);
        gravity_power_prev_ = pg;
    }
    // Energy bookkeeping: trapezoidal rule between the previous force pass and this one.
    const double dt = p_.dt;
    if (!first_step_) {
        en_.dissipated_normal += 0.5 * dt * (power_prev_[0] + power_now_[0]);
        en_.dissipated_tangential += 0.5 * dt * (power_prev_[1] + power_now_[1]);
        en_.tangential_work += 0.5 * dt * (power_prev_[2] + power_now_[2]);
        if constexpr (B::sheared) en_.boundary_work += 0.5 * dt * (power_prev_[3] + power_now_[3]);
        for (int s = 0; s < 2; ++s)
            en_.wall_work[s] += 0.5 * dt * (power_wall_prev_[s] + wall_power_now_[s]);
    }
    first_step_ = false;
    for (int k = 0; k < 4; ++k)
        power_prev_[k] = power_now_[k];
    power_wall_prev_[0] = wall_power_now_[0];
    power_wall_prev_[1] = wall_power_now_[1];
    if constexpr (B::kind == BoundaryKind::walls)
        b.finish_force_pass(p_.system.mass, p_.wall, wall_power_now_);
}

template <class Access>
void Engine::wrap_sheared(const LeesEdwardsBoundary& b, const Access& v, std::int32_t i) {
    const int image = b.image_of(v.y(i));
    if (image == 0) return;
    v.y(i) -= image * box_.ly;
    v.x(i) -= image * b.offset;
    v.vx(i) -= b.image_velocity(image);
    v.vx_prev(i) -= b.image_velocity(image);
}

template <class B>
double Engine::half_skin_now(const B& b, std::int64_t step) const {
    const double half = std::sqrt(half_skin2_);
    if constexpr (!B::sheared) {
        (void)b;
        (void)step;
        return half;
    } else {
        // |d| >= c (1 - shear_rate t/2) - 2 m for a pair listed at distance c (the smallest
        // singular value of the shear [[1, g t], [0, 1]] is >= 1 - g t/2): every disk within
        // m = skin/2 - c g t/4 of its sheared build position (docs/dem.md).
        return half -
               0.25 * cutoff_ * b.shear_rate * static_cast<double>(step - build_step_) * p_.dt;
    }
}

} // namespace gs::dem
