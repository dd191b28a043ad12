// Long checks of the linear stability (CTest label `validate`, not in the default suite):
// grid convergence of the Couette eigenvalues and of the time-integration check.
#include "stability/couette.hpp"
#include "stability/time_integration_check.hpp"
#include "stability/uniform_shear.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

using namespace gs;
using namespace gs::stability;

// The leading Couette eigenvalues (paper's case, Jenkins-Richman chi) at h = 4, 2, 1 converge at
// second order: successive differences shrink about fourfold (the staggered central scheme).
TEST(StabilityValidate, CouetteEigenvaluesConvergeAtSecondOrder) {
    for (double kx : {0.0, 2 * std::numbers::pi / 180}) {
        std::complex<double> s[3];
        int i = 0;
        for (double h : {4.0, 2.0, 1.0}) {
            CouetteSettings c;
            c.spacing = h;
            // k_x != 0 eigenvalues come in conjugate pairs (the base is real): take the member
            // with Im s >= 0, so that the grids are compared on the same eigenvalue
            const auto v = couette_spectrum(couette_base_state(c), kx, 1).eigenvalues.front();
            s[i++] = {v.real(), std::abs(v.imag())};
        }
        const double ratio = std::abs(s[1] - s[0]) / std::abs(s[2] - s[1]);
        EXPECT_NEAR(ratio, 4.0, 0.8) << "kx " << kx;
        EXPECT_LT(s[2].real(), 0.0); // stable
    }
}

// The USF growth rate measured by the nonlinear hydro converges to the eigenvalue at second
// order in the grid (32, 64, 128 points per wavelength).
TEST(StabilityValidate, TimeIntegrationConvergesToTheEigenvalue) {
    kinetic::Closures cl;
    const auto r = layering_critical(0.5, 0.7, cl);
    double err[3];
    int i = 0;
    for (int n : {32, 64, 128}) {
        TimeIntegrationSettings s;
        s.points_per_wavelength = n;
        err[i++] = usf_growth_by_time_integration(0.5, 0.7, cl, r.k_fastest, s).relative_error;
    }
    EXPECT_LT(err[2], 0.005);
    EXPECT_NEAR(err[0] / err[1], 4.0, 1.0);
    EXPECT_NEAR(err[1] / err[2], 4.0, 1.0);
}
