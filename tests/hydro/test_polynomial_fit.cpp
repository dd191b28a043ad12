// Parity polynomial fits (the paper's initial condition, Fig. 5 caption) and initial profiles.
#include "hydro/initial_profile.hpp"
#include "hydro/polynomial_fit.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

using namespace gs::hydro;

namespace {
std::vector<double> slab_centres() { // DEM slabs of width sigma on [-90, 90]
    std::vector<double> y;
    for (int i = 0; i < 180; ++i)
        y.push_back(-89.5 + i);
    return y;
}
} // namespace

TEST(PolynomialFit, RecoversEvenAndOddPolynomialsExactly) {
    const auto y = slab_centres();
    // nu-like even polynomial up to y^6 and u-like odd one up to y^5 (coefficients of the size
    // a DEM profile gives: the y^6 term is ~0.1 at the wall).
    const std::vector<double> ce{0.3, -2.0e-5, 3.0e-9, -1.5e-13};
    const std::vector<double> co{0.012, -1.0e-7, 2.0e-11};
    std::vector<double> fe, fo;
    for (double v : y) {
        fe.push_back(ce[0] + ce[1] * v * v + ce[2] * std::pow(v, 4) + ce[3] * std::pow(v, 6));
        fo.push_back(co[0] * v + co[1] * std::pow(v, 3) + co[2] * std::pow(v, 5));
    }
    const auto re = fit_parity_polynomial(y, fe, Parity::even, 6, 90.0);
    const auto ro = fit_parity_polynomial(y, fo, Parity::odd, 5, 90.0);
    ASSERT_EQ(re.polynomial.coefficients.size(), 4u);
    ASSERT_EQ(ro.polynomial.coefficients.size(), 3u);
    for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(re.polynomial.coefficients[k], ce[k], 1e-10 * std::abs(ce[k]));
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(ro.polynomial.coefficients[k], co[k], 1e-10 * std::abs(co[k]));
    EXPECT_LT(re.rms_residual, 1e-13);
    EXPECT_LT(ro.rms_residual, 1e-13);
    EXPECT_EQ(re.polynomial.powers(), (std::vector<int>{0, 2, 4, 6}));
    EXPECT_EQ(ro.polynomial.powers(), (std::vector<int>{1, 3, 5}));
}

TEST(PolynomialFit, LeastSquaresRemovesTheOtherParityAndNoise) {
    // f = even part + odd contamination + noise: the even fit must return the even part's
    // least-squares projection; on a symmetric grid the odd part is orthogonal to it.
    const auto y = slab_centres();
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 1e-3);
    std::vector<double> f;
    for (double v : y)
        f.push_back(0.2 + 1e-5 * v * v + 3e-3 * v + noise(rng));
    const auto r = fit_parity_polynomial(y, f, Parity::even, 2, 90.0);
    EXPECT_NEAR(r.polynomial.coefficients[0], 0.2, 5e-4);
    EXPECT_NEAR(r.polynomial.coefficients[1], 1e-5, 2e-7);
    // residual = the odd part's rms plus the noise
    double odd_rms = 0.0;
    for (double v : y)
        odd_rms += (3e-3 * v) * (3e-3 * v);
    odd_rms = std::sqrt(odd_rms / y.size());
    EXPECT_NEAR(r.rms_residual, std::sqrt(odd_rms * odd_rms + 1e-6), 0.05 * odd_rms);
}

TEST(PolynomialFit, RejectsBadInput) {
    const auto y = slab_centres();
    std::vector<double> f(y.size(), 1.0);
    EXPECT_THROW(fit_parity_polynomial(y, f, Parity::even, 5, 90.0), std::invalid_argument);
    EXPECT_THROW(fit_parity_polynomial(y, f, Parity::odd, 4, 90.0), std::invalid_argument);
    EXPECT_THROW(fit_parity_polynomial({0.0, 1.0}, {1.0, 2.0}, Parity::even, 6, 90.0),
                 std::invalid_argument);
    EXPECT_THROW(fit_parity_polynomial(y, {1.0}, Parity::even, 2, 90.0), std::invalid_argument);
}

TEST(InitialProfile, AnalyticProfileHasTheMeanAreaFractionExactly) {
    HydroGrid g{180.0, 180};
    const auto p = analytic_initial_profile(g, 0.121, 0.05, 1.0, 1.0);
    double m = 0.0;
    for (int j = 0; j < g.nodes(); ++j)
        m += g.weight(j) * g.spacing() * p.nu[j];
    EXPECT_NEAR(m / g.channel_width, 0.121, 1e-15);
    EXPECT_DOUBLE_EQ(p.u_x.front(), -1.0);
    EXPECT_DOUBLE_EQ(p.u_x.back(), 1.0);
    EXPECT_DOUBLE_EQ(p.nu.front(), p.nu.back()); // symmetric
}

TEST(InitialProfile, DemFitEvaluatesOnTheGridAndInterpolationIsLinear) {
    const auto y = slab_centres();
    std::vector<double> nu, ux, uy, th;
    for (double v : y) {
        nu.push_back(0.1 + 2e-5 * v * v);
        ux.push_back(v / 100.0);
        uy.push_back(1e-7 * v * v * v);
        th.push_back(1.0 - 5e-5 * v * v);
    }
    HydroGrid g{180.0, 90};
    const auto fit = fit_dem_profile(y, nu, ux, uy, th, 180.0);
    const auto p = evaluate_fit(g, fit);
    for (int j = 0; j < g.nodes(); ++j) {
        const double v = g.y(j);
        EXPECT_NEAR(p.nu[j], 0.1 + 2e-5 * v * v, 1e-12);
        EXPECT_NEAR(p.theta[j], 1.0 - 5e-5 * v * v, 1e-12);
        EXPECT_NEAR(p.u_x[j], v / 100.0, 1e-12);
        if (j > 0 && j < g.intervals) {
            EXPECT_NEAR(p.u_y[j], 1e-7 * v * v * v, 1e-12);
        }
    }
    EXPECT_EQ(p.u_y.front(), 0.0); // no flow through the walls
    // Interpolating a linear function is exact inside the table; ends are held constant.
    const auto q = interpolate_profile(g, y, ux, ux, {}, th, 1.0);
    EXPECT_NEAR(q.nu[45], 0.0, 1e-15);
    EXPECT_NEAR(q.nu[46], 0.02, 1e-15);
    EXPECT_NEAR(q.nu.back(), 0.895, 1e-15);
    EXPECT_THROW(interpolate_profile(g, y, ux, ux, {}, th, 0.1), std::invalid_argument);
}
