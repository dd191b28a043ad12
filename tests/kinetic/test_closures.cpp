// The closure families of the kinetic library (kinetic/closures.hpp): each radial distribution
// against its closed form, its low-density limit and its derivatives; the two forms of the
// collisional dissipation against an independent numerical evaluation of the Enskog energy
// loss of hard disks (docs/kinetic.md derives it in closed form).
#include "core/paper_values.hpp"
#include "finite_difference.hpp"
#include "kinetic/closures.hpp"
#include "kinetic/jenkins_richman.hpp"

#include "core/error.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

using namespace gs::kinetic;
using gs::kinetic::testing::five_point_derivative;

namespace {
constexpr double pi = std::numbers::pi;
const RadialDistributionModel kModels[] = {RadialDistributionModel::volfson,
                                           RadialDistributionModel::henderson,
                                           RadialDistributionModel::torquato};
double henderson_closed_form(double nu) {
    return (1 - 7 * nu / 16) / ((1 - nu) * (1 - nu));
}
// A finite-difference step small against nu, the distance to the singular fraction, the
// paper's blend width and (Torquato) the distance to the kink at nu_f.
double step(double nu, const RadialDistribution& g) {
    double s = std::min({nu, g.singular_fraction() - nu, blend_width});
    if (g.model == RadialDistributionModel::torquato)
        s = std::min(s, std::abs(nu - torquato_freezing_fraction));
    return 1e-3 * s;
}
std::vector<double> fractions(const RadialDistribution& g) {
    std::vector<double> v;
    for (double nu = 0.001; nu < g.singular_fraction() - 0.005; nu *= 1.09)
        v.push_back(nu);
    return v;
}
} // namespace

TEST(Closures, HendersonIsItsClosedForm) {
    const RadialDistribution g{RadialDistributionModel::henderson};
    for (double nu : {1e-6, 0.05, 0.121, 0.3, 0.6, 0.85, 0.95})
        EXPECT_NEAR(g.value(nu, gs::paper::restitution), henderson_closed_form(nu),
                    1e-14 * henderson_closed_form(nu));
    // it is the g_c of the paper's blend, which dominates below the blend
    EXPECT_NEAR(g.value(0.3, gs::paper::restitution),
                RadialDistribution{}.value(0.3, gs::paper::restitution), 1e-12);
    EXPECT_EQ(g.singular_fraction(), 1.0);
}

TEST(Closures, TorquatoIsHendersonBelowFreezingAndDivergesAtRandomClosePacking) {
    const RadialDistribution g{RadialDistributionModel::torquato};
    const double nf = 0.69, nc = 0.82; // Torquato (1995) for disks
    for (double nu : {0.01, 0.2, 0.5, 0.689})
        EXPECT_NEAR(g.value(nu, 0.8), henderson_closed_form(nu), 1e-14 * henderson_closed_form(nu));
    const double amplitude = henderson_closed_form(nf) * (nc - nf);
    for (double nu : {0.7, 0.75, 0.8, 0.819, 0.82 - 1e-9})
        EXPECT_NEAR(g.value(nu, 0.8), amplitude / (nc - nu), 1e-12 * amplitude / (nc - nu)) << nu;
    // continuous at nu_f; a kink there (the slope jumps from g_H' to g_H/(nu_c - nu_f))
    for (double d : {1e-4, 1e-6, 1e-8})
        EXPECT_NEAR(g.value(nf + d, 0.8), g.value(nf - d, 0.8), 60 * 2 * d);
    EXPECT_NEAR(g.derivative(nf - 1e-12, 0.8), (25 - 7 * nf) / (16 * std::pow(1 - nf, 3)), 1e-9);
    EXPECT_NEAR(g.derivative(nf + 1e-12, 0.8), henderson_closed_form(nf) / (nc - nf), 1e-6);
    // the divergence: (nu_c - nu) g -> g_H(nu_f) (nu_c - nu_f)
    EXPECT_NEAR((nc - (nc - 1e-10)) * g.value(nc - 1e-10, 0.8), amplitude, 1e-5 * amplitude);
    EXPECT_EQ(g.singular_fraction(), nc);
}

