// Johnson-Jackson wall-condition mode, the least-squares fit, and the CLI.
#include "core/paper_values.hpp"
#include "kinetic/radial_distribution.hpp"
#include "steady/fit.hpp"
#include "steady/wall_conditions.hpp"

#include "core/io.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using namespace gs::steady;

TEST(JohnsonJackson, WallConditionsHoldAndGiveTheStresses) {
    SteadyParameters sp;
    const gs::kinetic::JohnsonJacksonWall wall{gs::paper::roughness, gs::paper::hardness};
    const auto jj = solve_steady_johnson_jackson(sp, wall);
    const auto& s = jj.profile.summary;
    EXPECT_GT(s.pressure, 0);
    EXPECT_LT(s.shear_stress, 0);
    EXPECT_NEAR(s.mean_fraction, 0.121, 1e-8);
    EXPECT_LT(s.residual, 1e-6);
    // Re-check both conditions here from the summary (eqs. 8.4, 8.6, 8.7, top wall).
    const double q = std::numbers::pi / 4;
    const double g = gs::kinetic::radial_distribution(s.nu_wall, s.restitution);
    const double slip = 1 - s.u_x_wall;
    EXPECT_GT(slip, 0);
    const double tau_wall = q * wall.roughness * s.nu_wall * g * std::sqrt(s.theta_wall) * slip;
    EXPECT_NEAR(-s.shear_stress, tau_wall, 1e-9 * std::abs(s.shear_stress));
    const double gamma = q * wall.hardness * s.nu_wall * g * std::pow(s.theta_wall, 1.5);
    const double heat_in = s.energy.heat_in_per_wall;
    EXPECT_NEAR(heat_in, -s.shear_stress * slip - gamma, 1e-8 * (std::abs(heat_in) + gamma));
    EXPECT_LT(std::abs(jj.momentum_residual), 1e-9);
    EXPECT_LT(std::abs(jj.energy_residual), 1e-9);
    // A given-stress solve at the returned p, tau reproduces the same profile.
    SteadyParameters again = sp;
    again.pressure = s.pressure;
    again.shear_stress = s.shear_stress;
    again.method = SteadyMethod::shooting;
    const auto r = solve_steady(again);
    EXPECT_NEAR(r.summary.nu_center, s.nu_center, 1e-7);
    EXPECT_NEAR(r.summary.nu_wall, s.nu_wall, 1e-7);
}

TEST(SteadyFit, RecoversStressesFromNoisyProfile) {
    // Profile produced by the solver (p = 0.1, tau = -0.0017), sampled at the DEM's cell
    // centres, with 1% multiplicative noise on nu and theta and 0.005 on u_x.
    SteadyParameters truth;
    const auto exact = solve_steady(truth);
    MeasuredProfile d;
    for (int i = 0; i < 180; ++i)
        d.y.push_back(-89.5 + i);
    const auto smp = sample_profile(exact, d.y);
    std::mt19937 rng(7);
    std::normal_distribution<double> N(0, 1);
    for (std::size_t i = 0; i < d.y.size(); ++i) {
        d.nu.push_back(smp.nu[i] * (1 + 0.01 * N(rng)));
        d.theta.push_back(smp.theta[i] * (1 + 0.01 * N(rng)));
        d.u_x.push_back(smp.u_x[i] + 0.005 * N(rng));
    }
    SteadyParameters start = truth;
    start.pressure = 0.05;
    start.shear_stress = -0.003;
    const auto f = fit_steady_profile(d, start);
    EXPECT_NEAR(f.pressure, 0.1, 0.01 * 0.1);
    EXPECT_NEAR(f.shear_stress, gs::paper::shear_stress, 0.01 * std::abs(gs::paper::shear_stress));
    // the reported uncertainties are consistent with the actual errors (within 4 sigma)
    EXPECT_GT(f.pressure_error, 0);
    EXPECT_GT(f.shear_stress_error, 0);
    EXPECT_LT(std::abs(f.pressure - 0.1), 4 * f.pressure_error + 1e-12);
    EXPECT_LT(std::abs(f.shear_stress - gs::paper::shear_stress), 4 * f.shear_stress_error + 1e-12);
    // sample_profile reproduces the grid values at grid points
    const auto at_grid = sample_profile(exact, {exact.y[100], exact.y[900]});
    EXPECT_NEAR(at_grid.nu[0], exact.nu[100], 1e-14);
    EXPECT_NEAR(at_grid.u_x[1], exact.u_x[900], 1e-14);
}

