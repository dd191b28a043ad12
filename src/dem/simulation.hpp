#pragma once
// The DEM engine for the sheared channel (paper Section II): disks with the linear
// spring-dashpot law (contact/linear_spring_dashpot.hpp), rotation, Adams-Bashforth 2 for
// positions, velocities, spins and tangential stretches, periodic in x, bumpy walls of fixed
// disks at y = +-Delta/2 driven at +-U/2 with the wall equation of motion.
// No I/O: the CLI drives advance() and reads the observables.
#include "dem/neighbor_list.hpp"
#include "dem/params.hpp"
#include "dem/particles.hpp"
#include "dem/state_access.hpp"

#include <cstdint>
#include <vector>

namespace gs::dem {

// A wall: a rigid row of disks at y = y_line moving in x.
struct Wall {
    double y_line = 0;   // centre line of the wall disks
    double offset = 0;   // x of disk 0 (mod L_x)
    double velocity = 0; // c_W (x)
    double velocity_prev = 0;
    double accel = 0, accel_prev = 0; // dc_W/dt at steps n and n-1
    double target_velocity = 0;       // +-U/2
    double force_x = 0, force_y = 0;  // force of the gas on the wall at the last step (F_ex)
    double power = 0;                 // power the wall gives to the gas at the last step
};

// History of one particle-wall-disk contact, keyed by (particle, wall, disk).
struct WallContact {
    std::int64_t key;
    double stretch, ct_prev;
    double fn, ft, nx, ny; // last force (on the particle) and normal
};

// Energy bookkeeping (docs/dem.md): powers integrated with the trapezoidal rule (second
// order, like AB2).  The balance E_kin + E_spring - E(0) = W_wall - D holds up to the
// integration error.
struct Energetics {
    double wall_work[2] = {0, 0};     // work done on the gas by the bottom [0] and top [1] walls
    double dissipated_normal = 0;     // normal damping, integral of m eta_n v_n^2
    double dissipated_tangential = 0; // tangential damping of sticking contacts, m eta_t c_t^2
    // Coulomb sliding and the tangential spring energy lost when a contact opens: the rest of
    // the tangential work, -W_t - E_spring,t - dissipated_tangential.
    double dissipated_sliding = 0;
    double tangential_work = 0; // W_t: integral of sum F_t c_t over contacts
    double dissipated() const {
        return dissipated_normal + dissipated_tangential + dissipated_sliding;
    }
};

// Sums of per-step wall observables since the last take_wall_sums().
struct WallSums {
    std::int64_t steps = 0;
    double fx[2] = {0, 0}, fy[2] = {0, 0}, power[2] = {0, 0};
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
    std::int32_t q; // slot of the pair in the half neighbour list
    double fx, fy, torque;
    double power_normal, power_tangential, tangential_work_rate;
    double spring_normal, spring_tangential;
    double overlap;
};

class Simulation {
  public:
    // Random initial state from params (seeded).  Throws std::invalid_argument when the
    // particles cannot be placed.
    explicit Simulation(const DemParams& params);
    // Given initial state (positions, velocities, spins; history arrays are reset).
    Simulation(const DemParams& params, const Particles& initial);

    void advance(std::int64_t steps);

