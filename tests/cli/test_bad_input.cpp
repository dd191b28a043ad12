// Bad input across the subcommands (issue 8): every case gives a clear message naming the
// key or file, exit code 2, and no crash.
#include "cli_runner.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

using Result = gs::test::CliResult;
Result run(const std::string& args) {
    return gs::test::run_cli(args);
}

class BadInput : public ::testing::Test {
  protected:
    void SetUp() override {
        dir = fs::temp_directory_path() / ("granshear_bad_" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        write("empty.toml", "");
        write("garbage.toml", std::string("\x00\xff\xfe\x01[[[\x7f", 9) + std::string(200, '\xc3'));
        write("bad_syntax.toml", "[contact\nk_n = 1\n");
        write("dup.toml", "[contact]\nk_n = 1\nk_n = 2\n");
        write("nan.csv", "y,nu,u_x,u_y,theta\n-1,0.1,0,0,1\n0,nan,0,0,1\n1,0.1,0,0,1\n");
        write("ragged.csv", "y,nu,u_x,u_y,theta\n-1,0.1,0,0\n");
        write("empty.csv", "");
        write("header_only.csv", "y,nu,u_x,u_y,theta\n");
        write("text.csv", "y,nu,u_x,u_y,theta\n-1,abc,0,0,1\n");
        write("binary.csv", std::string("\x01\x02\x03\xff\xfe,\x00\x00\n", 10));
        std::string line(100 * 1024 * 1024, '1');
        write("long_line.csv", "y,nu\n" + line + "\n");
        fs::create_directories(dir / "a_directory.csv");
    }
    void TearDown() override { fs::remove_all(dir); }
    void write(const std::string& name, const std::string& text) {
        std::ofstream(dir / name, std::ios::binary) << text;
    }
    std::string p(const std::string& name) const { return (dir / name).string(); }
    fs::path dir;
};

const std::string kPaper = gs::test::paper_config();

} // namespace

