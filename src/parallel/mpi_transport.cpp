#include "parallel/mpi_transport.hpp"

#include <limits>
#include <stdexcept>

namespace gs::parallel {

namespace {
void check(int rc, const char* what) {
    if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}
int as_count(std::size_t n) {
    if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw std::runtime_error("MPI: a message of more than 2^31 bytes (split the system over "
                                 "more ranks)");
    return static_cast<int>(n);
}
} // namespace

MpiTransport::MpiTransport(MPI_Comm comm) : comm_(comm) {
    check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
}

bool MpiTransport::any(bool local) {
    int in = local ? 1 : 0, out = 0;
    check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, comm_), "MPI_Allreduce");
    return out != 0;
}

void MpiTransport::sum(std::vector<std::int64_t>& v) {
    check(MPI_Allreduce(MPI_IN_PLACE, v.data(), as_count(v.size()), MPI_INT64_T, MPI_SUM, comm_),
          "MPI_Allreduce");
}

std::int64_t MpiTransport::exclusive_prefix(std::int64_t local) {
    std::int64_t out = 0;
    check(MPI_Exscan(&local, &out, 1, MPI_INT64_T, MPI_SUM, comm_), "MPI_Exscan");
    return rank_ == 0 ? 0 : out;
}

void MpiTransport::exchange(const std::vector<std::vector<std::uint8_t>>& send,
                            std::vector<std::vector<std::uint8_t>>& recv) {
    const auto n = static_cast<std::size_t>(size_);
    std::vector<int> sc(n), rc(n), sd(n), rd(n);
    for (std::size_t s = 0; s < n; ++s)
        sc[s] = as_count(send[s].size());
    check(MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, comm_), "MPI_Alltoall");
    std::vector<std::uint8_t> sb, rb;
    std::size_t st = 0, rt = 0;
    for (std::size_t s = 0; s < n; ++s) {
        sd[s] = as_count(st);
        rd[s] = as_count(rt);
        st += static_cast<std::size_t>(sc[s]);
        rt += static_cast<std::size_t>(rc[s]);
        sb.insert(sb.end(), send[s].begin(), send[s].end());
        if (sc[s] > 0 && s != static_cast<std::size_t>(rank_)) ++messages_;
    }
    rb.resize(rt);
    check(MPI_Alltoallv(sb.data(), sc.data(), sd.data(), MPI_BYTE, rb.data(), rc.data(), rd.data(),
                        MPI_BYTE, comm_),
          "MPI_Alltoallv");
    recv.assign(n, {});
    for (std::size_t s = 0; s < n; ++s)
        recv[s].assign(rb.begin() + rd[s], rb.begin() + rd[s] + rc[s]);
}

void MpiTransport::exchange_known(const std::vector<std::vector<double>>& send,
                                  std::vector<std::vector<double>>& recv) {
    std::vector<MPI_Request> req;
    req.reserve(2 * static_cast<std::size_t>(size_));
    for (int s = 0; s < size_; ++s) {
        auto& r = recv[static_cast<std::size_t>(s)];
        if (s == rank_ || r.empty()) continue;
        req.emplace_back();
        check(MPI_Irecv(r.data(), as_count(r.size()), MPI_DOUBLE, s, 17, comm_, &req.back()),
              "MPI_Irecv");
    }
    for (int s = 0; s < size_; ++s) {
        const auto& b = send[static_cast<std::size_t>(s)];
        if (s == rank_ || b.empty()) continue;
        req.emplace_back();
        check(MPI_Isend(b.data(), as_count(b.size()), MPI_DOUBLE, s, 17, comm_, &req.back()),
              "MPI_Isend");
        ++messages_;
    }
    check(MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE),
          "MPI_Waitall");
}

void MpiTransport::allgather(const std::vector<std::uint8_t>& mine,
                             std::vector<std::vector<std::uint8_t>>& all) {
    const auto n = static_cast<std::size_t>(size_);
    int count = as_count(mine.size());
    std::vector<int> counts(n), displ(n);
    check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_), "MPI_Allgather");
    std::size_t total = 0;
    for (std::size_t s = 0; s < n; ++s) {
        displ[s] = as_count(total);
        total += static_cast<std::size_t>(counts[s]);
    }
    std::vector<std::uint8_t> buf(total);
    check(MPI_Allgatherv(mine.data(), count, MPI_BYTE, buf.data(), counts.data(), displ.data(),
                         MPI_BYTE, comm_),
          "MPI_Allgatherv");
    messages_ += size_ - 1;
    all.assign(n, {});
    for (std::size_t s = 0; s < n; ++s)
        all[s].assign(buf.begin() + displ[s], buf.begin() + displ[s] + counts[s]);
}

void MpiTransport::gather(const std::vector<std::uint8_t>& mine,
                          std::vector<std::vector<std::uint8_t>>& all) {
    const auto n = static_cast<std::size_t>(size_);
    int count = as_count(mine.size());
    std::vector<int> counts(n), displ(n);
    check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_), "MPI_Gather");
    std::size_t total = 0;
    for (std::size_t s = 0; s < n && rank_ == 0; ++s) {
        displ[s] = as_count(total);
        total += static_cast<std::size_t>(counts[s]);
    }
    std::vector<std::uint8_t> buf(total);
    check(MPI_Gatherv(mine.data(), count, MPI_BYTE, buf.data(), counts.data(), displ.data(),
                      MPI_BYTE, 0, comm_),
          "MPI_Gatherv");
    if (rank_ != 0) ++messages_;
    all.clear();
    if (rank_ != 0) return;
    all.assign(n, {});
    for (std::size_t s = 0; s < n; ++s)
        all[s].assign(buf.begin() + displ[s], buf.begin() + displ[s] + counts[s]);
}

void MpiTransport::chain(std::vector<double>& running,
                         const std::function<void(std::vector<double>&)>& fold) {
    const int count = as_count(running.size());
    if (rank_ > 0)
        check(MPI_Recv(running.data(), count, MPI_DOUBLE, rank_ - 1, 23, comm_, MPI_STATUS_IGNORE),
              "MPI_Recv");
    fold(running);
    if (rank_ + 1 < size_) {
        check(MPI_Send(running.data(), count, MPI_DOUBLE, rank_ + 1, 23, comm_), "MPI_Send");
        ++messages_;
    }
    if (size_ > 1)
        check(MPI_Bcast(running.data(), count, MPI_DOUBLE, size_ - 1, comm_), "MPI_Bcast");
}

} // namespace gs::parallel
