// The eigenvalues against the growth of a small perturbation integrated with the nonlinear
// hydro on a periodic (HCS) or sheared-periodic (USF) domain: within 2 % (docs/stability.md
// section 7).
#include "stability/homogeneous_cooling.hpp"
#include "stability/time_integration_check.hpp"
#include "stability/uniform_shear.hpp"

#include <cmath>

#include <gtest/gtest.h>

using namespace gs;
using namespace gs::stability;

namespace {
void expect_match(const GrowthCheck& g) {
    EXPECT_LT(g.relative_error, 0.02) << g.state << " " << g.mode << " k " << g.k << " predicted "
                                      << g.predicted << " measured " << g.measured;
    // the perturbation grew or decayed by a factor e^2 at least: the window means something
    EXPECT_GT(std::abs(std::log(g.amplitude_end / g.amplitude_start)), 2.0);
}
} // namespace

TEST(TimeIntegration, HcsShearModeUnstableAndStable) {
    kinetic::Closures cl;
    const double nu = 0.121, e = 0.798;
    const auto c = hcs_critical_sizes(nu, e, cl);
    const auto u = hcs_growth_by_time_integration(nu, e, cl, HcsMode::shear, 0.5 * c.k_shear);
    EXPECT_GT(u.predicted, 0);
    expect_match(u);
    const auto s = hcs_growth_by_time_integration(nu, e, cl, HcsMode::shear, 2.0 * c.k_shear);
    EXPECT_LT(s.predicted, 0);
    expect_match(s);
}

TEST(TimeIntegration, HcsHeatModeUnstable) {
    kinetic::Closures cl;
    const double nu = 0.121, e = 0.798;
    const auto c = hcs_critical_sizes(nu, e, cl);
    const auto u = hcs_growth_by_time_integration(nu, e, cl, HcsMode::heat, 0.5 * c.k_heat);
    EXPECT_GT(u.predicted, 0);
    expect_match(u);
}

TEST(TimeIntegration, UsfLayeringUnstableAndStable) {
    kinetic::Closures cl;
    const auto r = layering_critical(0.5, 0.7, cl);
    ASSERT_TRUE(r.unstable);
    const auto u = usf_growth_by_time_integration(0.5, 0.7, cl, r.k_fastest);
    EXPECT_GT(u.predicted, 0);
    expect_match(u);
    const auto s = usf_growth_by_time_integration(0.121, 0.798, cl, 0.1);
    EXPECT_LT(s.predicted, 0);
    expect_match(s);
}
