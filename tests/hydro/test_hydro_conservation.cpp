// Transient runs of the 1D hydrodynamics: conservation of mass, closure of the energy budget,
// the discrete wall conditions, RK4 against CVODE, and detection of RK4 instability.
#include "hydro_test_support.hpp"

#include "kinetic/jenkins_richman.hpp"
#include "kinetic/radial_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

using namespace gs::hydro;
using namespace gs::hydro::test;

namespace {
struct Case {
    HydroModel model;
    IntegratorKind kind;
};
HydroResult transient(Case c, double shear, double t_end, double h = 1.0) {
    auto p = paper_parameters(c.model, c.kind, h);
    p.output_times = {20.0, t_end};
    return run_hydro(p, analytic_start(p, shear));
}
} // namespace

// Mass: no flux through the walls, conservative face fluxes.  Energy: the total energy is a
// conservative variable of the full model and the budget integrals run with the same stepper.
TEST(HydroConservation, FullModelConservesMassAndClosesTheEnergyBudget) {
    for (auto kind : {IntegratorKind::rk4, IntegratorKind::cvode}) {
        const auto r = transient({HydroModel::full, kind}, 0.0, 140.0);
        const auto& s = r.summary;
        SCOPED_TRACE(to_string(kind));
        ASSERT_EQ(s.status, RunStatus::completed) << s.message;
        EXPECT_LT(std::abs(s.mass_drift), 1e-10);
        const auto& b = s.budget;
        // Gas at rest between walls at +-1: the walls do work, the gas cools.
        EXPECT_GT(b.wall_work, 0.1);
        EXPECT_GT(b.collisional_dissipation, 0.0);
        EXPECT_GT(b.wall_dissipation, 0.0);
        EXPECT_LT(std::abs(b.residual()), 1e-3 * b.wall_work)
            << "W " << b.wall_work << " Gamma " << b.wall_dissipation << " chi "
            << b.collisional_dissipation << " dI " << b.delta_internal << " dK " << b.delta_kinetic;
        // RK4 preserves the linear invariant exactly: round-off only.
        if (kind == IntegratorKind::rk4) {
            EXPECT_LT(std::abs(b.residual()), 1e-10 * b.wall_work);
        }
    }
}

TEST(HydroConservation, SimplifiedModelConservesMass) {
    const auto r = transient({HydroModel::simplified, IntegratorKind::rk4}, 0.0, 100.0);
    ASSERT_EQ(r.summary.status, RunStatus::completed) << r.summary.message;
    EXPECT_LT(std::abs(r.summary.mass_drift), 1e-10);
}

// RK4 at the paper's dt = 0.01 against the adaptive BDF solution.
TEST(HydroIntegrators, Rk4AndCvodeAgree) {
    for (auto model : {HydroModel::full, HydroModel::simplified}) {
        const auto a = transient({model, IntegratorKind::rk4}, 0.0, 100.0);
        const auto b = transient({model, IntegratorKind::cvode}, 0.0, 100.0);
        ASSERT_EQ(a.summary.status, RunStatus::completed);
        ASSERT_EQ(b.summary.status, RunStatus::completed);
        const auto& pa = a.profiles.back().profile;
        const auto& pb = b.profiles.back().profile;
        double dnu = 0.0, dth = 0.0;
        for (std::size_t j = 0; j < pa.nu.size(); ++j) {
            dnu = std::max(dnu, std::abs(pa.nu[j] - pb.nu[j]));
            dth = std::max(dth, std::abs(pa.theta[j] - pb.theta[j]));
        }
        EXPECT_LT(dnu, 1e-3) << to_string(model);
        EXPECT_LT(dth, 1e-3) << to_string(model);
        // the run is not trivial: the profile moved away from the initial one
        const auto& p0 = a.profiles.front().profile;
        double moved = 0.0;
        for (std::size_t j = 0; j < pa.nu.size(); ++j)
            moved = std::max(moved, std::abs(pa.nu[j] - p0.nu[j]));
        EXPECT_GT(moved, 0.01);
    }
}

