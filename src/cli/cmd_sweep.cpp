// `granshear sweep SPEC --out DIR [--jobs N] [--submit slurm]` and `granshear sweep --collect
// DIR`: parameter studies (docs/sweep.md).  This file reads the options and calls the
// library: the plan (axes -> points) is src/runner/sweep_plan, the runs go through the stage
// runner that `reproduce` uses (src/runner/stage_runner), the Slurm scripts are
// src/runner/slurm, and the table, figures and report are analysis/sweep_report.py.
#include "cli/common.hpp"
#include "cli/registry.hpp"
#include "core/io.hpp"
#include "runner/process.hpp"
#include "runner/slurm.hpp"
#include "runner/stage_runner.hpp"
#include "runner/sweep_plan.hpp"
#include "setup/dem_config.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

#include <sys/wait.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace gs::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using runner::Args;

struct SweepOptions {
    std::string spec;
    std::string out;
    int jobs = 2;
    std::string submit;
    bool wait = false;
    std::optional<std::size_t> task;
    std::optional<std::size_t> points_per_task;
    std::string collect;
    std::vector<std::string> sets;
    bool list = false;
    bool force = false;
    bool no_collect = false;
    bool quiet = false;
};

json read_json(const fs::path& f) {
    std::ifstream in(f);
    if (!in) return json();
    json j = json::parse(in, nullptr, false);
    return j.is_discarded() ? json() : j;
}

std::string read_text(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// Settings of every point unless the spec gives them: a DEM run uses one thread (runs are the
// parallelism) and writes no checkpoints (a rerun starts the point again; a checkpoint of the
// paper's system is ~125 MB).
toml::table command_defaults(const std::string& command) {
    toml::table t;
    if (command == "dem") {
        t.insert("run.threads", 1);
        t.insert("run.checkpoint_interval", 0);
    }
    return t;
}

std::string quoted_list(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v)
        s += (s.empty() ? "'" : ", '") + x + "'";
    return s;
}

// The result names of `command`'s table, from data/sweep_results.json (read by
// analysis/sweep_report.py too); none: its results are the numbers of its summary.json.
std::vector<std::string> known_results(const std::string& command) {
    const fs::path file = source_dir() / "data" / "sweep_results.json";
    const json table = read_json(file);
    if (!table.is_object() || !table.contains("commands"))
        throw InputError(fmt::format("{}: missing or not a table of result names", file.string()));
    std::vector<std::string> out;
    if (table["commands"].contains(command))
        for (const auto& r : table["commands"][command]["results"])
            out.push_back(r["name"].get<std::string>());
    return out;
}

void check_collect_names(const runner::SweepPlan& plan) {
    const auto known = known_results(plan.spec.command);
    if (known.empty()) return; // a command whose results are its summary's numbers: any name
    for (const char* field : {"results", "figures"})
        for (const auto& n : plan.spec.collect.value(field, std::vector<std::string>{})) {
            if (n.rfind("summary:", 0) == 0) continue; // any number of summary.json
            if (std::find(known.begin(), known.end(), n) == known.end())
                throw InputError(fmt::format(
                    "{}: [collect] {}: unknown result '{}' (known for {}: {}; or "
                    "summary:/json/pointer)",
                    plan.spec.file.string(), field, n, plan.spec.command, quoted_list(known)));
        }
}

// The command of the SPEC must be one whose configuration can be checked before it runs
// (registry.hpp: it reaches prepare_output_dir before it writes); so must a follow-on stage's
// that takes the point's configuration.  One that takes the point's directory ("{point}") only
// has to exist: what it reads does not exist before the point has run.
void check_command_kind(const fs::path& spec_file, const std::string& command,
                        const std::string& where, bool needs_check = true) {
    std::string names;
    for (const auto& c : registry()) {
        if (c.name == command && (c.checkable == Checkable::yes || !needs_check)) return;
        if (c.name == command)
            throw InputError(fmt::format("{}: {} command '{}': not a command a sweep can run",
                                         spec_file.string(), where, command));
        if (c.checkable == Checkable::yes) names += (names.empty() ? "" : ", ") + c.name;
    }
    throw InputError(fmt::format("{}: {} command '{}': unknown command (a sweep runs one of: {})",
                                 spec_file.string(), where, command, names));
}

