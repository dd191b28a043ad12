// The homogeneous states of the kinetic theory (kinetic/homogeneous_states.hpp) against what
// they claim: the uniform shear state makes the energy equation's source vanish (viscous
// heating = collisional dissipation, both from the library's own coefficient functions), and
// Haff's law is the solution of the cooling equation (integrated here by RK4).
#include "kinetic/homogeneous_states.hpp"
#include "kinetic/jenkins_richman.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gs::kinetic;

namespace {
const Closures kJR{};
Closures printed() {
    Closures c;
    c.chi.model = DissipationModel::printed;
    return c;
}
} // namespace

TEST(HomogeneousStates, UniformShearBalancesViscousHeatingAndDissipation) {
    for (const Closures& c : {kJR, printed()})
        for (double nu : {0.05, 0.121, 0.3, 0.6})
            for (double e : {0.5, 0.798, 0.95})
                for (double rate : {0.01, 1.0}) {
                    const auto s = uniform_shear_state(nu, e, c);
                    const double theta = s.theta * rate * rate;
                    const auto tc = jenkins_richman(nu, e, c);
                    // -P_yx du/dy with P_yx = -(eta/2) theta^1/2 du/dy
                    const double heating = 0.5 * tc.eta * std::sqrt(theta) * rate * rate;
                    const double chi = collisional_dissipation(nu, theta, 0.0, e, c);
                    EXPECT_NEAR(heating, chi, 1e-12 * chi) << nu << " " << e;
                    EXPECT_NEAR(s.p_xy * rate * rate, -0.5 * tc.eta * std::sqrt(theta) * rate,
                                1e-12 * std::fabs(s.p_xy) * rate * rate);
                    EXPECT_NEAR(s.p_yy * rate * rate, tc.p * theta, 1e-12 * tc.p * theta);
                }
}

TEST(HomogeneousStates, PrintedDissipationGivesTwiceTheShearTemperature) {
    // chi as printed is half of Jenkins-Richman's (docs/kinetic.md): theta doubles, P_xy
    // grows by sqrt 2.
    for (double nu : {0.05, 0.2})
        for (double e : {0.7, 0.885}) {
            const auto jr = uniform_shear_state(nu, e, kJR),
                       pr = uniform_shear_state(nu, e, printed());
            EXPECT_NEAR(pr.theta / jr.theta, 2.0, 1e-12);
            EXPECT_NEAR(pr.p_xy / jr.p_xy, std::sqrt(2.0), 1e-12);
        }
}

TEST(HomogeneousStates, HaffLawSolvesTheCoolingEquation) {
    // (nu/2) d theta/dt = -chi(nu, theta), integrated by RK4 against the closed form.
    for (const Closures& c : {kJR, printed()}) {
        const double nu = 0.1, e = 0.885, theta0 = 2.0;
        const double t0 = haff_time(nu, e, theta0, c);
        auto rate = [&](double th) {
            return -2.0 / nu * collisional_dissipation(nu, th, 0.0, e, c);
        };
        double th = theta0;
        const double h = t0 / 2000;
        for (int k = 0; k < 6000; ++k) {
            const double k1 = rate(th), k2 = rate(th + 0.5 * h * k1), k3 = rate(th + 0.5 * h * k2),
                         k4 = rate(th + h * k3);
            th += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
        const double t = 6000 * h;
        EXPECT_NEAR(th, theta0 / ((1 + t / t0) * (1 + t / t0)), 1e-9 * theta0);
    }
}

TEST(HomogeneousStates, HaffTimeIsTheEnskogCoolingTime) {
    // t0 = 2 / zeta0 with the 2D Enskog zeta0 = sqrt(pi) (1 - e^2) n sigma g sqrt(T0/m)
    // (sigma = m = 1, n = 4 nu / pi, T = theta / 2): Jenkins-Richman's chi is the Enskog loss.
    const double pi = 3.14159265358979323846;
    for (double nu : {0.05, 0.1, 0.3})
        for (double e : {0.7, 0.885}) {
            const double theta0 = 2.0, g = kJR.g.value(nu, e);
            const double zeta0 =
                std::sqrt(pi) * (1 - e * e) * (4 * nu / pi) * g * std::sqrt(0.5 * theta0);
            EXPECT_NEAR(haff_time(nu, e, theta0, kJR), 2.0 / zeta0, 1e-12 * 2.0 / zeta0);
        }
}

TEST(HomogeneousStates, NoSteadyShearOrCoolingWithoutDissipation) {
    EXPECT_THROW(uniform_shear_state(0.1, 1.0, kJR), std::domain_error);
    EXPECT_THROW(haff_time(0.1, 1.0, 1.0, kJR), std::domain_error);
    EXPECT_THROW(haff_time(0.1, 0.9, 0.0, kJR), std::domain_error);
}
