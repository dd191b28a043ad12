// `granshear dem` writes the coarse-grained outputs: profiles at the requested times with the
// columns the hydro solver reads, 2D fields, the steady profile with errors, stress.csv,
// contacts.csv and the summary keys; bad [fields] input names the key and exits with 2.
#include "cli_runner.hpp"
#include "core/paper_values.hpp"

#include <gtest/gtest.h>

#include "core/io.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {
using Result = gs::test::CliResult;
Result run(const std::string& args) {
    return gs::test::run_cli(args);
}
const std::string kPaper = gs::test::paper_config();
fs::path tmpdir(const std::string& name) {
    return gs::test::fresh_temp_dir("fields_" + name);
}
} // namespace

TEST(CliFields, ShortRunWritesProfilesFieldsStressAndContacts) {
    const auto out = tmpdir("run");
    const auto r = run("dem " + kPaper + " --out " + out.string() +
                       " --set run.t_end=1 --set system.n_particles=500 --set run.threads=1 "
                       "--set fields.times=[0.5,1] --set fields.window=0.4 -q");
    ASSERT_EQ(r.code, 0) << r.output;
    for (auto f : {"profiles/t=0.5.csv", "profiles/t=1.csv", "fields/t=0.5.csv", "fields/t=1.csv",
                   "steady_profile.csv", "stress.csv", "contacts.csv", "energy.csv", "wall.csv"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    const auto prof = gs::core::read_csv(out / "profiles/t=0.5.csv");
    for (auto c : {"y", "nu", "u_x", "u_y", "theta", "P_xx", "P_xy", "P_yy", "counts"})
        EXPECT_TRUE(prof.has(c)) << c;
    // 180 slabs of width 1 across Delta = 180, centred on the channel centre; the mean area
    // fraction of the slabs is the system's
    ASSERT_EQ(prof.rows(), 180u);
    EXPECT_NEAR(prof.col("y").front(), -89.5, 1e-12);
    double nu = 0;
    for (double v : prof.col("nu"))
        nu += v / 180;
    EXPECT_NEAR(nu, 0.121, 1e-9);
    const auto steady = gs::core::read_csv(out / "steady_profile.csv");
    for (auto c : {"nu_err", "u_x_err", "theta_err", "P_xy_err", "P_yy_err"})
        EXPECT_TRUE(steady.has(c)) << c;
    const auto stress = gs::core::read_csv(out / "stress.csv");
    EXPECT_EQ(stress.rows(), 11u); // every 0.1 from t = 0
    const auto contacts = gs::core::read_csv(out / "contacts.csv");
    EXPECT_EQ(contacts.rows(), 11u);
    std::ifstream in(out / "summary.json");
    const auto j = nlohmann::json::parse(in);
    for (auto key : {"contact_fraction", "multibody_fraction", "contact_statistics",
                     "steady_stress", "fields", "n_particles", "final_energy"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_DOUBLE_EQ(j["contact_statistics"]["contact_fraction_paper"].get<double>(),
                     gs::paper::contact_fraction);
    fs::remove_all(out);
}

TEST(CliFields, BadFieldsInputNamesTheKey) {
    for (std::string set : {"fields.sample_interval=0", "fields.window=-1",
                            "fields.steady_blocks=1", "fields.slab_width=0", "fields.bogus=1"}) {
        const auto out = tmpdir("err");
        const auto r = run("dem " + kPaper + " --out " + out.string() + " --set " + set +
                           " --set run.t_end=0.01 -q");
        EXPECT_EQ(r.code, 2) << set << ": " << r.output;
        EXPECT_NE(r.output.find(set.substr(0, set.find('='))), std::string::npos) << r.output;
        fs::remove_all(out);
    }
}
