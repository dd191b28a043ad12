// Validation (label `validate`, not in the default suite): the shift of the collisional
// pressure by the soft contacts.  The overlap of a collision scales as v / sqrt(2 k_n), i.e.
// as s = sqrt(theta / k_n); the measured collisional pressure relative to the hard-disk
// equation of state is measured at theta = 1 and theta = 1/4 (k_n = 1.2e4, nu = 0.3, four
// seeds each) and extrapolated linearly in s to hard disks.  docs/fields.md has the numbers.
#include "equilibrium_gas.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace gs;

TEST(EquilibriumPressureValidate, SoftContactShiftOfTheCollisionalPressure) {
    auto mean_ratio = [](double theta, double t_measure) {
        double r = 0, r2 = 0;
        const int seeds = 4;
        for (int s = 0; s < seeds; ++s) {
            const auto m = test::measure_equilibrium_pressure(
                2000, 0.3, theta, 1.2e4, 4.0 / std::sqrt(theta), t_measure, 10, 100 + s);
            r += m.collisional_ratio() / seeds;
            r2 += m.collisional_ratio() * m.collisional_ratio() / seeds;
        }
        const double se = std::sqrt(std::max(0.0, r2 - r * r) / (seeds - 1));
        return std::pair<double, double>{r, se};
    };
    const auto [r1, e1] = mean_ratio(1.0, 15.0);
    const auto [r4, e4] = mean_ratio(0.25, 30.0);
    const double s1 = std::sqrt(1.0 / 1.2e4), s4 = std::sqrt(0.25 / 1.2e4);
    const double slope = (r1 - r4) / (s1 - s4);
    const double hard = r4 - slope * s4;
    std::printf("collisional pressure / hard-disk theory at nu = 0.3: theta = 1: %.4f +- %.4f; "
                "theta = 1/4: %.4f +- %.4f; extrapolated to hard disks: %.4f; slope per "
                "sqrt(theta/k_n): %.3g\n",
                r1, e1, r4, e4, hard, slope);
    RecordProperty("ratio_theta1", std::to_string(r1));
    RecordProperty("ratio_theta025", std::to_string(r4));
    RecordProperty("ratio_hard_disks", std::to_string(hard));
    // soft contacts lower the collisional pressure, and the hard-disk limit agrees with the
    // equation of state within the statistical error of the extrapolation
    EXPECT_LT(r1, r4 + 2 * std::hypot(e1, e4));
    EXPECT_NEAR(hard, 1.0, 3 * std::hypot(2 * e4, e1) + 0.01);
}
