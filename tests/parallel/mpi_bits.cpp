// The domain decomposition's bits (docs/mpi.md): run under mpirun with 1-4 ranks.  For each
// case (the channel with and without the lid at constant pressure, with gravity; the periodic
// box; the Lees-Edwards box, at constant pressure too; equal and unequal disks; 1 and 2
// threads) the
// decomposed run's whole state, gathered as the checkpoint one process writes (every disk's
// state and history, the neighbour list with each pair's contact history, the energy
// bookkeeping), must equal the one-process run's byte for byte; and a checkpoint written by
// all ranks, resumed on 1 and on size - 1 ranks, must end where the uninterrupted run ends.
// Also required, so that the comparison means something: disks migrated between ranks,
// contacts across ranks' boundaries, disks across the Lees-Edwards seam.
// Exit 0 when every check holds; a line per failure otherwise.
#include "dem/simulation.hpp"
#include "parallel/mpi_transport.hpp"

#include <mpi.h>

#include <cstdio>
#include <string>
#include <vector>

using namespace gs;

namespace {

struct Case {
    std::string name;
    dem::DemParams p;
};

dem::DemParams box(dem::BoundaryKind kind, dem::SizeDistribution sizes, int threads) {
    dem::DemParams p;
    p.lazy_free_flight = false;
    p.system.boundary = kind;
    p.system.n_particles = 1200;
    p.system.area_fraction = 0.35;
    p.system.shear_rate = kind == dem::BoundaryKind::lees_edwards ? 1.0 : 0.0;
    p.system.size_distribution = sizes;
    p.system.size_ratio = 1.4;
    p.system.size_width = 0.2;
    p.contact.tangential = true;
    p.init.theta = 2.0;
    p.seed = 11;
    p.threads = threads;
    p.parallel_min_particles = threads > 1 ? 0 : -1;
    // Sorted (the migration) at every second rebuild, from the first.
    p.neighbor.sort_min_particles = 0;
    p.neighbor.sort_interval = 2;
    return p;
}

// The paper's channel (bumpy walls moving at +-U/2), smaller; with the lid at constant
// pressure when `lid`.
dem::DemParams channel(bool lid, dem::SizeDistribution sizes, int threads) {
    dem::DemParams p = box(dem::BoundaryKind::walls, sizes, threads);
    p.system.shear_rate = 0.0;
    p.system.n_particles = 1200;
    p.system.channel_width = 40;
    p.system.area_fraction = 0.3;
    if (lid) {
        p.wall.pressure = 0.006;
        p.wall.normal_damping = 1.0;
    }
    return p;
}

int failures = 0;
void fail(int rank, const std::string& what) {
    if (rank == 0) std::printf("FAIL %s\n", what.c_str());
    ++failures;
}

std::vector<std::uint8_t> broadcast(std::vector<std::uint8_t> b, MPI_Comm comm) {
    auto n = static_cast<long long>(b.size());
    MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, comm);
    b.resize(static_cast<std::size_t>(n));
    MPI_Bcast(b.data(), static_cast<int>(n), MPI_BYTE, 0, comm);
    return b;
}

} // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    parallel::MpiTransport world(MPI_COMM_WORLD);
    const int rank = world.rank(), size = world.size();
    const std::int64_t steps = argc > 1 ? std::stoll(argv[1]) : 3000, half = steps / 2;
    std::vector<Case> cases;
    for (int threads : {1, 2}) {
        const std::string t = threads > 1 ? "-2threads" : "";
        using K = dem::BoundaryKind;
        using S = dem::SizeDistribution;
        cases.push_back({"periodic" + t, box(K::periodic, S::monodisperse, threads)});
        cases.push_back({"periodic-bidisperse" + t, box(K::periodic, S::bidisperse, threads)});
        cases.push_back({"lees-edwards" + t, box(K::lees_edwards, S::monodisperse, threads)});
        cases.push_back({"lees-edwards-uniform" + t, box(K::lees_edwards, S::uniform, threads)});
        cases.push_back({"channel" + t, channel(false, S::monodisperse, threads)});
        cases.push_back({"channel-lid-bidisperse" + t, channel(true, S::bidisperse, threads)});
        auto falling = channel(false, S::monodisperse, threads);
        falling.system.gravity[1] = -0.05;
        cases.push_back({"channel-gravity" + t, falling});
        auto held = box(K::lees_edwards, S::uniform, threads);
        held.system.pressure = 1.0;
        held.system.pressure_rate = 0.1;
        cases.push_back({"lees-edwards-pressure" + t, held});
    }
    for (const auto& c : cases) {
        // The one-process reference, at half the run (for the resume) and at its end.
        std::vector<std::uint8_t> ref_half, ref_end;
        if (rank == 0) {
            dem::Simulation serial(c.p);
            serial.advance(half);
            ref_half = serial.checkpoint();
            serial.advance(steps - half);
            ref_end = serial.checkpoint();
        }
        dem::Simulation sim(c.p);
        sim.distribute(world);
        sim.advance(half);
        const auto at_half = broadcast(sim.gathered_checkpoint(), MPI_COMM_WORLD);
        sim.advance(steps - half);
        const auto at_end = sim.gathered_checkpoint();
        if (rank == 0 && at_half != ref_half)
            fail(rank, c.name + ": the state at step " + std::to_string(half) + " on " +
                           std::to_string(size) + " ranks differs from one process's");
        if (rank == 0 && at_end != ref_end)
            fail(rank, c.name + ": the state at step " + std::to_string(steps) + " on " +
                           std::to_string(size) + " ranks differs from one process's");
        const auto counts = sim.decomposition_counts();
        std::vector<std::int64_t> total{counts.migrated_in, counts.cross_touching,
                                        counts.seam_wraps, counts.halo_doubles_sent};
        world.sum(total);
        if (rank == 0)
            std::printf("%-26s ranks %d: %s; migrated %lld, cross-rank touching pair-builds %lld, "
                        "seam wraps %lld, halo %.1f doubles/step\n",
                        c.name.c_str(), size, at_end == ref_end ? "same bits" : "DIFFERENT",
                        static_cast<long long>(total[0]), static_cast<long long>(total[1]),
                        static_cast<long long>(total[2]),
                        static_cast<double>(total[3]) / static_cast<double>(steps));
        if (size > 1 && total[0] == 0) fail(rank, c.name + ": no disk migrated between ranks");
        if (size > 1 && total[1] == 0) fail(rank, c.name + ": no contact across ranks");
        if (c.p.system.boundary == dem::BoundaryKind::lees_edwards && total[2] == 0)
            fail(rank, c.name + ": no disk crossed the Lees-Edwards seam");
        // The checkpoint of all ranks resumed on 1 and on size - 1 ranks.
        for (int resume : {1, size - 1}) {
            if (resume < 1 || (resume == size - 1 && resume == 1 && size == 2 && false)) continue;
            MPI_Comm sub;
            MPI_Comm_split(MPI_COMM_WORLD, rank < resume ? 0 : MPI_UNDEFINED, rank, &sub);
            if (sub != MPI_COMM_NULL) {
                parallel::MpiTransport part(sub);
                auto resumed = dem::Simulation::from_checkpoint(c.p, at_half);
                resumed.distribute(part);
                resumed.advance(steps - half);
                const auto end = resumed.gathered_checkpoint();
                if (rank == 0 && end != ref_end)
                    fail(rank, c.name + ": written on " + std::to_string(size) +
                                   " ranks, resumed on " + std::to_string(resume) +
                                   ": the end differs from the uninterrupted run");
                MPI_Comm_free(&sub);
            }
            MPI_Barrier(MPI_COMM_WORLD);
        }
    }
    int all = 0;
    MPI_Allreduce(&failures, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (rank == 0) std::printf(all ? "mpi_bits: FAILED\n" : "mpi_bits: every check holds\n");
    MPI_Finalize();
    return all ? 1 : 0;
}
