// `mpirun -np R granshear dem CONFIG` (docs/mpi.md, "Runs"): the files of a run on R ranks are
// those of one process, byte for byte (summary.json but its timings and rank count); what
// cannot run decomposed yet is refused with exit 2 naming the key, writing nothing; SIGTERM ends
// every rank with the checkpoint kept, and that checkpoint resumes on another rank count.
#include "cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

using namespace gs;
namespace fs = std::filesystem;

namespace {

// (as root in CI containers; passive waits: the ranks share two cores)
const char* kEnv = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                   "OMP_WAIT_POLICY=passive OMPI_MCA_mpi_yield_when_idle=1";

test::CliResult shell(const std::string& cmd) {
    FILE* f = popen((cmd + " 2>&1").c_str(), "r");
    std::string out;
    char buf[4096];
    while (f && fgets(buf, sizeof buf, f))
        if (out.size() < 100000) out += buf;
    const int status = f ? pclose(f) : -1;
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

std::string dem_cmd(int ranks, const std::string& args) {
    const std::string bin = GRANSHEAR_BINARY;
    if (ranks == 0) return bin + " dem " + args; // (one process, no mpirun)
    return std::string(kEnv) + " mpirun -np " + std::to_string(ranks) +
           " --oversubscribe --bind-to none " + bin + " dem " + args;
}

// A sheared (or resting) box on the sweep engine, sorted at every 16th rebuild from the start
// so that disks migrate between ranks.
std::string box_args(const std::string& config, double t_end) {
    return std::string(GRANSHEAR_SOURCE_DIR) + "/configs/" + config +
           " --set run.free_flight=\\\"sweep\\\" --set run.t_end=" + std::to_string(t_end) +
           " --set neighbor.sort_min_particles=0 --set contact.tangential=true -q";
}

std::string read(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// Every file of the two runs the same, summary.json but its timings and rank count.
void expect_same_files(const fs::path& a, const fs::path& b) {
    std::size_t files = 0;
    for (const auto& e : fs::recursive_directory_iterator(a)) {
        if (!e.is_regular_file()) continue;
        const auto rel = fs::relative(e.path(), a);
        ASSERT_TRUE(fs::exists(b / rel)) << rel;
        if (rel == "summary.json") {
            auto ja = nlohmann::json::parse(read(a / rel)),
                 jb = nlohmann::json::parse(read(b / rel));
            for (const char* k :
                 {"wall_seconds", "advance_seconds", "ns_per_particle_step", "ranks"}) {
                ja.erase(k);
                jb.erase(k);
            }
            EXPECT_EQ(ja, jb) << "summary.json";
        } else {
            EXPECT_TRUE(read(a / rel) == read(b / rel)) << rel << " differs";
        }
        ++files;
    }
    EXPECT_GE(files, 6u); // (energy, box, contacts, snapshots, config, summary)
    EXPECT_TRUE(fs::exists(a / "energy.csv") && fs::exists(a / "snapshots"));
}

} // namespace

TEST(MpirunDem, TheFilesOfTwoAndFourRanksAreThoseOfOneProcessInEveryBoundary) {
    const auto dir = test::fresh_temp_dir("mpirun_files");
    // (the channel smaller than the paper's, its wall.csv and profiles included)
    const std::string small_channel =
        " --set system.n_particles=1000 --set system.channel_width=40";
    for (const std::string config : {"usf.toml", "hcs.toml", "paper.toml"}) {
        const double t_end = config == "usf.toml" ? 4.0 : 2.0;
        const std::string args =
            box_args(config, t_end) + (config == "paper.toml" ? small_channel : "");
        const auto one = dir / (config + "-1");
        ASSERT_EQ(shell(dem_cmd(0, args + " --out " + one.string())).code, 0);
        for (int ranks : {2, 4}) {
            const auto many = dir / (config + "-" + std::to_string(ranks));
            const auto r = shell(dem_cmd(ranks, args + " --out " + many.string()));
            ASSERT_EQ(r.code, 0) << r.output;
            expect_same_files(one, many);
            EXPECT_EQ(nlohmann::json::parse(read(many / "summary.json"))["ranks"], ranks);
        }
    }
}

TEST(MpirunDem, WhatDoesNotRunOnRanksYetIsRefusedNamingTheKeyAndWritesNothing) {
    const auto dir = test::fresh_temp_dir("mpirun_refused");
    const auto out = dir / "channel";
    const auto r = shell(dem_cmd(2, test::paper_config() + " --out " + out.string() + " -q"));
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("run.free_flight"), std::string::npos)
        << r.output; // (paper.toml: lazy)
    EXPECT_FALSE(fs::exists(out));
}

TEST(MpirunDem, SigtermEndsEveryRankWithACheckpointThatResumesOnAnotherRankCount) {
    const auto dir = test::fresh_temp_dir("mpirun_sigterm");
    const auto one = dir / "one", cut = dir / "cut";
    const std::string args = box_args("usf.toml", 60.0) + " --set run.checkpoint_interval=2";
    ASSERT_EQ(shell(dem_cmd(0, args + " --out " + one.string())).code, 0);
    // Three ranks, stopped by SIGTERM once the run is under way (its first checkpoint written:
    // the ranks' handlers are in place).
    // SIGTERM to every rank, as Slurm's scancel does.  (Given to mpirun, it reaches the ranks
    // too, but mpirun kills them 1 s later, odls_base_sigkill_timeout: on a loaded machine
    // that may come before the interrupt's checkpoint, and the periodic one is what is kept.)
    const std::string start = "( " + dem_cmd(3, args + " --out " + cut.string()) + " > " +
                              (dir / "log").string() + " 2>&1 & wait )";
    std::thread runner([&] { shell(start); });
    for (int i = 0; i < 1200 && !fs::exists(cut / "checkpoint.bin"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    shell("pkill -TERM -f '^[^ ]*granshear dem .*--out " + cut.string() + "$'");
    runner.join();
    EXPECT_NE(read(dir / "log").find("interrupted at t ="), std::string::npos) << read(dir / "log");
    ASSERT_TRUE(fs::exists(cut / "checkpoint.bin")) << read(dir / "log");
    const auto r = shell(dem_cmd(2, "--resume " + cut.string() + " -q"));
    ASSERT_EQ(r.code, 0) << r.output;
    expect_same_files(one, cut);
}

TEST(MpirunDem, ARankThatDiesEndsEveryRankAndTheLastCheckpointResumes) {
    const auto dir = test::fresh_temp_dir("mpirun_dead_rank");
    const auto one = dir / "one", cut = dir / "cut";
    const std::string args = box_args("usf.toml", 60.0) + " --set run.checkpoint_interval=2";
    ASSERT_EQ(shell(dem_cmd(0, args + " --out " + one.string())).code, 0);
    const auto log = dir / "log";
    std::thread runner([&] {
        const auto r = shell(dem_cmd(3, args + " --out " + cut.string()) + " > " + log.string());
        std::ofstream(dir / "code") << r.code;
    });
    // Once a checkpoint exists, one rank (not rank 0: the last started) is killed outright.
    for (int i = 0; i < 600 && !fs::exists(cut / "checkpoint.bin"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_TRUE(fs::exists(cut / "checkpoint.bin"));
    const auto t0 = std::chrono::steady_clock::now();
    shell("kill -KILL $(pgrep -f 'granshear dem .*--out " + cut.string() +
          "$' | sort -n | tail -1)");
    runner.join(); // (the other ranks end: no rank is left waiting for the dead one)
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(waited, 60.0);
    EXPECT_NE(read(dir / "code"), "0") << read(log);
    EXPECT_EQ(shell("pgrep -f 'granshear dem .*--out " + cut.string() + "$'").output, "");
    // The last checkpoint, written whole by rank 0 before, resumes (on one process here) to
    // the files of the uninterrupted run.
    const auto r = shell(dem_cmd(0, "--resume " + cut.string() + " -q"));
    ASSERT_EQ(r.code, 0) << r.output;
    expect_same_files(one, cut);
}
