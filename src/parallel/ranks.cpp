#include "parallel/ranks.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace gs::parallel {

namespace {
void serve_commands(dem::Simulation& sim);
enum Op : std::int64_t {
    kAdvance = 1,
    kGather = 2,
    kClearOverlap = 3,
    kTakeWallSums = 4,
    kFinish = 5
};
} // namespace

bool launched_by_mpi() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
        if (std::getenv(v)) return true;
    return false;
}

Session::Session(int* argc, char*** argv) {
    int provided = 0;
    // (OpenMP threads inside a rank; only the main thread calls MPI)
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        throw std::runtime_error("MPI_Init_thread failed");
    // A rank that fails ends the job (the default handler aborts every rank): the last
    // checkpoint, written atomically by rank 0, is what remains.
    world_ = std::make_unique<MpiTransport>(MPI_COMM_WORLD);
}

Session::~Session() {
    world_.reset();
    MPI_Finalize();
}

bool Session::agree(bool ok_on_root) {
    int v = ok_on_root ? 1 : 0;
    MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return v != 0;
}

std::vector<std::uint8_t> Session::broadcast(std::vector<std::uint8_t> bytes) {
    auto n = static_cast<long long>(bytes.size());
    MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
    bytes.resize(static_cast<std::size_t>(n));
    // (in pieces below 2^31 bytes)
    constexpr long long kPiece = 1ll << 30;
    for (long long at = 0; at < n; at += kPiece)
        MPI_Bcast(bytes.data() + at, static_cast<int>(std::min(kPiece, n - at)), MPI_BYTE, 0,
                  MPI_COMM_WORLD);
    return bytes;
}

void Commander::command(std::int64_t op, std::int64_t arg) {
    std::int64_t c[2] = {op, arg};
    MPI_Bcast(c, 2, MPI_INT64_T, 0, MPI_COMM_WORLD);
}

void Commander::advance(std::int64_t steps) {
    command(kAdvance, steps);
    sim_.advance(steps);
}

std::vector<std::uint8_t> Commander::gather() {
    command(kGather, 0);
    return sim_.gathered_checkpoint();
}

void Commander::clear_max_overlap() {
    command(kClearOverlap, 0);
    sim_.clear_max_overlap();
}

void Commander::take_wall_sums() {
    command(kTakeWallSums, 0);
    (void)sim_.take_wall_sums();
}

void Commander::finish() {
    command(kFinish, 0);
}

void serve(Session& s, dem::Simulation& sim) {
    try {
        serve_commands(sim);
    } catch (const std::exception& e) {
        // A rank that fails ends the job: rank 0 would wait for it for ever.  The last
        // checkpoint (written atomically by rank 0) is kept.
        std::fprintf(stderr, "granshear: rank %d: %s; ending every rank\n", s.rank(), e.what());
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
}

namespace {
void serve_commands(dem::Simulation& sim) {
    for (;;) {
        std::int64_t c[2] = {0, 0};
        MPI_Bcast(c, 2, MPI_INT64_T, 0, MPI_COMM_WORLD);
        switch (c[0]) {
        case kAdvance:
            sim.advance(c[1]);
            break;
        case kGather:
            (void)sim.gathered_checkpoint();
            break;
        case kClearOverlap:
            sim.clear_max_overlap();
            break;
        case kTakeWallSums:
            (void)sim.take_wall_sums();
            break;
        case kFinish:
            return;
        default:
            throw std::logic_error("granshear: unknown command from rank 0");
        }
    }
}

} // namespace

} // namespace gs::parallel
