// The plane Couette state's linear operator (docs/stability.md section 4): the base state, the
// k_x = 0 spectrum against the time integration of the 1D hydro, and the terms of the 2D
// perturbations (isotropy, Galilean invariance, the shearing-wave matrix).
#include "hydro/hydro_solver.hpp"
#include "kinetic/homogeneous_states.hpp"
#include "stability/couette.hpp"
#include "stability/linearised_hydro.hpp"
#include "stability/uniform_shear.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

using namespace gs;
using namespace gs::stability;
using hydro::HydroSystem;
using cd = std::complex<double>;

namespace {
constexpr double pi = std::numbers::pi;

hydro::HydroGrid periodic_grid(hydro::HydroBoundary b, double length, int n) {
    hydro::HydroGrid g;
    g.boundary = b;
    g.channel_width = length;
    g.intervals = n;
    return g;
}
std::vector<double> uniform_state(const HydroSystem& sys, double nu, double u, double theta,
                                  double shear = 0) {
    hydro::FieldProfile f;
    for (int j = 0; j < sys.grid().nodes(); ++j) {
        f.y.push_back(sys.grid().y(j));
        f.nu.push_back(nu);
        f.u_x.push_back(u + shear * sys.grid().y(j));
        f.u_y.push_back(0.0);
        f.theta.push_back(theta);
    }
    return sys.pack(f);
}
// The operator restricted to one discrete Fourier mode of y (staggered: faces at y_j + h/2),
// an invariant subspace of a translation-invariant operator; order (nu, u_x, theta, u_y).
Eigen::Matrix4cd fourier_block(const Eigen::MatrixXcd& L, const hydro::HydroGrid& g, double ky) {
    const int N = g.intervals;
    const double h = g.spacing();
    Eigen::MatrixXcd P = Eigen::MatrixXcd::Zero(L.rows(), 4);
    for (int j = 0; j < N; ++j) {
        const cd node = std::exp(cd(0, ky * g.y(j))), face = std::exp(cd(0, ky * (g.y(j) + h / 2)));
        P(HydroSystem::index_nu(j), 0) = node;
        P(HydroSystem::index_a(j), 1) = node;
        P(HydroSystem::index_b(j), 2) = node;
        P(HydroSystem::index_face_uy(j), 3) = face;
    }
    P /= std::sqrt(static_cast<double>(N));
    // invariance: L P = P (P^H L P)
    const Eigen::MatrixXcd LP = L * P;
    const Eigen::Matrix4cd M = P.adjoint() * LP;
    EXPECT_LT((LP - P * M).norm(), 1e-8 * (1 + LP.norm()));
    return M;
}
std::vector<cd> eigenvalues(const Eigen::Matrix4cd& M) {
    Eigen::ComplexEigenSolver<Eigen::Matrix4cd> es(M, false);
    return {es.eigenvalues().data(), es.eigenvalues().data() + 4};
}
} // namespace

// Isotropy: for a uniform gas at rest the eigenvalues of a wave along x (k_x = k, uniform in y:
// only the x-terms of this issue act) equal those of a wave along y (k_x = 0: only the 1D
// hydro's Jacobian acts) up to the y-discretisation, O((k h)^2): 4x smaller at h/2.
TEST(CouetteOperator, XTermsAreIsotropicWithTheOneDimensionalScheme) {
    kinetic::Closures cl;
    hydro::ModelParameters par;
    par.restitution = 0.8;
    par.closures = cl;
    const double k = 0.2;
    double dev[2];
    for (int r = 0; r < 2; ++r) {
        const int n = r == 0 ? 32 : 64;
        const auto g = periodic_grid(hydro::HydroBoundary::periodic, 2 * pi / k, n);
        HydroSystem sys(hydro::HydroModel::full, g, par);
        LinearisedHydro lin(sys, uniform_state(sys, 0.2, 0.0, 1.0));
        const auto along_x = eigenvalues(fourier_block(lin.operator_at(k), g, 0.0));
        const auto along_y = eigenvalues(fourier_block(lin.operator_at(0.0), g, k));
        dev[r] = 0;
        double size = 0;
        for (int i = 0; i < 4; ++i) { // each eigenvalue against the nearest of the other set
            double nearest = 1e300;
            for (int m = 0; m < 4; ++m)
                nearest = std::min(nearest, std::abs(along_x[i] - along_y[m]));
            dev[r] = std::max(dev[r], nearest);
            size = std::max(size, std::abs(along_x[i]));
        }
        dev[r] /= size;
        EXPECT_LT(dev[r], 2e-2) << "n " << n;
    }
    EXPECT_NEAR(dev[0] / dev[1], 4.0, 0.6);
}

