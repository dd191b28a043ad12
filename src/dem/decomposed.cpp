// The domain decomposition of the DEM over ranks (docs/mpi.md), for the sweep engine in the
// three boundaries (the channel's walls, the periodic and the Lees-Edwards box).  What it keeps:
// the bits of one process, for every rank and thread count.  How (docs/mpi.md, "Bits that do not
// depend on the rank count"):
//  - every disk has its global slot g, the index one process would store it at; a rank owns a
//    contiguous range of g and holds its ghosts beside them, all in ascending g, so that its
//    neighbour list's rows, and the order in which a disk's pair forces are added, are the
//    serial ones;
//  - the global sort (the serial spatial_sort, a stable counting sort by cell) is done by
//    moving each disk to the rank of its cell row and sorting there by (cell, old g); the
//    touching pairs' history moves with the disks;
//  - the ghosts are the disks of the rows next to a row holding an owned disk, chosen at
//    every rebuild (cells at least the list's cutoff high: every listed pair is in them), and
//    given their owners' state after every step;
//  - the force pass's sums are folded across the ranks in global order (Transport::chain).
// No MPI here: the transport (src/parallel) moves the bytes.
#include "dem/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace gs::dem {

namespace {

// The rows of the halo: bands of the box at least `cutoff` high, numbered from the bottom.
struct HaloRows {
    int n = 1;
    double h = 1, ly = 1;
    bool periodic = true;
    HaloRows(const Box& box, double cutoff)
        : n(std::max(1, static_cast<int>(std::floor(box.ly / cutoff)))), h(box.ly / n), ly(box.ly),
          periodic(box.periodic_y) {}
    int of(double y) const { return std::clamp(static_cast<int>((y + 0.5 * ly) / h), 0, n - 1); }
    // The rows within one of those marked (periodic: across the seam; fewer than three rows:
    // all of them).
    std::vector<std::uint8_t> dilated(const std::vector<std::uint8_t>& occupied) const {
        std::vector<std::uint8_t> out(static_cast<std::size_t>(n), 0);
        bool any = false;
        for (int r = 0; r < n; ++r)
            any = any || occupied[static_cast<std::size_t>(r)];
        if (n < 3) {
            std::fill(out.begin(), out.end(), any ? 1 : 0);
            return out;
        }
        for (int r = 0; r < n; ++r) {
            if (!occupied[static_cast<std::size_t>(r)]) continue;
            for (int o = -1; o <= 1; ++o) {
                int rr = r + o;
                if (rr < 0 || rr >= n) {
                    if (!periodic) continue;
                    rr = (rr + n) % n;
                }
                out[static_cast<std::size_t>(rr)] = 1;
            }
        }
        return out;
    }
};

template <class T>
void put(std::vector<std::uint8_t>& b, const T& v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
}
template <class T>
T take(const std::uint8_t*& p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
}

// A disk as it migrates at a sort: its whole state.
struct MigratingDisk {
    std::int64_t g, id, forced;
    std::int32_t key, pad;
    double v[13];
};
// A ghost as it is sent at a rebuild.
struct GhostRecord {
    std::int64_t g, g_old, id;
    double x, y, vx, vy, omega;
};

std::vector<std::vector<double>*> state_arrays(Particles& s) {
    return {&s.x,       &s.y,       &s.vx,         &s.vy, &s.omega, &s.vx_prev, &s.vy_prev,
            &s.ax_prev, &s.ay_prev, &s.alpha_prev, &s.ax, &s.ay,    &s.alpha};
}

template <class T>
std::vector<T> subset(const std::vector<T>& v, const std::vector<std::int64_t>& keep) {
    std::vector<T> out(keep.size());
    for (std::size_t a = 0; a < keep.size(); ++a)
        out[a] = v[static_cast<std::size_t>(keep[a])];
    return out;
}

} // namespace

std::string decomposition_problem(const DemParams& p) {
    // What is decomposed so far (docs/mpi.md, "Status"): the sweep engine, every boundary,
    // gravity and the box at constant pressure.
    if (p.lazy_free_flight)
        return "run.free_flight = \"lazy\": the lazy engine does not run on several ranks yet; "
               "use run.free_flight = \"sweep\" or one rank";
    return {};
}

