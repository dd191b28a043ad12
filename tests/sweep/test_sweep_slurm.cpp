// `granshear sweep --submit slurm` against a real one-node Slurm cluster (Debian's slurm-wlm and
// munge, started and stopped here by scripts/slurm-local.sh): submit, array tasks, the collect
// job after them; the same table as the local run and bit-identical outputs per point; a point
// on two ranks (--ntasks=2) with the bits of one process.
// Needs root and the packages (scripts/install-deps.sh); skipped, saying why, without them.
#include "sweep_test_support.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <unistd.h>

namespace {

using namespace gs::test;

const std::string kScript = std::string(GRANSHEAR_SOURCE_DIR) + "/scripts/slurm-local.sh";

// Stops the cluster whatever happens in the test.
struct Cluster {
    fs::path dir;
    bool started = false;
    std::string output;
    explicit Cluster(fs::path d) : dir(std::move(d)) {
        const auto r = run_shell("bash " + kScript + " start " + dir.string());
        output = r.output;
        started = r.code == 0;
        if (started) ::setenv("SLURM_CONF", (dir / "slurm.conf").c_str(), 1);
    }
    ~Cluster() {
        run_shell("bash " + kScript + " stop " + dir.string());
        ::unsetenv("SLURM_CONF");
    }
};

bool have(const char* prog) {
    return std::system((std::string("command -v ") + prog + " >/dev/null 2>&1").c_str()) == 0;
}

// The body of the test; the cluster is stopped when it returns (before DIR is removed).
void submit_and_compare(const fs::path& dir) {
    const auto t0 = std::chrono::steady_clock::now();
    Cluster cluster(dir / "cluster");
    ASSERT_TRUE(cluster.started) << cluster.output;
    const double t_up =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    // 6 points, 2 per array task: 3 tasks
    const auto spec = write_spec(dir, "tiny.toml",
                                 dem_spec(2.0, "[0.8, 0.85, 0.9]", "[1, 2]", "") +
                                     "[slurm]\npoints_per_task = 2\n");
    const auto local = dir / "local", slurm = dir / "slurm";
    const auto r0 = run_cli("sweep " + spec.string() + " --out " + local.string() + " -q");
    ASSERT_EQ(r0.code, 0) << r0.output;

    const auto t1 = std::chrono::steady_clock::now();
    const auto r =
        run_cli("sweep " + spec.string() + " --out " + slurm.string() + " --submit slurm --wait");
    const double t_slurm =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    ASSERT_EQ(r.code, 0) << r.output << "\nslurmctld log:\n"
                         << slurp(dir / "cluster/log/slurmctld.log");
    EXPECT_NE(r.output.find("3 tasks, 2 points each"), std::string::npos) << r.output;
    const auto jobs = read_json(slurm / "slurm/jobs.json");
    EXPECT_EQ(jobs["tasks"], 3);
    EXPECT_NE(slurp(slurm / "slurm/array.sbatch").find("#SBATCH --array=0-2"), std::string::npos);
    EXPECT_NE(slurp(slurm / "slurm/collect.sbatch").find("sweep --collect"), std::string::npos);
    // every array task ran its two points; the collect job wrote the manifest and the table
    for (int k = 0; k < 3; ++k) {
        const auto log = slurp(slurm / ("slurm/task-" + std::to_string(k) + ".out"));
        EXPECT_EQ(std::count(log.begin(), log.end(), '\n') > 0, true);
        EXPECT_NE(log.find("2 points in"), std::string::npos) << "task " << k << ": " << log;
    }
    EXPECT_NE(slurp(slurm / "slurm/collect.out").find("6 of 6 points finished"), std::string::npos)
        << slurp(slurm / "slurm/collect.out");
    const auto m = read_json(slurm / "manifest.json");
    EXPECT_EQ(m["points_ok"], 6);

    EXPECT_EQ(table_without_times(slurm / "results.csv"),
              table_without_times(local / "results.csv"));
    int compared = 0;
    for (const auto& d : fs::directory_iterator(local / "runs/tiny")) {
        const auto other = slurm / "runs/tiny" / d.path().filename();
        for (const auto& f : deterministic_outputs()) {
            EXPECT_EQ(slurp(d.path() / f), slurp(other / f)) << d.path().filename() << "/" << f;
            ++compared;
        }
        for (const auto& p : fs::directory_iterator(d.path() / "profiles"))
            EXPECT_EQ(slurp(p.path()), slurp(other / "profiles" / p.path().filename())) << p.path();
        EXPECT_EQ(read_json(d.path() / "stage.json")["hash"],
                  read_json(other / "stage.json")["hash"]);
    }
    EXPECT_EQ(compared, 6 * static_cast<int>(deterministic_outputs().size()));

    // a second submission reuses every point (the tasks find them finished)
    const auto r2 =
        run_cli("sweep " + spec.string() + " --out " + slurm.string() + " --submit slurm --wait");
    ASSERT_EQ(r2.code, 0) << r2.output;
    EXPECT_NE(slurp(slurm / "slurm/task-0.out").find("0 run, 2 reused"), std::string::npos)
        << slurp(slurm / "slurm/task-0.out");
    std::printf("cluster up in %.1f s; submit to collected in %.1f s\n", t_up, t_slurm);

    // A point on two ranks ([sweep] ranks = 2: --ntasks=2, mpirun inside the job; docs/mpi.md):
    // the files of the same point run locally on one.  (mpirun as root, its ranks waiting
    // passively on the node's cores: sbatch hands the job this environment.)
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    ::setenv("OMP_WAIT_POLICY", "passive", 1);
    const std::string sweep_engine = "\"run.free_flight\" = \"sweep\"\n"
                                     "\"system.n_particles\" = 1000\n"
                                     "\"system.channel_width\" = 40\n";
    const std::string one_text = dem_spec(1.0, "[0.8]", "[1]", sweep_engine);
    std::string two_text = one_text;
    two_text.replace(two_text.find("[sweep]\n"), 8, "[sweep]\nranks = 2\n");
    const auto one_rank = dir / "one_rank", two_ranks = dir / "two_ranks";
    const auto r3 = run_cli("sweep " + write_spec(dir, "one.toml", one_text).string() + " --out " +
                            one_rank.string() + " -q");
    ASSERT_EQ(r3.code, 0) << r3.output;
    const auto r4 = run_cli("sweep " + write_spec(dir, "two.toml", two_text).string() + " --out " +
                            two_ranks.string() + " --submit slurm --wait");
    ASSERT_EQ(r4.code, 0) << r4.output;
    EXPECT_NE(slurp(two_ranks / "slurm/array.sbatch").find("#SBATCH --ntasks=2"),
              std::string::npos);
    int points = 0;
    for (const auto& d : fs::directory_iterator(one_rank / "runs/tiny")) {
        const auto other = two_ranks / "runs/tiny" / d.path().filename();
        ASSERT_TRUE(fs::exists(other / "summary.json")) << slurp(two_ranks / "slurm/task-0.out");
        EXPECT_EQ(read_json(other / "summary.json")["ranks"], 2);
        EXPECT_EQ(read_json(d.path() / "summary.json")["ranks"], 1);
        for (const auto& f : deterministic_outputs())
            EXPECT_EQ(slurp(d.path() / f), slurp(other / f)) << d.path().filename() << "/" << f;
        ++points;
    }
    EXPECT_EQ(points, 1);
}

TEST(SweepSlurm, ArrayTasksAndCollectGiveTheTableOfTheLocalRun) {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root (the one-node cluster runs as root)";
    for (const char* p : {"sbatch", "slurmctld", "slurmd", "munged"})
        if (!have(p))
            GTEST_SKIP() << p
                         << " not installed (scripts/install-deps.sh installs slurm-wlm, munge)";
    const auto dir = fresh_temp_dir("sweep_slurm");
    submit_and_compare(dir);
    if (!HasFailure()) fs::remove_all(dir); // on failure the logs stay for a look
}

} // namespace