TEST(Closures, EveryRadialDistributionHasTheHardDiskLowDensityLimit) {
    // g -> 1 + (25/16) nu: Henderson's coefficient, within 0.2 % of the exact one from the
    // third virial coefficient of hard disks, B3/B2^2 = 4/3 - sqrt(3)/pi: (g - 1)/nu -> 2 B3/B2^2
    // with Z = 1 + 2 nu g (an independent literature constant).
    const double exact = 2 * (4.0 / 3 - std::sqrt(3.0) / pi);
    EXPECT_NEAR(25.0 / 16, exact, 2e-3 * exact);
    for (auto m : kModels) {
        const RadialDistribution g{m};
        for (double nu : {1e-9, 1e-7, 1e-5}) {
            // second order: 34/16 nu; rounding of g - 1: 2.2e-16/nu
            EXPECT_NEAR((g.value(nu, gs::paper::restitution) - 1) / nu, 25.0 / 16,
                        3 * nu + 5e-16 / nu)
                << to_string(m);
            EXPECT_NEAR(g.derivative(nu, gs::paper::restitution), 25.0 / 16, 1e-3) << to_string(m);
        }
    }
}

TEST(Closures, DerivativesOfEveryRadialDistributionMatchFiniteDifferences) {
    for (auto m : kModels) {
        const RadialDistribution g{m};
        for (double e : {gs::paper::restitution, 1.0}) {
            for (double nu : fractions(g)) {
                const double h = step(nu, g);
                if (h <= 0) continue;
                const double fd1 =
                    five_point_derivative([&](double x) { return g.value(x, e); }, nu, h);
                const double fd2 =
                    five_point_derivative([&](double x) { return g.derivative(x, e); }, nu, h);
                const double scale = 1.0 / std::min(nu, g.singular_fraction() - nu);
                EXPECT_NEAR(g.derivative(nu, e), fd1,
                            1e-7 * (std::abs(fd1) + g.value(nu, e) * scale))
                    << to_string(m) << " nu " << nu;
                EXPECT_NEAR(g.second_derivative(nu, e), fd2,
                            1e-6 * (std::abs(fd2) + std::abs(g.derivative(nu, e)) * scale))
                    << to_string(m) << " nu " << nu;
            }
        }
    }
}

TEST(Closures, TheCoefficientsUseTheChosenRadialDistribution) {
    // p = nu [1 + (1 + e) nu g]/2 with the closure's g; the analytic nu-derivatives of every
    // coefficient agree with finite differences for each g.
    for (auto m : kModels) {
        const Closures cl{RadialDistribution{m}, {}};
        for (double nu : {0.05, 0.3, 0.6, 0.75}) {
            const double e = 0.8, g = cl.g.value(nu, e);
            const auto c = jenkins_richman(nu, e, cl);
            EXPECT_NEAR(c.p, 0.5 * nu * (1 + (1 + e) * nu * g), 1e-15);
            const double h = step(nu, cl.g);
            const auto d = jenkins_richman_derivative(nu, e, cl);
            const double fd = five_point_derivative(
                [&](double x) { return jenkins_richman(x, e, cl).eta; }, nu, h);
            EXPECT_NEAR(d.eta, fd, 1e-7 * (std::abs(fd) + c.eta / nu)) << to_string(m);
            const double fdl = five_point_derivative(
                [&](double x) { return jenkins_richman(x, e, cl).lambda; }, nu, h);
            EXPECT_NEAR(d.lambda, fdl, 1e-6 * (std::abs(fdl) + std::abs(c.lambda) / nu))
                << to_string(m);
        }
    }
    // the coefficients differ between closures where the g differ (dense), not where they agree
    const Closures tq{RadialDistribution{RadialDistributionModel::torquato}, {}};
    EXPECT_NEAR(jenkins_richman(0.3, 0.8, tq).eta, jenkins_richman(0.3, 0.8, {}).eta, 1e-9);
    EXPECT_GT(std::abs(jenkins_richman(0.75, 0.8, tq).p / jenkins_richman(0.75, 0.8, {}).p - 1),
              0.1);
}

