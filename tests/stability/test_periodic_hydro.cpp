// The periodic and sheared-periodic domains added to the 1D hydro (docs/stability.md section 6).
#include "hydro/hydro_solver.hpp"
#include "kinetic/homogeneous_states.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

using namespace gs;
using namespace gs::hydro;

namespace {
HydroParameters box(HydroBoundary b, double length, int n, double shear_rate) {
    HydroParameters p;
    p.grid.boundary = b;
    p.grid.channel_width = length;
    p.grid.intervals = n;
    p.physics.shear_rate = shear_rate;
    p.integrator.kind = IntegratorKind::rk4;
    p.integrator.time_step = 0.002;
    p.start_time = 0;
    p.report_interval = 1e9;
    return p;
}
// A uniform shear flow u_x = rate y with a perturbation of every field, shifted by `shift` nodes.
FieldProfile perturbed_shear(const HydroParameters& p, double nu0, double theta0, double rate,
                             int shift) {
    FieldProfile f;
    const double L = p.grid.channel_width, k = 2 * std::numbers::pi / L;
    for (int j = 0; j < p.grid.nodes(); ++j) {
        const double y = p.grid.y(j), ys = y - shift * p.grid.spacing();
        f.y.push_back(y);
        f.nu.push_back(nu0 * (1 + 0.05 * std::cos(k * ys) + 0.02 * std::sin(2 * k * ys)));
        f.u_x.push_back(rate * y + 0.1 * std::sin(k * ys));
        f.u_y.push_back(0.05 * std::cos(3 * k * ys));
        f.theta.push_back(theta0 * (1 + 0.1 * std::sin(k * ys + 0.3)));
    }
    return f;
}
} // namespace

// The uniform shear state of the kinetic library is a steady state of the discrete
// sheared-periodic equations (the seam carries the shear).
TEST(PeriodicHydro, UniformShearStateIsSteady) {
    kinetic::Closures cl;
    const double nu = 0.2, e = 0.8, rate = 0.5;
    const double theta = kinetic::uniform_shear_state(nu, e, cl).theta * rate * rate;
    auto p = box(HydroBoundary::sheared_periodic, 40.0, 32, rate);
    p.physics.restitution = e;
    HydroSystem sys(p.model, p.grid, p.physics);
    FieldProfile f;
    for (int j = 0; j < p.grid.nodes(); ++j) {
        f.y.push_back(p.grid.y(j));
        f.nu.push_back(nu);
        f.u_x.push_back(rate * p.grid.y(j));
        f.u_y.push_back(0.0);
        f.theta.push_back(theta);
    }
    const auto s = sys.pack(f);
    std::vector<double> r(sys.state_size());
    ASSERT_TRUE(sys.rhs(s.data(), r.data()));
    EXPECT_LT(sys.residual_norm(r.data()), 1e-14);
    // the work of the sliding images equals the dissipation
    const std::size_t b = sys.field_size();
    EXPECT_NEAR(r[b + integral_wall_work], r[b + integral_collisional_dissipation],
                1e-12 * r[b + integral_wall_work]);
    // a slightly hotter gas is not steady (the test can fail)
    for (int j = 0; j < p.grid.nodes(); ++j)
        f.theta[j] = 1.01 * theta;
    const auto s2 = sys.pack(f);
    ASSERT_TRUE(sys.rhs(s2.data(), r.data()));
    EXPECT_GT(sys.residual_norm(r.data()), 1e-6);
}

// Mass is conserved and the energy budget closes with the sliding images' work as "wall work".
TEST(PeriodicHydro, ShearedDomainConservesMassAndClosesTheEnergyBudget) {
    const double rate = 0.5;
    auto p = box(HydroBoundary::sheared_periodic, 40.0, 40, rate);
    p.output_times = {0.0, 20.0};
    const auto r = run_hydro(p, perturbed_shear(p, 0.2, 1.0, rate, 0));
    ASSERT_EQ(r.summary.status, RunStatus::completed) << r.summary.message;
    EXPECT_LT(std::abs(r.summary.mass_drift), 1e-14);
    EXPECT_GT(r.summary.budget.wall_work, 0.0);
    EXPECT_LT(std::abs(r.summary.budget.residual()), 1e-11 * r.summary.budget.wall_work);
    EXPECT_EQ(r.summary.budget.wall_dissipation, 0.0);
}

// Where the seam is does not matter: the same initial fields moved by 7 nodes evolve into the
// same fields moved by 7 nodes (u_x relative to rate y).  Breaks if the seam's Galilean shift of
// the fluxes is wrong.
TEST(PeriodicHydro, SeamPositionDoesNotMatter) {
    const double rate = 0.5;
    auto p = box(HydroBoundary::sheared_periodic, 40.0, 40, rate);
    p.output_times = {10.0};
    const auto a = run_hydro(p, perturbed_shear(p, 0.2, 1.0, rate, 0));
    const auto b = run_hydro(p, perturbed_shear(p, 0.2, 1.0, rate, 7));
    const auto& fa = a.profiles.back().profile;
    const auto& fb = b.profiles.back().profile;
    const int n = p.grid.nodes();
    double dev = 0, size = 0;
    for (int j = 0; j < n; ++j) {
        const int js = (j + 7) % n;
        dev = std::max({dev, std::abs(fa.nu[j] - fb.nu[js]), std::abs(fa.theta[j] - fb.theta[js]),
                        std::abs(fa.u_y[j] - fb.u_y[js]),
                        std::abs((fa.u_x[j] - rate * fa.y[j]) - (fb.u_x[js] - rate * fb.y[js]))});
        size = std::max(size, std::abs(fa.u_x[j] - rate * fa.y[j]));
    }
    EXPECT_GT(size, 1e-3);
    EXPECT_LT(dev, 1e-11);
}

// A periodic domain at rest cools by Haff's law (the homogeneous part of the equations).
TEST(PeriodicHydro, HomogeneousGasCoolsByHaffsLaw) {
    kinetic::Closures cl;
    const double nu = 0.121, e = 0.798;
    auto p = box(HydroBoundary::periodic, 30.0, 16, 0.0);
    p.physics.restitution = e;
    p.integrator.time_step = 0.05;
    const double t0 = kinetic::haff_time(nu, e, 1.0, cl);
    p.output_times = {3 * t0};
    FieldProfile f;
    for (int j = 0; j < p.grid.nodes(); ++j) {
        f.y.push_back(p.grid.y(j));
        f.nu.push_back(nu);
        f.u_x.push_back(0.0);
        f.u_y.push_back(0.0);
        f.theta.push_back(1.0);
    }
    const auto r = run_hydro(p, f);
    EXPECT_NEAR(r.profiles.back().profile.theta[5], 1.0 / 16.0, 1e-9);
    EXPECT_THROW(
        [&] {
            auto q = p;
            q.integrator.kind = IntegratorKind::cvode;
            run_hydro(q, f);
        }(),
        std::invalid_argument);
}