void Engine::distribute(Transport& t) {
    if (tr_) throw std::logic_error("dem: distribute() on a decomposed engine");
    if (const auto problem = decomposition_problem(p_); !problem.empty())
        throw std::invalid_argument(problem);
    const auto n = static_cast<std::int64_t>(s_.size());
    const int ranks = t.size(), me = t.rank();
    // The owned slots: an even split of the global order (which the sorts keep row by row).
    std::vector<std::int64_t> first(static_cast<std::size_t>(ranks) + 1);
    for (int s = 0; s <= ranks; ++s)
        first[static_cast<std::size_t>(s)] = n * s / ranks;
    auto owner = [&](std::int64_t d) {
        return static_cast<int>(std::upper_bound(first.begin(), first.end(), d) - first.begin()) -
               1;
    };
    // The ghosts, from the build positions (every rank holds the whole state here).
    const HaloRows rows(box_, cutoff_);
    std::vector<std::vector<std::uint8_t>> need(static_cast<std::size_t>(ranks));
    {
        std::vector<std::vector<std::uint8_t>> occ(
            static_cast<std::size_t>(ranks),
            std::vector<std::uint8_t>(static_cast<std::size_t>(rows.n), 0));
        for (std::int64_t d = 0; d < n; ++d)
            occ[static_cast<std::size_t>(owner(d))]
               [static_cast<std::size_t>(rows.of(y_build_[static_cast<std::size_t>(d)]))] = 1;
        for (int s = 0; s < ranks; ++s)
            need[static_cast<std::size_t>(s)] = rows.dilated(occ[static_cast<std::size_t>(s)]);
    }
    auto needs = [&](int s, std::int64_t d) {
        return need[static_cast<std::size_t>(s)]
                   [static_cast<std::size_t>(rows.of(y_build_[static_cast<std::size_t>(d)]))] != 0;
    };
    std::vector<std::int64_t> keep;
    dc_.recv_first.assign(static_cast<std::size_t>(ranks), 0);
    dc_.recv_count.assign(static_cast<std::size_t>(ranks), 0);
    for (std::int64_t d = 0; d < n; ++d) {
        const int o = owner(d);
        if (o == me || needs(me, d)) {
            if (o != me && dc_.recv_count[static_cast<std::size_t>(o)]++ == 0)
                dc_.recv_first[static_cast<std::size_t>(o)] =
                    static_cast<std::int32_t>(keep.size());
            keep.push_back(d);
        }
    }
    dc_.lo = 0;
    while (dc_.lo < static_cast<std::int32_t>(keep.size()) &&
           keep[static_cast<std::size_t>(dc_.lo)] < first[static_cast<std::size_t>(me)])
        ++dc_.lo;
    dc_.hi = dc_.lo + static_cast<std::int32_t>(first[static_cast<std::size_t>(me) + 1] -
                                                first[static_cast<std::size_t>(me)]);
    dc_.send.assign(static_cast<std::size_t>(ranks), {});
    for (std::int32_t a = dc_.lo; a < dc_.hi; ++a)
        for (int s = 0; s < ranks; ++s)
            if (s != me && needs(s, keep[static_cast<std::size_t>(a)]))
                dc_.send[static_cast<std::size_t>(s)].push_back(a);
    // The local arrays and the list's rows of the local disks, partners renumbered.
    std::vector<std::int32_t> local(static_cast<std::size_t>(n), -1);
    for (std::size_t a = 0; a < keep.size(); ++a)
        local[static_cast<std::size_t>(keep[a])] = static_cast<std::int32_t>(a);
    NeighborList nl;
    nl.start.assign(keep.size() + 1, 0);
    for (std::size_t a = 0; a < keep.size(); ++a) {
        const auto d = static_cast<std::size_t>(keep[a]);
        for (std::int32_t q = nl_.start[d]; q < nl_.start[d + 1]; ++q) {
            const std::int32_t k = local[static_cast<std::size_t>(nl_.j[q])];
            if (k < 0) continue;
            nl.j.push_back(k);
            nl.shift_x.push_back(nl_.shift_x[q]);
            nl.shift_y.push_back(nl_.shift_y[q]);
            nl.stretch.push_back(nl_.stretch[q]);
            nl.ct_prev.push_back(nl_.ct_prev[q]);
            nl.touching.push_back(nl_.touching[q]);
            nl.fn.push_back(nl_.fn[q]);
            nl.ft.push_back(nl_.ft[q]);
        }
        nl.start[a + 1] = static_cast<std::int32_t>(nl.j.size());
    }
    nl_ = std::move(nl);
    if (auto* w = std::get_if<WallsBoundary>(&boundary_)) {
        // (the rows' contacts and the disks near them: the owned ones, in local slots)
        const std::int64_t per = 2 * std::int64_t{w->disk_count};
        std::vector<std::int32_t> near;
        for (const std::int32_t d : w->near)
            if (owner(d) == me) near.push_back(local[static_cast<std::size_t>(d)]);
        w->near = std::move(near);
        std::vector<WallContact> contacts;
        for (WallContact c : w->contacts) {
            const std::int64_t d = c.key / per;
            if (owner(d) != me) continue;
            c.key = local[static_cast<std::size_t>(d)] * per + c.key % per;
            contacts.push_back(c);
        }
        w->contacts = std::move(contacts);
    }
    for (auto* v : state_arrays(s_))
        *v = subset(*v, keep);
    x_build_ = subset(x_build_, keep);
    y_build_ = subset(y_build_, keep);
    last_forced_step_ = subset(last_forced_step_, keep);
    id_ = subset(id_, keep);
    assign_sizes();
    // (the largest overlap's particle: its global slot, as the folds keep it)
    dc_.g = std::move(keep);
    dc_.counts.owned = dc_.hi - dc_.lo;
    dc_.counts.ghosts = static_cast<std::int64_t>(dc_.g.size()) - dc_.counts.owned;
    tr_ = &t;
}