void check_command_kind(const runner::SweepSpec& spec) {
    check_command_kind(spec.file, spec.command, "[sweep]");
    for (const auto& th : spec.then)
        check_command_kind(spec.file, th.command, fmt::format("[[sweep.then]] '{}':", th.name),
                           !th.takes_point);
}

// Every point's configuration is read and validated by the command itself, in this process
// (check_command: the command's own options and validation, stopped before it writes), before
// any run starts; a failure names the study, the axis and its value.  Every key the sweep sets
// must be one the command reads.  `out`: the sweep directory (the points' --out, as they run).
void check_points(const runner::SweepPlan& plan, const fs::path& out) {
    const auto& spec = plan.spec;
    check_command_kind(spec);
    for (const auto& pt : plan.points) {
        // which of the point's settings a message is about: an axis, a fixed setting, a seed
        auto blame = [&](const std::string& key) {
            for (const auto& [name, k] : pt.axis_keys.items())
                if (k == key)
                    return fmt::format("study '{}', {} '{}' = {}", pt.study,
                                       name == "seed" ? "seed key" : "axis", key,
                                       pt.parameters[name].dump());
            if (pt.settings.contains(key))
                return fmt::format("study '{}', setting '{}' = {}", pt.study, key,
                                   pt.settings[key].dump());
            return fmt::format("study '{}'", pt.study);
        };
        // the point's configuration, read from memory under the name of its file in DIR
        const std::string config = "points/" + pt.stage + ".toml";
        Args a = {config};
        a.insert(a.end(), spec.args.begin(), spec.args.end());
        a.insert(a.end(), {"--out", (out / "runs" / pt.stage).string(), "--force", "-q"});
        CheckedConfiguration checked;
        std::string refused;
        try {
            checked = check_command(spec.command, a, {{config, pt.config_text}}, &refused);
        } catch (const InputError& e) {
            throw InputError(fmt::format("{}: {} (point {}): {}", spec.file.string(),
                                         blame(refused), pt.stage, e.what()));
        }
        const std::set<std::string> read(checked.keys_read.begin(), checked.keys_read.end());
        for (const auto& [key, v] : pt.settings.items())
            if (!read.count(key))
                throw InputError(fmt::format(
                    "{}: {}: `granshear {}` does not read '{}' (misspelled, or a key of another "
                    "command)",
                    spec.file.string(), blame(key), spec.command, key));
        // the follow-on stages that read the point's configuration, as they will run (the
        // point's directory does not exist yet: those that read it are not checked here)
        for (const auto& th : spec.then) {
            if (th.takes_point) continue;
            Args b = {config};
            const auto targs = runner::then_arguments(th, (out / "runs" / pt.stage).string());
            b.insert(b.end(), targs.begin(), targs.end());
            b.insert(b.end(),
                     {"--out", (out / "runs" / pt.stage / th.name).string(), "--force", "-q"});
            std::string why;
            try {
                (void)check_command(th.command, b, {{config, pt.config_text}}, &why);
            } catch (const InputError& e) {
                throw InputError(fmt::format("{}: [[sweep.then]] '{}' (`granshear {}`): {} "
                                             "(point {}): {}",
                                             spec.file.string(), th.name, th.command, blame(why),
                                             pt.stage, e.what()));
            }
        }
    }
}

// The arguments of the [collect.stability] run, as sweep.json holds them.
Args stability_args(const json& overlay) {
    Args a;
    for (const auto& x : overlay["args"])
        a.push_back(x.get<std::string>());
    return a;
}

// [collect.stability]: its configuration is checked by `granshear stability` as the points'
// are, before any run starts.
void check_stability_overlay(const runner::SweepPlan& plan, const fs::path& out) {
    if (!plan.spec.collect.contains("stability")) return;
    const auto& st = plan.spec.collect["stability"];
    const auto config = st["config"].get<std::string>();
    Args a = {config};
    for (auto& x : stability_args(st))
        a.push_back(std::move(x));
    a.insert(a.end(), {"--out", (out / "stability").string(), "--force", "-q"});
    try {
        check_command("stability", a);
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}: [collect.stability]: `granshear stability {}`: {}",
                                     plan.spec.file.string(), config, e.what()));
    }
}

