#pragma once
// Sums over the particle samples that fall into one bin (slab or cell), accumulated over the
// samples of a time window, and the coarse-grained fields they give (docs/fields.md):
// number of centres, mean velocity u = <c> (the paper's v: the mean of c_i, docs/paper-readings.md
// D12) and the fluctuation tensor <(c - u_loc)(c - u_loc)> about the local mean velocity
//     u_loc(r) = u + G (r - r_bar),
// the bin's mean plus its gradient G (from the neighbouring bins) times the distance from the
// bin's centroid r_bar, so that a linear velocity field (rigid translation, uniform shear)
// has no fluctuation.  Positions are relative to the bin centre (small numbers: no loss of
// precision in the covariances).
namespace gs::fields {

struct Vec2 {
    double x = 0, y = 0;
};

// A 2x2 tensor; for a gradient, ab = d u_a / d r_b.
struct Tensor2 {
    double xx = 0, xy = 0, yx = 0, yy = 0;
};

struct BinMoments {
    double n = 0;                                      // particle samples
    double rx = 0, ry = 0, rxx = 0, rxy = 0, ryy = 0;  // sums of r and r r (r from the bin centre)
    double cx = 0, cy = 0, cxx = 0, cxy = 0, cyy = 0;  // sums of c and c c
    double cx_rx = 0, cx_ry = 0, cy_rx = 0, cy_ry = 0; // sums of c_a r_b

    void add(double dx, double dy, double vx, double vy) {
        n += 1;
        rx += dx;
        ry += dy;
        rxx += dx * dx;
        rxy += dx * dy;
        ryy += dy * dy;
        cx += vx;
        cy += vy;
        cxx += vx * vx;
        cxy += vx * vy;
        cyy += vy * vy;
        cx_rx += vx * dx;
        cx_ry += vx * dy;
        cy_rx += vy * dx;
        cy_ry += vy * dy;
    }
    BinMoments& operator+=(const BinMoments& o);
    bool empty() const { return n <= 0; }
    // Mean velocity (zero for an empty bin).
    Vec2 mean_velocity() const;
    // Centroid of the samples relative to the bin centre (zero for an empty bin).
    Vec2 centroid() const;
    // <(c - u_loc)_a (c - u_loc)_b> per particle sample for the local mean with gradient
    // `grad` (symmetric; xy == yx).  Negative round-off on the diagonal is clipped to zero.
    Tensor2 fluctuation(const Tensor2& grad) const;
};

} // namespace gs::fields
