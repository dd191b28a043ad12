#pragma once
// Periodic wrapping shared by the DEM engines.
#include <cmath>

namespace gs::dem {

// x mod l in [0, l).  One subtraction or addition where that is exact (Sterbenz: x in
// [l, 2l) or (-l, 0)), which gives fmod's bits, else fmod (about 30 ns: it was a visible
// cost when every disk is wrapped at every rebuild).
inline double wrap(double x, double l) {
    if (x >= 0) {
        if (x < l) return x;
        if (x < 2 * l) return x - l;
    } else if (x > -l) {
        return x + l;
    }
    x = std::fmod(x, l);
    return x < 0 ? x + l : x;
}

} // namespace gs::dem
