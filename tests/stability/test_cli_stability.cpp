// `granshear stability`: --help, bad input (exit 2, naming the option or key, nothing written),
// and a quick run whose outputs hold the library's numbers.
#include "cli_runner.hpp"
#include "kinetic/closures.hpp"
#include "stability/homogeneous_cooling.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using gs::test::run_cli;

TEST(StabilityCli, HelpDescribesTheCommand) {
    const auto r = run_cli("stability --help");
    EXPECT_EQ(r.code, 0) << r.output;
    for (const char* word : {"--nu", "--e", "--k", "--quick", "docs/stability.md", "summary.json",
                             "critical_sizes.csv"})
        EXPECT_NE(r.output.find(word), std::string::npos) << word;
}

TEST(StabilityCli, BadInputExitsWith2NamingItAndWritesNothing) {
    const auto dir = gs::test::fresh_temp_dir("stability_bad");
    const std::string cfg = gs::test::paper_config();
    struct Case {
        std::string args, names;
    };
    const Case cases[] = {
        {"--k 0.1 0", "--k"},
        {"--k -0.5", "--k"},
        {"--nu 0", "--nu"},
        {"--nu 0.82", "--nu"},
        {"--nu 1.5", "--nu"},
        {"--e 0", "--e"},
        {"--e 1.01", "--e"},
        {"--e -0.2", "--e"},
        {"--set stability.wavenumbers=[0.1,-1]", "stability.wavenumbers"},
        {"--set stability.kx=[0]", "stability.kx"},
        {"--set system.area_fraction=0.9", "system.area_fraction"},
        {"--set kinetic.restitution=0", "kinetic.restitution"},
        {"--set kinetic.restitution=1.5", "kinetic.restitution"},
        {"--set stability.spacing=7", "stability.spacing"},
        {"--set stability.no_such_key=1", "stability.no_such_key"},
    };
    int i = 0;
    for (const auto& c : cases) {
        const fs::path out = dir / ("out" + std::to_string(i++));
        const auto r = run_cli("stability " + cfg + " --quick --no-plot -q " + c.args + " --out " +
                               out.string());
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find(c.names), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_FALSE(fs::exists(out / "summary.json")) << c.args;
    }
    fs::remove_all(dir);
}

// The quick run (no Couette) writes the tables and its HCS critical sizes are the library's;
// e = 1 (allowed) has no critical size and no uniform shear state, and says so.
TEST(StabilityCli, QuickRunWritesTheLibrarysNumbers) {
    const auto dir = gs::test::fresh_temp_dir("stability_quick");
    const auto r = run_cli("stability " + gs::test::paper_config() +
                           " --quick --no-plot -q --set stability.couette=false --nu 0.2 --e 0.9"
                           " --out " +
                           (dir / "a").string());
    ASSERT_EQ(r.code, 0) << r.output;
    std::ifstream in(dir / "a" / "summary.json");
    const auto j = nlohmann::json::parse(in);
    const auto c = gs::stability::hcs_critical_sizes(0.2, 0.9, gs::kinetic::Closures{});
    EXPECT_NEAR(j["hcs"]["L_shear"].get<double>(), c.shear, 1e-9 * c.shear);
    EXPECT_NEAR(j["hcs"]["L_heat"].get<double>(), c.heat, 1e-9 * c.heat);
    EXPECT_EQ(j["usf"]["layering_unstable"], false); // nu = 0.2 < nu_* (docs/stability.md)
    EXPECT_EQ(j["table"]["rows"].size(), 2u * 6u * 4u);
    for (const char* f : {"hcs_modes.csv", "usf_layering_modes.csv", "shearing_waves.csv",
                          "critical_sizes.csv", "lc_vs_e.csv", "stability_map.csv"})
        EXPECT_TRUE(fs::exists(dir / "a" / f)) << f;
    const auto e1 = run_cli("stability " + gs::test::paper_config() +
                            " --quick --no-plot -q --set stability.couette=false --e 1 --out " +
                            (dir / "b").string());
    ASSERT_EQ(e1.code, 0) << e1.output;
    std::ifstream in1(dir / "b" / "summary.json");
    const auto j1 = nlohmann::json::parse(in1);
    EXPECT_TRUE(j1["hcs"]["critical_sizes"].is_null());
    EXPECT_TRUE(j1["usf"].contains("note"));
    fs::remove_all(dir);
}