bool Engine::dc_step_exchange(bool exceeded) {
    const auto ranks = static_cast<std::size_t>(tr_->size());
    dc_.send_buf.resize(ranks);
    dc_.recv_buf.resize(ranks);
    for (std::size_t s = 0; s < ranks; ++s) {
        auto& b = dc_.send_buf[s];
        b.clear();
        for (const std::int32_t i : dc_.send[s]) {
            const auto u = static_cast<std::size_t>(i);
            b.insert(b.end(), {s_.x[u], s_.y[u], s_.vx[u], s_.vy[u], s_.omega[u]});
        }
        dc_.counts.halo_doubles_sent += static_cast<std::int64_t>(b.size());
        dc_.recv_buf[s].resize(5 * static_cast<std::size_t>(dc_.recv_count[s]));
    }
    tr_->exchange_known(dc_.send_buf, dc_.recv_buf);
    for (std::size_t s = 0; s < ranks; ++s) {
        const double* p = dc_.recv_buf[s].data();
        for (std::int32_t a = 0; a < dc_.recv_count[s]; ++a, p += 5) {
            const auto u = static_cast<std::size_t>(dc_.recv_first[s] + a);
            s_.x[u] = p[0];
            s_.y[u] = p[1];
            s_.vx[u] = p[2];
            s_.vy[u] = p[3];
            s_.omega[u] = p[4];
        }
    }
    ++dc_.counts.steps;
    return tr_->any(exceeded);
}

void Engine::dc_relocal(bool sort_due) {
    if (sort_due) dc_migrate();
    dc_select_halo(sort_due);
}

