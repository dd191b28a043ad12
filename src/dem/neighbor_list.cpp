#include "dem/neighbor_list.hpp"

#include "core/huge_pages.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace gs::dem {

std::int32_t NeighborList::add_pair(std::int32_t i, std::int32_t k, double sx, double sy) {
    const auto pair = static_cast<std::int32_t>(j.size());
    extra_i.push_back(i);
    j.push_back(k);
    shift_x.push_back(sx);
    shift_y.push_back(sy);
    stretch.push_back(0.0);
    ct_prev.push_back(0.0);
    touching.push_back(0);
    fn.push_back(0.0);
    ft.push_back(0.0);
    return pair;
}

void NeighborList::assign_carried(const std::vector<CarriedPair>& pairs, std::size_t n) {
    start.assign(n + 1, 0);
    for (auto* v : {&shift_x, &shift_y, &stretch, &ct_prev, &fn, &ft})
        v->clear();
    j.clear();
    touching.clear();
    extra_i.clear();
    for (const auto& c : pairs) {
        ++start[static_cast<std::size_t>(c.a) + 1];
        j.push_back(c.b);
        shift_x.push_back(0);
        shift_y.push_back(0);
        stretch.push_back(c.stretch);
        ct_prev.push_back(c.ct_prev);
        touching.push_back(1);
        fn.push_back(c.fn);
        ft.push_back(c.ft);
    }
    for (std::size_t i = 0; i < n; ++i)
        start[i + 1] += start[i];
}

void NeighborList::bin(const std::vector<double>& x, const std::vector<double>& y, const Box& box,
                       double cutoff) {
    const auto n = static_cast<std::int32_t>(x.size());
    n_ = n;
    ncx_ = static_cast<int>(std::floor(box.lx / cutoff));
    ncy_ = static_cast<int>(std::floor(box.ly / cutoff));
    ly_ = box.ly;
    lx_ = box.lx;
    periodic_y_ = box.periodic_y;
    sheared_ = box.sheared;
    offset_ = box.offset;
    all_pairs_ = ncx_ < 3 || ncy_ < 3; // tiny box
    if (all_pairs_) return;
    // Counting sort of particles into cells.
    const int ncx = ncx_, ncy = ncy_;
    const double cwx = box.lx / ncx, cwy = box.ly / ncy;
    cwx_ = cwx;
    cwy_ = cwy;
    const int ncell = ncx * ncy;
    cell_start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
    cell_of_.resize(static_cast<std::size_t>(n));
    cell_y_.resize(static_cast<std::size_t>(n));
    for (std::int32_t i = 0; i < n; ++i) {
        int cx = static_cast<int>(x[i] / cwx);
        int cy = static_cast<int>((y[i] + 0.5 * box.ly) / cwy);
        cx = std::clamp(cx, 0, ncx - 1);
        cy = std::clamp(cy, 0, ncy - 1);
        const int c = cy * ncx + cx;
        cell_of_[i] = c;
        cell_y_[i] = cy;
        ++cell_start_[c + 1];
    }
    for (int c = 0; c < ncell; ++c)
        cell_start_[c + 1] += cell_start_[c];
    // (Padded: the candidate gather of build() copies a fixed width past a range's end.)
    cell_items_.resize(static_cast<std::size_t>(n) + 16);
    auto& fill = fill_;
    fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    for (std::int32_t i = 0; i < n; ++i)
        cell_items_[fill[cell_of_[i]]++] = i;
}

