#pragma once
// dem::Transport over MPI itself (OpenMPI from Debian; docs/mpi.md): the collectives the
// domain decomposition needs, on a communicator (MPI_COMM_WORLD, or a part of it).
#include "dem/transport.hpp"

#include <mpi.h>

namespace gs::parallel {

class MpiTransport final : public dem::Transport {
  public:
    explicit MpiTransport(MPI_Comm comm);
    int rank() const override { return rank_; }
    int size() const override { return size_; }
    bool any(bool local) override;
    void sum(std::vector<std::int64_t>& v) override;
    std::int64_t exclusive_prefix(std::int64_t local) override;
    void exchange(const std::vector<std::vector<std::uint8_t>>& send,
                  std::vector<std::vector<std::uint8_t>>& recv) override;
    void exchange_known(const std::vector<std::vector<double>>& send,
                        std::vector<std::vector<double>>& recv) override;
    void allgather(const std::vector<std::uint8_t>& mine,
                   std::vector<std::vector<std::uint8_t>>& all) override;
    void gather(const std::vector<std::uint8_t>& mine,
                std::vector<std::vector<std::uint8_t>>& all) override;
    void chain(std::vector<double>& running,
               const std::function<void(std::vector<double>&)>& fold) override;
    // Messages sent by this rank so far (the communication model of docs/mpi.md).
    std::int64_t messages() const { return messages_; }
    MPI_Comm comm() const { return comm_; }

  private:
    MPI_Comm comm_;
    int rank_ = 0, size_ = 1;
    std::int64_t messages_ = 0;
};

} // namespace gs::parallel
