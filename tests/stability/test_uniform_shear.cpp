// The linear modes of the uniform shear flow (docs/stability.md section 3).
#include "kinetic/homogeneous_states.hpp"
#include "kinetic/jenkins_richman.hpp"
#include "stability/uniform_shear.hpp"
#include "steady/steady_equation.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

using namespace gs;
using namespace gs::stability;

// (ln R)' of the closed form against a difference of the steady theory's own R(nu)
// (steady::uniform_shear_epsilon), and the sign rule: unstable at long waves iff R' > 0.
TEST(UsfModes, LayeringCriterionIsTheSlopeOfTheUniformShearEpsilon) {
    for (auto chi :
         {kinetic::DissipationModel::jenkins_richman, kinetic::DissipationModel::printed})
        for (double e : {0.7, 0.836, 0.95})
            for (double nu : {0.05, 0.121, 0.2, 0.35, 0.45, 0.6}) {
                kinetic::Closures cl;
                cl.chi.model = chi;
                const double h = 1e-5;
                const double fd = (std::log(steady::uniform_shear_epsilon(nu + h, e, cl)) -
                                   std::log(steady::uniform_shear_epsilon(nu - h, e, cl))) /
                                  (2 * h);
                const auto r = layering_critical(nu, e, cl);
                EXPECT_NEAR(r.log_epsilon_slope, fd, 1e-6 * (1 + std::abs(fd)));
                EXPECT_EQ(r.unstable, fd > 0);
                // the long-wave growth rate has the sign of R'
                const double s = layering_modes(nu, e, cl, 2e-3)[0].real();
                EXPECT_EQ(s > 0, r.unstable) << "nu " << nu << " e " << e << " s " << s;
            }
}

// k_c from det M(0, k) = 0 (closed form) against the bisected zero of the eigenvalues: 1e-6.
TEST(UsfModes, CriticalWavenumberMatchesClosedForm) {
    int unstable = 0;
    for (auto chi :
         {kinetic::DissipationModel::jenkins_richman, kinetic::DissipationModel::printed})
        for (double e : {0.6, 0.7, 0.8, 0.8854, 0.95})
            for (double nu : {0.35, 0.4, 0.5, 0.6, 0.7}) {
                kinetic::Closures cl;
                cl.chi.model = chi;
                const auto r = layering_critical(nu, e, cl);
                const double kn = layering_critical_wavenumber_numerical(nu, e, cl);
                ASSERT_TRUE(r.unstable) << "nu " << nu << " e " << e;
                EXPECT_NEAR(kn / r.k_c, 1.0, 1e-6) << "nu " << nu << " e " << e;
                EXPECT_GT(r.growth_fastest, 0);
                EXPECT_LT(r.k_fastest, r.k_c);
                ++unstable;
            }
    EXPECT_EQ(unstable, 50);
}

// k = 0: the temperature relaxes at the rate of the homogeneous energy balance
// (nu/2) dtheta/dt = (eta/2) theta^(1/2) gamma^2 - K theta^(3/2), linearised at its fixed point
// (kinetic::uniform_shear_state), -eta gamma^2/(nu theta_0^(1/2)); the other three vanish.
TEST(UsfModes, LongWaveLimitIsTheHomogeneousEnergyBalance) {
    kinetic::Closures cl;
    const double nu = 0.121, e = 0.798;
    const auto c = kinetic::jenkins_richman(nu, e, cl);
    const double th = kinetic::uniform_shear_state(nu, e, cl).theta;
    const double K = kinetic::uniform_dissipation_coefficient(nu, e, cl);
    auto f = [&](double t) {
        return 2.0 / nu * (0.5 * c.eta * std::sqrt(t) - K * t * std::sqrt(t));
    };
    const double dfdth = (f(th * (1 + 1e-6)) - f(th * (1 - 1e-6))) / (2e-6 * th);
    const auto s = layering_modes(nu, e, cl, 1e-6);
    EXPECT_NEAR(s[3].real(), dfdth, 1e-6 * std::abs(dfdth));
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(std::abs(s[i]), 0.0, 1e-4);
}

// The shearing wave: RK4 converged (halving the step changes the gain by < 1e-6), and the
// transient (algebraic) amplification grows with the wavelength: the y-velocity of a long wave
// is turned into x-velocity, delta u_x = -gamma t delta u_y, for as long as k_y(t) stays small.
TEST(UsfModes, ShearingWaveAmplificationConvergesAndGrowsWithTheWavelength) {
    kinetic::Closures cl;
    const double nu = 0.121, e = 0.798;
    const auto a = shearing_wave_amplification(nu, e, cl, 2 * std::numbers::pi / 180, 20.0, 4000);
    const auto b = shearing_wave_amplification(nu, e, cl, 2 * std::numbers::pi / 180, 20.0, 8000);
    EXPECT_NEAR(a.max_gain, b.max_gain, 1e-6 * b.max_gain);
    const auto s = shearing_wave_amplification(nu, e, cl, 2 * std::numbers::pi / 20, 20.0);
    const auto l = shearing_wave_amplification(nu, e, cl, 2 * std::numbers::pi / 3000, 20.0);
    EXPECT_LT(s.max_gain, b.max_gain);
    EXPECT_LT(b.max_gain, l.max_gain);
    EXPECT_GT(l.max_gain, 5.0);
    // every wave decays in the end: over a long enough window the end-to-end gain is < 1
    const auto far = shearing_wave_amplification(nu, e, cl, 2 * std::numbers::pi / 180, 100.0);
    EXPECT_LT(far.final_gain, 1e-3);
}
