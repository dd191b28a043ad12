// The steady solver: ODE residual, mass, symmetry, the equation of state, agreement of the
// paper's quadrature with the independent CVODE shooting, the uniform-shear limit, both
// cluster shapes, and the energy identity.
#include "core/paper_values.hpp"
#include "kinetic/jenkins_richman.hpp"
#include "steady/steady_equation.hpp"
#include "steady/steady_solver.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <gtest/gtest.h>

using namespace gs::steady;

namespace {
SteadyParameters paper(double p, double e = gs::paper::restitution) {
    SteadyParameters s;
    s.pressure = p;
    s.shear_stress = gs::paper::shear_stress;
    s.restitution = e;
    return s;
}
double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}
// Composite Simpson over the uniform grid (odd number of points).
double simpson_mean(const std::vector<double>& y, const std::vector<double>& f) {
    const std::size_t n = y.size();
    const double h = (y.back() - y.front()) / double(n - 1);
    double s = f.front() + f.back();
    for (std::size_t i = 1; i + 1 < n; ++i)
        s += (i % 2 ? 4 : 2) * f[i];
    return s * h / 3 / (y.back() - y.front());
}
} // namespace

TEST(SteadyEquation, FAndGFromTheTable) {
    // F = alpha^(-3/2) [(1/2 + (1+e)/2 d(nu^2 g)/dnu) kappa/alpha - lambda], alpha = p(nu).
    const double e = gs::paper::restitution, eps = 3e-4;
    const SteadyEquation eq(e, eps, {});
    for (double nu : {0.01, 0.121, 0.5, 0.8}) {
        const auto c = gs::kinetic::jenkins_richman(nu, e, {});
        const auto d = gs::kinetic::jenkins_richman_derivative(nu, e, {});
        // d alpha/dnu from the table's p: 1/2 + (1+e)/2 d(nu^2 g)/dnu = d.p
        const double F = std::pow(c.p, -1.5) * (d.p * c.kappa / c.p - c.lambda);
        EXPECT_NEAR(eq.diffusivity(nu), F, 1e-13 * F);
        // Jenkins-Richman's chi (the default closure) = 2 (1 - e) xi theta^(3/2) (docs/kinetic.md)
        const double G = eps * 2 * std::sqrt(c.p) / c.eta - 2 * (1 - e) * c.xi / std::pow(c.p, 1.5);
        EXPECT_NEAR(eq.source(nu), G, 1e-13 * std::abs(G));
        EXPECT_GT(eq.diffusivity(nu), 0); // conduction, not anti-diffusion
    }
    EXPECT_NEAR(SteadyEquation(e, uniform_shear_epsilon(0.121, e, {}), {}).source(0.121), 0, 1e-16);
}

TEST(SteadySolver, PaperCaseSatisfiesOdeMassAndSymmetry) {
    for (double p : {0.1, 0.06}) {
        auto sp = paper(p);
        sp.grid_points = 18001; // h = 0.01, so that the difference checks below resolve it
        const auto r = solve_steady(sp);
        const auto& s = r.summary;
        EXPECT_LT(s.residual, 1e-6) << p;
        EXPECT_LT(s.residual_fd4, 1e-6) << p; // pointwise, 4th-order differences at h = 0.01
        EXPECT_NEAR(s.mean_fraction, 0.121, 1e-8);
        EXPECT_NEAR(simpson_mean(r.y, r.nu), 0.121, 1e-8) << p;
        EXPECT_EQ(s.shape, ClusterShape::centre);
        const std::size_t n = r.y.size();
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t j = n - 1 - i;
            EXPECT_EQ(r.y[i], -r.y[j]);
            EXPECT_NEAR(r.nu[i], r.nu[j], 1e-14);
            EXPECT_NEAR(r.u_x[i], -r.u_x[j], 1e-14);
            // equation of state and the shear stress (eq. du/dy-theta)
            const auto c = gs::kinetic::jenkins_richman(r.nu[i], s.restitution, {});
            EXPECT_NEAR(c.p * r.theta[i], p, 1e-13 * p);
            EXPECT_NEAR(-0.5 * c.eta * std::sqrt(r.theta[i]) * r.du_x_dy[i],
                        gs::paper::shear_stress, 1e-15);
        }
        EXPECT_EQ(r.u_x[n / 2], 0.0);
        // nu decreases monotonically from the centre to the wall
        for (std::size_t i = n / 2; i + 1 < n; ++i)
            EXPECT_LE(r.nu[i + 1], r.nu[i]);
        // u_x = int du_x/dy: trapezoid check of the integration of the shear rate
        const double h = r.y[1] - r.y[0];
        double u = r.u_x.front();
        for (std::size_t i = 0; i + 1 < n; ++i)
            u += 0.5 * h * (r.du_x_dy[i] + r.du_x_dy[i + 1]);
        EXPECT_NEAR(u, r.u_x.back(), 1e-6);
    }
}