void Engine::dc_migrate() {
    const int ranks = tr_->size(), me = tr_->rank();
    const auto n_global = p_.system.n_particles;
    // The grid of spatial_sort.
    const int ncx = std::max(1, static_cast<int>(std::floor(box_.lx / cutoff_)));
    const int ncy = std::max(1, static_cast<int>(std::floor(box_.ly / cutoff_)));
    const double cwx = box_.lx / ncx, cwy = box_.ly / ncy;
    const auto n_local = static_cast<std::int32_t>(s_.size());
    std::vector<std::int32_t> key(static_cast<std::size_t>(n_local));
    for (std::int32_t i = 0; i < n_local; ++i) {
        const auto u = static_cast<std::size_t>(i);
        const int cx = std::clamp(static_cast<int>(s_.x[u] / cwx), 0, ncx - 1);
        const int cy = std::clamp(static_cast<int>((s_.y[u] + 0.5 * box_.ly) / cwy), 0, ncy - 1);
        key[u] = cy * ncx + cx;
    }
    // The rows of each rank: the cumulative disk count split evenly (integers: the same choice
    // on every rank).
    std::vector<std::int64_t> per_row(static_cast<std::size_t>(ncy), 0);
    for (std::int32_t i = dc_.lo; i < dc_.hi; ++i)
        ++per_row[static_cast<std::size_t>(key[static_cast<std::size_t>(i)] / ncx)];
    tr_->sum(per_row);
    std::vector<int> rank_of_row(static_cast<std::size_t>(ncy));
    {
        std::int64_t below = 0;
        int s = 0;
        for (int row = 0; row < ncy; ++row) {
            while (s + 1 < ranks && below * ranks >= n_global * (s + 1))
                ++s;
            rank_of_row[static_cast<std::size_t>(row)] = s;
            below += per_row[static_cast<std::size_t>(row)];
        }
    }
    auto dest = [&](std::int32_t i) {
        return rank_of_row[static_cast<std::size_t>(key[static_cast<std::size_t>(i)] / ncx)];
    };
    std::vector<std::vector<std::uint8_t>> send(static_cast<std::size_t>(ranks)), recv;
    const auto arrays_now = state_arrays(s_);
    for (std::int32_t i = dc_.lo; i < dc_.hi; ++i) {
        const auto u = static_cast<std::size_t>(i);
        MigratingDisk rec{};
        rec.g = dc_.g[u];
        rec.id = id_[u];
        rec.forced = last_forced_step_[u];
        rec.key = key[u];
        for (int c = 0; c < 13; ++c)
            rec.v[c] = (*arrays_now[static_cast<std::size_t>(c)])[u];
        put(send[static_cast<std::size_t>(dest(i))], rec);
    }
    tr_->exchange(send, recv);
    // The touching pairs of the owned rows go to the new owners of both disks.
    std::vector<std::vector<std::uint8_t>> psend(static_cast<std::size_t>(ranks)), precv;
    for (std::int32_t i = dc_.lo; i < dc_.hi; ++i)
        for (std::int32_t q = nl_.start[i]; q < nl_.start[i + 1]; ++q) {
            if (!nl_.touching[q]) continue;
            const std::int32_t k = nl_.j[q];
            const LocalSet::Pair pr{dc_.g[static_cast<std::size_t>(i)],
                                    dc_.g[static_cast<std::size_t>(k)],
                                    nl_.stretch[q],
                                    nl_.ct_prev[q],
                                    nl_.fn[q],
                                    nl_.ft[q]};
            const int di = dest(i), dk = dest(k);
            put(psend[static_cast<std::size_t>(di)], pr);
            if (dk != di) put(psend[static_cast<std::size_t>(dk)], pr);
        }
    tr_->exchange(psend, precv);
    // The rows' contacts go with their disks (keyed by the old slot meanwhile).
    auto* walls = std::get_if<WallsBoundary>(&boundary_);
    const std::int64_t per = walls ? 2 * std::int64_t{walls->disk_count} : 1;
    std::vector<std::vector<std::uint8_t>> wsend(static_cast<std::size_t>(ranks)), wrecv;
    if (walls) {
        for (WallContact c : walls->contacts) {
            const auto i = static_cast<std::int32_t>(c.key / per);
            c.key = dc_.g[static_cast<std::size_t>(i)] * per + c.key % per;
            put(wsend[static_cast<std::size_t>(dest(i))], c);
        }
        tr_->exchange(wsend, wrecv);
    }
    // The received disks in old global order (the senders' ranges ascend with their rank),
    // then a stable counting sort by cell: the serial sort's (cell, old slot) order.
    std::vector<MigratingDisk> got;
    for (int s = 0; s < ranks; ++s) {
        const auto& b = recv[static_cast<std::size_t>(s)];
        const std::uint8_t* p = b.data();
        const std::size_t count = b.size() / sizeof(MigratingDisk);
        for (std::size_t c = 0; c < count; ++c)
            got.push_back(take<MigratingDisk>(p));
        if (s != me) dc_.counts.migrated_in += static_cast<std::int64_t>(count);
    }
    std::stable_sort(got.begin(), got.end(),
                     [](const MigratingDisk& u, const MigratingDisk& v) { return u.key < v.key; });
    const auto n_own = static_cast<std::int64_t>(got.size());
    const std::int64_t offset = tr_->exclusive_prefix(n_own);
    s_.resize(static_cast<std::size_t>(n_own));
    id_.resize(static_cast<std::size_t>(n_own));
    last_forced_step_.resize(static_cast<std::size_t>(n_own));
    dc_.g.resize(static_cast<std::size_t>(n_own));
    dc_.g_old.resize(static_cast<std::size_t>(n_own));
    const auto arrays = state_arrays(s_);
    for (std::size_t a = 0; a < got.size(); ++a) {
        for (int c = 0; c < 13; ++c)
            (*arrays[static_cast<std::size_t>(c)])[a] = got[a].v[c];
        id_[a] = got[a].id;
        last_forced_step_[a] = got[a].forced;
        dc_.g_old[a] = got[a].g;
        dc_.g[a] = offset + static_cast<std::int64_t>(a);
    }
    dc_.lo = 0;
    dc_.hi = static_cast<std::int32_t>(n_own);
    if (walls) { // (the contacts' keys in the new local slots, in key order)
        std::vector<std::pair<std::int64_t, std::int32_t>> by_old(got.size());
        for (std::size_t a = 0; a < got.size(); ++a)
            by_old[a] = {got[a].g, static_cast<std::int32_t>(a)};
        std::sort(by_old.begin(), by_old.end());
        walls->contacts.clear();
        for (const auto& b : wrecv) {
            const std::uint8_t* p = b.data();
            for (std::size_t c = 0; c < b.size() / sizeof(WallContact); ++c) {
                auto wc = take<WallContact>(p);
                const auto it =
                    std::lower_bound(by_old.begin(), by_old.end(),
                                     std::pair<std::int64_t, std::int32_t>{wc.key / per, -1});
                wc.key = it->second * per + wc.key % per;
                walls->contacts.push_back(wc);
            }
        }
        std::sort(walls->contacts.begin(), walls->contacts.end(),
                  [](const WallContact& u, const WallContact& v) { return u.key < v.key; });
        walls->near.clear(); // (built again after the halo)
    }
    dc_.pending.clear();
    for (const auto& b : precv) {
        const std::uint8_t* p = b.data();
        for (std::size_t c = 0; c < b.size() / sizeof(LocalSet::Pair); ++c)
            dc_.pending.push_back(take<LocalSet::Pair>(p));
    }
    nl_ = NeighborList{}; // (the old slots mean nothing now; the pairs are in pending)
}

