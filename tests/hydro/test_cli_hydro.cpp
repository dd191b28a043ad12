// `granshear hydro` end to end: help, outputs, the DEM fit, input errors, instability exit.
#include "core/io.hpp"
#include "core/paper_values.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("granshear_test_hydro_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}
int run(const std::string& args, const fs::path& log) {
    const std::string cmd =
        std::string(GRANSHEAR_BINARY) + " " + args + " >" + log.string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    return WEXITSTATUS(rc);
}
std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), {}};
}
void write(const fs::path& p, const std::string& s) {
    std::ofstream out(p);
    out << s;
}
nlohmann::json read_json(const fs::path& p) {
    return nlohmann::json::parse(slurp(p));
}
const std::string small_config = "[system]\nchannel_width = 40\narea_fraction = 0.121\n"
                                 "[kinetic]\nrestitution = " +
                                 fmt::format("{}", gs::paper::restitution) +
                                 "\n[hydro]\ngrid_spacing = 1.0\noutput_times = [20, 30]\n"
                                 "init_shear = 0.0\n";
} // namespace

TEST(CliHydro, HelpDocumentsEveryOption) {
    const auto d = scratch("help");
    ASSERT_EQ(run("hydro --help", d / "log"), 0);
    const auto h = slurp(d / "log");
    for (const char* opt :
         {"--model", "--integrator", "--init", "--init-dem", "--init-time", "--out", "--set",
          "--until-steady", "--force", "--quiet", "summary.json", "profiles/t=<time>.csv"})
        EXPECT_NE(h.find(opt), std::string::npos) << opt;
}

TEST(CliHydro, WritesProfilesAndSummary) {
    const auto d = scratch("run");
    write(d / "c.toml", small_config);
    for (std::string model : {"full", "simplified"}) {
        const auto out = d / model;
        ASSERT_EQ(run("hydro " + (d / "c.toml").string() + " -q --model " + model + " --out " +
                          out.string(),
                      d / "log"),
                  0)
            << slurp(d / "log");
        for (const char* t : {"t=20.csv", "t=30.csv"}) {
            const auto table = gs::core::read_csv(out / "profiles" / t);
            for (const char* c : {"y", "nu", "u_x", "u_y", "theta", "P_xy", "P_yy", "q_y"})
                EXPECT_TRUE(table.has(c)) << c;
            ASSERT_EQ(table.rows(), 41u);
            EXPECT_DOUBLE_EQ(table.col("y").front(), -20.0);
            EXPECT_DOUBLE_EQ(table.col("u_y").front(), 0.0);
        }
        const auto j = read_json(out / "summary.json");
        EXPECT_EQ(j["model"], model);
        EXPECT_EQ(j["integrator"], "rk4");
        EXPECT_EQ(j["status"], "completed");
        EXPECT_EQ(j["steps"], 1000);
        EXPECT_LT(std::abs(j["mass_drift"].get<double>()), 1e-10);
        EXPECT_NEAR(j["mean_area_fraction"].get<double>(), 0.121, 1e-12);
        for (const char* k : {"wall_work", "wall_dissipation", "collisional_dissipation",
                              "delta_internal", "delta_kinetic", "residual"})
            EXPECT_TRUE(j["energy_budget"].contains(k)) << k;
        EXPECT_TRUE(j.contains("steady"));
        EXPECT_TRUE(j.contains("residual_norm"));
        EXPECT_TRUE(j.contains("nu_center"));
        EXPECT_TRUE(j.contains("theta_center"));
        EXPECT_GT(j["wall_seconds"].get<double>(), 0.0);
    }
}