TEST(HydroIntegrators, ExplicitRunDetectsItsInstabilityAndKeepsEarlierProfiles) {
    auto p = paper_parameters(HydroModel::full, IntegratorKind::rk4, 1.0);
    p.integrator.time_step = 0.6; // far beyond the conduction limit ~ 0.7 h^2 / D
    p.output_times = {20.0, 21.2, 400.0};
    std::vector<double> seen;
    const auto r = run_hydro(p, analytic_start(p, 0.0),
                             [&](const ProfileSnapshot& s) { seen.push_back(s.time); });
    EXPECT_EQ(r.summary.status, RunStatus::unstable);
    EXPECT_NE(r.summary.message.find("--integrator cvode"), std::string::npos) << r.summary.message;
    ASSERT_FALSE(seen.empty());
    EXPECT_EQ(seen.front(), 20.0);
    EXPECT_LT(r.summary.end_time, 400.0);
    // the state kept is the last good one
    HydroSystem sys(p.model, p.grid, p.physics);
    EXPECT_TRUE(sys.valid(r.final_state.data()));
}

// The discrete solution satisfies the continuous conditions (8.4), (8.6) with one-sided
// second-order wall derivatives of the profile, to discretisation accuracy: the mismatch is
// small and falls by about h^2 when h halves.
namespace {
struct WallMismatch {
    double shear, heat;
};
WallMismatch wall_mismatch(const HydroResult& r, const HydroParameters& p) {
    const auto& d = r.profiles.back().profile;
    const int n = p.grid.intervals;
    const double h = p.grid.spacing(), e = p.physics.restitution;
    const auto& w = p.physics.wall;
    WallMismatch m{0.0, 0.0};
    for (int side : {0, 1}) {
        // node indices from the wall inwards and the outward sign of y
        const int j0 = side ? n : 0, s = side ? -1 : 1;
        const double sgn = side ? 1.0 : -1.0;           // outward normal n_y
        auto dydn = [&](const std::vector<double>& f) { // d f / dy at the wall, 2nd order
            return -s * (3.0 * f[j0] - 4.0 * f[j0 + s] + f[j0 + 2 * s]) / (2.0 * h);
        };
        const double nu = d.nu[j0], th = d.theta[j0], ux = d.u_x[j0];
        const auto c = gs::kinetic::jenkins_richman(nu, e, {});
        const double g = gs::kinetic::radial_distribution(nu, e);
        const double omega = nu * g * std::sqrt(th);
        const double uw = sgn * p.physics.wall_velocity;
        // (8.4): -n.P.t = c phi Omega |u_sl| with the force opposing the slip:
        //   n_y P_yx = c phi Omega (u_x - u_w)
        const double p_yx = -0.5 * c.eta * std::sqrt(th) * dydn(d.u_x);
        const double jj_shear = w.prefactor * w.roughness * omega * (ux - uw);
        m.shear = std::max(m.shear, std::abs(sgn * p_yx - jj_shear) / std::abs(jj_shear));
        // (8.6), (8.7): heat into the gas  -n_y q_y = c omega [phi u_sl^2 - Phi theta]
        const double q_y =
            -c.kappa * std::sqrt(th) * dydn(d.theta) - c.lambda * th * std::sqrt(th) * dydn(d.nu);
        const double slip = w.prefactor * w.roughness * omega * (ux - uw) * (ux - uw);
        const double gamma = w.prefactor * w.hardness * omega * th;
        m.heat = std::max(m.heat, std::abs(-sgn * q_y - (slip - gamma)) / std::max(slip, gamma));
    }
    return m;
}
} // namespace

TEST(HydroWalls, DiscreteSolutionSatisfiesJohnsonJacksonConditions) {
    WallMismatch m[2];
    for (int k = 0; k < 2; ++k) {
        const double h = k == 0 ? 2.0 : 1.0;
        auto p = paper_parameters(HydroModel::full, IntegratorKind::cvode, h);
        p.output_times = {1e6};
        p.report_interval = 5e4;
        const auto r = run_hydro(p, analytic_start(p, 1.0));
        ASSERT_TRUE(r.summary.steady) << r.summary.residual_norm;
        m[k] = wall_mismatch(r, p);
    }
    EXPECT_LT(m[1].shear, 0.02);
    EXPECT_LT(m[1].heat, 0.05);
    EXPECT_LT(m[1].shear, m[0].shear / 2.5) << m[0].shear << " -> " << m[1].shear;
    EXPECT_LT(m[1].heat, m[0].heat / 2.5) << m[0].heat << " -> " << m[1].heat;
    RecordProperty("shear_mismatch_h1", std::to_string(m[1].shear));
    RecordProperty("heat_mismatch_h1", std::to_string(m[1].heat));
}