TEST(SteadySolver, SecondOrderOdeFromNuAlone) {
    // D(F(nu) D nu) - G from the nu column only (nested 6th-order differences, not using the
    // solver's w = F nu').  Its accuracy is limited by rounding: nu = nu0 - t^2 carries an
    // absolute error ~1e-16, which the nested difference amplifies by F/h^2 (F ~ 5e4 near the
    // walls); at h = 0.02 this floor is ~3e-6 of max|G| and truncation is below it, so
    // the bound is 1e-5.  (The solver's own residuals, tested above, are below 1e-6.)
    for (auto m : {SteadyMethod::quadrature, SteadyMethod::shooting}) {
        auto sp = paper(0.1);
        sp.method = m;
        sp.grid_points = 9001;
        const auto r = solve_steady(sp);
        const auto& s = r.summary;
        const std::size_t n = r.y.size();
        const double p = sp.pressure;
        // the full second-order ODE from nu alone: D(F(nu) D nu) - G, nested 6th-order
        // differences (does not use the solver's w = F nu')
        const double h = r.y[1] - r.y[0];
        const SteadyEquation eq(s.restitution, s.epsilon, s.closures);
        std::vector<double> w(n, 0.0);
        auto d6 = [&](const std::vector<double>& f, std::size_t i) {
            return (-f[i - 3] + 9 * f[i - 2] - 45 * f[i - 1] + 45 * f[i + 1] - 9 * f[i + 2] +
                    f[i + 3]) /
                   (60 * h);
        };
        for (std::size_t i = 3; i + 3 < n; ++i)
            w[i] = eq.diffusivity(r.nu[i]) * d6(r.nu, i);
        double rmax = 0, gmax = 0;
        for (std::size_t i = 6; i + 6 < n; ++i) {
            rmax = std::max(rmax, std::abs(d6(w, i) - eq.source(r.nu[i])));
            gmax = std::max(gmax, std::abs(eq.source(r.nu[i])));
        }
        EXPECT_LT(rmax / gmax, 1e-5) << p;
    }
}

TEST(SteadySolver, QuadratureAndShootingAgree) {
    // The paper's two parameter sets (and p = 0.1 at the frictionless e = e_bar = 0.85).
    for (auto sp : {paper(0.1), paper(0.06), paper(0.1, 0.85)}) {
        sp.method = SteadyMethod::quadrature;
        const auto q = solve_steady(sp);
        sp.method = SteadyMethod::shooting;
        const auto s = solve_steady(sp);
        EXPECT_LT(max_abs_diff(q.nu, s.nu), 1e-4) << sp.pressure << " " << sp.restitution;
        // in fact they agree far better; a regression in either shows here
        EXPECT_LT(max_abs_diff(q.nu, s.nu), 1e-7);
        EXPECT_LT(max_abs_diff(q.theta, s.theta) / q.summary.theta_wall, 1e-7);
        EXPECT_LT(max_abs_diff(q.u_x, s.u_x), 1e-7);
        EXPECT_NEAR(q.summary.nu_center, s.summary.nu_center, 1e-8);
        EXPECT_LT(s.summary.residual, 1e-6);
    }
}

TEST(SteadySolver, FirstIntegralAgainstIndependentQuadrature) {
    // (1/2) (F nu')^2 = int_{nu(0)}^{nu(y)} F G dnu (the paper's first integral), checked
    // with Gauss-Kronrod on the shooting solution.
    auto sp = paper(0.1);
    sp.method = SteadyMethod::shooting;
    const auto r = solve_steady(sp);
    const SteadyEquation eq(gs::paper::restitution, r.summary.epsilon, {});
    const std::size_t n = r.y.size();
    for (std::size_t i : {n / 2 + 50, n / 2 + 170, n / 2 + 400, n - 1}) {
        const double FG = boost::math::quadrature::gauss_kronrod<double, 31>::integrate(
            [&](double nu) { return eq.diffusivity(nu) * eq.source(nu); }, r.summary.nu_center,
            r.nu[i], 12, 1e-13);
        const double w = eq.diffusivity(r.nu[i]) * r.dnu_dy[i];
        EXPECT_NEAR(0.5 * w * w, FG, 1e-8 * FG) << r.y[i];
    }
}