TEST_F(BadInput, EveryCaseNamesTheProblemAndExitsWith2) {
    int serial = 0;
    // a fresh output directory per case, and a short run should a case wrongly pass
    auto out_dir = [&] {
        return " --out " + (dir / ("out" + std::to_string(serial++))).string() + " -q";
    };
    const std::string out = "\x01"; // placeholder replaced per case below
    struct Case {
        std::string args, expect;
    };
    const std::vector<Case> cases = {
        // configuration files
        {"dem " + p("missing.toml") + out, "missing.toml"},
        {"dem " + p("empty.toml") + " --set run.t_end=0" + out,
         ""}, // empty config = defaults: valid (checked below)
        {"dem " + p("garbage.toml") + out, "garbage.toml"},
        {"dem " + p("bad_syntax.toml") + out, "bad_syntax.toml"},
        {"dem " + p("dup.toml") + out, "dup.toml"},
        {"dem " + p("a_directory.csv") + out, "a_directory.csv"},
        // unknown keys, wrong types, out-of-range values
        {"dem " + kPaper + " --set contact.kn=1" + out, "contact.kn"},
        {"dem " + kPaper + " --set nonsense.key=1" + out, "nonsense"},
        {"dem " + kPaper + " --set contact.k_n=abc" + out, "contact.k_n"},
        {"dem " + kPaper + " --set contact.k_n=[1,2]" + out, "contact.k_n"},
        {"dem " + kPaper + " --set contact.k_n=-5" + out, "contact.k_n"},
        {"dem " + kPaper + " --set contact.k_n=0" + out, "contact.k_n"},
        {"dem " + kPaper + " --set contact.mu=-0.1" + out, "contact.mu"},
        {"dem " + kPaper + " --set contact.eta_n=1000" + out, "contact.eta_n"},
        {"dem " + kPaper + " --set contact.e_bar=1.5 --set contact.eta_n=6" + out, "contact.e_bar"},
        {"dem " + kPaper + " --set run.dt=0.5" + out, "run.dt"},
        {"dem " + kPaper + " --set run.dt=-1" + out, "run.dt"},
        {"dem " + kPaper + " --set run.t_end=-3" + out, "run.t_end"},
        {"dem " + kPaper + " --set run.seed=-1" + out, "run.seed"},
        {"dem " + kPaper + " --set run.threads=100000" + out, "run.threads"},
        {"dem " + kPaper + " --set system.n_particles=1" + out, "system.n_particles"},
        {"dem " + kPaper + " --set system.n_particles=2.5" + out, "system.n_particles"},
        {"dem " + kPaper + " --set system.area_fraction=0.95" + out, "system.area_fraction"},
        {"dem " + kPaper + " --set system.area_fraction=0.8" + out, "system.area_fraction"},
        {"dem " + kPaper + " --set system.channel_width=1" + out, "system.channel_width"},
        {"dem " + kPaper + " --set particle.inertia=0" + out, "particle.inertia"},
        {"dem " + kPaper + " --set wall.mass=0" + out, "wall.mass"},
        {"dem " + kPaper + " --set wall.disk_spacing=2.0" + out, "wall.disk_spacing"},
        {"dem " + kPaper + " --set init.theta=-1" + out, "init.theta"},
        {"dem " + kPaper + " --set neighbor.skin=0" + out, "neighbor.skin"},
        {"dem " + kPaper + " --set output.energy_interval=0" + out, "output.energy_interval"},
        {"dem " + kPaper + " --set output.snapshot_times=[-1]" + out, "output.snapshot_times"},
        {"dem " + kPaper + " --set =3" + out, "--set"},
        {"dem " + kPaper + " --set novalue" + out, "--set"},
        // arguments
        {"dem " + kPaper + " --bogus-flag" + out, "bogus"},
        {"nosuchcommand", "nosuchcommand"},
        {"collide " + kPaper + " --angles 0" + out, "--angles"},
        {"collide " + kPaper + " --speed -1" + out, "--speed"},
        {"collide " + kPaper + " --speed abc" + out, "speed"},
        // CSV inputs (hydro initial profiles)
        {"hydro " + kPaper + " --init " + p("nan.csv") + out, "nan.csv"},
        {"hydro " + kPaper + " --init " + p("ragged.csv") + out, "ragged.csv"},
        {"hydro " + kPaper + " --init " + p("empty.csv") + out, "empty.csv"},
        {"hydro " + kPaper + " --init " + p("header_only.csv") + out, "header_only.csv"},
        {"hydro " + kPaper + " --init " + p("text.csv") + out, "text.csv"},
        {"hydro " + kPaper + " --init " + p("binary.csv") + out, "binary.csv"},
        {"hydro " + kPaper + " --init " + p("long_line.csv") + out, "long_line.csv"},
        {"hydro " + kPaper + " --init " + p("missing.csv") + out, "missing.csv"},
        {"hydro " + kPaper + " --init " + p("a_directory.csv") + out, "a_directory.csv"},
        {"hydro " + kPaper + " --init-dem " + p("no_such_dir") + out, "no_such_dir"},
        {"hydro " + kPaper + " --set hydro.roughness=-1" + out, "hydro.roughness"},
        {"hydro " + kPaper + " --set hydro.bogus=1" + out, "hydro.bogus"},
    };
    int checked = 0;
    for (const auto& c0 : cases) {
        if (c0.expect.empty()) continue;
        std::string args = c0.args;
        const auto at = args.find(out);
        if (at != std::string::npos) args.replace(at, out.size(), out_dir());
        if (args.rfind("dem ", 0) == 0 && args.find("run.t_end") == std::string::npos)
            args += " --set run.t_end=0.01";
        const Case c{args, c0.expect};
        const auto r = run(c.args);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.output.substr(0, 2000);
        EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n"
                                                              << r.output.substr(0, 2000);
        EXPECT_EQ(r.output.find("internal error"), std::string::npos) << c.args;
        ++checked;
    }
    EXPECT_GE(checked, 30);
    // An empty configuration means all defaults: a valid (short) run.
    EXPECT_EQ(run("dem " + p("empty.toml") + " --set run.t_end=0.001 --set system.n_particles=500" +
                  out_dir())
                  .code,
              0);
}

TEST_F(BadInput, AnotherConfigurationsOutputIsNotOverwritten) {
    const std::string o = " --out " + (dir / "keep").string() +
                          " -q --set run.t_end=0.01 --set system.n_particles=500";
    ASSERT_EQ(run("dem " + kPaper + o).code, 0);
    const auto before = fs::last_write_time(dir / "keep" / "summary.json");
    const auto r = run("dem " + kPaper + o + " --set contact.mu=0.3");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
    EXPECT_EQ(fs::last_write_time(dir / "keep" / "summary.json"), before);
    EXPECT_EQ(run("dem " + kPaper + o + " --set contact.mu=0.3 --force").code, 0);
}