// Galilean invariance: a uniform x-velocity U shifts every eigenvalue by -i k_x U.
TEST(CouetteOperator, UniformVelocityShiftsTheSpectrumByDoppler) {
    hydro::ModelParameters par;
    par.restitution = 0.8;
    const auto g = periodic_grid(hydro::HydroBoundary::periodic, 30.0, 12);
    HydroSystem sys(hydro::HydroModel::full, g, par);
    const double kx = 0.3, U = 0.7;
    LinearisedHydro rest(sys, uniform_state(sys, 0.2, 0.0, 1.0));
    LinearisedHydro moving(sys, uniform_state(sys, 0.2, U, 1.0));
    const Eigen::MatrixXcd d = moving.operator_at(kx) - rest.operator_at(kx) +
                               cd(0, kx * U) * Eigen::MatrixXcd::Identity(rest.size(), rest.size());
    EXPECT_LT(d.norm(), 1e-6 * rest.operator_at(kx).norm());
}

// The operator about a uniformly sheared base, applied to X exp(i k_y y) at interior points,
// equals the shearing-wave matrix of the USF, [M(k_x, k_y) - i k_x gamma y] X, to O(h^2).
TEST(CouetteOperator, ShearedBaseReproducesTheUniformShearMatrix) {
    kinetic::Closures cl;
    const double nu = 0.2, e = 0.8, kx = 0.15, ky = 0.1;
    const double theta = kinetic::uniform_shear_state(nu, e, cl).theta; // gamma = 1
    hydro::ModelParameters par;
    par.restitution = e;
    par.shear_rate = 1.0;
    double err[2];
    for (int r = 0; r < 2; ++r) {
        const int n = r == 0 ? 80 : 160;
        const auto g = periodic_grid(hydro::HydroBoundary::sheared_periodic, 40.0, n);
        HydroSystem sys(hydro::HydroModel::full, g, par);
        LinearisedHydro lin(sys, uniform_state(sys, nu, 0.0, theta, 1.0));
        const Eigen::MatrixXcd L = lin.operator_at(kx);
        const Eigen::Matrix4cd M = uniform_shear_matrix(nu, e, cl, kx, ky);
        const Eigen::Vector4cd X(0.01, 0.3 * std::sqrt(theta), cd(0, -0.2) * std::sqrt(theta),
                                 0.05 * theta); // (nu, u_x, u_y, theta)
        const double h = g.spacing();
        Eigen::VectorXcd f = Eigen::VectorXcd::Zero(L.rows());
        for (int j = 0; j < n; ++j) {
            const cd node = std::exp(cd(0, ky * g.y(j)));
            f(HydroSystem::index_nu(j)) = X(0) * node;
            f(HydroSystem::index_a(j)) = X(1) * node;
            f(HydroSystem::index_b(j)) = X(3) * node;
            f(HydroSystem::index_face_uy(j)) = X(2) * std::exp(cd(0, ky * (g.y(j) + h / 2)));
        }
        const Eigen::VectorXcd Lf = L * f;
        err[r] = 0;
        double size = 0;
        for (int j = n / 4; j < 3 * n / 4; ++j) {
            const double y = g.y(j), yf = y + h / 2;
            const Eigen::Vector4cd node_expect =
                (M * X - cd(0, kx * y) * X) * std::exp(cd(0, ky * y));
            const cd face_expect = ((M * X)(2) - cd(0, kx * yf) * X(2)) * std::exp(cd(0, ky * yf));
            const cd got[4] = {Lf(HydroSystem::index_nu(j)), Lf(HydroSystem::index_a(j)),
                               Lf(HydroSystem::index_face_uy(j)), Lf(HydroSystem::index_b(j))};
            const cd want[4] = {node_expect(0), node_expect(1), face_expect, node_expect(3)};
            const double unit[4] = {nu, std::sqrt(theta), std::sqrt(theta), theta};
            for (int c = 0; c < 4; ++c) {
                err[r] = std::max(err[r], std::abs(got[c] - want[c]) / unit[c]);
                size = std::max(size, std::abs(want[c]) / unit[c]);
            }
        }
        err[r] /= size;
        EXPECT_LT(err[r], 5e-3) << "n " << n;
    }
    EXPECT_GT(err[0] / err[1], 3.0); // second order
}