void NeighborList::cells_within(double x, double y, double reach_x, std::vector<int>& out) const {
    out.clear();
    if (all_pairs_) {
        out.push_back(0);
        return;
    }
    const int c = cell_of(x, y), cy = c / ncx_;
    for (int oy = -1; oy <= 1; ++oy) {
        int yy = cy + oy;
        double xs = x;
        if (yy < 0 || yy >= ncy_) {
            if (!periodic_y_) continue;
            yy += yy < 0 ? ncy_ : -ncy_;
            if (sheared_) xs += oy > 0 ? -offset_ : offset_;
        }
        const int c0 = static_cast<int>(std::floor((xs - reach_x) / cwx_));
        const int c1 = static_cast<int>(std::floor((xs + reach_x) / cwx_));
        for (int cc = c0; cc <= c1 && cc < c0 + ncx_; ++cc)
            out.push_back(yy * ncx_ + ((cc % ncx_) + ncx_) % ncx_);
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
}

void NeighborList::build(const std::vector<double>& x, const std::vector<double>& y, const Box& box,
                         double cutoff, int threads) {
    const auto n = static_cast<std::int32_t>(x.size());
    const double cut2 = cutoff * cutoff;
    bin(x, y, box, cutoff);
    const int ncx = ncx_, ncy = ncy_;
    const bool all_pairs = all_pairs_;
    new_start_.assign(static_cast<std::size_t>(n) + 1, 0);

    // The rows of particles [i0, i1) (pairs i < k within the cutoff, k ascending) appended
    // to (rj, rsx, rsy); row lengths into new_start_[i + 1].
    //
    // Written for the branch predictor: in the dilute gas a stencil holds about three disks,
    // so the time went into mispredicted branches (a loop exit per cell range, k > i and the
    // distance test per candidate), not arithmetic.  The candidates of the three stencil rows
    // are first gathered into one short array by fixed-width copies, then tested in one loop
    // whose result is written unconditionally and kept by advancing the end (no branch).
    auto rows = [&](std::int32_t i0, std::int32_t i1, std::vector<std::int32_t>& rj,
                    std::vector<double>& rsx, std::vector<double>& rsy) {
        const double lx = box.lx, ly = box.ly, half_lx = 0.5 * lx, half_ly = 0.5 * ly;
        const bool periodic_y = box.periodic_y;
        std::size_t end = rj.size();
        auto room = [&](std::size_t extra) { // capacity for `extra` more unconditional writes
            if (rj.size() < end + extra) {
                const std::size_t grown = std::max(2 * rj.size(), end + extra + 64);
                rj.resize(grown);
                rsx.resize(grown);
                rsy.resize(grown);
            }
        };
        // Candidates k of particle i into rj/rsx/rsy from `end`, kept where k > i and within
        // the cutoff; image(dx, dy, sx, sy) gives the image shift of the separation x_i - x_k
        // and applies it.
        auto test_with = [&](std::int32_t i, const std::int32_t* cand, std::int32_t count,
                             auto&& image) {
            const double xi = x[i], yi = y[i];
            std::int32_t* __restrict oj = rj.data();
            double* __restrict osx = rsx.data();
            double* __restrict osy = rsy.data();
            std::size_t e = end;
            for (std::int32_t t = 0; t < count; ++t) {
                const std::int32_t k = cand[t];
                double dx = xi - x[k];
                double dy = yi - y[k];
                double sx, sy;
                image(dx, dy, sx, sy);
                oj[e] = k;
                osx[e] = sx;
                osy[e] = sy;
                e += static_cast<std::size_t>((k > i) & (dx * dx + dy * dy < cut2));
            }
            end = e;
        };
        auto test = [&](std::int32_t i, const std::int32_t* cand, std::int32_t count) {
            if (box.sheared) {
                // Lees-Edwards: the image of k above (below) the box is shifted by +offset
                // (-offset) in x; shift_x holds the whole x shift at the build (the offset
                // moves on: the engines take the minimum image with the current offset).
                test_with(i, cand, count, [&](double& dx, double& dy, double& sx, double& sy) {
                    sy = dy > half_ly ? -ly : (dy < -half_ly ? ly : 0.0);
                    const double so =
                        dy > half_ly ? -box.offset : (dy < -half_ly ? box.offset : 0.0);
                    dx += so;
                    sx = so - lx * std::nearbyint(dx / lx);
                    dx += sx - so;
                    dy += sy;
                });
                return;
            }
            // (the image shift as in the all-pairs path: |d + s| <= l/2)
            test_with(i, cand, count, [&](double& dx, double& dy, double& sx, double& sy) {
                sx = dx > half_lx ? -lx : (dx < -half_lx ? lx : 0.0);
                sy = periodic_y ? (dy > half_ly ? -ly : (dy < -half_ly ? ly : 0.0)) : 0.0;
                dx += sx;
                dy += sy;
            });
        };
        constexpr std::int32_t kWidth = 16; // fixed copy width (cell_items_ is padded by it)
        std::int32_t cand[3 * 3 * kWidth + 3 * kWidth];
        for (std::int32_t i = i0; i < i1; ++i) {
            const std::size_t first = end;
            if (all_pairs) {
                room(static_cast<std::size_t>(n));
                for (std::int32_t k = i + 1; k < n; ++k)
                    cand[0] = k, test(i, cand, 1);
            } else {
                // (Wrapped by comparison, not %.)
                const int c = cell_of_[i];
                const int cy = cell_y_[i], cx = c - cy * ncx;
                std::int32_t count = 0;
                // Appends the items [lo, hi): kWidth at a time, the excess overwritten.
                auto gather = [&](std::int32_t lo, std::int32_t hi) {
                    for (std::int32_t q = lo; q < hi; q += kWidth) {
                        std::memcpy(cand + count, cell_items_.data() + q,
                                    sizeof(std::int32_t) * kWidth);
                        count += std::min(kWidth, hi - q);
                        if (count > 3 * 3 * kWidth) { // (a crowded stencil: test in chunks)
                            room(static_cast<std::size_t>(count));
                            test(i, cand, count);
                            count = 0;
                        }
                    }
                };
                for (int oy = -1; oy <= 1; ++oy) {
                    int yy = cy + oy;
                    if (yy < 0 || yy >= ncy) {
                        if (!periodic_y) continue;
                        yy += yy < 0 ? ncy : -ncy;
                        if (box.sheared) {
                            // Across the sliding seam: k's image is at x_k +- offset, so the
                            // columns within the cutoff of x_i -+ offset (at most three).
                            const double xs = x[i] + (oy > 0 ? -box.offset : box.offset);
                            const int c0 = static_cast<int>(std::floor((xs - cutoff) / cwx_));
                            const int c1 = static_cast<int>(std::floor((xs + cutoff) / cwx_));
                            const int row = yy * ncx;
                            for (int cc = c0; cc <= c1; ++cc) {
                                const int xx = ((cc % ncx) + ncx) % ncx;
                                gather(cell_start_[row + xx], cell_start_[row + xx + 1]);
                            }
                            continue;
                        }
                    }
                    // The row's three cells as item ranges: one range away from the x seam
                    // (the cells are consecutive).
                    const int row = yy * ncx;
                    if (cx > 0 && cx < ncx - 1) {
                        gather(cell_start_[row + cx - 1], cell_start_[row + cx + 2]);
                    } else {
                        for (int ox = -1; ox <= 1; ++ox) {
                            int xx = cx + ox;
                            if (xx < 0)
                                xx += ncx;
                            else if (xx >= ncx)
                                xx -= ncx;
                            gather(cell_start_[row + xx], cell_start_[row + xx + 1]);
                        }
                    }
                }
                room(static_cast<std::size_t>(count));
                test(i, cand, count);
            }
            // k ascending within each row (a small insertion sort of (k, sx, sy)): the
            // history carried below looks pairs up in their rows.
            const std::size_t last = end;
            for (std::size_t a = first + 1; a < last; ++a) {
                const auto jj = rj[a];
                const double sx = rsx[a], sy = rsy[a];
                std::size_t b = a;
                while (b > first && rj[b - 1] > jj) {
                    rj[b] = rj[b - 1];
                    rsx[b] = rsx[b - 1];
                    rsy[b] = rsy[b - 1];
                    --b;
                }
                rj[b] = jj;
                rsx[b] = sx;
                rsy[b] = sy;
            }
            new_start_[i + 1] = static_cast<std::int32_t>(last - first);
        }
        rj.resize(end);
        rsx.resize(end);
        rsy.resize(end);
    };
    new_j_.clear();
    new_sx_.clear();
    new_sy_.clear();
    if (threads > 1 && n >= 2 * threads) {
        // Contiguous blocks of particles, one per thread, concatenated in order: the same
        // list as one thread builds.
        if (static_cast<int>(part_j_.size()) < threads) {
            part_j_.resize(static_cast<std::size_t>(threads));
            part_sx_.resize(static_cast<std::size_t>(threads));
            part_sy_.resize(static_cast<std::size_t>(threads));
        }
#pragma omp parallel for schedule(static, 1) num_threads(threads)
        for (int t = 0; t < threads; ++t) {
            auto& pj = part_j_[static_cast<std::size_t>(t)];
            auto& psx = part_sx_[static_cast<std::size_t>(t)];
            auto& psy = part_sy_[static_cast<std::size_t>(t)];
            pj.clear();
            psx.clear();
            psy.clear();
            rows(static_cast<std::int32_t>(std::int64_t{n} * t / threads),
                 static_cast<std::int32_t>(std::int64_t{n} * (t + 1) / threads), pj, psx, psy);
        }
        for (int t = 0; t < threads; ++t) {
            const auto& pj = part_j_[static_cast<std::size_t>(t)];
            new_j_.insert(new_j_.end(), pj.begin(), pj.end());
            const auto& psx = part_sx_[static_cast<std::size_t>(t)];
            new_sx_.insert(new_sx_.end(), psx.begin(), psx.end());
            const auto& psy = part_sy_[static_cast<std::size_t>(t)];
            new_sy_.insert(new_sy_.end(), psy.begin(), psy.end());
        }
    } else {
        rows(0, n, new_j_, new_sx_, new_sy_);
    }
    for (std::int32_t i = 0; i < n; ++i)
        new_start_[i + 1] += new_start_[i];

    // Carry the contact history of pairs present in both lists.
    // (Into reused buffers: fresh ones of this size cost page faults at every rebuild.)
    const std::size_t m = new_j_.size();
    auto& nst = new_stretch_;
    auto& nct = new_ct_;
    auto& nfn = new_fn_;
    auto& nft = new_ft_;
    auto& ntouch = new_touching_;
    // (The history is read at scattered slots in the contact pass: huge pages, with room to
    // grow so that the buffers are not reallocated at every rebuild.)
    for (auto* v : {&nst, &nct, &nfn, &nft})
        if (v->capacity() < m) core::reserve_huge_pages(*v, m + m / 4);
    if (ntouch.capacity() < m) core::reserve_huge_pages(ntouch, m + m / 4);
    nst.assign(m, 0.0);
    nct.assign(m, 0.0);
    nfn.assign(m, 0.0);
    nft.assign(m, 0.0);
    ntouch.assign(m, 0);
    if (start.size() == static_cast<std::size_t>(n) + 1) {
        // Only a touching pair's history is ever read again (a pair that separates has its
        // stretch reset, and the rest is rewritten at its next touch), so only those are
        // carried: found by a scan of the flags, each one's row by bisection of the old
        // starts, its slot in the new row by a short search.  (Merging every row cost more
        // than the rest of the build: a branchy pass over all N rows.)
        // (A pair added after the last build has its lower index in extra_i.)
        const std::size_t m_old = j.size(), rows_old = row_pairs();
        for (std::size_t a = 0; a < m_old; ++a) {
            if (!touching[a]) continue;
            const auto slot = static_cast<std::int32_t>(a);
            const auto i =
                a >= rows_old
                    ? extra_i[a - rows_old]
                    : static_cast<std::int32_t>(std::upper_bound(start.begin(), start.end(), slot) -
                                                start.begin() - 1);
            for (std::int32_t b = new_start_[i]; b < new_start_[i + 1]; ++b)
                if (new_j_[b] == j[a]) {
                    nst[b] = stretch[a];
                    nct[b] = ct_prev[a];
                    ntouch[b] = touching[a];
                    nfn[b] = fn[a];
                    nft[b] = ft[a];
                    break;
                }
        }
    }
    extra_i.clear();
    start.swap(new_start_);
    j.swap(new_j_);
    shift_x.swap(new_sx_);
    shift_y.swap(new_sy_);
    stretch.swap(nst);
    ct_prev.swap(nct);
    touching.swap(ntouch);
    fn.swap(nfn);
    ft.swap(nft);
}

} // namespace gs::dem