// The collect step's stability stage ([collect.stability]): `granshear stability CONFIG ARGS
// --out DIR/stability`, through the stage runner (reused while its configuration, arguments and
// the binary are unchanged).  Returns false when it did not succeed (the report says so).
bool run_stability_overlay(const fs::path& out, const json& sweep, bool quiet) {
    const auto& st = sweep["collect"]["stability"];
    std::vector<runner::Stage> stages(1);
    auto& s = stages[0];
    s.name = "stability";
    s.command = "stability";
    s.description = fmt::format("sweep '{}': the linear-stability map over study '{}'",
                                sweep.value("name", ""), st.value("study", ""));
    s.config = st["config"].get<std::string>();
    s.args = stability_args(st);
    runner::RunnerOptions ro;
    ro.out = out;
    ro.stage_root = out;
    ro.jobs = 1;
    ro.write_manifest = false;
    if (!quiet)
        ro.log = [](const std::string& l) { std::fprintf(stderr, "sweep: %s\n", l.c_str()); };
    runner::StageRunner r(stages, ro);
    return r.run() == 0;
}

// DIR holds a sweep (sweep.json) or nothing; anything else is refused without --force.
void prepare_sweep_dir(const fs::path& out, bool force) {
    std::error_code ec;
    if (fs::exists(out / "sweep.json") || !fs::exists(out)) return;
    if (!fs::is_directory(out))
        throw InputError(fmt::format("--out {}: exists and is not a directory", out.string()));
    if (!fs::is_empty(out, ec) && !force)
        throw InputError(fmt::format("--out {}: holds files that are not a sweep (no sweep.json); "
                                     "choose another --out or pass --force",
                                     out.string()));
}

// DIR/sweep.json and DIR/points/<study>/<point>.toml (a file is rewritten only when its
// content changes, so the inputs of finished points keep their times).
void write_plan(const runner::SweepPlan& plan, const fs::path& out) {
    core::ensure_directory(out);
    for (const auto& pt : plan.points) {
        const fs::path f = out / "points" / (pt.stage + ".toml");
        if (fs::exists(f) && read_text(f) == pt.config_text) continue;
        core::ensure_directory(f.parent_path());
        core::write_file_atomic(f, pt.config_text);
    }
    json j = plan.to_json();
    j["binary"] = runner::self_executable().string();
    j["source_dir"] = source_dir().string();
    core::write_json_atomic(out / "sweep.json", j);
}

// `mpirun -np R` (its path from PATH), the launcher of a point on R ranks (docs/mpi.md): on a
// workstation it starts the ranks, inside a Slurm job it takes the job's tasks.
Args mpi_launcher(int ranks) {
    const auto mpirun = runner::find_in_path("mpirun");
    if (!mpirun.empty()) return {mpirun, "-np", std::to_string(ranks)};
    throw InputError(fmt::format("[sweep] ranks = {}: mpirun is not in PATH (OpenMPI: "
                                 "scripts/install-deps.sh installs it)",
                                 ranks));
}

