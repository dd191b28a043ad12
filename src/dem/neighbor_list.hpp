#pragma once
// Cell list + Verlet list with a skin (half list, i < j, j ascending for each i) and the
// per-pair contact history stored beside each pair.  The history is carried across rebuilds
// by merging the old and new sorted lists, so the force loop never looks anything up.
#include "dem/boundary.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace gs::dem {

// A touching pair's history, carried to a new numbering of the disks (a sort, a new local set
// of a rank): the disks a < b and the scalars of the pair (the same when i and j swap).
struct CarriedPair {
    std::int32_t a, b;
    double stretch, ct_prev, fn, ft;
};

struct NeighborList {
    // CSR: pairs of particle i are [start[i], start[i+1]).
    std::vector<std::int32_t> start;
    std::vector<std::int32_t> j;
    std::vector<double> shift_x, shift_y; // periodic image shift: x_i - x_j + shift = separation
    // Contact history of each pair.
    std::vector<double> stretch; // tangential spring stretch w_t
    std::vector<double> ct_prev; // tangential contact velocity at the previous step (AB2)
    std::vector<std::uint8_t> touching;
    // Last evaluated forces of touching pairs (for statistics and stresses).
    std::vector<double> fn, ft;

    // Pairs added after the build (the lazy engine's re-anchored disks, lazy_engine.cpp):
    // the slots from row_pairs() on, with their lower index in extra_i (j holds the higher).
    std::vector<std::int32_t> extra_i;

    std::size_t pairs() const { return j.size(); }
    std::size_t row_pairs() const {
        return start.empty() ? 0 : static_cast<std::size_t>(start.back());
    }
    // The list replaced by the carried pairs alone (sorted by (a, b)) over n disks, for the
    // next build() to take their history from; in place (the buffers keep their capacity).
    void assign_carried(const std::vector<CarriedPair>& pairs, std::size_t n);
    // Appends the pair (i, k), i < k, with no history; returns its slot.
    std::int32_t add_pair(std::int32_t i, std::int32_t k, double sx, double sy);
    // The cells of the last build (or bin()).  Every particle within the cutoff of (x, y)
    // (x in [0, lx)) then lies in one of cells_near(x, y): up to 9 indices into out, their
    // count returned.  A box too small for cells has one cell, 0, holding everything.
    int cell_count() const { return all_pairs_ ? 1 : ncx_ * ncy_; }
    int cell_of(double x, double y) const {
        if (all_pairs_) return 0;
        const int cx = std::clamp(static_cast<int>(x / cwx_), 0, ncx_ - 1);
        const int cy = std::clamp(static_cast<int>((y + 0.5 * ly_) / cwy_), 0, ncy_ - 1);
        return cy * ncx_ + cx;
    }
    int cells_near(double x, double y, int out[9]) const {
        if (all_pairs_) {
            out[0] = 0;
            return 1;
        }
        const int c = cell_of(x, y), cy = c / ncx_, cx = c - cy * ncx_;
        int count = 0;
        for (int oy = -1; oy <= 1; ++oy) {
            int yy = cy + oy;
            if (yy < 0 || yy >= ncy_) {
                if (!periodic_y_) continue;
                yy += yy < 0 ? ncy_ : -ncy_;
            }
            for (int ox = -1; ox <= 1; ++ox)
                out[count++] = yy * ncx_ + (cx + ox + ncx_) % ncx_;
        }
        return count;
    }
    // Lees-Edwards re-anchoring: the cells holding every build position within reach_x in x
    // and one cell height in y of (x, y) (x in [0, lx), y in the box), the rows across the
    // sliding seam shifted by the build's offset; deduplicated, into out.
    void cells_within(double x, double y, double reach_x, std::vector<int>& out) const;
    // f(k) for the particles of cell c, ascending.
    template <class F>
    void for_each_in_cell(int c, F&& f) const {
        if (all_pairs_) {
            for (std::int32_t k = 0; k < n_; ++k)
                f(k);
            return;
        }
        for (std::int32_t q = cell_start_[c]; q < cell_start_[c + 1]; ++q)
            f(cell_items_[q]);
    }
    void build(const std::vector<double>& x, const std::vector<double>& y, const Box& box,
               double cutoff, int threads = 1);
    // Only the cells of build() (for for_each_near), from the given positions; the pairs are
    // left as they are (a restored checkpoint's list).
    void bin(const std::vector<double>& x, const std::vector<double>& y, const Box& box,
             double cutoff);

  private:
    int ncx_ = 0, ncy_ = 0, n_ = 0;
    double cwx_ = 1, cwy_ = 1, ly_ = 0, lx_ = 0;
    bool periodic_y_ = false, all_pairs_ = true;
    bool sheared_ = false;
    double offset_ = 0; // Lees-Edwards offset of the build
    std::vector<std::int32_t> cell_start_, cell_items_, cell_of_, cell_y_;
    std::vector<std::int32_t> new_start_, new_j_;
    std::vector<double> new_sx_, new_sy_;
    std::vector<double> new_stretch_, new_ct_, new_fn_, new_ft_;
    std::vector<std::uint8_t> new_touching_;
    std::vector<std::int32_t> fill_;
    std::vector<std::vector<std::int32_t>> part_j_;
    std::vector<std::vector<double>> part_sx_, part_sy_;
};

} // namespace gs::dem
