// The sweep's plan (src/runner/sweep_plan): SPEC text -> axes -> points, names, configurations,
// alternative keys; and the errors of a bad SPEC, each naming where it is.
#include "runner/sweep_plan.hpp"

#include "core/error.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

namespace {

namespace fs = std::filesystem;
using gs::runner::expand_sweep;
using gs::runner::parse_sweep_spec;
using gs::runner::SweepPlan;

const std::string kPaper = std::string(GRANSHEAR_SOURCE_DIR) + "/configs/paper.toml";
const gs::runner::AlternativeKeys kAlt = {{"contact.eta_n", "contact.e_bar"}};

SweepPlan plan_of(const std::string& body, const toml::table& defaults = {}) {
    const std::string text = "[sweep]\nbase = \"" + kPaper + "\"\n" + body;
    return expand_sweep(parse_sweep_spec(text, "/tmp/spec.toml"), kAlt, defaults);
}

// The InputError message of a bad SPEC ("" when there is none).
std::string error_of(const std::string& body) {
    try {
        (void)plan_of(body);
    } catch (const gs::InputError& e) {
        return e.what();
    }
    return "";
}

toml::table config_of(const gs::runner::SweepPoint& p) {
    return toml::parse(p.config_text);
}

TEST(SweepPlan, CrossedAxesAndSeedsGiveEveryCombinationOnce) {
    const auto plan = plan_of("seeds = [1, 2]\n"
                              "[[axis]]\nkey = \"contact.mu\"\nvalues = [0, 0.2]\n"
                              "[[axis]]\nkey = \"init.theta\"\nvalues = [1.0, 2.0, 4.0]\n");
    ASSERT_EQ(plan.points.size(), 12u);
    std::set<std::string> names;
    for (const auto& p : plan.points)
        names.insert(p.name);
    EXPECT_EQ(names.size(), 12u);
    // first axis outermost, seeds innermost
    EXPECT_EQ(plan.points[0].name, "mu=0,theta=1,seed=1");
    EXPECT_EQ(plan.points[1].name, "mu=0,theta=1,seed=2");
    EXPECT_EQ(plan.points[2].name, "mu=0,theta=2,seed=1");
    EXPECT_EQ(plan.points[11].name, "mu=0.2,theta=4,seed=2");
    EXPECT_EQ(plan.points[11].stage, "spec/mu=0.2,theta=4,seed=2");
    const auto c = config_of(plan.points[11]);
    EXPECT_EQ(c.at_path("contact.mu").value<double>(), 0.2);
    EXPECT_EQ(c.at_path("init.theta").value<double>(), 4.0);
    EXPECT_EQ(c.at_path("run.seed").value<std::int64_t>(), 2);
    // the rest of the base is kept
    EXPECT_EQ(c.at_path("system.n_particles").value<std::int64_t>(), 5000);
    EXPECT_EQ(plan.points[11].parameters["theta"], 4.0);
    EXPECT_EQ(plan.points[11].axis_keys["theta"], "init.theta");
}

TEST(SweepPlan, ZippedAxesVaryTogether) {
    const auto plan = plan_of("[[axis]]\nkey = \"system.area_fraction\"\nname = \"nu\"\n"
                              "values = [0.05, 0.121]\nzip = \"d\"\n"
                              "[[axis]]\nkey = \"system.n_particles\"\nname = \"N\"\n"
                              "values = [2066, 5000]\nzip = \"d\"\n"
                              "[[axis]]\nkey = \"contact.mu\"\nvalues = [0, 0.2, 0.4]\n");
    ASSERT_EQ(plan.points.size(), 6u);
    EXPECT_EQ(plan.points[0].name, "nu=0.05,N=2066,mu=0");
    EXPECT_EQ(plan.points[3].name, "nu=0.121,N=5000,mu=0");
    for (const auto& p : plan.points) {
        const auto c = config_of(p);
        const double nu = *c.at_path("system.area_fraction").value<double>();
        const auto n = *c.at_path("system.n_particles").value<std::int64_t>();
        EXPECT_EQ(nu == 0.05 ? 2066 : 5000, n) << p.name;
    }
}

TEST(SweepPlan, RangesGiveCleanValues) {
    const auto plan = plan_of("[[study]]\nname = \"a\"\n"
                              "[[study.axis]]\nkey = \"contact.mu\"\nrange = [0.0, 0.3, 0.1]\n"
                              "[[study]]\nname = \"b\"\n"
                              "[[study.axis]]\nkey = \"system.n_particles\"\nrange = [100, 300, "
                              "100]\n"
                              "[[study]]\nname = \"c\"\n"
                              "[[study.axis]]\nkey = \"init.theta\"\nlogspace = [0.5, 8, 5]\n"
                              "[[study]]\nname = \"d\"\n"
                              "[[study.axis]]\nkey = \"contact.mu\"\nlinspace = [0, 1, 3]\n");
    std::vector<std::string> names;
    for (const auto& p : plan.points)
        names.push_back(p.stage);
    const std::vector<std::string> want = {"a/mu=0",
                                           "a/mu=0.1",
                                           "a/mu=0.2",
                                           "a/mu=0.3",
                                           "b/n_particles=100",
                                           "b/n_particles=200",
                                           "b/n_particles=300",
                                           "c/theta=0.5",
                                           "c/theta=1",
                                           "c/theta=2",
                                           "c/theta=4",
                                           "c/theta=8",
                                           "d/mu=0",
                                           "d/mu=0.5",
                                           "d/mu=1"};
    EXPECT_EQ(names, want);
    // an integer range stays integer (n_particles is read as an integer)
    EXPECT_TRUE(config_of(plan.points[5]).at_path("system.n_particles").is_integer());
}

TEST(SweepPlan, AnAxisOverEbarReplacesEtaNOfTheBase) {
    const auto plan = plan_of("[[axis]]\nkey = \"contact.e_bar\"\nvalues = [0.7, 0.95]\n");
    ASSERT_EQ(plan.points.size(), 2u);
    for (const auto& p : plan.points) {
        const auto c = config_of(p);
        EXPECT_FALSE(c.at_path("contact.eta_n")) << "eta_n of paper.toml must be gone";
        EXPECT_TRUE(c.at_path("contact.e_bar"));
        ASSERT_TRUE(p.replaced.contains("contact.eta_n"));
        EXPECT_EQ(p.replaced["contact.eta_n"]["value"], 6.0);
        EXPECT_EQ(p.replaced["contact.eta_n"]["replaced_by"], "contact.e_bar");
    }
    // and the reverse: an axis over eta_n on a base with e_bar
    const auto text = "[sweep]\nbase = \"" + std::string(GRANSHEAR_SOURCE_DIR) +
                      "/configs/paper-ebar085.toml\"\n[[axis]]\nkey = \"contact.eta_n\"\nvalues = "
                      "[4.0]\n";
    const auto p2 = expand_sweep(parse_sweep_spec(text, "/tmp/s.toml"), kAlt);
    EXPECT_FALSE(config_of(p2.points[0]).at_path("contact.e_bar"));
    EXPECT_TRUE(p2.points[0].replaced.contains("contact.e_bar"));
}

TEST(SweepPlan, DefaultsYieldToTheSpecAndFixedSettingsApply) {
    toml::table defaults;
    defaults.insert("run.threads", 1);
    defaults.insert("run.checkpoint_interval", 0);
    const auto plan = plan_of("[sweep.set]\n\"run.threads\" = 2\nrun.t_end = 5.0\n"
                              "[[axis]]\nkey = \"contact.mu\"\nvalues = [0]\n",
                              defaults);
    const auto c = config_of(plan.points[0]);
    EXPECT_EQ(c.at_path("run.threads").value<std::int64_t>(), 2);
    EXPECT_EQ(c.at_path("run.checkpoint_interval").value<std::int64_t>(), 0);
    EXPECT_EQ(c.at_path("run.t_end").value<double>(), 5.0);
    // the plan hash follows the configurations
    const auto other = plan_of("[sweep.set]\n\"run.threads\" = 2\nrun.t_end = 6.0\n"
                               "[[axis]]\nkey = \"contact.mu\"\nvalues = [0]\n",
                               defaults);
    EXPECT_NE(plan.hash, other.hash);
    EXPECT_EQ(plan.hash, plan_of("[sweep.set]\n\"run.threads\" = 2\nrun.t_end = 5.0\n"
                                 "[[axis]]\nkey = \"contact.mu\"\nvalues = [0]\n",
                                 defaults)
                             .hash);
}

TEST(SweepPlan, NonNumericValuesGetSafeDirectoryNames) {
    const auto plan = plan_of("[[axis]]\nkey = \"run.free_flight\"\nvalues = [\"lazy\", "
                              "\"sweep\"]\n"
                              "[[axis]]\nkey = \"fields.times\"\nvalues = [[1.0, 2.0], [3.0]]\n");
    ASSERT_EQ(plan.points.size(), 4u);
    EXPECT_EQ(plan.points[0].name.rfind("free_flight=lazy,times=h", 0), 0u) << plan.points[0].name;
    for (const auto& p : plan.points)
        EXPECT_EQ(p.name.find('/'), std::string::npos);
}

struct BadSpec {
    std::string body;
    std::vector<std::string> mentions; // the message names these
};

TEST(SweepPlan, BadSpecsNameWhereAndWhy) {
    const std::vector<BadSpec> cases = {
        {"seedz = [1]\n", {"[sweep]", "unknown key 'seedz'"}},
        {"[[axis]]\nkey = \"contact.mu\"\nvalues = []\n", {"axis 'contact.mu'", "empty"}},
        {"[[axis]]\nkey = \"contact.mu\"\n", {"axis 'contact.mu'", "exactly one of"}},
        {"[[axis]]\nkey = \"contact.mu\"\nvalues = [0]\nrange = [0, 1, 0.5]\n",
         {"axis 'contact.mu'", "exactly one of"}},
        {"[[axis]]\nkey = \"contact.mu\"\nvalues = [0, 0]\n", {"axis 'contact.mu'", "twice"}},
        {"[[axis]]\nkey = \"contact.mu\"\nvalues = [{a = 1}]\n", {"axis 'contact.mu'", "table"}},
        {"[[axis]]\nkey = \"contact.mu\"\nrange = [0, 1, -0.5]\n", {"axis 'contact.mu'", "step"}},
        {"[[axis]]\nkey = \"init.theta\"\nlogspace = [0, 1, 3]\n",
         {"axis 'init.theta'", "positive"}},
        {"[[axis]]\nkey = \"contact.mu\"\nvalues = [0]\nzip = \"z\"\n"
         "[[axis]]\nkey = \"init.theta\"\nvalues = [1, 2]\nzip = \"z\"\n",
         {"zip 'z'", "contact.mu", "init.theta"}},
        {"[[axis]]\nkey = \"contact.mu\"\nvalues = [0]\nbogus = 1\n",
         {"axis 'contact.mu'", "unknown key 'bogus'"}},
        {"[[axis]]\nkey = \"run.seed\"\nvalues = [1]\n", {"axis 'run.seed'", "seeds"}},
        {"seeds = [1, 1]\n", {"seeds", "twice"}},
        {"ranks = 0\n", {"[sweep]", "'ranks'", "got 0"}},
        {"ranks = 2\ncommand = \"steady\"\n", {"'ranks' = 2", "steady"}},
        {"seeds = [\"a\"]\n", {"seeds", "\"a\""}},
        {"args = [\"--out\", \"x\"]\n", {"args", "--out"}},
        {"[collect]\nresults = \"t_cluster\"\n", {"[collect]", "results"}},
        {"[slurm]\npoints_per_task = 0\n", {"[slurm]", "points_per_task"}},
        {"[[study]]\nname = \"a b\"\n", {"name 'a b'"}},
        {"[[axis]]\nkey = \"contact.mu\"\nvalues = [0]\n[[study]]\nname = \"x\"\n",
         {"either [[axis]]", "[[study]]"}},
        {"[[axis]]\nkey = \"contact.mu\"\nvalues = [1e-7, 1.00000001e-7]\nname = \"m\"\n"
         "[[axis]]\nkey = \"init.theta\"\nvalues = [1]\nname = \"m\"\n",
         {"two axes are named 'm'"}},
    };
    for (const auto& c : cases) {
        const auto msg = error_of(c.body);
        ASSERT_FALSE(msg.empty()) << "accepted:\n" << c.body;
        EXPECT_NE(msg.find("/tmp/spec.toml"), std::string::npos) << msg;
        for (const auto& m : c.mentions)
            EXPECT_NE(msg.find(m), std::string::npos) << "'" << m << "' not in: " << msg;
    }
    // a missing base file
    try {
        (void)parse_sweep_spec("[sweep]\nbase = \"no-such.toml\"\n", "/tmp/spec.toml");
        ADD_FAILURE() << "a missing base was accepted";
    } catch (const gs::InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no-such.toml"), std::string::npos) << e.what();
    }
}

} // namespace