TEST(Closures, DomainAndNames) {
    for (auto m : kModels) {
        const RadialDistribution g{m};
        EXPECT_EQ(parse_radial_distribution(to_string(m)), m);
        EXPECT_THROW(g.value(g.singular_fraction(), 0.8), std::domain_error);
        EXPECT_THROW(g.value(0.0, 0.8), std::domain_error);
        EXPECT_THROW(g.value(0.5, 1.5), std::domain_error);
        EXPECT_THROW(jenkins_richman(g.singular_fraction() + 0.01, 0.8, {g, {}}),
                     std::domain_error);
        EXPECT_NO_THROW(jenkins_richman(g.singular_fraction() - 1e-6, 0.8, {g, {}}));
    }
    // Henderson's g is finite beyond the paper's nu_c = 0.82
    EXPECT_NO_THROW(
        jenkins_richman(0.9, 0.8, {RadialDistribution{RadialDistributionModel::henderson}, {}}));
    for (auto m : {DissipationModel::jenkins_richman, DissipationModel::printed})
        EXPECT_EQ(parse_dissipation(to_string(m)), m);
    try {
        parse_radial_distribution("carnahan");
        FAIL();
    } catch (const gs::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("torquato"), std::string::npos) << e.what();
    }
    EXPECT_THROW(parse_dissipation("half"), gs::InputError);
    EXPECT_EQ(describe(Closures{}), "g=volfson chi=jenkins_richman");
}

// The Enskog energy loss of inelastic hard disks, integrated numerically: per unit area and
// time, (1/2) n^2 g sigma  int d^2G phi(G) int dtheta (G.k)_+  (m/4)(1 - e^2) (G.k)^2, phi the
// Maxwellian of the relative velocity (variance 2T per component, T per unit mass).  No closed
// form enters; in the paper's units (chi in rho_p U^3/(8 sigma), theta = T/(U^2/8)) it must equal
// Jenkins-Richman's chi* = sqrt(2/pi)(1 - e^2) nu^2 g theta^(3/2), twice the printed one.
TEST(Closures, JenkinsRichmanDissipationIsTheEnskogEnergyLossOfHardDisks) {
    const double T = 0.7;                                 // per unit mass, simulation units
    const double m = 1, sigma = 1, U = 2, rho_p = 4 / pi; // rho_p = 4 m / (pi sigma^2)
    // angular integral A(G) = int dtheta max(0, G cos theta)^3 by the trapezoidal rule
    const int n_theta = 4096;
    double a1 = 0; // A(G) / G^3
    for (int k = 0; k < n_theta; ++k)
        a1 += std::pow(std::max(0.0, std::cos(2 * pi * k / n_theta)), 3) * 2 * pi / n_theta;
    // radial integral of 2 pi G phi(G) G^3 A1, phi(G) = exp(-G^2/(4T)) / (4 pi T), Simpson
    const int n_g = 20000;
    const double g_max = 14 * std::sqrt(2 * T), dg = g_max / n_g;
    double moment = 0;
    for (int i = 0; i <= n_g; ++i) {
        const double G = i * dg;
        const double w = (i == 0 || i == n_g) ? 1 : (i % 2 ? 4 : 2);
        moment += w * 2 * pi * G * std::exp(-G * G / (4 * T)) / (4 * pi * T) * G * G * G;
    }
    moment *= dg / 3;
    const double loss_integral = a1 * moment; // int d^2G phi int dtheta (G.k)_+^3
    for (double nu : {0.05, 0.121, 0.4}) {
        for (double e : {0.5, 0.8854}) {
            const double g = RadialDistribution{}.value(nu, e);
            const double n = 4 * nu / (pi * sigma * sigma);
            const double loss = 0.5 * n * n * g * sigma * (m / 4) * (1 - e * e) * loss_integral;
            const double chi_star = loss / (rho_p * U * U * U / (8 * sigma));
            const double theta = T / (U * U / 8);
            const double jr = collisional_dissipation(nu, theta, 0.0, e, {});
            EXPECT_NEAR(chi_star, jr, 1e-9 * jr) << "nu " << nu << " e " << e;
            const Closures printed{{}, Dissipation{DissipationModel::printed}};
            EXPECT_NEAR(collisional_dissipation(nu, theta, 0.0, e, printed), 0.5 * chi_star,
                        1e-9 * jr);
            // the 2D Enskog cooling rate zeta = sqrt(pi)(1 - e^2) n sigma g sqrt(T/m):
            // loss = zeta n m T
            const double zeta = std::sqrt(pi) * (1 - e * e) * n * sigma * g * std::sqrt(T / m);
            EXPECT_NEAR(loss, zeta * n * m * T, 1e-9 * loss);
        }
    }
}
