// The linear modes of the homogeneous cooling state (docs/stability.md section 2).
#include "kinetic/homogeneous_states.hpp"
#include "kinetic/jenkins_richman.hpp"
#include "stability/homogeneous_cooling.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

using namespace gs;
using namespace gs::stability;

namespace {
std::vector<kinetic::Closures> all_closures() {
    std::vector<kinetic::Closures> v;
    for (auto g :
         {kinetic::RadialDistributionModel::volfson, kinetic::RadialDistributionModel::henderson,
          kinetic::RadialDistributionModel::torquato})
        for (auto chi :
             {kinetic::DissipationModel::jenkins_richman, kinetic::DissipationModel::printed}) {
            kinetic::Closures c;
            c.g.model = g;
            c.chi.model = chi;
            v.push_back(c);
        }
    return v;
}
} // namespace

// K' (added to the kinetic library for the linearisation) against a five-point difference of K.
TEST(HcsModes, DissipationDerivativeMatchesFiniteDifference) {
    for (const auto& cl : all_closures())
        for (double e : {0.5, 0.798, 0.99})
            for (double nu : {0.01, 0.121, 0.3, 0.6, 0.75}) {
                const double h = 1e-4 * std::min(nu, 0.82 - nu);
                auto K = [&](double x) {
                    return kinetic::uniform_dissipation_coefficient(x, e, cl);
                };
                const double fd =
                    (-K(nu + 2 * h) + 8 * K(nu + h) - 8 * K(nu - h) + K(nu - 2 * h)) / (12 * h);
                EXPECT_NEAR(kinetic::uniform_dissipation_coefficient_derivative(nu, e, cl), fd,
                            1e-7 * std::abs(fd))
                    << "nu " << nu << " e " << e;
            }
}

// The closed forms of L_perp and L_par (derived in docs/stability.md) against the bisected
// zero of the eigenvalues of the 4x4 linearised problem: to 1e-6.
TEST(HcsModes, CriticalSizesMatchTheirClosedForms) {
    int n = 0;
    for (const auto& cl : all_closures())
        for (double e : {0.7, 0.8, 0.8854, 0.95, 0.99})
            for (double nu : {0.02, 0.05, 0.121, 0.2, 0.3, 0.5, 0.7}) {
                const auto a = hcs_critical_sizes(nu, e, cl);
                const auto b = hcs_critical_sizes_numerical(nu, e, cl);
                EXPECT_NEAR(b.shear / a.shear, 1.0, 1e-6) << "nu " << nu << " e " << e;
                EXPECT_NEAR(b.heat / a.heat, 1.0, 1e-6) << "nu " << nu << " e " << e;
                EXPECT_LT(a.shear, a.heat); // the vortices go first
                ++n;
            }
    EXPECT_EQ(n, 6 * 5 * 7);
}

// k = 0: the shear and the longitudinal velocity grow at K/nu (a velocity relative to the thermal
// speed theta_H^(1/2)), a homogeneous change of density is neutral, and a temperature
// perturbation decays at K/nu: Haff's law shifted in time, theta_H(t + dt)/theta_H(t) - 1 =
// -2 dt/(t0 + t) = -2 (dt/t0) exp(-K tau/nu) with tau = (nu/K) ln(1 + t/t0).
TEST(HcsModes, LongWaveLimitIsHaffsLaw) {
    kinetic::Closures cl;
    const double nu = 0.121, e = 0.798;
    const double K = kinetic::uniform_dissipation_coefficient(nu, e, cl);
    const auto m = hcs_modes(nu, e, cl, 1e-7);
    EXPECT_NEAR(m.shear, K / nu, 1e-9 * K / nu);
    EXPECT_NEAR(m.longitudinal[0].real(), K / nu, 1e-6 * K / nu);
    EXPECT_NEAR(m.longitudinal[1].real(), 0.0, 1e-6 * K / nu);
    EXPECT_NEAR(m.longitudinal[2].real(), -K / nu, 1e-6 * K / nu);
    // The Haff-clock decay rate from Haff's law itself, by a finite difference in tau.
    const double t0 = kinetic::haff_time(nu, e, 1.0, cl);
    auto rel_shift = [&](double tau) {
        const double t = t0 * std::expm1(K * tau / nu), dt = 1e-6 * t0;
        return std::pow(1 + t / t0, 2) / std::pow(1 + (t + dt) / t0, 2) - 1;
    };
    const double rate = std::log(rel_shift(20.0) / rel_shift(10.0)) / 10.0;
    EXPECT_NEAR(rate, m.longitudinal[2].real(), 1e-5 * K / nu);
}

// Dilute limit: k_par^2 / k_perp^2 -> eta_0 / (4 kappa_0).
TEST(HcsModes, DiluteRatioOfCriticalWavenumbers) {
    kinetic::Closures cl;
    for (double e : {0.7, 0.9}) {
        const auto s = hcs_critical_sizes(1e-5, e, cl);
        const auto c = kinetic::jenkins_richman(1e-5, e, cl);
        const double ratio = std::pow(s.k_heat / s.k_shear, 2);
        EXPECT_NEAR(ratio, c.eta / (4 * c.kappa), 1e-3 * ratio);
    }
}

// Both critical sizes diverge like (1 - e^2)^(-1/2) at e -> 1 (K ~ 1 - e^2).
TEST(HcsModes, CriticalSizesDivergeAtElasticLimit) {
    kinetic::Closures cl;
    const double nu = 0.121;
    const auto a = hcs_critical_sizes(nu, 0.999, cl), b = hcs_critical_sizes(nu, 0.9999, cl);
    const double expect = std::sqrt((1 - 0.999 * 0.999) / (1 - 0.9999 * 0.9999));
    EXPECT_NEAR(b.shear / a.shear, expect, 2e-3 * expect);
    EXPECT_NEAR(b.heat / a.heat, expect, 2e-3 * expect);
}