// The stages of the points [first, last): each point, then its follow-on stages
// ([[sweep.then]], which depend on it and run in its directory).  With `longest_first` the
// points that take longest come first (a DEM point's disks times its steps, t_end / dt, as its
// cost estimate), so that the last ones to finish are short and no core idles long at the end
// (longest-processing-time-first scheduling); a point's follow-on stages come right after it,
// so that they start as soon as it has finished.  The table's order is the plan's, not this.
std::vector<runner::Stage> stages_of(const runner::SweepPlan& plan, const fs::path& out,
                                     std::size_t first, std::size_t last,
                                     bool longest_first = false) {
    std::vector<std::size_t> order;
    for (std::size_t i = first; i < last; ++i)
        order.push_back(i);
    if (longest_first && plan.spec.command == "dem") {
        std::vector<std::pair<double, std::size_t>> key;
        for (const auto i : order) {
            auto cfg = core::Config::parse(plan.points[i].config_text, plan.points[i].stage);
            const double steps =
                cfg.get_double("run.t_end", 380.0) / cfg.get_double("run.dt", 4e-4);
            key.push_back({double(cfg.get_int("system.n_particles", 5000)) * steps, i});
        }
        std::stable_sort(key.begin(), key.end(),
                         [](const auto& a, const auto& b) { return a.first > b.first; });
        order.clear();
        for (const auto& [n, i] : key)
            order.push_back(i);
    }
    std::vector<runner::Stage> stages;
    for (const auto i : order) {
        const auto& pt = plan.points[i];
        runner::Stage s;
        s.name = pt.stage;
        s.command = plan.spec.command;
        s.description = fmt::format("sweep '{}', study '{}'", plan.spec.name, pt.study);
        s.config = out / "points" / (pt.stage + ".toml");
        s.args = plan.spec.args;
        if (plan.spec.ranks > 1) s.launcher = mpi_launcher(plan.spec.ranks);
        s.info = {{"study", pt.study},           {"point", pt.name},
                  {"parameters", pt.parameters}, {"axis_keys", pt.axis_keys},
                  {"settings", pt.settings},     {"replaced", pt.replaced}};
        const fs::path config = s.config;
        stages.push_back(std::move(s));
        for (const auto& th : plan.spec.then) {
            runner::Stage t;
            t.name = pt.stage + "/" + th.name;
            t.command = th.command;
            t.description = fmt::format("sweep '{}', study '{}': follow-on stage '{}' of {}",
                                        plan.spec.name, pt.study, th.name, pt.stage);
            if (!th.takes_point) t.config = config;
            t.args = runner::then_arguments(th, (out / "runs" / pt.stage).string());
            t.deps = {pt.stage};
            t.output = th.output;
            t.info = {{"study", pt.study}, {"point", pt.name}, {"then", th.name}};
            stages.push_back(std::move(t));
        }
    }
    return stages;
}

runner::SweepPlan make_plan(const SweepOptions& o) {
    auto spec = runner::read_sweep_spec(o.spec);
    for (const auto& s : o.sets)
        runner::add_sweep_override(spec, s);
    return runner::expand_sweep(spec, kAlternativeKeys, command_defaults(spec.command));
}

// manifest.json of a sweep directory from its points' stage.json (after Slurm tasks, or to see
// where a local sweep stands).  Returns {points, ok}.
std::pair<std::size_t, std::size_t> aggregate_manifest(const fs::path& out, const json& sweep) {
    json m;
    m["command"] = "sweep";
    m["name"] = sweep.value("name", "");
    m["spec"] = sweep.value("spec", "");
    m["plan_hash"] = sweep.value("plan_hash", "");
    m["collected"] = runner::now_iso();
    m["stages"] = json::object();
    std::size_t ok = 0, n = 0;
    std::size_t then_n = 0, then_ok = 0;
    for (const auto& pt : sweep["points"]) {
        const auto stage = pt["stage"].get<std::string>();
        json rec = read_json(out / "runs" / stage / "stage.json");
        if (!rec.is_object()) rec = {{"status", "missing"}};
        ok += rec.value("status", "") == "ok";
        ++n;
        m["stages"][stage] = rec;
        for (const auto& th : sweep.value("then", json::array())) {
            const auto name = stage + "/" + th["name"].get<std::string>();
            json tr = read_json(out / "runs" / name / "stage.json");
            if (!tr.is_object()) tr = {{"status", "missing"}};
            then_ok += tr.value("status", "") == "ok";
            ++then_n;
            m["stages"][name] = tr;
        }
    }
    m["points"] = n;
    m["points_ok"] = ok;
    m["then_stages"] = then_n;
    m["then_stages_ok"] = then_ok;
    core::write_json_atomic(out / "manifest.json", m);
    return {n, ok};
}

