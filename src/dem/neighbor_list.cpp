#include "dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace gs::dem {

namespace {
inline double image_shift(double d, double l) {
    // shift s such that |d + s| <= l/2
    if (d > 0.5 * l) return -l;
    if (d < -0.5 * l) return l;
    return 0.0;
}
} // namespace

void NeighborList::build(const std::vector<double>& x, const std::vector<double>& y, const Box& box,
                         double cutoff) {
    const auto n = static_cast<std::int32_t>(x.size());
    const double cut2 = cutoff * cutoff;
    const int ncx = static_cast<int>(std::floor(box.lx / cutoff));
    const int ncy = static_cast<int>(std::floor(box.ly / cutoff));
    new_start_.assign(static_cast<std::size_t>(n) + 1, 0);
    new_j_.clear();
    new_sx_.clear();
    new_sy_.clear();

    auto consider = [&](std::int32_t i, std::int32_t k) {
        double dx = x[i] - x[k];
        double dy = y[i] - y[k];
        const double sx = image_shift(dx, box.lx);
        const double sy = box.periodic_y ? image_shift(dy, box.ly) : 0.0;
        dx += sx;
        dy += sy;
        if (dx * dx + dy * dy < cut2) {
            new_j_.push_back(k);
            new_sx_.push_back(sx);
            new_sy_.push_back(sy);
        }
    };

    if (ncx < 3 || ncy < 3) {
        // Tiny box: all pairs.
        for (std::int32_t i = 0; i < n; ++i) {
            for (std::int32_t k = i + 1; k < n; ++k)
                consider(i, k);
            new_start_[i + 1] = static_cast<std::int32_t>(new_j_.size());
        }
    } else {
        // Counting sort of particles into cells.
        const double cwx = box.lx / ncx, cwy = box.ly / ncy;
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
        cell_items_.resize(static_cast<std::size_t>(n));
        {
            auto& fill = fill_;
            fill.assign(cell_start_.begin(), cell_start_.end() - 1);
            for (std::int32_t i = 0; i < n; ++i)
                cell_items_[fill[cell_of_[i]]++] = i;
        }
        // (Wrapped by comparison, not %: nine integer divisions per particle were most of
        // the cost of a build.)
        for (std::int32_t i = 0; i < n; ++i) {
            const int c = cell_of_[i];
            const int cy = cell_y_[i], cx = c - cy * ncx;
            const std::size_t first = new_j_.size();
            for (int oy = -1; oy <= 1; ++oy) {
                int yy = cy + oy;
                if (yy < 0 || yy >= ncy) {
                    if (!box.periodic_y) continue;
                    yy += yy < 0 ? ncy : -ncy;
                }
                for (int ox = -1; ox <= 1; ++ox) {
                    int xx = cx + ox;
                    if (xx < 0)
                        xx += ncx;
                    else if (xx >= ncx)
                        xx -= ncx;
                    const int cc = yy * ncx + xx;
                    for (int q = cell_start_[cc]; q < cell_start_[cc + 1]; ++q) {
                        const std::int32_t k = cell_items_[q];
                        if (k > i) consider(i, k);
                    }
                }
            }
            // j ascending within each i, so the history merge below is a linear pass.
            const std::size_t last = new_j_.size();
            if (last - first > 1) {
                // small insertion sort of (j, sx, sy)
                for (std::size_t a = first + 1; a < last; ++a) {
                    const auto jj = new_j_[a];
                    const double sx = new_sx_[a], sy = new_sy_[a];
                    std::size_t b = a;
                    while (b > first && new_j_[b - 1] > jj) {
                        new_j_[b] = new_j_[b - 1];
                        new_sx_[b] = new_sx_[b - 1];
                        new_sy_[b] = new_sy_[b - 1];
                        --b;
                    }
                    new_j_[b] = jj;
                    new_sx_[b] = sx;
                    new_sy_[b] = sy;
                }
            }
            new_start_[i + 1] = static_cast<std::int32_t>(last);
        }
    }

    // Carry the contact history of pairs present in both lists.
    // (Into reused buffers: fresh ones of this size cost page faults at every rebuild.)
    const std::size_t m = new_j_.size();
    auto& nst = new_stretch_;
    auto& nct = new_ct_;
    auto& nfn = new_fn_;
    auto& nft = new_ft_;
    auto& ntouch = new_touching_;
    nst.assign(m, 0.0);
    nct.assign(m, 0.0);
    nfn.assign(m, 0.0);
    nft.assign(m, 0.0);
    ntouch.assign(m, 0);
    if (start.size() == static_cast<std::size_t>(n) + 1) {
        for (std::int32_t i = 0; i < n; ++i) {
            std::int32_t a = start[i], ae = start[i + 1];
            for (std::int32_t b = new_start_[i]; b < new_start_[i + 1] && a < ae; ++b) {
                while (a < ae && j[a] < new_j_[b])
                    ++a;
                if (a < ae && j[a] == new_j_[b]) {
                    nst[b] = stretch[a];
                    nct[b] = ct_prev[a];
                    ntouch[b] = touching[a];
                    nfn[b] = fn[a];
                    nft[b] = ft[a];
                }
            }
        }
    }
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