    double time() const { return static_cast<double>(step_) * p_.dt; }
    std::int64_t step_count() const { return step_; }
    const DemParams& params() const { return p_; }
    const Box& box() const { return box_; }
    // Positions of disks in lazy free flight are brought up to date first (docs/dem.md).
    // (The reference stays valid; after advance() call particles() again for the positions.)
    const Particles& particles() const {
        sync_positions();
        return s_;
    }
    // Identity (index in the initial state) of the particle at each position of the arrays;
    // the identity map unless the system is large enough for spatial sorting.
    const std::vector<std::int64_t>& ids() const { return id_; }
    Particles& mutable_particles() { // tests only; call reset_history() after
        sync_positions();
        arrays_changed_ = true; // the lazy engine reads its records from them again
        return s_;
    }
    const Wall& wall(int side) const { return walls_[side]; }
    int wall_disk_count() const { return n_wall_disks_; }
    double wall_disk_spacing() const { return wall_spacing_; }
    Energetics energetics() const;
    KineticEnergy kinetic_energy() const;
    // Stored energy of all contact springs (normal + tangential) at the current step.
    double spring_energy() const { return spring_normal_ + spring_tangential_; }
    WallSums take_wall_sums();
    std::int64_t rebuilds() const { return rebuilds_; }
    // Lazy engine: disks re-anchored in all (docs/dem.md, "Re-anchoring"), and since the
    // last rebuild.
    std::int64_t reanchors() const { return reanchors_; }
    std::int64_t reanchored_since_rebuild() const {
        return static_cast<std::int64_t>(reanchored_.size());
    }
    // Lazy free flight: disks integrated step by step at the current step, and the
    // particle-steps integrated so far (the rest were advanced analytically).
    std::int64_t active_count() const { return static_cast<std::int64_t>(active_list_.size()); }
    std::int64_t integrated_particle_steps() const { return integrated_particle_steps_; }
    // Threads the engine really uses (1 below DemParams::parallel_min_particles).
    int threads_used() const { return threads_used_; }
    const NeighborList& neighbor_list() const { return nl_; }
    const std::vector<WallContact>& wall_contacts() const { return wall_contacts_; }
    // The contacts of the current step (after advance()).
    std::vector<ContactRecord> contacts() const;
    // Recomputes forces for the current state without advancing (AB2 start); used after
    // the state was changed from outside.
    void reset_history();
    // Minimum-image separation in x.
    double min_image_x(double dx) const;

    // Checkpoints (docs/dem.md): the complete state, contact history included, as bytes with
    // a format version and a checksum.  A simulation restored from them continues
    // bit-identically.  from_checkpoint throws std::invalid_argument with the reason for a
    // truncated, corrupted, foreign or mismatched (other N) checkpoint.
    static constexpr std::uint32_t kCheckpointVersion = 4;
    std::vector<std::uint8_t> checkpoint() const;
    static Simulation from_checkpoint(const DemParams& params,
                                      const std::vector<std::uint8_t>& bytes);

    // A blow-up check: NaN or infinite state, an overlap beyond `max_overlap` (fraction of the
    // diameter), a particle outside the channel.  Empty when healthy, else a message naming
    // the particle, the time and the likely cause.
    std::string health_problem(double max_overlap) const;
    // Largest overlap (and its particle) since the last clear_max_overlap().
    double max_overlap() const { return max_overlap_; }
    void clear_max_overlap() {
        max_overlap_ = 0;
        max_overlap_particle_ = -1;
    }

  private:
    struct RestoreTag {};
    Simulation(const DemParams& params, RestoreTag);
    void setup();
    void compute_forces();
    void pair_forces();
    // The contact of the listed pair q = (i, k), i < k, separation (dx, dy) = x_i - x_k with
    // r2 = |dx|^2 < sigma^2: the contact law on it, its history advanced (both engines).
    // Both are templates on the state layout (dem/state_access.hpp), instantiated for the two.
    template <class Access>
    PairRecord pair_contact(const Access& v, std::int32_t i, std::int32_t k, std::int32_t q,
                            double dx, double dy, double r2);
    // Applies the records' forces and sums their powers and energies, in the given order.
    template <class Access>
    void apply_pair_records(const Access& v, const std::vector<PairRecord>& records,
                            double sums[5]);
    // The records' powers and energies added to sums, and the largest overlap, in order.
    void sum_pair_records(const std::vector<PairRecord>& records, double sums[5]);
    // Adds the sums of apply_pair_records to this step's powers and spring energies.
    void add_pair_sums(const double sums[5]);
    template <class Access>
    void wall_forces(const Access& v);
    void integrate();
    void advance_walls();
    void rebuild();
    void place_random();
    void spatial_sort();