TEST(SteadySolver, UniformShearLimit) {
    // epsilon with G(nu_bar) = 0: heating balances dissipation at nu_bar, nu = nu_bar.
    for (auto m : {SteadyMethod::quadrature, SteadyMethod::shooting}) {
        SteadyParameters sp;
        sp.method = m;
        sp.pressure = 0.1;
        sp.shear_stress =
            -sp.pressure * std::sqrt(uniform_shear_epsilon(0.121, gs::paper::restitution, {}));
        const auto r = solve_steady(sp);
        for (double nu : r.nu)
            EXPECT_NEAR(nu, 0.121, 1e-9);
        EXPECT_NEAR(r.summary.nu_center, 0.121, 1e-9);
        // uniform shear: u_x linear in y
        const double rate = r.du_x_dy[0];
        for (std::size_t i = 0; i < r.y.size(); ++i)
            EXPECT_NEAR(r.u_x[i], rate * r.y[i], 1e-8);
        EXPECT_NEAR(r.summary.energy.heat_in_per_wall, 0, 1e-9);
    }
}

TEST(SteadySolver, DenseWallLayersAroundDiluteCentre) {
    // epsilon above the uniform value: viscous heating wins in the dilute centre and the
    // dense material sits at the walls.  Both methods must find it and agree.
    // (The printed chi: with Jenkins-Richman's the same state needs 2 epsilon in a channel
    // narrower by sqrt(2), TheDissipationClosureScalesEpsilon.)
    SteadyParameters sp;
    sp.closures.chi.model = gs::kinetic::DissipationModel::printed;
    sp.pressure = 0.01;
    sp.shear_stress = -sp.pressure * std::sqrt(0.07); // 10 % above the uniform value 0.0637
    sp.shape = ClusterShape::walls;
    const auto q = solve_steady(sp);
    sp.method = SteadyMethod::shooting;
    const auto s = solve_steady(sp);
    EXPECT_EQ(q.summary.shape, ClusterShape::walls);
    EXPECT_LT(q.summary.nu_center, 0.121);
    EXPECT_GT(q.summary.nu_wall, 0.7); // a dense layer near close packing at each wall
    EXPECT_LT(q.summary.residual, 1e-6);
    EXPECT_LT(s.summary.residual, 1e-6);
    EXPECT_NEAR(q.summary.mean_fraction, 0.121, 1e-8);
    EXPECT_LT(max_abs_diff(q.nu, s.nu), 1e-4);
    // nu increases monotonically towards the walls
    for (std::size_t i = q.y.size() / 2; i + 1 < q.y.size(); ++i)
        EXPECT_GE(q.nu[i + 1], q.nu[i]);
    // auto finds the same (no dense-centre profile exists for this epsilon)
    sp.shape = ClusterShape::automatic;
    sp.method = SteadyMethod::quadrature;
    EXPECT_NEAR(solve_steady(sp).summary.nu_center, q.summary.nu_center, 1e-10);
    // and asking for a dense centre fails with a reason
    sp.shape = ClusterShape::centre;
    EXPECT_THROW(solve_steady(sp), std::runtime_error);
}

TEST(SteadySolver, EnergyIdentityAndThePapersStresses) {
    // Heat entering through a wall = dissipation - viscous heating (the integrated ODE);
    // computed from w at the wall and from two independent integrals.
    for (auto sp : {paper(0.1), paper(0.06), paper(0.1, 0.85)}) {
        const auto r = solve_steady(sp);
        const auto& en = r.summary.energy;
        EXPECT_LT(std::abs(en.balance_residual), 1e-9);
        EXPECT_NEAR(en.viscous_heating + en.slip_heating, en.wall_work, 1e-15);
        // docs/paper-readings.md S2: the walls supply at most |tau| U/2 = 0.0017 per wall, but the
        // model with the paper's fitted stresses needs ~50-120 times more heat.
        EXPECT_GT(en.heat_in_per_wall, 20 * en.wall_work);
        EXPECT_LT(en.implied_wall_loss, 0);
    }
}

