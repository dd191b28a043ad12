#pragma once
// The DEM (paper Section II): disks with the linear spring-dashpot law through one contact
// evaluator (contact/contact_evaluator.hpp), rotation, Adams-Bashforth 2 for positions,
// velocities, spins and tangential stretches, in a box with one of three boundaries
// (boundary.hpp: the paper's bumpy-wall channel, a periodic box, a Lees-Edwards box).
// This class is the facade callers use; it holds one of the two engines (engine.hpp):
// the lazy free-flight engine (the default) or the sweep engine (the reference path).
// No I/O: the run driver and the CLI call advance() and read the observables.
#include "dem/engine.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace gs::dem {

class Simulation {
  public:
    // Random initial state from params (seeded).  Throws std::invalid_argument when the
    // parameters are invalid or the particles cannot be placed.
    explicit Simulation(const DemParams& params);
    // Given initial state (positions, velocities, spins; history arrays are reset).
    Simulation(const DemParams& params, const Particles& initial);
    Simulation(Simulation&&) noexcept = default;
    Simulation& operator=(Simulation&&) noexcept = default;

    void advance(std::int64_t steps) { engine_->advance(steps); }

    double time() const { return engine_->time(); }
    std::int64_t step_count() const { return engine_->step_count(); }
    const DemParams& params() const { return engine_->params(); }
    const Box& box() const { return engine_->box(); }
    BoundaryKind boundary_kind() const { return params().system.boundary; }
    // Positions of disks in lazy free flight are brought up to date first (docs/dem.md).
    // (The reference stays valid; after advance() call particles() again for the positions.)
    const Particles& particles() const { return engine_->particles(); }
    // Identity (index in the initial state) of the particle at each position of the arrays;
    // the identity map unless the system is large enough for spatial sorting.
    const std::vector<std::int64_t>& ids() const { return engine_->ids(); }
    // Polydisperse disks (docs/polydisperse.md): the diameter of the particle at each position
    // of the arrays; empty when monodisperse (every disk params().system.diameter).
    const std::vector<double>& diameters() const { return engine_->diameters(); }
    Particles& mutable_particles() {
        return engine_->mutable_particles();
    } // tests; then reset_history()

    // Walls (the channel): the rows, their disks; the contacts with them.
    const Wall& wall(int side) const { return walls().rows[side]; }
    // The lid at constant pressure (docs/pressure-wall.md; wall(1) is the lid): whether the
    // top row moves in y, its kinetic energy, the work of the applied pressure on it and of
    // its damping since t = 0.  With E_gas = E_kin + E_spring of the disks, the disks'
    // balance E_gas - E_gas(0) = W - D holds as without a lid (W includes the lid's normal
    // power), and the lid's own: lid_kinetic_energy = -W_lid,y + lid_pressure_work +
    // lid_damping_work.
    bool lid_moves() const { return walls_or_null() && walls().lid_moves(); }
    double lid_kinetic_energy() const {
        return lid_moves() ? walls().lid_kinetic_energy(params().system.mass) : 0.0;
    }
    double lid_pressure_work() const { return lid_moves() ? walls().lid_pressure_work() : 0.0; }
    double lid_damping_work() const { return lid_moves() ? walls().lid.damping_work : 0.0; }
    // The state with every disk in the box: x in [0, L_x), y in [-L_y/2, L_y/2) (between
    // rebuilds the engines let positions leave it); under Lees-Edwards a disk outside is
    // replaced by its image (x -+ offset, u_x -+ shear_rate L_y).  A copy (outputs, tests).
    Particles state_in_box() const;
    int wall_disk_count() const { return walls_or_null() ? walls().disk_count : 0; }
    double wall_disk_spacing() const { return walls_or_null() ? walls().disk_spacing : 0.0; }
    const std::vector<WallContact>& wall_contacts() const;
    WallSums take_wall_sums() { return engine_->take_wall_sums(); }
    // The steps summed in the wall sums not taken yet (0 without walls).
    std::int64_t wall_sum_steps() const { return walls_or_null() ? walls().sums.steps : 0; }
    // Lees-Edwards: the shear rate and the current offset of the image above (in [0, L_x)).
    double shear_rate() const { return params().system.shear_rate; }
    double image_offset() const;
    // The separation x_i - x_k made the minimum image over the box's images (with the current
    // offset); returns the y-image of k used (+-1 across a Lees-Edwards boundary, else 0).
    int min_image(double& dx, double& dy) const;
    double min_image_x(double dx) const; // (x only)

