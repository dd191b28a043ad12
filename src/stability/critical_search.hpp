#pragma once
// The wavenumber where a growth rate s(k) that is positive at long waves turns negative:
// a scan in log k from k = 1e-6 upwards (factor 1.25) to the first sign change, then bisection
// to a relative width rel_tol.  Returns 0 when s is not positive at k = 1e-6 (no long-wave
// instability) and throws std::runtime_error when s stays positive up to k = 1e3.
#include <cmath>
#include <stdexcept>

namespace gs::stability {

template <class F>
double last_unstable_wavenumber(F growth, double rel_tol = 1e-10) {
    double lo = 1e-6;
    if (!(growth(lo) > 0)) return 0.0;
    double hi = lo;
    while (growth(hi) > 0) {
        lo = hi;
        hi *= 1.25;
        if (hi > 1e3) throw std::runtime_error("last_unstable_wavenumber: unstable up to k = 1e3");
    }
    while (hi - lo > rel_tol * hi)
        (growth(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
    return 0.5 * (lo + hi);
}

} // namespace gs::stability