int run_report(const fs::path& out, bool quiet) {
    const std::string python = find_python();
    const std::string cmd =
        fmt::format("{} {} {}{}", python,
                    runner::shell_quote((source_dir() / "analysis" / "sweep_report.py").string()),
                    runner::shell_quote(out.string()), quiet ? " --quiet" : "");
    const int sys = std::system(cmd.c_str());
    const int rc = sys == -1 ? 1 : (WIFEXITED(sys) ? WEXITSTATUS(sys) : 1);
    if (rc != 0)
        std::fprintf(stderr, "sweep: error: the table could not be written (%s, exit %d)\n",
                     cmd.c_str(), rc);
    return rc;
}

// `aggregate`: rebuild manifest.json from the points' stage.json (after Slurm array tasks); a
// local sweep's runner has just written it.
int collect(const fs::path& out, bool quiet, bool aggregate = true) {
    const json sweep = read_json(out / "sweep.json");
    if (!sweep.is_object() || !sweep.contains("points"))
        throw InputError(
            fmt::format("--collect {}: no sweep.json (not a sweep directory)", out.string()));
    if (aggregate) {
        const auto [n, ok] = aggregate_manifest(out, sweep);
        if (!quiet) std::fprintf(stderr, "sweep: %zu of %zu points finished successfully\n", ok, n);
    }
    if (sweep.contains("collect") && sweep["collect"].contains("stability") &&
        !run_stability_overlay(out, sweep, quiet))
        std::fprintf(stderr, "sweep: error: the stability map for the overlay failed (%s)\n",
                     (out / "logs" / "stability.log").string().c_str());
    const int rc = run_report(out, quiet);
    if (rc != 0) return 1;
    if (!quiet)
        std::fprintf(stderr, "sweep: table %s/results.csv, report %s/report.html\n",
                     out.string().c_str(), out.string().c_str());
    return 0;
}

// The points and their follow-on stages counted apart; returns how many points did not
// succeed (a follow-on stage that failed is reported in the table, not counted here).
std::size_t log_summary(const std::function<void(const std::string&)>& log,
                        const std::vector<runner::Stage>& stages, double seconds) {
    std::size_t ran = 0, reused = 0, failed = 0, points = 0;
    std::size_t t_ran = 0, t_reused = 0, t_failed = 0, t_skipped = 0, thens = 0;
    for (const auto& s : stages) {
        const bool then = s.info.contains("then");
        (then ? thens : points) += 1;
        (then ? t_ran : ran) += s.status == "ok" && !s.cached;
        (then ? t_reused : reused) += s.cached;
        (then ? t_failed : failed) += s.status == "failed";
        t_skipped += then && s.status == "skipped";
    }
    const auto not_started = points - ran - reused - failed;
    log(fmt::format("{} points in {:.1f} s: {} run, {} reused, {} failed{}", points, seconds, ran,
                    reused, failed,
                    not_started ? fmt::format(", {} not started", not_started) : ""));
    if (thens)
        log(fmt::format("{} follow-on stages: {} run, {} reused, {} failed, {} skipped (their "
                        "point failed){}",
                        thens, t_ran, t_reused, t_failed, t_skipped,
                        t_failed ? "; the table lists them (not a failure of the sweep)" : ""));
    return points - ran - reused;
}