void Engine::dc_select_halo(bool after_sort) {
    const int ranks = tr_->size(), me = tr_->rank();
    const HaloRows rows(box_, cutoff_);
    // Which rows each rank's owned disks occupy, on every rank; who needs whom.
    std::vector<std::uint8_t> occ(static_cast<std::size_t>(rows.n), 0);
    for (std::int32_t i = dc_.lo; i < dc_.hi; ++i)
        occ[static_cast<std::size_t>(rows.of(s_.y[static_cast<std::size_t>(i)]))] = 1;
    std::vector<std::vector<std::uint8_t>> all_occ;
    tr_->allgather(occ, all_occ);
    std::vector<std::vector<std::int32_t>> send_list(static_cast<std::size_t>(ranks));
    std::vector<std::vector<std::uint8_t>> send(static_cast<std::size_t>(ranks)), recv;
    for (int s = 0; s < ranks; ++s) {
        if (s == me) continue;
        const auto need = rows.dilated(all_occ[static_cast<std::size_t>(s)]);
        for (std::int32_t i = dc_.lo; i < dc_.hi; ++i) {
            const auto u = static_cast<std::size_t>(i);
            if (!need[static_cast<std::size_t>(rows.of(s_.y[u]))]) continue;
            send_list[static_cast<std::size_t>(s)].push_back(i);
            const GhostRecord gr{dc_.g[u], after_sort ? dc_.g_old[u] : dc_.g[u],
                                 id_[u],   s_.x[u],
                                 s_.y[u],  s_.vx[u],
                                 s_.vy[u], s_.omega[u]};
            put(send[static_cast<std::size_t>(s)], gr);
        }
    }
    tr_->exchange(send, recv);
    // The new local arrays: each rank's block in rank order, the owned block as it was.
    std::vector<std::vector<GhostRecord>> ghosts(static_cast<std::size_t>(ranks));
    std::size_t total = static_cast<std::size_t>(dc_.hi - dc_.lo);
    for (int s = 0; s < ranks; ++s) {
        const auto& b = recv[static_cast<std::size_t>(s)];
        const std::uint8_t* p = b.data();
        for (std::size_t c = 0; c < b.size() / sizeof(GhostRecord); ++c)
            ghosts[static_cast<std::size_t>(s)].push_back(take<GhostRecord>(p));
        total += ghosts[static_cast<std::size_t>(s)].size();
    }
    Particles ns;
    ns.resize(total);
    std::vector<std::int64_t> nid(total), ng(total), ng_old(total), nforced(total, 0);
    dc_.recv_first.assign(static_cast<std::size_t>(ranks), 0);
    dc_.recv_count.assign(static_cast<std::size_t>(ranks), 0);
    std::size_t at = 0;
    std::int32_t new_lo = 0;
    const auto old_arrays = state_arrays(s_);
    const auto new_arrays = state_arrays(ns);
    for (int s = 0; s < ranks; ++s) {
        if (s == me) {
            new_lo = static_cast<std::int32_t>(at);
            for (std::int32_t i = dc_.lo; i < dc_.hi; ++i, ++at) {
                const auto u = static_cast<std::size_t>(i);
                for (std::size_t c = 0; c < 13; ++c)
                    (*new_arrays[c])[at] = (*old_arrays[c])[u];
                nid[at] = id_[u];
                ng[at] = dc_.g[u];
                ng_old[at] = after_sort ? dc_.g_old[u] : dc_.g[u];
                nforced[at] = last_forced_step_[u];
            }
            continue;
        }
        dc_.recv_first[static_cast<std::size_t>(s)] = static_cast<std::int32_t>(at);
        dc_.recv_count[static_cast<std::size_t>(s)] =
            static_cast<std::int32_t>(ghosts[static_cast<std::size_t>(s)].size());
        for (const auto& gr : ghosts[static_cast<std::size_t>(s)]) {
            ns.x[at] = gr.x;
            ns.y[at] = gr.y;
            ns.vx[at] = gr.vx;
            ns.vy[at] = gr.vy;
            ns.omega[at] = gr.omega;
            nid[at] = gr.id;
            ng[at] = gr.g;
            ng_old[at] = gr.g_old;
            ++at;
        }
    }
    const std::int32_t new_hi = new_lo + (dc_.hi - dc_.lo);
    // The histories of the touching pairs with an owned disk, in the new local slots.
    std::vector<CarriedPair> pairs;
    auto owned_new = [&](std::int32_t a) { return a >= new_lo && a < new_hi; };
    if (after_sort) {
        std::vector<std::pair<std::int64_t, std::int32_t>> by_old(total);
        for (std::size_t a = 0; a < total; ++a)
            by_old[a] = {ng_old[a], static_cast<std::int32_t>(a)};
        std::sort(by_old.begin(), by_old.end());
        auto find = [&](std::int64_t g_old) {
            const auto it = std::lower_bound(by_old.begin(), by_old.end(),
                                             std::pair<std::int64_t, std::int32_t>{g_old, -1});
            return it != by_old.end() && it->first == g_old ? it->second : -1;
        };
        for (const auto& pr : dc_.pending) {
            std::int32_t a = find(pr.a), b = find(pr.b);
            if (a < 0 || b < 0 || (!owned_new(a) && !owned_new(b))) continue;
            if (a > b) std::swap(a, b);
            // (several senders may hold the same pair: kept once)
            pairs.push_back({a, b, pr.stretch, pr.ct_prev, pr.fn, pr.ft});
        }
        std::sort(pairs.begin(), pairs.end(),
                  [](const auto& u, const auto& v) { return u.a != v.a ? u.a < v.a : u.b < v.b; });
        pairs.erase(
            std::unique(pairs.begin(), pairs.end(),
                        [](const auto& u, const auto& v) { return u.a == v.a && u.b == v.b; }),
            pairs.end());
        dc_.pending.clear();
    } else {
        auto find = [&](std::int64_t g) {
            const auto it = std::lower_bound(ng.begin(), ng.end(), g);
            return it != ng.end() && *it == g ? static_cast<std::int32_t>(it - ng.begin()) : -1;
        };
        const auto n_old = static_cast<std::int32_t>(s_.size());
        for (std::int32_t i = 0; i < n_old && !nl_.start.empty(); ++i)
            for (std::int32_t q = nl_.start[i]; q < nl_.start[i + 1]; ++q) {
                if (!nl_.touching[q]) continue;
                const std::int32_t k = nl_.j[q];
                const bool oi = i >= dc_.lo && i < dc_.hi, ok = k >= dc_.lo && k < dc_.hi;
                if (!oi && !ok) continue; // (a pair of two ghosts is never evaluated here)
                const std::int32_t a = find(dc_.g[static_cast<std::size_t>(i)]);
                const std::int32_t b = find(dc_.g[static_cast<std::size_t>(k)]);
                if (a < 0 || b < 0) continue;
                pairs.push_back({a, b, nl_.stretch[q], nl_.ct_prev[q], nl_.fn[q], nl_.ft[q]});
            }
    }
    // (in (a, b) order: sorted above after a sort; else the old rows' order, which the new
    // slots keep, both being ascending in g)
    nl_.assign_carried(pairs, total);
    const std::int32_t shift = new_lo - dc_.lo; // (an owned disk's new local slot)
    if (auto* w = std::get_if<WallsBoundary>(&boundary_)) {
        const std::int64_t per = 2 * std::int64_t{w->disk_count};
        for (auto& c : w->contacts)
            c.key += shift * per;
        for (auto& i : w->near)
            i += shift;
    }
    dc_.send.assign(static_cast<std::size_t>(ranks), {});
    for (int s = 0; s < ranks; ++s)
        for (const std::int32_t i : send_list[static_cast<std::size_t>(s)])
            dc_.send[static_cast<std::size_t>(s)].push_back(i + shift);
    s_ = std::move(ns);
    id_ = std::move(nid);
    dc_.g = std::move(ng);
    last_forced_step_ = std::move(nforced);
    dc_.lo = new_lo;
    dc_.hi = new_hi;
    assign_sizes();
    dc_.counts.owned = dc_.hi - dc_.lo;
    dc_.counts.ghosts = static_cast<std::int64_t>(total) - dc_.counts.owned;
}

