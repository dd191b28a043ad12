// `granshear dem` from the outside: configuration errors name the key and exit with 2; a
// short run writes its documented outputs.
#include "cli_runner.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {
using Result = gs::test::CliResult;
Result run(const std::string& args) {
    return gs::test::run_cli(args);
}
const std::string kPaper = gs::test::paper_config();
fs::path tmpdir(const std::string& name) {
    return gs::test::fresh_temp_dir("" + name);
}
} // namespace

TEST(CliDem, ConfigurationErrorsNameTheKeyAndExitWith2) {
    struct Case {
        std::string set, expect;
    };
    const Case cases[] = {
        {"contact.k_n=-1", "contact.k_n"},
        {"contact.k_nn=1", "contact.k_nn"},     // unknown key
        {"contact.mu=\\\"a\\\"", "contact.mu"}, // wrong type
        {"run.dt=0.01", "run.dt"},              // > a tenth of the contact duration
        {"system.area_fraction=0.95", "system.area_fraction"},
        {"system.area_fraction=0.85", "system.area_fraction"}, // cannot be built by insertion
        {"run.threads=-2", "run.threads"},
        {"run.free_flight=\\\"fast\\\"", "run.free_flight"}, // not lazy or sweep
        {"run.parallel_min_particles=-5", "run.parallel_min_particles"},
        {"neighbor.sort_interval=0", "neighbor.sort_interval"},
        {"contact.e_bar=0.85", "contact.e_bar"}, // both eta_n and e_bar
        {"wall.disk_spacing=0", "wall.disk_spacing"},
        {"bogus.key=1", "bogus"},
    };
    for (const auto& c : cases) {
        const auto out = tmpdir("err");
        const auto r = run("dem " + kPaper + " --out " + out.string() + " --set " + c.set +
                           " --set run.t_end=0.01 -q");
        EXPECT_EQ(r.code, 2) << c.set << ": " << r.output;
        EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.set << ": " << r.output;
        fs::remove_all(out);
    }
    const auto r = run("dem /nonexistent/x.toml -q");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("/nonexistent/x.toml"), std::string::npos);
}

TEST(CliDem, ShortRunWritesItsOutputs) {
    const auto out = tmpdir("run");
    const auto r = run("dem " + kPaper + " --out " + out.string() +
                       " --set run.t_end=0.2 --set system.n_particles=500 --set run.threads=1 "
                       "--set output.snapshot_times=[0,0.2] -q");
    ASSERT_EQ(r.code, 0) << r.output;
    for (auto f :
         {"energy.csv", "wall.csv", "summary.json", "snapshots/t=0.csv", "snapshots/t=0.2.csv"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    std::ifstream in(out / "summary.json");
    std::stringstream ss;
    ss << in.rdbuf();
    for (auto key : {"n_particles", "box_lx", "box_ly", "steps", "sim_time", "wall_seconds",
                     "ns_per_particle_step", "threads", "final_energy"})
        EXPECT_NE(ss.str().find(std::string("\"") + key + "\""), std::string::npos) << key;
    fs::remove_all(out);
}