TEST(CliHydro, FitsTheDemProfileAndWritesTheCoefficients) {
    const auto d = scratch("dem");
    write(d / "c.toml", small_config);
    fs::create_directories(d / "dem" / "profiles");
    {
        std::ofstream f(d / "dem" / "profiles" / "t=20.csv");
        f << std::setprecision(17) << "y,nu,u_x,u_y,theta,extra\n";
        for (int i = 0; i < 40; ++i) {
            const double y = -19.5 + i;
            f << y << "," << 0.1 + 1e-4 * y * y << "," << 0.04 * y << "," << 1e-6 * y * y * y << ","
              << 1.0 - 1e-3 * y * y + 1e-6 * y * y * y * y << ",7\n";
        }
    }
    ASSERT_EQ(run("hydro " + (d / "c.toml").string() + " -q --init-dem " + (d / "dem").string() +
                      " --out " + (d / "out").string(),
                  d / "log"),
              0)
        << slurp(d / "log");
    const auto fit = read_json(d / "out" / "init_fit.json");
    EXPECT_EQ(fit["kind"], "dem_fit");
    const auto& nu = fit["fit"]["nu"];
    EXPECT_EQ(nu["powers"], (std::vector<int>{0, 2, 4, 6}));
    EXPECT_NEAR(nu["coefficients"][0].get<double>(), 0.1, 1e-10);
    EXPECT_NEAR(nu["coefficients"][1].get<double>(), 1e-4, 1e-12);
    EXPECT_EQ(fit["fit"]["u_x"]["powers"], (std::vector<int>{1, 3, 5}));
    EXPECT_NEAR(fit["fit"]["u_x"]["coefficients"][0].get<double>(), 0.04, 1e-10);
    EXPECT_NEAR(fit["fit"]["theta"]["coefficients"][2].get<double>(), 1e-6, 1e-12);
    EXPECT_NEAR(fit["fit"]["u_y"]["coefficients"][1].get<double>(), 1e-6, 1e-12);
    // The initial profile is the fit on the grid nodes (the walls at +-20 included).
    const auto t20 = gs::core::read_csv(d / "out" / "profiles" / "t=20.csv");
    EXPECT_NEAR(t20.col("nu").back(), 0.1 + 1e-4 * 400, 1e-10);
    EXPECT_NEAR(t20.col("u_x").front(), -0.8, 1e-10);
}

TEST(CliHydro, RejectsBadInputWithExitCode2) {
    const auto d = scratch("bad");
    write(d / "c.toml", std::string(small_config) + "roughnes = 0.3\n");
    EXPECT_EQ(
        run("hydro " + (d / "c.toml").string() + " -q --out " + (d / "o1").string(), d / "log"), 2);
    EXPECT_NE(slurp(d / "log").find("roughnes"), std::string::npos);
    write(d / "c2.toml", small_config);
    EXPECT_EQ(run("hydro " + (d / "c2.toml").string() + " -q --set hydro.grid_spacing=0.7 --out " +
                      (d / "o2").string(),
                  d / "log"),
              2);
    EXPECT_NE(slurp(d / "log").find("grid_spacing"), std::string::npos);
    EXPECT_EQ(run("hydro " + (d / "c2.toml").string() + " -q --init-dem " +
                      (d / "nowhere").string() + " --out " + (d / "o3").string(),
                  d / "log"),
              2);
    EXPECT_NE(slurp(d / "log").find("t=20.csv"), std::string::npos);
}

TEST(CliHydro, UnstableExplicitRunStopsWithExitCode3AndKeepsOutputs) {
    const auto d = scratch("unstable");
    write(d / "c.toml", small_config);
    const int rc = run("hydro " + (d / "c.toml").string() + " -q --set hydro.time_step=0.6 --out " +
                           (d / "o").string(),
                       d / "log");
    EXPECT_EQ(rc, 3);
    const auto log = slurp(d / "log");
    EXPECT_NE(log.find("unstable"), std::string::npos) << log;
    EXPECT_NE(log.find("--integrator cvode"), std::string::npos) << log;
    EXPECT_TRUE(fs::exists(d / "o" / "profiles" / "t=20.csv"));
    const auto j = read_json(d / "o" / "summary.json");
    EXPECT_EQ(j["status"], "unstable");
    // and the stiff integrator runs the same case
    EXPECT_EQ(run("hydro " + (d / "c.toml").string() + " -q --integrator cvode --out " +
                      (d / "o2").string(),
                  d / "log"),
              0)
        << slurp(d / "log");
}
