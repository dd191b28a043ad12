#pragma once
// Bins of the coarse graining (docs/fields.md): slabs of width ~sigma across y (the 1D
// profiles, averaged over x) and sigma x sigma cells (the 2D fields).  A grid tiles its
// interval exactly: the requested width is adjusted to length / round(length / width).
#include <algorithm>
#include <cmath>

namespace gs::fields {

struct SlabGrid {
    double y_min = 0;      // lower edge of slab 0
    double width = 1;      // slab width
    int n = 1;             // number of slabs
    bool periodic = false; // periodic in y (no walls): indices wrap instead of clamping

    // n = max(1, round(length / requested_width)), width = length / n.
    static SlabGrid spanning(double y_min, double length, double requested_width, bool periodic) {
        SlabGrid g;
        g.y_min = y_min;
        g.n = std::max(1, static_cast<int>(std::lround(length / requested_width)));
        g.width = length / g.n;
        g.periodic = periodic;
        return g;
    }
    double length() const { return n * width; }
    double centre(int k) const { return y_min + (k + 0.5) * width; }
    // Slab holding y: wrapped when periodic, else clamped to [0, n) (a centre on the far edge
    // belongs to the last slab).
    int index(double y) const { return fold(static_cast<int>(std::floor((y - y_min) / width))); }
    // y relative to the centre of the slab holding it.  Periodic: the centre of its image on
    // the unbounded line, so a disk a little past the seam (positions are wrapped only at
    // neighbour-list rebuilds) has the offset of its image, not one of about a box length.
    double offset(double y) const {
        const int k = static_cast<int>(std::floor((y - y_min) / width));
        return y - centre(periodic ? k : fold(k));
    }
    // An index on the unbounded slab line mapped onto the grid.
    int fold(int k) const {
        if (periodic) {
            k %= n;
            return k < 0 ? k + n : k;
        }
        return std::clamp(k, 0, n - 1);
    }
};

// Cells: periodic in x on [0, lx), y as a SlabGrid.
struct CellGrid {
    double lx = 1; // period in x
    int nx = 1;    // cells in x; cell width lx / nx
    SlabGrid y;    // rows

    static CellGrid spanning(double lx, double requested_width, const SlabGrid& rows) {
        CellGrid g;
        g.lx = lx;
        g.nx = std::max(1, static_cast<int>(std::lround(lx / requested_width)));
        g.y = rows;
        return g;
    }
    double hx() const { return lx / nx; }
    double centre_x(int i) const { return (i + 0.5) * hx(); }
    // Cell column of x (any real x, wrapped into [0, lx)).
    int column(double x) const {
        int i = static_cast<int>(std::floor(x / hx()));
        i %= nx;
        return i < 0 ? i + nx : i;
    }
    int cells() const { return nx * y.n; }
};

} // namespace gs::fields