TEST(SteadySolver, InvalidInputAndNoSolution) {
    SteadyParameters sp;
    sp.mean_fraction = 0.9;
    EXPECT_THROW(solve_steady(sp), gs::InputError);
    sp = SteadyParameters{};
    sp.pressure = -1;
    EXPECT_THROW(solve_steady(sp), gs::InputError);
    sp = SteadyParameters{};
    sp.grid_points = 3;
    EXPECT_THROW(solve_steady(sp), gs::InputError);
    // A mean fraction no monotone dense-centre profile can hold at this epsilon.
    sp = SteadyParameters{};
    sp.mean_fraction = 0.6;
    sp.shape = ClusterShape::centre;
    EXPECT_THROW(solve_steady(sp), std::runtime_error);
    EXPECT_THROW(parse_steady_method("euler"), gs::InputError);
    EXPECT_THROW(parse_cluster_shape("ring"), gs::InputError);
}

TEST(SteadySolver, TheDissipationClosureScalesEpsilon) {
    // G = epsilon H(nu) - X(nu): doubling the loss X (printed -> Jenkins-Richman) together with
    // epsilon doubles G, which in d/dy[F nu'] = G is y -> y / sqrt(2).  So the Jenkins-Richman
    // profile at 2 epsilon in a channel Delta is the printed one at epsilon in sqrt(2) Delta,
    // point by point on grids of the same number of points (and theta = p/alpha(nu) alike).
    SteadyParameters printed;
    printed.closures.chi.model = gs::kinetic::DissipationModel::printed;
    printed.pressure = 0.1;
    printed.shear_stress = gs::paper::shear_stress;
    printed.channel_width = 180.0 * std::sqrt(2.0);
    SteadyParameters jr = printed;
    jr.closures.chi.model = gs::kinetic::DissipationModel::jenkins_richman;
    jr.channel_width = 180.0;
    jr.shear_stress = printed.shear_stress * std::sqrt(2.0);
    const auto a = solve_steady(printed), b = solve_steady(jr);
    EXPECT_NEAR(a.summary.nu_center, b.summary.nu_center, 1e-9);
    EXPECT_NEAR(a.summary.nu_wall, b.summary.nu_wall, 1e-9 * a.summary.nu_wall);
    EXPECT_LT(max_abs_diff(a.nu, b.nu), 1e-7);
    EXPECT_NEAR(a.summary.theta_wall, b.summary.theta_wall, 1e-7 * a.summary.theta_wall);
    EXPECT_NEAR(a.summary.cluster_width, std::sqrt(2.0) * b.summary.cluster_width,
                1e-3 * a.summary.cluster_width);
    // with the same epsilon and channel, Jenkins-Richman's (doubled) loss makes the centre
    // denser and the dilute wall region more dilute, hence hotter (theta = p / alpha)
    printed.channel_width = 180.0;
    jr.shear_stress = printed.shear_stress;
    const auto p1 = solve_steady(printed), c = solve_steady(jr);
    EXPECT_GT(c.summary.nu_center, p1.summary.nu_center);
    EXPECT_LT(c.summary.nu_wall, p1.summary.nu_wall);
    EXPECT_EQ(c.summary.closures.chi.model, gs::kinetic::DissipationModel::jenkins_richman);
    // and the model's energy budget closes with either form
    for (const auto* r : {&p1, &c})
        EXPECT_LT(std::abs(r->summary.energy.balance_residual), 1e-9);
}

TEST(SteadySolver, EveryRadialDistributionGivesASolutionThatHoldsTheMass) {
    for (auto m : {gs::kinetic::RadialDistributionModel::volfson,
                   gs::kinetic::RadialDistributionModel::henderson,
                   gs::kinetic::RadialDistributionModel::torquato}) {
        SteadyParameters sp = paper(0.1);
        sp.closures.g.model = m;
        const auto q = solve_steady(sp);
        SCOPED_TRACE(gs::kinetic::to_string(m));
        EXPECT_NEAR(q.summary.mean_fraction, 0.121, 1e-8);
        // Torquato's g has a kink at nu_f = 0.69: F (through g') jumps there and the cell
        // balance, integrated by 5-point Gauss-Legendre across the jump, is only 1e-2 accurate;
        // the two independent methods still agree (below).
        EXPECT_LT(q.summary.residual,
                  m == gs::kinetic::RadialDistributionModel::torquato ? 2e-2 : 1e-5);
        EXPECT_LT(q.summary.nu_center, sp.closures.g.singular_fraction());
        sp.method = SteadyMethod::shooting;
        EXPECT_LT(max_abs_diff(q.nu, solve_steady(sp).nu), 1e-4);
    }
}
