// The periodic and Lees-Edwards boxes from the command line (docs/dem.md "Boundaries"): bad
// input names its key and exits with 2 before anything is written; the shipped configurations
// run and report the box's measurement beside the kinetic theory.
#include "cli_runner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {
std::string config(const std::string& name) {
    return std::string(GRANSHEAR_SOURCE_DIR) + "/configs/" + name;
}
} // namespace

TEST(BoxesCli, BadBoxInputNamesItsKeyBeforeAnythingIsWritten) {
    struct Case {
        std::string config, set, expect;
    };
    const std::string usf = config("usf.toml"), hcs = config("hcs.toml"),
                      paper = gs::test::paper_config();
    const std::vector<Case> cases = {
        // a shear rate where the boundary does not shear
        {paper, "--set system.shear_rate=1", "system.shear_rate"},
        {hcs, "--set system.shear_rate=0.5", "system.shear_rate"},
        // the shear rate of a Lees-Edwards box: given, finite, not negative
        {usf, "--set system.shear_rate=-1", "system.shear_rate"},
        {usf, "--set system.shear_rate=nan", "system.shear_rate"},
        {usf, "--set system.shear_rate=inf", "system.shear_rate"},
        {usf, "--set system.shear_rate=-inf", "system.shear_rate"},
        {usf, "--set system.shear_rate=\\\"fast\\\"", "system.shear_rate"},
        // the walls' keys in a box, the boxes' keys with walls
        {usf, "--set system.channel_width=50", "system.channel_width"},
        {hcs, "--set wall.speed=1", "wall.speed"},
        {hcs, "--set wall.disk_spacing=1", "wall.disk_spacing"},
        {usf, "--set init.shear_profile=true", "init.shear_profile"},
        {paper, "--set system.aspect_ratio=2", "system.aspect_ratio"},
        {paper, "--set wall.enabled=false", "wall.enabled"},
        // the boundary's name, the aspect ratio
        {usf, "--set system.boundary=\\\"lees-edwards\\\"", "system.boundary"},
        {usf, "--set system.boundary=3", "system.boundary"},
        {usf, "--set system.aspect_ratio=0", "system.aspect_ratio"},
        {usf, "--set system.aspect_ratio=-2", "system.aspect_ratio"},
        {usf, "--set system.aspect_ratio=nan", "system.aspect_ratio"},
        {usf, "--set system.aspect_ratio=1e300", "system.aspect_ratio"},
        // a box narrower than the neighbour stencil (3 (sigma + skin))
        {usf, "--set system.n_particles=2", "narrower than the neighbour stencil"},
        {hcs, "--set system.aspect_ratio=1000", "narrower than the neighbour stencil"},
        {usf, "--set system.n_particles=4 --set system.area_fraction=0.5",
         "narrower than the neighbour stencil"},
    };
    const auto root = gs::test::fresh_temp_dir("boxes_bad");
    int n = 0;
    for (const auto& c : cases) {
        const fs::path out = root / ("case" + std::to_string(n++));
        const auto r = gs::test::run_cli("dem " + c.config + " " + c.set +
                                         " --set run.t_end=0.01 --out " + out.string() + " -q");
        const std::string where = c.config + " " + c.set + "\n" + r.output.substr(0, 1500);
        EXPECT_EQ(r.code, 2) << where;
        EXPECT_NE(r.output.find(c.expect), std::string::npos) << where;
        EXPECT_EQ(r.output.find("internal error"), std::string::npos) << where;
        EXPECT_FALSE(fs::exists(out)) << where;
    }
    fs::remove_all(root);
}

TEST(BoxesCli, ShippedBoxesRunAndReportBesideTheTheory) {
    const auto root = gs::test::fresh_temp_dir("boxes_run");
    // Uniform shear: a short run; the box's stresses, the work of the sliding boundary and the
    // Jenkins-Richman uniform shear state with both forms of the dissipation.
    {
        const auto out = root / "usf";
        const auto r = gs::test::run_cli("dem " + config("usf.toml") +
                                         " --set run.t_end=12 --set fields.steady_start=6 --out " +
                                         out.string() + " -q");
        ASSERT_EQ(r.code, 0) << r.output;
        std::ifstream in(out / "summary.json");
        const auto s = nlohmann::json::parse(in);
        const auto& b = s.at("box");
        EXPECT_EQ(s.at("boundary"), "lees_edwards");
        // sheared: P_xy < 0 (momentum flows down the gradient), the gas is heated
        EXPECT_LT(b.at("P_xy").at("mean").get<double>(), 0.0);
        EXPECT_GT(b.at("theta").at("mean").get<double>(), 5.0);
        // the exact time average from the work of the boundary agrees with the sampled stress
        EXPECT_NEAR(b.at("P_xy_from_work").get<double>(), b.at("P_xy").at("mean").get<double>(),
                    0.1 * std::fabs(b.at("P_xy").at("mean").get<double>()));
        const auto& jr = b.at("theory").at("jenkins_richman");
        const auto& pr = b.at("theory").at("printed");
        EXPECT_NEAR(pr.at("theta").get<double>() / jr.at("theta").get<double>(), 2.0, 1e-9);
        EXPECT_GT(b.at("T_rot").at("mean").get<double>(), 0.0); // friction spins the disks
        for (const char* f : {"energy.csv", "box.csv", "contacts.csv", "steady_profile.csv"})
            EXPECT_TRUE(fs::exists(out / f)) << f;
        EXPECT_FALSE(fs::exists(out / "wall.csv"));
    }
    // Cooling: Haff's law fitted beside the theory's Haff time.
    {
        const auto out = root / "hcs";
        const auto r = gs::test::run_cli("dem " + config("hcs.toml") +
                                         " --set run.t_end=20 --out " + out.string() + " -q");
        ASSERT_EQ(r.code, 0) << r.output;
        std::ifstream in(out / "summary.json");
        const auto s = nlohmann::json::parse(in);
        const auto& b = s.at("box");
        const double t0 = b.at("haff_fit").at("t0").get<double>();
        const double t0_jr = b.at("theory").at("jenkins_richman").at("haff_time").get<double>();
        EXPECT_NEAR(t0 / t0_jr, 1.0, 0.25);
        EXPECT_EQ(b.at("T_rot").at("mean").get<double>(), 0.0); // frictionless
        EXPECT_LT(b.at("decay_per_collision").at("dlnT_dc").get<double>(), 0.0);
    }
    fs::remove_all(root);
}