    // Lazy free flight (free_flight.cpp).  A free disk i moves on x = free_[i].x +
    // (n - free_[i].step) free_[i].hx; only the active ones are integrated.
    struct Wake {
        std::int32_t i, j;    // the pair predicted to touch; j < 0: re-anchor the free disk i
        std::uint32_t gi, gj; // their generations when predicted (stale when changed)
    };
    void advance_lazy();
    void integrate_active();
    void pair_forces_active();
    void rebuild_lazy();
    // The full neighbour list from the half list; with `predictions`, also the wakes of every
    // listed pair of free disks that may touch before the next rebuild, in disk order.
    void build_full_list(std::vector<std::pair<Wake, std::int64_t>>* predictions = nullptr);
    void wake(std::int32_t i, std::int64_t step);
    // Re-anchoring (docs/dem.md, "Re-anchoring"): the disk i, about to leave its skin/2,
    // takes its current position as its build position; its pairs within the cutoff of it
    // that the list lacks are added.  The step at which a free disk must be re-anchored.
    void reanchor(std::int32_t i, std::int64_t step);
    void schedule_reanchor(std::int32_t i, std::int64_t step);
    void rebuild_extra_adjacency();
    void add_extra_entry(std::int32_t a, std::int32_t b, std::int32_t q);
    void place_reanchored(std::int32_t i); // (into the cell of its build position)
    void merge_woken(std::size_t first);
    void prefetch_state(std::int32_t i) const;
    // Step at which the free disks i and j (positions at `step`) may first touch, or -1.
    std::int64_t predict_touch(std::int32_t i, std::int32_t j, std::int64_t step, double xi,
                               double yi, double xj, double yj) const;
    void schedule(const Wake& w, std::int64_t at);
    double free_x(std::int32_t i, std::int64_t step) const;
    double free_y(std::int32_t i, std::int64_t step) const;
    // The lazy engine keeps the state in records_ (dem/state_access.hpp).  At the end of
    // advance() the records of the disks that were active are copied to s_ (all of them after
    // a spatial sort): velocities, spins and AB2 history in s_ are then current, as with the
    // sweep; the positions of free disks are filled in by sync_positions().  The records are
    // read from s_ where it was changed from outside or restored (load_records).
    void sync_positions() const;
    void flush_records();
    void load_records();
    void mark_dirty(std::int32_t i) {
        if (!dirty_flag_[i]) {
            dirty_flag_[i] = 1;
            dirty_.push_back(i);
        }
    }
    void reset_lazy();
    ArraysAccess arrays() { return {&s_, last_forced_step_.data()}; }
    RecordsAccess records() { return {records_.data()}; }

    DemParams p_;
    Box box_;
    mutable Particles s_; // mutable: sync_positions() fills in free-flight positions
    NeighborList nl_;
    Wall walls_[2];
    int n_wall_disks_ = 0;
    double wall_spacing_ = 1.0;
    std::vector<std::int32_t> near_wall_; // particles that may touch a wall before the next rebuild
    std::vector<WallContact> wall_contacts_, wall_contacts_next_;
    // (mutable: checkpoint() fills them from the lazy engine's records)
    mutable std::vector<double> x_build_, y_build_;
    mutable std::vector<std::int64_t>
        last_forced_step_;         // last step at which a particle felt a force
    std::vector<std::int64_t> id_; // identity of the particle in each slot
    // What each thread of a parallel contact pass produces, reused every step; a cache line
    // or more apart (vectors side by side would bounce the line holding their ends between
    // the cores at every push_back).
    struct alignas(64) ThreadBuffers {
        std::vector<PairRecord> records;
        std::vector<std::int32_t> woken; // (lazy engine) free partners found touching
        // (lazy rebuild) disks near a wall row, active disks, skin/2 steps counted
        std::vector<std::int32_t> near_wall, active, trigger_count;
        std::vector<std::pair<Wake, std::int64_t>> predicted; // (lazy full list) touches
    };
    std::vector<ThreadBuffers> thread_buffers_;
    std::vector<std::int32_t> thread_split_disks_; // (lazy contact pass) each block's first disk
    double cutoff_ = 0, half_skin2_ = 0;
    int threads_used_ = 1;
    std::int64_t step_ = 0, rebuilds_ = 0;
    bool first_step_ = true;
    Energetics en_;
    WallSums wall_sums_;
    // Powers at the previous and the current force pass: normal damping, tangential damping
    // (sticking), tangential work rate sum F_t c_t.
    double power_prev_[3] = {0, 0, 0}, power_now_[3] = {0, 0, 0};
    double power_wall_prev_[2] = {0, 0};
    double wall_power_now_[2] = {0, 0};                // power of each wall on the gas at this step
    double spring_normal_ = 0, spring_tangential_ = 0; // stored contact energy at this step
    double max_overlap_ = 0;
    std::int32_t max_overlap_particle_ = -1;

