// The Johnson-Jackson wall closure, eqs. (8.4), (8.6), (8.7): signs and identities, for each
// radial distribution (the closure's g enters through Omega = nu g theta^(1/2)).
#include "core/paper_values.hpp"
#include "kinetic/radial_distribution.hpp"
#include "kinetic/wall_conditions.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

using namespace gs::kinetic;

TEST(JohnsonJackson, ForceOpposesSlipAndEnergyIdentitiesHold) {
    JohnsonJacksonWall wall{gs::paper::roughness, gs::paper::hardness, std::numbers::pi / 4};
    const double e = gs::paper::restitution;
    for (auto model : {RadialDistributionModel::volfson, RadialDistributionModel::henderson,
                       RadialDistributionModel::torquato})
        for (double uw : {1.0, -1.0}) {
            for (double ux : {-1.3, -0.4, 0.2, 0.9, 1.5}) {
                const double nu = 0.13, theta = 0.7;
                const Closures cl{RadialDistribution{model}, {}};
                const auto x = johnson_jackson_exchange(wall, uw, nu, ux, theta, e, cl);
                const double omega = nu * cl.g.value(nu, e) * std::sqrt(theta);
                EXPECT_NEAR(x.collision_frequency, omega, 1e-15);
                // eq. (8.4): |F| = (pi/4) phi Omega |u_sl|, opposing the slip
                EXPECT_NEAR(std::abs(x.shear_force),
                            std::numbers::pi / 4 * gs::paper::roughness * omega * std::abs(ux - uw),
                            1e-14);
                EXPECT_LE(x.shear_force * (ux - uw), 0.0);
                // the wall's work = slip heating + work on the gas' mean flow
                EXPECT_NEAR(x.work, x.slip_heating + x.shear_force * ux, 1e-14);
                EXPECT_GE(x.slip_heating, 0.0);
                // eq. (8.7) and (8.6)
                EXPECT_NEAR(x.dissipation,
                            std::numbers::pi / 4 * gs::paper::hardness * omega * theta, 1e-14);
                EXPECT_NEAR(x.heat_into_gas, x.slip_heating - x.dissipation, 1e-15);
                // the coefficients the steady theory uses are the same closure
                const auto wc = wall_coefficients(wall, nu, e, cl);
                EXPECT_NEAR(wc.friction * std::sqrt(theta) * (uw - ux), x.shear_force, 1e-15);
                EXPECT_NEAR(wc.loss * std::pow(theta, 1.5), x.dissipation, 1e-15);
            }
        }
}

TEST(JohnsonJackson, NoSlipMeansNoForceAndOnlyDissipation) {
    JohnsonJacksonWall wall{gs::paper::roughness, gs::paper::hardness};
    const auto x = johnson_jackson_exchange(wall, 1.0, 0.2, 1.0, 0.5, 0.9, {});
    EXPECT_EQ(x.shear_force, 0.0);
    EXPECT_EQ(x.slip_heating, 0.0);
    EXPECT_GT(x.dissipation, 0.0);
    EXPECT_LT(x.heat_into_gas, 0.0);
}
