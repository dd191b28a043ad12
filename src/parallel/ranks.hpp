#pragma once
// A DEM run on several MPI ranks (docs/mpi.md, "Runs"): rank 0 runs the driver (observer,
// files, checkpoints) on the whole state, gathered after each chunk, and commands the others,
// which only advance their part of the system.  Every rank holds the decomposed simulation.
#include "dem/simulation.hpp"
#include "parallel/mpi_transport.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace gs::parallel {

// Whether this process was started by mpirun or srun (the launchers' environment), without
// touching MPI: a plain `granshear dem` never initialises it.
bool launched_by_mpi();

// MPI_Init / MPI_Finalize around a decomposed run.
class Session {
  public:
    Session(int* argc, char*** argv);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;
    int rank() const { return world_->rank(); }
    int size() const { return world_->size(); }
    MpiTransport& world() { return *world_; }
    // Rank 0's verdict (ok or not) on every rank, e.g. whether the run could be set up.
    bool agree(bool ok_on_root);
    // Rank 0's bytes on every rank.
    std::vector<std::uint8_t> broadcast(std::vector<std::uint8_t> bytes);

  private:
    std::unique_ptr<MpiTransport> world_;
};

// Rank 0's side: each call is carried out by every rank.
class Commander {
  public:
    Commander(Session& s, dem::Simulation& sim) : s_(s), sim_(sim) {}
    void advance(std::int64_t steps);
    std::vector<std::uint8_t> gather(); // the whole state's checkpoint (on rank 0)
    void clear_max_overlap();
    void take_wall_sums();
    void finish(); // the others leave serve()

  private:
    void command(std::int64_t op, std::int64_t arg);
    Session& s_;
    dem::Simulation& sim_;
};

// The other ranks' side: carries out rank 0's commands until finish().
void serve(Session& s, dem::Simulation& sim);

} // namespace gs::parallel
