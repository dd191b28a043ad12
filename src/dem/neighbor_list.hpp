#pragma once
// Cell list + Verlet list with a skin (half list, i < j, j ascending for each i) and the
// per-pair contact history stored beside each pair.  The history is carried across rebuilds
// by merging the old and new sorted lists, so the force loop never looks anything up.
#include <cstdint>
#include <vector>

namespace gs::dem {

struct Box {
    double lx = 0, ly = 0;   // x periodic on [0, lx); y on [-ly/2, ly/2]
    bool periodic_y = false; // no walls: periodic in y as well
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

    std::size_t pairs() const { return j.size(); }

    // Rebuilds from positions (x must lie in [0, lx), y in the box) with the given cutoff
    // (pair distance below which a pair is listed), keeping the history of pairs that
    // stay listed.  Uses a cell list (O(N)); falls back to all pairs for tiny boxes.
    // `threads` > 1 searches blocks of particles concurrently (the same list).
    void build(const std::vector<double>& x, const std::vector<double>& y, const Box& box,
               double cutoff, int threads = 1);

  private:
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
