#include "core/paper_values.hpp"
#include "finite_difference.hpp"
#include "kinetic/radial_distribution.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

using namespace gs::kinetic;
using gs::kinetic::testing::fd_step;
using gs::kinetic::testing::five_point_derivative;

namespace {
std::vector<double> sample_fractions() {
    std::vector<double> nus;
    for (double nu = 0.001; nu < 0.81; nu *= 1.07)
        nus.push_back(nu);
    // dense sampling through the blend and up to the divergence
    for (double nu = 0.66; nu < 0.81; nu += 0.0037)
        nus.push_back(nu);
    nus.push_back(0.81);
    nus.push_back(0.001);
    return nus;
}
} // namespace

TEST(RadialDistribution, DerivativeMatchesFiniteDifference) {
    for (double e : {gs::paper::restitution, 0.5, 1.0}) {
        for (double nu : sample_fractions()) {
            const double h = fd_step(nu);
            const double fd =
                five_point_derivative([&](double x) { return radial_distribution(x, e); }, nu, h);
            const double an = radial_distribution_derivative(nu, e);
            EXPECT_NEAR(an, fd, 1e-7 * (std::abs(an) + radial_distribution(nu, e) / nu))
                << "nu = " << nu << " e = " << e;
        }
    }
}

TEST(RadialDistribution, SecondDerivativeMatchesFiniteDifference) {
    for (double e : {gs::paper::restitution, 1.0}) {
        for (double nu : sample_fractions()) {
            const double h = fd_step(nu);
            const double fd = five_point_derivative(
                [&](double x) { return radial_distribution_derivative(x, e); }, nu, h);
            const double an = radial_distribution_second_derivative(nu, e);
            EXPECT_NEAR(an, fd,
                        1e-7 * (std::abs(an) + std::abs(radial_distribution_derivative(nu, e)) /
                                                   std::min(nu, close_packing_fraction - nu)))
                << "nu = " << nu << " e = " << e;
        }
    }
}

TEST(RadialDistribution, DiluteLimitIsOne) {
    // g -> 1 as nu -> 0 with slope g_c'(0) = 25/16 (the g_f tail is suppressed by ~e^-63).
    for (double nu : {1e-12, 1e-8, 1e-5}) {
        EXPECT_NEAR(radial_distribution(nu, gs::paper::restitution), 1.0 + 25.0 / 16.0 * nu, 1e-9);
        EXPECT_TRUE(std::isfinite(radial_distribution_derivative(nu, gs::paper::restitution)));
        EXPECT_TRUE(
            std::isfinite(radial_distribution_second_derivative(nu, gs::paper::restitution)));
    }
    EXPECT_NEAR(radial_distribution_derivative(1e-9, gs::paper::restitution), 25.0 / 16.0, 1e-6);
}

TEST(RadialDistribution, BlendAroundNu0) {
    const double e = gs::paper::restitution;
    // At nu_0 the logistic weight is 1/2: g is the mean of g_c and g_f.
    const double nu0 = blend_centre_fraction;
    EXPECT_DOUBLE_EQ(radial_distribution_blend_weight(nu0), 0.5);
    EXPECT_NEAR(radial_distribution(nu0, e),
                0.5 * (radial_distribution_dilute(nu0) + radial_distribution_dense(nu0, e)), 1e-13);
    // Ten widths below nu_0 it is g_c, ten above it is g_f (weight e^-10 = 4.5e-5).
    const double below = nu0 - 10 * blend_width, above = nu0 + 10 * blend_width;
    const double wtail = 1.0 / (1.0 + std::exp(10.0));
    EXPECT_NEAR(
        radial_distribution(below, e), radial_distribution_dilute(below),
        1.01 * wtail *
            std::abs(radial_distribution_dense(below, e) - radial_distribution_dilute(below)));
    EXPECT_NEAR(
        radial_distribution(above, e), radial_distribution_dense(above, e),
        1.01 * wtail *
            std::abs(radial_distribution_dense(above, e) - radial_distribution_dilute(above)));
    // Near nu_c g diverges like w g_f with g_f ~ 2 / ((1 + e)(nu_c - nu)), so
    // (1 + e)(nu_c - nu) g / 2 -> w(nu_c) = 1 - 2.1e-5 (the g_c share stays finite).
    const double nu = close_packing_fraction - 1e-8;
    const double w_c = 1.0 / (1.0 + std::exp(-(close_packing_fraction - nu0) / blend_width));
    EXPECT_NEAR(radial_distribution(nu, e) * (1 + e) * (close_packing_fraction - nu) / 2.0, w_c,
                1e-7);
}

TEST(RadialDistribution, OutsideRangeThrows) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (double nu : {0.0, -0.1, close_packing_fraction, 0.9, 1.0, nan}) {
        EXPECT_THROW(radial_distribution(nu, gs::paper::restitution), std::domain_error) << nu;
        EXPECT_THROW(radial_distribution_derivative(nu, gs::paper::restitution), std::domain_error)
            << nu;
        EXPECT_THROW(radial_distribution_second_derivative(nu, gs::paper::restitution),
                     std::domain_error)
            << nu;
    }
    EXPECT_THROW(radial_distribution(0.3, 1.2), std::domain_error);
    EXPECT_THROW(radial_distribution(0.3, -0.1), std::domain_error);
    try {
        radial_distribution(0.9, gs::paper::restitution);
        FAIL();
    } catch (const std::domain_error& err) {
        EXPECT_NE(std::string(err.what()).find("0.82"), std::string::npos) << err.what();
    }
}