void Engine::dc_fold_sums(double sums[8], const std::function<void(double*)>& disks,
                          const std::function<void(double*)>& wall, double* disk_out,
                          double* wall_out) {
    // [0, 8) the pair sums, 8-9 the largest overlap of the pairs and its disk, [10, 13) the
    // sums over the disks, then the walls' running values (their largest overlap from the one
    // before the pass).
    constexpr int kWall = 13;
    std::vector<double> run(kWall + kDcWallSums, 0.0);
    run[8] = run[kWall + 17] = max_overlap_;
    run[9] = run[kWall + 18] = max_overlap_particle_;
    const std::int32_t lo = dc_.lo, hi = dc_.hi;
    const int nthreads = threads_used_;
    tr_->chain(run, [&](std::vector<double>& r) {
        double s8[8];
        std::copy(r.begin(), r.begin() + 8, s8);
        double mo = r[8];
        auto mp = static_cast<std::int32_t>(r[9]);
        for (int t = 0; t < nthreads; ++t)
            fold_pair_records(
                thread_buffers_[static_cast<std::size_t>(t)].records, s8, mo, mp,
                [&](const PairRecord& pr) { return pr.i >= lo && pr.i < hi; },
                [&](std::int32_t i) {
                    return static_cast<std::int32_t>(dc_.g[static_cast<std::size_t>(i)]);
                });
        std::copy(s8, s8 + 8, r.begin());
        r[8] = mo;
        r[9] = mp;
        if (disks) disks(r.data() + 10);
        if (wall) wall(r.data() + kWall);
    });
    std::copy(run.begin(), run.begin() + 8, sums);
    // One process runs the walls' pass after every pair: its largest overlap replaces the
    // pairs' only when larger (the first disk of the largest wall overlap then).
    const bool wall_larger = wall && run[kWall + 17] > run[8];
    max_overlap_ = wall_larger ? run[kWall + 17] : run[8];
    max_overlap_particle_ = static_cast<std::int32_t>(wall_larger ? run[kWall + 18] : run[9]);
    if (disk_out) std::copy(run.begin() + 10, run.begin() + kWall, disk_out);
    if (wall_out) std::copy(run.begin() + kWall, run.end(), wall_out);
}