    // Lazy free flight state.
    std::vector<std::int32_t> active_list_; // the active disks, ascending
    std::vector<std::int32_t> woken_;       // woken during the current force pass
    // What a pair check needs of a free disk, in one cache line.
    struct alignas(64) FreeState {
        double x, y;   // anchor: position at step `step`
        double hx, hy; // displacement per step
        double xb, yb; // build position (the frame of the drifting coordinates)
        std::int64_t step;
        std::uint32_t generation; // bumped when the disk becomes free
        std::uint8_t active;      // 1: integrated step by step
        std::uint8_t pad[3];      // explicit: checkpoints hold no indeterminate bytes
    };
    std::vector<FreeState> free_;
    std::vector<std::int32_t> touching_prev_; // half-list slots touching at the last pass
    std::vector<std::uint8_t> active_status_; // integrate_active's per-slot marks
    // The full neighbour list (both directions): partner and the pair's half-list slot.
    struct FullEntry {
        std::int32_t j, q;
    };
    std::vector<std::int32_t> full_start_;
    std::vector<FullEntry> full_;
    std::vector<std::vector<Wake>> calendar_; // bucket k: wakes due at step calendar_base_ + k
    std::int64_t calendar_base_ = 0;
    std::int64_t rebuild_due_ = 0; // the free disks may have moved skin/2 by this step
    std::int64_t integrated_particle_steps_ = 0;
    mutable std::int64_t synced_step_ = -1;
    // The lazy engine's state, one record per disk (dem/state_access.hpp); the disks whose
    // records changed since the last flush_records(), or all of them (full_flush_).
    std::vector<DiskRecord> records_;
    std::vector<std::uint8_t> dirty_flag_;
    std::vector<std::int32_t> dirty_;
    bool full_flush_ = false;
    bool arrays_changed_ = false; // s_ was handed out for changes (mutable_particles)
    std::vector<PairRecord> lazy_records_;
    std::vector<std::pair<Wake, std::int64_t>> predicted_; // a rebuild's predicted wakes
    std::vector<std::int32_t> full_fill_;                  // build_full_list's cursors
    std::vector<double> sort_scratch_double_;              // spatial_sort's permutation buffers
    std::vector<std::int64_t> sort_scratch_int64_;
    std::vector<FreeState> sort_scratch_free_;
    std::vector<DiskRecord> sort_scratch_records_;
    std::vector<std::pair<std::int32_t, std::int64_t>> pending_wakes_; // (partner, step)
    // Re-anchoring: the disks re-anchored since the last rebuild (their cells in the list's
    // grid are stale), the re-anchors left before the next one forces a rebuild, the active
    // disks found past skin/2 at this step, and the pairs added since the rebuild, per disk
    // (a linked list into extra_full_, -1 ends it).
    std::vector<std::int32_t> reanchored_;
    std::vector<std::uint8_t> reanchored_flag_;
    // ... and where they are now: the re-anchored disks of each of the list's cells, a linked
    // list from reanchor_head_[cell] through reanchor_next_ (-1 ends it).
    std::vector<std::int32_t> reanchor_head_, reanchor_next_, reanchor_cell_, reanchor_found_;
    std::int64_t reanchor_budget_ = 0, reanchors_ = 0;
    std::vector<std::int32_t> exceeded_, reanchor_now_;
    std::vector<std::pair<std::int64_t, std::int32_t>> triggers_; // (step, disk) at a rebuild
    std::vector<std::int32_t> trigger_k_, trigger_count_;
    struct ExtraEntry {
        std::int32_t j, q, next;
    };
    std::vector<std::int32_t> extra_head_;
    std::vector<ExtraEntry> extra_full_;
};

} // namespace gs::dem