    Energetics energetics() const { return engine_->energetics(); }
    // Translational (about the shear profile u_x = shear_rate y in a Lees-Edwards box) and
    // rotational kinetic energy.
    KineticEnergy kinetic_energy() const { return engine_->kinetic_energy(); }
    // Stored energy of all contact springs (normal + tangential) at the current step.
    double spring_energy() const { return engine_->spring_energy(); }
    // The work of gravity on the disks since t = 0 (docs/gravity.md); the balance
    // E_kin + E_spring - E(0) = W + W_gravity - D then holds.
    double gravity_work() const { return engine_->gravity_work(); }
    // Lees-Edwards: the work of the sliding boundary on the motion about the shear profile
    // since t = 0, the integral of -shear_rate A P_xy (docs/dem.md): the balance
    // E_kin + E_spring - E(0) = W - D then holds.
    double boundary_work() const;
    // Pairs that started touching since t = 0 (collisions; each involves two disks).
    std::int64_t collisions() const { return engine_->collisions(); }
    std::int64_t rebuilds() const { return engine_->rebuilds(); }
    // Lazy engine: disks re-anchored in all (docs/dem.md, "Re-anchoring"), and since the
    // last rebuild.
    std::int64_t reanchors() const { return engine_->reanchors(); }
    std::int64_t reanchored_since_rebuild() const { return engine_->reanchored_since_rebuild(); }
    // Lazy free flight: disks integrated step by step at the current step, and the
    // particle-steps integrated so far (the rest were advanced analytically).
    std::int64_t active_count() const { return engine_->active_count(); }
    std::int64_t integrated_particle_steps() const { return engine_->integrated_particle_steps(); }
    // Threads the engine really uses (1 below DemParams::parallel_min_particles).
    int threads_used() const { return engine_->threads_used(); }
    const NeighborList& neighbor_list() const { return engine_->neighbor_list(); }
    // The contacts of the current step (after advance()).
    std::vector<ContactRecord> contacts() const { return engine_->contacts(); }
    // Recomputes forces for the current state without advancing (AB2 start); used after
    // the state was changed from outside.
    void reset_history() { engine_->reset_history(); }

    // Checkpoints (docs/dem.md): the complete state, contact history and boundary state
    // included, as bytes with a format version and a checksum.  A simulation restored from
    // them continues bit-identically.  from_checkpoint throws std::invalid_argument with the
    // reason for a truncated, corrupted, foreign or mismatched (other N, other boundary)
    // checkpoint.
    static constexpr std::uint32_t kCheckpointVersion = 8;
    std::vector<std::uint8_t> checkpoint() const;
    static Simulation from_checkpoint(const DemParams& params,
                                      const std::vector<std::uint8_t>& bytes);

    // A blow-up check: NaN or infinite state, an overlap beyond `max_overlap` (fraction of the
    // diameter), a particle outside the channel.  Empty when healthy, else a message naming
    // the particle, the time and the likely cause.
    std::string health_problem(double max_overlap) const {
        return engine_->health_problem(max_overlap);
    }
    // Largest overlap (and its particle) since the last clear_max_overlap().
    double max_overlap() const { return engine_->max_overlap(); }
    void clear_max_overlap() { engine_->clear_max_overlap(); }

    // ---- domain decomposition (docs/mpi.md) ----
    // Collective over the transport's ranks, each holding this same simulation (constructed
    // or restored alike): from then on each rank keeps its own disks and their ghosts and
    // advance() runs the one system across the ranks, with the bits of one process.  The
    // accessors above then describe the rank's local disks; the whole state is
    // gathered_checkpoint().  Throws std::invalid_argument naming the key of what does not
    // run decomposed yet.
    void distribute(Transport& t) { engine_->distribute(t); }
    bool decomposed() const { return engine_->decomposed(); }
    // Collective: the checkpoint one process would write at this step, on rank 0 (empty on
    // the others); from_checkpoint() restores it on any number of ranks.
    std::vector<std::uint8_t> gathered_checkpoint() const;
    Engine::DecompositionCounts decomposition_counts() const {
        return engine_->decomposition_counts();
    }

  private:
    struct RestoreTag {};
    Simulation(const DemParams& params, RestoreTag);
    const WallsBoundary* walls_or_null() const {
        return std::get_if<WallsBoundary>(&engine_->boundary());
    }
    const WallsBoundary& walls() const; // throws std::logic_error without walls
    std::unique_ptr<Engine> engine_;
};

// The engines (sweep_engine.cpp, lazy_engine.cpp), for the facade.
std::unique_ptr<Engine> make_sweep_engine(const DemParams& params);
std::unique_ptr<Engine> make_lazy_engine(const DemParams& params);

} // namespace gs::dem