int run_sweep(const SweepOptions& o) {
    if (!o.collect.empty()) {
        if (!o.spec.empty() || o.task || !o.submit.empty() || !o.sets.empty())
            throw InputError("--collect DIR: takes only the sweep directory (no SPEC, --task or "
                             "--submit)");
        return collect(fs::absolute(o.collect), o.quiet);
    }
    if (o.spec.empty()) throw InputError("SPEC: the sweep specification is required");
    if (o.jobs < 1 || o.jobs > 256)
        throw InputError(fmt::format("--jobs: must lie in [1, 256] (got {})", o.jobs));
    if (!o.submit.empty() && o.submit != "slurm")
        throw InputError(fmt::format("--submit: only 'slurm' is known (got '{}')", o.submit));
    if (o.wait && o.submit.empty()) throw InputError("--wait: only with --submit slurm");
    if (o.points_per_task && !o.task)
        throw InputError("--points-per-task: only with --task (the array script passes both)");

    auto plan = make_plan(o);
    const fs::path out = fs::absolute(o.out.empty() ? fs::path("out") / ("sweep-" + plan.spec.name)
                                                    : fs::path(o.out));
    if (o.list) {
        for (const auto& pt : plan.points)
            std::printf("%s\n", pt.stage.c_str());
        std::fprintf(stderr, "sweep: %zu points\n", plan.points.size());
        return 0;
    }
    const std::function<void(const std::string&)> log = [&](const std::string& line) {
        if (!o.quiet) std::fprintf(stderr, "sweep: %s\n", line.c_str());
    };

    if (o.task) {
        // An array task: the plan must be the one that was submitted.
        const json sweep = read_json(out / "sweep.json");
        if (!sweep.is_object())
            throw InputError(
                fmt::format("--task: {}/sweep.json is missing (submit first)", out.string()));
        if (sweep.value("plan_hash", "") != plan.hash)
            throw InputError(fmt::format("--task: {} changed since it was submitted to {} (plan "
                                         "hash {} there, {} now)",
                                         plan.spec.file.string(), out.string(),
                                         sweep.value("plan_hash", ""), plan.hash));
        const auto per = o.points_per_task.value_or(runner::slurm_points_per_task(plan));
        const auto [first, last] = runner::slurm_task_points(*o.task, plan.points.size(), per);
        auto stages = stages_of(plan, out, first, last);
        runner::RunnerOptions ro;
        ro.out = out;
        ro.stage_root = out / "runs";
        ro.jobs = o.jobs;
        ro.force = o.force;
        ro.write_manifest = false; // array tasks run concurrently: collect writes the manifest
        ro.log = log;
        runner::StageRunner r(stages, ro);
        r.run();
        const auto failed = log_summary(log, stages, r.wall_seconds());
        if (r.interrupted()) return 130;
        return failed ? 1 : 0;
    }

    // Everything is checked before anything is written or run.
    const auto t_check = std::chrono::steady_clock::now();
    check_points(plan, out);
    check_stability_overlay(plan, out);
    check_collect_names(plan);
    const double check_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_check).count();
    prepare_sweep_dir(out, o.force);
    std::optional<runner::SlurmScripts> scripts;
    if (!o.submit.empty()) scripts = runner::slurm_scripts(plan, runner::self_executable(), out);
    write_plan(plan, out);
    log(fmt::format("{} points of `granshear {}` in {} (configurations checked in {:.1f} s)",
                    plan.points.size(), plan.spec.command, out.string(), check_seconds));

    if (scripts) {
        const auto sub = runner::submit_slurm(*scripts, out, o.wait, [](const std::string& l) {
            std::fprintf(stderr, "sweep: %s\n", l.c_str());
        });
        std::printf("sweep: submitted array job %s (%zu tasks, %zu points each) and collect job "
                    "%s (afterany); scripts in %s/slurm/\n",
                    sub.array_job.c_str(), scripts->tasks, scripts->per_task,
                    sub.collect_job.c_str(), out.string().c_str());
        std::fflush(stdout);
        if (!o.wait) return 0;
        std::printf("sweep: collect job %s ended with exit code %d; table %s/results.csv\n",
                    sub.collect_job.c_str(), sub.collect_exit_code, out.string().c_str());
        return sub.collect_exit_code == 0 ? 0 : 1;
    }

    auto stages = stages_of(plan, out, 0, plan.points.size(), true);
    runner::RunnerOptions ro;
    ro.out = out;
    ro.stage_root = out / "runs";
    ro.jobs = o.jobs;
    ro.force = o.force;
    ro.log = log;
    ro.config_base = out;
    ro.status_interval = 60;
    ro.manifest_fields = {{"command", "sweep"},
                          {"name", plan.spec.name},
                          {"spec", plan.spec.file.string()},
                          {"plan_hash", plan.hash},
                          {"points", plan.points.size()}};
    runner::StageRunner r(stages, ro);
    r.run();
    const auto failed = log_summary(log, stages, r.wall_seconds());
    if (r.interrupted()) {
        log("interrupted; rerun the same command to continue (finished points are reused)");
        return 130;
    }
    if (o.no_collect) return failed ? 1 : 0;
    const int rc = collect(out, o.quiet, false);
    return rc != 0 ? rc : (failed ? 1 : 0);
}