namespace {
namespace fs = std::filesystem;
int run(const std::string& args) {
    const std::string cmd = std::string(GRANSHEAR_BINARY) + " " + args + " >/dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    return WEXITSTATUS(rc);
}
} // namespace

TEST(SteadyCli, WritesProfileAndSummary) {
    const fs::path dir = fs::temp_directory_path() / "granshear_test_steady_cli";
    fs::remove_all(dir);
    const std::string cfg = std::string(GRANSHEAR_SOURCE_DIR) + "/configs/paper.toml";
    ASSERT_EQ(run("steady " + cfg +
                  fmt::format(" --p {} --tau {}", gs::paper::pressure_frictional,
                              gs::paper::shear_stress) +
                  " --out " + dir.string()),
              0);
    const auto csv = gs::core::read_csv(dir / "steady.csv");
    EXPECT_EQ(csv.rows(), 1801u);
    for (const char* c : {"y", "nu", "theta", "u_x", "du_x_dy"})
        EXPECT_TRUE(csv.has(c)) << c;
    std::ifstream in(dir / "summary.json");
    const auto j = nlohmann::json::parse(in);
    for (const char* k : {"nu_center", "nu_wall", "theta_center", "theta_wall", "u_x_wall",
                          "cluster_width", "epsilon", "p", "tau", "e", "method", "residual"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_DOUBLE_EQ(j["p"].get<double>(), 0.06);
    EXPECT_NEAR(j["epsilon"].get<double>(),
                std::pow(gs::paper::shear_stress / gs::paper::pressure_frictional, 2), 1e-15);
    EXPECT_LT(j["residual"].get<double>(), 1e-6);

    // --epsilon: tau = -p sqrt(epsilon)
    // configs/paper.toml sets steady.pressure = 0.06 (rotational case): fix p = 0.1 here
    ASSERT_EQ(run("steady " + cfg + " --set steady.pressure=0.1 --epsilon 0.000289 --out " +
                  dir.string() + " --force"),
              0);
    std::ifstream in2(dir / "summary.json");
    const auto j2 = nlohmann::json::parse(in2);
    EXPECT_NEAR(j2["tau"].get<double>(), gs::paper::shear_stress, 1e-15);

    // bad input: exit code 2
    EXPECT_EQ(run("steady " + cfg + " --method euler --out " + dir.string() + " --force"), 2);
    EXPECT_EQ(run("steady " + cfg + " --set steady.typo=1 --out " + dir.string() + " --force"), 2);
    EXPECT_EQ(
        run("steady " + cfg + " --epsilon 1e-4 --tau -0.001 --out " + dir.string() + " --force"),
        2);
    fs::remove_all(dir);
}

TEST(SteadyCli, HelpDocumentsEveryOption) {
    const fs::path out = fs::temp_directory_path() / "granshear_test_steady_help.txt";
    std::system((std::string(GRANSHEAR_BINARY) + " steady --help > " + out.string()).c_str());
    std::ifstream in(out);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    for (const char* opt :
         {"--out", "--set", "--p", "--tau", "--epsilon", "--wall-conditions", "--phi", "--Phi",
          "--fit", "--method", "--shape", "--points", "--force", "--quiet"})
        EXPECT_NE(text.find(opt), std::string::npos) << opt;
    fs::remove(out);
}
