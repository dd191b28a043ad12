#pragma once
// What the domain decomposition of the DEM (docs/mpi.md) needs from the processes it runs on:
// a rank, a size and a few collective operations.  The DEM library knows no MPI: the
// implementation over MPI itself is src/parallel/mpi_transport.* (built where MPI is found).
// Every operation is collective over the ranks and called at most a few times per step, never
// in an inner loop.
#include <cstdint>
#include <functional>
#include <vector>

namespace gs::dem {

class Transport {
  public:
    virtual ~Transport() = default;
    virtual int rank() const = 0;
    virtual int size() const = 0;
    // Whether `local` is true on any rank.
    virtual bool any(bool local) = 0;
    // Element-wise sum over the ranks, in place (integers: exact, any order).
    virtual void sum(std::vector<std::int64_t>& v) = 0;
    // Exclusive prefix sum over the ranks (rank 0: 0).
    virtual std::int64_t exclusive_prefix(std::int64_t local) = 0;
    // Personalised exchange: send[s] goes to rank s, recv[s] comes from rank s (resized).
    virtual void exchange(const std::vector<std::vector<std::uint8_t>>& send,
                          std::vector<std::vector<std::uint8_t>>& recv) = 0;
    // The same with sizes both sides know already (the halo of every step): recv[s] holds
    // as many doubles as rank s sends.
    virtual void exchange_known(const std::vector<std::vector<double>>& send,
                                std::vector<std::vector<double>>& recv) = 0;
    // Every rank's bytes, on every rank, in rank order.
    virtual void allgather(const std::vector<std::uint8_t>& mine,
                           std::vector<std::vector<std::uint8_t>>& all) = 0;
    // Every rank's bytes on rank 0, in rank order (empty elsewhere).
    virtual void gather(const std::vector<std::uint8_t>& mine,
                        std::vector<std::vector<std::uint8_t>>& all) = 0;
    // The serial left-to-right fold across ranks: rank r receives `running` from rank r - 1
    // (rank 0 keeps its own), applies fold, hands it to rank r + 1; the last rank's result
    // ends on every rank.  Sums over disks or pairs in global order thus round exactly as
    // the one-process sum (docs/mpi.md, "Bits that do not depend on the rank count").
    virtual void chain(std::vector<double>& running,
                       const std::function<void(std::vector<double>&)>& fold) = 0;
};

} // namespace gs::dem