Registrar reg(
    "sweep",
    "Parameter studies: every point of the SPEC's axes an ordinary run directory, on this "
    "machine (--jobs) or a Slurm cluster (--submit slurm); a table, figures and a report",
    [](CLI::App& sub) -> Runner {
        auto o = std::make_shared<SweepOptions>();
        sub.add_option("spec", o->spec, "sweep specification (TOML; docs/sweep.md)");
        sub.add_option("--out,-o", o->out, "sweep directory (default out/sweep-<name>)");
        sub.add_option("--set", o->sets,
                       "key=value over every point's settings (not an axis key; repeatable), "
                       "e.g. --set run.t_end=50 for a quick look");
        sub.add_option("--jobs,-j", o->jobs,
                       "points run concurrently, one process each (default 2; a DEM point uses "
                       "one thread)");
        sub.add_option("--submit", o->submit,
                       "slurm: write DIR/slurm/array.sbatch (an sbatch --array job) and "
                       "collect.sbatch (afterany) and submit both instead of running here");
        sub.add_flag("--wait", o->wait, "with --submit slurm: wait until the collect job ends");
        sub.add_option("--task", o->task,
                       "run only array task K's points (what the Slurm array script calls)");
        sub.add_option("--points-per-task", o->points_per_task,
                       "with --task: points per array task (the array script passes it)");
        sub.add_option("--collect", o->collect,
                       "DIR: write DIR/manifest.json, results.csv, figures/ and report.html "
                       "from the points finished so far");
        sub.add_flag("--list", o->list, "print the points' names and exit (nothing written)");
        sub.add_flag("--force", o->force,
                     "rerun every point; use a --out that holds files other than a sweep");
        sub.add_flag("--no-collect", o->no_collect, "run the points only, no table or report");
        sub.add_flag("--quiet,-q", o->quiet, "no progress lines");
        sub.footer(
            "SPEC ([sweep] base, command, seeds, set, args; [[study]] tables with [[study.axis]] "
            "key/values|range|linspace|logspace/zip/name; [collect]; [slurm]) is checked whole "
            "before anything runs: an unknown key, an empty axis, a value of the wrong type or a "
            "point whose configuration the command refuses stops with exit 2 naming the axis "
            "and value.  Every point is a run directory DIR/runs/<study>/<axis=value,...>/ "
            "(config.toml, the command's outputs, stage.json with its hash and parameters), its "
            "input DIR/points/<study>/<point>.toml; a point whose hash (configuration, "
            "arguments, the binary's bytes) is unchanged and that succeeded is reused, a failed "
            "one rerun; SIGINT stops the running points (exit 130), rerun to continue.  An axis "
            "over contact.e_bar replaces contact.eta_n of the base (and the reverse).  DEM "
            "points get run.threads = 1 and run.checkpoint_interval = 0 unless SPEC sets them.  "
            "Collect writes DIR/results.csv (a row per point: parameters and scalar results), "
            "DIR/figures/ (heat maps over two axes, lines over one with the seed spread) and "
            "DIR/report.html; with [collect.stability] it runs `granshear stability` once "
            "(DIR/stability/) and draws its L_c = Delta curves over the study's (area fraction, "
            "e_bar) map.  [[sweep.then]] tables (name, command, args, output) add follow-on "
            "stages per point, run after it (in the same Slurm array task) with its "
            "configuration and --out POINT/<name>, or with its run directory where an argument "
            "holds {point}; reused like the points; one that fails is listed in the table "
            "(columns <name>:...) and does not fail the sweep.  docs/sweep.md describes the "
            "format, Slurm and the outputs.");
        return [o] { return run_sweep(*o); };
    },
    Checkable::no);

} // namespace
} // namespace gs::cli