// The Couette base is a steady state of the 1D hydro (Newton from the steady theory), and the
// slowest k_x = 0 eigenvalue is the rate at which the time integration (CVODE, nonlinear)
// approaches it from a perturbed start.
TEST(CouetteModes, SlowestModeIsTheApproachOfTheTimeIntegrationToTheSteadyState) {
    CouetteSettings s;
    s.spacing = 3.0;
    const auto base = couette_base_state(s);
    EXPECT_LT(base.residual, 1e-14);
    EXPECT_NEAR(base.profile.nu[base.grid.intervals / 2], 0.1268, 2e-3);
    const auto sp = couette_spectrum(base, 0.0, 1);
    EXPECT_LT(sp.mass_mode, 1e-12);
    const cd s1 = sp.eigenvalues[0];
    ASSERT_LT(s1.real(), 0);
    // perturb along the slowest mode's density profile (a symmetric perturbation of the same
    // mass), integrate, and fit the decay of |nu(0) - nu_base(0)|
    hydro::HydroParameters p;
    p.grid = base.grid;
    p.physics = base.physics;
    p.integrator.kind = hydro::IntegratorKind::cvode;
    p.integrator.relative_tolerance = 1e-10;
    p.integrator.absolute_tolerance = 1e-14;
    p.start_time = 0;
    const double T = 2.0 / std::abs(s1.real());
    p.output_times = {0.5 * T, T};
    p.report_interval = T;
    HydroSystem sys(hydro::HydroModel::full, base.grid, base.physics);
    auto init = sys.unpack(base.state.data());
    const auto& v = sp.leading[0].vector; // primitive variables (real mode at k_x = 0)
    double top = 0;
    for (int j = 0; j < base.grid.nodes(); ++j)
        top = std::max(top, std::abs(v(HydroSystem::index_nu(j))));
    const double eps = 1e-3 * base.settings.mean_fraction / top;
    for (int j = 0; j < base.grid.nodes(); ++j) {
        init.nu[j] += eps * v(HydroSystem::index_nu(j)).real();
        init.u_x[j] += eps * v(HydroSystem::index_a(j)).real();
        init.theta[j] += eps * v(HydroSystem::index_b(j)).real();
    }
    const auto run = hydro::run_hydro(p, init);
    ASSERT_EQ(run.profiles.size(), 2u);
    auto dev = [&](const hydro::DiagnosticProfile& f) {
        double d = 0;
        for (int j = 0; j < base.grid.nodes(); ++j)
            d = std::max(d, std::abs(f.nu[j] - base.profile.nu[j]));
        return d;
    };
    const double rate =
        std::log(dev(run.profiles[1].profile) / dev(run.profiles[0].profile)) / (0.5 * T);
    EXPECT_NEAR(rate / s1.real(), 1.0, 0.02) << "rate " << rate << " eigenvalue " << s1.real();
}
