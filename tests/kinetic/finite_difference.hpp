#pragma once
// Five-point central difference, used to check the analytic derivatives.
#include <algorithm>

#include "kinetic/radial_distribution.hpp"

namespace gs::kinetic::testing {
// Step small against every scale of the model: nu itself, the distance to nu_c, and the
// blend width m_0.
inline double fd_step(double nu) {
    return 1e-3 * std::min({nu, close_packing_fraction - nu, blend_width});
}
template <class F>
double five_point_derivative(F f, double x, double h) {
    return (-f(x + 2 * h) + 8 * f(x + h) - 8 * f(x - h) + f(x - 2 * h)) / (12 * h);
}
} // namespace gs::kinetic::testing
