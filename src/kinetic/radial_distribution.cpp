#include "kinetic/radial_distribution.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace gs::kinetic {

void check_kinetic_domain(double nu, double e, const char* who) {
    if (!(nu > 0.0 && nu < close_packing_fraction))
        throw std::domain_error(fmt::format(
            "{}: area fraction nu = {} is outside the kinetic model's range (0, nu_c = {})", who,
            nu, close_packing_fraction));
    if (!(e >= 0.0 && e <= 1.0))
        throw std::domain_error(fmt::format("{}: restitution e = {} is outside [0, 1]", who, e));
}

double radial_distribution_dilute(double nu) {
    const double s = 1.0 - nu;
    return (1.0 - 7.0 * nu / 16.0) / (s * s);
}
double radial_distribution_dilute_derivative(double nu) {
    const double s = 1.0 - nu;
    return (25.0 - 7.0 * nu) / (16.0 * s * s * s);
}
double radial_distribution_dilute_second_derivative(double nu) {
    const double s = 1.0 - nu;
    return (34.0 - 7.0 * nu) / (8.0 * s * s * s * s);
}

namespace {
// Free volume D(nu) = sqrt(nu_c nu) - nu so that g_f = 1 / ((1 + e) D), written as
// sqrt(nu) (nu_c - nu) / (sqrt(nu_c) + sqrt(nu)): nu_c - nu is exact near nu_c (Sterbenz), so D
// keeps full relative precision where g diverges.
double free_volume(double nu) {
    const double s = std::sqrt(nu);
    return s * (close_packing_fraction - nu) / (std::sqrt(close_packing_fraction) + s);
}
double free_volume_derivative(double nu) {
    return 0.5 * std::sqrt(close_packing_fraction / nu) - 1.0;
}
double free_volume_second_derivative(double nu) {
    return -0.25 * std::sqrt(close_packing_fraction / nu) / nu;
}
// Both logistic weights computed without cancellation: w and 1 - w.
struct BlendWeights {
    double w, one_minus_w, dw, d2w;
};
BlendWeights blend(double nu) {
    const double x = (nu - blend_centre_fraction) / blend_width;
    BlendWeights b{};
    b.w = 1.0 / (1.0 + std::exp(-x));
    b.one_minus_w = 1.0 / (1.0 + std::exp(x));
    b.dw = b.w * b.one_minus_w / blend_width;
    b.d2w = b.dw * (b.one_minus_w - b.w) / blend_width;
    return b;
}
} // namespace

double radial_distribution_dense(double nu, double e) {
    return 1.0 / ((1.0 + e) * free_volume(nu));
}
double radial_distribution_dense_derivative(double nu, double e) {
    const double d = free_volume(nu);
    return -free_volume_derivative(nu) / ((1.0 + e) * d * d);
}
double radial_distribution_dense_second_derivative(double nu, double e) {
    const double d = free_volume(nu);
    const double d1 = free_volume_derivative(nu) / d; // D'/D, kept as a ratio (no D^3 underflow)
    const double d2 = free_volume_second_derivative(nu) / d;
    return (2.0 * d1 * d1 - d2) / ((1.0 + e) * d);
}

double radial_distribution_blend_weight(double nu) {
    return blend(nu).w;
}

// eq. (CS-f)
double radial_distribution(double nu, double e) {
    check_kinetic_domain(nu, e, "radial_distribution");
    const BlendWeights b = blend(nu);
    double g = b.one_minus_w * radial_distribution_dilute(nu);
    if (b.w > 0.0) g += b.w * radial_distribution_dense(nu, e);
    return g;
}

// d/dnu of eq. (CS-f): g' = (1 - w) g_c' + w g_f' + (g_f - g_c) w'.
double radial_distribution_derivative(double nu, double e) {
    check_kinetic_domain(nu, e, "radial_distribution_derivative");
    const BlendWeights b = blend(nu);
    double dg = b.one_minus_w * radial_distribution_dilute_derivative(nu) -
                b.dw * radial_distribution_dilute(nu);
    if (b.w > 0.0)
        dg += b.w * radial_distribution_dense_derivative(nu, e) +
              b.dw * radial_distribution_dense(nu, e);
    return dg;
}

// d^2/dnu^2 of eq. (CS-f): g'' = (1 - w) g_c'' - 2 w' g_c' - w'' g_c + w g_f'' + 2 w' g_f' +
// w'' g_f.
double radial_distribution_second_derivative(double nu, double e) {
    check_kinetic_domain(nu, e, "radial_distribution_second_derivative");
    const BlendWeights b = blend(nu);
    double d2g = b.one_minus_w * radial_distribution_dilute_second_derivative(nu) -
                 2.0 * b.dw * radial_distribution_dilute_derivative(nu) -
                 b.d2w * radial_distribution_dilute(nu);
    if (b.w > 0.0)
        d2g += b.w * radial_distribution_dense_second_derivative(nu, e) +
               2.0 * b.dw * radial_distribution_dense_derivative(nu, e) +
               b.d2w * radial_distribution_dense(nu, e);
    return d2g;
}

} // namespace gs::kinetic
