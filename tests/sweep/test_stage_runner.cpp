// The stage runner of src/runner/ (shared by `reproduce` and `sweep`): a stage is reused when
// its inputs, including the bytes of the granshear binary, are unchanged and its last run
// succeeded; a different binary, a changed configuration or a failed run make it run again.
#include "runner/stage_runner.hpp"

#include "cli_runner.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace {

namespace fs = std::filesystem;
using gs::runner::Stage;
using gs::runner::StageRunner;
using json = nlohmann::json;

json read_json(const fs::path& f) {
    std::ifstream in(f);
    return json::parse(in);
}

// One cheap stage: the steady theory with the paper's stresses (about 0.1 s).
std::vector<Stage> one_steady_stage(const fs::path& config) {
    Stage s;
    s.name = "steady_paper";
    s.command = "steady";
    s.config = config;
    return {s};
}

int run_once(std::vector<Stage>& stages, const fs::path& out, const fs::path& binary) {
    gs::runner::RunnerOptions o;
    o.out = out;
    o.jobs = 1;
    o.executable = binary;
    StageRunner r(stages, o);
    return r.run();
}

TEST(StageRunner, ADifferentBinaryRerunsTheStage) {
    const auto dir = gs::test::fresh_temp_dir("runner_binary");
    fs::create_directories(dir);
    const fs::path bin = GRANSHEAR_BINARY;
    // A copy of the binary with one byte appended: it runs the same, its bytes differ.
    const fs::path other = dir / "granshear-other";
    fs::copy_file(bin, other);
    { std::ofstream(other, std::ios::app | std::ios::binary) << '\0'; }
    fs::permissions(other, fs::perms::owner_all, fs::perm_options::add);

    auto s1 = one_steady_stage(gs::test::paper_config());
    ASSERT_EQ(run_once(s1, dir / "out", bin), 0);
    EXPECT_FALSE(s1[0].cached);
    const auto rec1 = read_json(dir / "out/stages/steady_paper/stage.json");
    EXPECT_EQ(rec1["status"], "ok");
    EXPECT_EQ(rec1["hash"], s1[0].hash);

    auto s2 = one_steady_stage(gs::test::paper_config());
    ASSERT_EQ(run_once(s2, dir / "out", bin), 0);
    EXPECT_TRUE(s2[0].cached) << "same binary, same inputs: reused";
    EXPECT_EQ(s2[0].hash, s1[0].hash);
    const auto m2 = read_json(dir / "out/manifest.json");
    EXPECT_EQ(m2["stages"]["steady_paper"]["original"]["finished"], rec1["finished"]);

    auto s3 = one_steady_stage(gs::test::paper_config());
    ASSERT_EQ(run_once(s3, dir / "out", other), 0);
    EXPECT_FALSE(s3[0].cached) << "another binary: rerun";
    EXPECT_NE(s3[0].hash, s1[0].hash);
    const auto m3 = read_json(dir / "out/manifest.json");
    EXPECT_EQ(m3["binary_hash"], gs::runner::file_hash(other));
    EXPECT_NE(m3["binary_hash"], gs::runner::file_hash(bin));
    fs::remove_all(dir);
}

TEST(StageRunner, AChangedConfigurationOrAFailedRunIsRerun) {
    const auto dir = gs::test::fresh_temp_dir("runner_config");
    fs::create_directories(dir);
    const fs::path bin = GRANSHEAR_BINARY;
    const fs::path cfg = dir / "c.toml";
    fs::copy_file(gs::test::paper_config(), cfg);

    auto s1 = one_steady_stage(cfg);
    ASSERT_EQ(run_once(s1, dir / "out", bin), 0);
    { std::ofstream(cfg, std::ios::app) << "\n# a comment\n"; } // the same content
    auto s2 = one_steady_stage(cfg);
    ASSERT_EQ(run_once(s2, dir / "out", bin), 0);
    EXPECT_TRUE(s2[0].cached);

    auto s3 = one_steady_stage(cfg);
    s3[0].args = {"--set", "steady.pressure=0.07"};
    ASSERT_EQ(run_once(s3, dir / "out", bin), 0);
    EXPECT_FALSE(s3[0].cached) << "a --set changes the configuration text";

    // A stage that fails (an unknown key: exit 2) is recorded as failed and run again.
    auto s4 = one_steady_stage(cfg);
    s4[0].args = {"--set", "steady.no_such_key=1"};
    EXPECT_EQ(run_once(s4, dir / "out", bin), 1);
    EXPECT_EQ(read_json(dir / "out/stages/steady_paper/stage.json")["status"], "failed");
    auto s5 = one_steady_stage(cfg);
    s5[0].args = {"--set", "steady.no_such_key=1"};
    EXPECT_EQ(run_once(s5, dir / "out", bin), 1);
    EXPECT_FALSE(s5[0].cached);
    EXPECT_EQ(s5[0].exit_code, 2);
    fs::remove_all(dir);
}

} // namespace