void Engine::dc_apply_wall(WallsBoundary& b, const double* r) {
    // (as boundary_forces after the pass)
    power_now_[0] += r[0];
    power_now_[1] += r[1];
    power_now_[2] += r[2];
    spring_normal_ += r[3];
    spring_tangential_ += r[4];
    wall_power_now_[0] = r[5];
    wall_power_now_[1] = r[6];
    set_wall_running(b, r);
}

void Engine::gather_into(Engine* full) const {
    std::vector<std::uint8_t> mine;
    put(mine, static_cast<std::int64_t>(dc_.hi - dc_.lo));
    const auto own_arrays = state_arrays(s_);
    for (std::int32_t i = dc_.lo; i < dc_.hi; ++i) {
        const auto u = static_cast<std::size_t>(i);
        for (const auto* v : own_arrays)
            put(mine, (*v)[u]);
        put(mine, x_build_[u]);
        put(mine, y_build_[u]);
        put(mine, last_forced_step_[u]);
        put(mine, id_[u]);
        put(mine, static_cast<std::int32_t>(nl_.start[i + 1] - nl_.start[i]));
        for (std::int32_t q = nl_.start[i]; q < nl_.start[i + 1]; ++q) {
            put(mine, static_cast<std::int32_t>(dc_.g[static_cast<std::size_t>(nl_.j[q])]));
            put(mine, nl_.shift_x[q]);
            put(mine, nl_.shift_y[q]);
            put(mine, nl_.stretch[q]);
            put(mine, nl_.ct_prev[q]);
            put(mine, nl_.touching[q]);
            put(mine, nl_.fn[q]);
            put(mine, nl_.ft[q]);
        }
    }
    const auto* walls = std::get_if<WallsBoundary>(&boundary_);
    const std::int64_t per = walls ? 2 * std::int64_t{walls->disk_count} : 1;
    if (walls) { // (the disks near a row and the rows' contacts, by global slot)
        put(mine, static_cast<std::int64_t>(walls->near.size()));
        for (const std::int32_t i : walls->near)
            put(mine, static_cast<std::int32_t>(dc_.g[static_cast<std::size_t>(i)]));
        put(mine, static_cast<std::int64_t>(walls->contacts.size()));
        for (WallContact c : walls->contacts) {
            c.key = dc_.g[static_cast<std::size_t>(c.key / per)] * per + c.key % per;
            put(mine, c);
        }
    }
    std::vector<std::vector<std::uint8_t>> all;
    tr_->gather(mine, all);
    if (tr_->rank() != 0) return;
    if (!full) throw std::logic_error("dem: gather_into() needs an engine on rank 0");
    Engine& f = *full;
    const auto n = static_cast<std::size_t>(p_.system.n_particles);
    f.s_.resize(n);
    f.x_build_.resize(n);
    f.y_build_.resize(n);
    f.last_forced_step_.resize(n);
    f.id_.resize(n);
    f.nl_ = NeighborList{};
    f.nl_.start.assign(n + 1, 0);
    const auto arrays = state_arrays(f.s_);
    struct {
        std::vector<std::int32_t> near;
        std::vector<WallContact> contacts;
    } wall_parts;
    std::size_t at = 0;
    for (const auto& b : all) {
        const std::uint8_t* p = b.data();
        const auto count = take<std::int64_t>(p);
        for (std::int64_t c = 0; c < count; ++c, ++at) {
            for (auto* v : arrays)
                (*v)[at] = take<double>(p);
            f.x_build_[at] = take<double>(p);
            f.y_build_[at] = take<double>(p);
            f.last_forced_step_[at] = take<std::int64_t>(p);
            f.id_[at] = take<std::int64_t>(p);
            const auto len = take<std::int32_t>(p);
            for (std::int32_t e = 0; e < len; ++e) {
                f.nl_.j.push_back(take<std::int32_t>(p));
                f.nl_.shift_x.push_back(take<double>(p));
                f.nl_.shift_y.push_back(take<double>(p));
                f.nl_.stretch.push_back(take<double>(p));
                f.nl_.ct_prev.push_back(take<double>(p));
                f.nl_.touching.push_back(take<std::uint8_t>(p));
                f.nl_.fn.push_back(take<double>(p));
                f.nl_.ft.push_back(take<double>(p));
            }
            f.nl_.start[at + 1] = static_cast<std::int32_t>(f.nl_.j.size());
        }
        if (walls) {
            auto& fw = wall_parts;
            const auto nn = take<std::int64_t>(p);
            for (std::int64_t c = 0; c < nn; ++c)
                fw.near.push_back(take<std::int32_t>(p));
            const auto nc = take<std::int64_t>(p);
            for (std::int64_t c = 0; c < nc; ++c)
                fw.contacts.push_back(take<WallContact>(p));
        }
    }
    if (at != n) throw std::logic_error("dem: gather_into() collected a wrong number of disks");
    f.assign_sizes();
    f.box_ = box_;
    f.boundary_ = boundary_;
    if (auto* fw = std::get_if<WallsBoundary>(&f.boundary_)) {
        fw->near = std::move(wall_parts.near);
        fw->contacts = std::move(wall_parts.contacts);
    }
    f.step_ = step_;
    f.rebuilds_ = rebuilds_;
    f.build_step_ = build_step_;
    f.collisions_ = collisions_;
    f.first_step_ = first_step_;
    f.en_ = en_;
    std::copy(power_prev_, power_prev_ + 4, f.power_prev_);
    std::copy(power_now_, power_now_ + 4, f.power_now_);
    std::copy(power_wall_prev_, power_wall_prev_ + 2, f.power_wall_prev_);
    std::copy(wall_power_now_, wall_power_now_ + 2, f.wall_power_now_);
    f.spring_normal_ = spring_normal_;
    f.spring_tangential_ = spring_tangential_;
    f.virial_yy_ = virial_yy_;
    f.kinetic_yy_ = kinetic_yy_;
    f.max_overlap_ = max_overlap_;
    f.max_overlap_particle_ = max_overlap_particle_;
    f.gravity_work_ = gravity_work_;
    f.gravity_power_prev_ = gravity_power_prev_;
    core::ByteWriter own; // (the engine's own state: the box at constant pressure's margins)
    save_engine(own);
    core::ByteReader back(own.out.data(), own.out.size());
    f.load_engine(back);
}

} // namespace gs::dem
