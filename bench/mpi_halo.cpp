// The decomposition's communication and speed (docs/mpi.md, "Measured"): one system on the
// ranks of mpirun, the sweep engine.  Usage:
//   mpirun -np R bench/mpi_halo [N] [steps] [periodic|lees_edwards|walls] [threads]
// Prints per rank: owned disks, ghosts, the halo's doubles and the messages per step; then the
// slowest rank's seconds per step, ns per particle-step (wall time per step / N) and the peak
// and the after-distribution resident memory per rank.
#include "dem/simulation.hpp"
#include "parallel/mpi_transport.hpp"

#include <mpi.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

using namespace gs;

namespace {
double resident_mb() { // (now, from /proc/self/statm)
    std::ifstream f("/proc/self/statm");
    long pages = 0, resident = 0;
    f >> pages >> resident;
    return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
}
double peak_mb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1e3;
}
} // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    parallel::MpiTransport world(MPI_COMM_WORLD);
    const int rank = world.rank(), size = world.size();
    const long n = argc > 1 ? std::stol(argv[1]) : 100000;
    const long steps = argc > 2 ? std::stol(argv[2]) : 200;
    const std::string kind = argc > 3 ? argv[3] : "periodic";
    const int threads = argc > 4 ? std::stoi(argv[4]) : 1;
    dem::DemParams p;
    p.lazy_free_flight = false;
    p.system.n_particles = n;
    p.system.area_fraction = 0.1; // (configs/hcs.toml's cooling gas)
    p.contact.tangential = false;
    p.init.theta = 2.0;
    p.threads = threads;
    p.parallel_min_particles = threads > 1 ? 0 : -1;
    if (kind == "walls") {
        p.system.boundary = dem::BoundaryKind::walls;
        p.system.channel_width = 180.0 * std::sqrt(static_cast<double>(n) / 5000.0);
        p.system.area_fraction = 0.3;
    } else {
        p.system.boundary =
            kind == "lees_edwards" ? dem::BoundaryKind::lees_edwards : dem::BoundaryKind::periodic;
        p.system.shear_rate = kind == "lees_edwards" ? 0.1 : 0.0;
    }
    dem::Simulation sim(p);
    sim.distribute(world);
    const double after_mb = resident_mb();
    sim.advance(20); // (the first sorts and halos)
    const auto c0 = sim.decomposition_counts();
    const auto m0 = world.messages();
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    sim.advance(steps);
    MPI_Barrier(MPI_COMM_WORLD);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto c1 = sim.decomposition_counts();
    const double halo = static_cast<double>(c1.halo_doubles_sent - c0.halo_doubles_sent) / steps;
    const double msgs = static_cast<double>(world.messages() - m0) / steps;
    for (int r = 0; r < size; ++r) {
        MPI_Barrier(MPI_COMM_WORLD);
        if (r == rank)
            std::printf("rank %d/%d: owned %lld ghosts %lld (%.2f %%) halo %.0f doubles/step "
                        "(%.1f kB) messages %.2f/step peak RSS %.0f MB, after distribution "
                        "%.0f MB\n",
                        rank, size, static_cast<long long>(c1.owned),
                        static_cast<long long>(c1.ghosts),
                        100.0 * static_cast<double>(c1.ghosts) / static_cast<double>(c1.owned),
                        halo, halo * 8e-3, msgs, peak_mb(), after_mb);
        std::fflush(stdout);
    }
    if (rank == 0)
        std::printf("%s N = %ld, %d ranks x %d threads: %.4g s/step, %.3f ns per particle-step "
                    "(wall time / N)\n",
                    kind.c_str(), n, size, threads, seconds / steps,
                    1e9 * seconds / (static_cast<double>(steps) * static_cast<double>(n)));
    MPI_Finalize();
    return 0;
}
