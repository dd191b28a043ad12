// `granshear reproduce [--out DIR] [--quick] [--jobs N]`: the whole paper in one command
// (issue 7, docs/reproduce.md).  This file is machinery only: it runs the granshear binary
// itself (/proc/self/exe) as subprocesses for collide, dem, steady and hydro, each with an
// explicit --out DIR/stages/<name>, concurrently up to --jobs, skips stages whose inputs are
// unchanged (DIR/manifest.json: per stage a hash of the canonical configuration text, the
// arguments and the hashes of the stages it depends on), and finally runs
// analysis/reproduce_report.py, which draws the figures and writes report.html, report.md
// and summary.json.  No physics is computed here: the few numbers a stage needs from another
// one (wall stresses, restitution coefficients) are read from that stage's summary.json.
#include "cli/common.hpp"
#include "cli/registry.hpp"
#include "cli/reproduce_stages.hpp"
#include "core/io.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

extern char** environ;

namespace gs::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
using Args = std::vector<std::string>;

struct ReproduceOptions {
    std::string out = "out/paper";
    bool quick = false;
    int jobs = 2;
    bool force = false;
    bool no_report = false;
    bool quiet = false;
};

// A number read from another stage's JSON output (the only coupling between stages besides
// file paths).  `pointer` is a JSON pointer such as "/steady_stress/p_wall/mean".
struct StageValue {
    std::string stage;
    std::string file;
    std::string pointer;
};

// One stage: `granshear <command> <config> <args> --out <dir> --force -q` plus arguments
// whose values come from earlier stages (`dynamic`: option text -> value, e.g.
// {"--p", {...}} or {"--set kinetic.restitution=", {...}}).  `alternatives` are extra argument
// lists tried in order until one succeeds (hydro: rk4, then cvode if rk4 turns unstable).
struct Stage {
    std::string name;
    std::string command;
    std::string description;
    fs::path config; // empty: no configuration file
    Args args;
    std::vector<std::pair<std::string, StageValue>> dynamic;
    std::vector<Args> alternatives{Args{}};
    std::vector<std::string> deps;

    // filled in by the scheduler
    std::string hash;
    std::string status = "pending"; // pending, running, ok, failed, skipped
    bool cached = false;
    int exit_code = 0;
    std::size_t attempt = 0;
    pid_t pid = -1;
    Clock::time_point started{};
    double wall_seconds = 0;
    Args argv_used;
    std::string message;
    json attempts = json::array();
};

// Set by SIGINT/SIGTERM: the scheduler stops its children and records them as interrupted.
volatile std::sig_atomic_t g_stop = 0;
extern "C" void reproduce_on_signal(int) {
    g_stop = 1;
}

std::string now_iso() {
    std::time_t t = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&t));
    return buf;
}

std::string join(const Args& a, const char* sep = " ") {
    std::string s;
    for (const auto& x : a)
        s += (s.empty() ? "" : sep) + x;
    return s;
}

std::string shell_quote(const std::string& s) {
    if (s.find_first_of(" '\"$[]*?;&|<>()\\") == std::string::npos) return s;
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string list_text(const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i)
        s += (i ? "," : "") + fmt::format("{:g}", v[i]);
    return s + "]";
}

// The stages of the paper (docs/reproduce.md lists them with the reason for each).
struct Pipeline {
    std::vector<Stage> stages;
    json settings; // what the report states about the run
};

Pipeline build_pipeline(const ReproduceOptions& o, const fs::path& stage_root) {
    Pipeline P;
    const fs::path configs = source_dir() / "configs";
    auto dir = [&](const std::string& name) { return (stage_root / name).string(); };

    // DEM: the paper's profile times, then on to the cap so that the statistically steady
    // state can be detected from the drift of the energy and the profiles (analysis layer).
    const double t_end = o.quick ? 30.0 : 3000.0;
    std::vector<double> profile_times, snapshot_times;
    if (o.quick) {
        profile_times = {20, 30};
        snapshot_times = {0, 5, 20, 30};
    } else {
        profile_times = {20, 60};
        for (double t = 100; t <= t_end + 1e-9; t += 100)
            profile_times.push_back(t);
        profile_times.push_back(380);
        std::sort(profile_times.begin(), profile_times.end());
        snapshot_times = {0, 5, 20, 60, 120, 380, 1000, 2000, 3000};
    }
    // The steady window of the DEM's steady_profile.csv and wall stresses: the last third of
    // the run (the cluster still grows at t_end/2 in our runs; docs/reproduce.md).
    const double steady_start = o.quick ? 0.5 * t_end : t_end - 1000.0;
    // No checkpoints: the pipeline never resumes a DEM stage, and each checkpoint of the
    // paper's system is ~125 MB.
    const Args dem_sets = {"--set", "run.threads=1",
                           "--set", fmt::format("run.t_end={:g}", t_end),
                           "--set", "fields.times=" + list_text(profile_times),
                           "--set", "output.snapshot_times=" + list_text(snapshot_times),
                           "--set", fmt::format("fields.steady_start={:g}", steady_start),
                           "--set", "run.checkpoint_interval=0"};
    P.settings["dem"] = {{"t_end", t_end},
                         {"profile_times", profile_times},
                         {"snapshot_times", snapshot_times},
                         {"steady_window", {steady_start, t_end}},
                         {"threads_per_run", 1},
                         {"arguments", join(dem_sets)}};

    // The stage names, runs and variants: data/reproduce_stages.json (one list for this file,
    // the report and the tests).
    const auto L = stages::load_stage_list(source_dir() / "data" / "reproduce_stages.json");
    // e of the theory fed with our DEM's numbers: consistent with that run's contact law
    // (Yoon-Jenkins from the model e_bar with tangential forces, e_bar without), read from
    // the collide stage of the same contact parameters (Run::collide, Run::e_pointer).

    auto add = [&](std::string name, std::string command, std::string description, fs::path config,
                   Args args = {}, std::vector<std::string> deps = {}) -> Stage& {
        Stage s;
        s.name = std::move(name);
        s.command = std::move(command);
        s.description = std::move(description);
        s.config = std::move(config);
        s.args = std::move(args);
        s.deps = std::move(deps);
        P.stages.push_back(std::move(s));
        return P.stages.back();
    };
    for (const auto& c : L.collide)
        add(c.name, "collide", c.description, configs / c.config, c.args);
    for (const auto& r : L.runs)
        add(L.dem(r.key), "dem", "DEM " + r.label, configs / r.config, dem_sets);
    // Every theory stage with each form of the collisional dissipation (issue 15): the default
    // (Jenkins-Richman) without a suffix, the printed one with its suffix.
    for (const auto& chi : L.dissipation) {
        const Args chi_set = {"--set", "kinetic.dissipation=" + chi.name};
        const std::string chi_note = " [" + chi.label + "]";
        for (const auto& r : L.runs) {
            const std::string dem = L.dem(r.key);
            const StageValue p_wall{dem, "summary.json", "/steady_stress/p_wall/mean"};
            const StageValue tau_wall{dem, "summary.json", "/steady_stress/tau_wall/mean"};
            const StageValue e_run{r.collide, "summary.json", r.e_pointer};
            if (r.paper_theory)
                add(L.steady(r.key, "paper", chi.suffix), "steady",
                    "steady theory with the paper's fitted p, tau and e (" + r.label + ")" +
                        chi_note,
                    configs / r.config, chi_set);
            Args fit_args = chi_set;
            fit_args.insert(fit_args.end(),
                            {"--fit", (fs::path(dir(dem)) / "steady_profile.csv").string()});
            auto& fit = add(L.steady(r.key, "fit", chi.suffix), "steady",
                            "steady theory, p and tau fitted to our DEM steady profile (" +
                                r.label + ")" + chi_note,
                            configs / r.config, fit_args, {dem, r.collide});
            fit.dynamic = {{"--set kinetic.restitution=", e_run}};
            // start at the measured wall stresses; if that fails, at the paper's values
            fit.alternatives = {{"@start=measured"}, {}};
            auto& meas = add(L.steady(r.key, "measured", chi.suffix), "steady",
                             "steady theory, p and tau measured at our DEM walls (" + r.label +
                                 ")" + chi_note,
                             configs / r.config, chi_set, {dem, r.collide});
            meas.dynamic = {
                {"--p", p_wall}, {"--tau", tau_wall}, {"--set kinetic.restitution=", e_run}};
            Args jj_args = chi_set;
            jj_args.push_back("--wall-conditions");
            auto& jj = add(L.steady(r.key, "jj", chi.suffix), "steady",
                           "steady theory closed by the Johnson-Jackson wall conditions (the "
                           "paper's phi, Phi; p, tau are outputs) (" +
                               r.label + ")" + chi_note,
                           configs / r.config, jj_args, {r.collide});
            jj.dynamic = {{"--set kinetic.restitution=", e_run}};
        }
    }

    // Hydro from the fit of our DEM at t = 20, output on a grid of times t = 20 + s (t_D - 20)
    // for the DEM profile times t_D > 20, so that the analysis can fit the time-rescaling s.
    std::vector<double> dem_targets;
    for (double t : profile_times)
        if (t > 20 && (o.quick || t == 60 || t == 380)) dem_targets.push_back(t);
    std::set<double> hydro_times = {20, 60, 380};
    std::vector<double> s_grid;
    const int ns = 49;
    for (int k = 0; k < ns; ++k)
        s_grid.push_back(0.05 * std::pow(8.0 / 0.05, double(k) / (ns - 1)));
    for (double td : dem_targets)
        for (double s : s_grid)
            hydro_times.insert(std::round(100.0 * (20.0 + s * (td - 20.0))) / 100.0);
    for (double td : dem_targets) // s = 1 (no rescaling) too
        hydro_times.insert(td);
    const std::vector<double> ht(hydro_times.begin(), hydro_times.end());
    P.settings["hydro"] = {{"output_times", ht},
                           {"rescale_targets", dem_targets},
                           {"rescale_grid", s_grid},
                           {"init_time", 20}};
    const auto* hydro_run = &L.runs.front();
    for (const auto& r : L.runs)
        if (r.key == L.hydro_run) hydro_run = &r;
    const std::string hydro_dem = L.dem(hydro_run->key);
    auto add_hydro = [&](const std::string& model, const stages::Variant& chi,
                         const stages::Variant& g, const std::vector<double>& times) {
        auto& h = add(L.hydro(model, chi.suffix, g.suffix), "hydro",
                      "hydrodynamics (" + model + " model) from the fit of our DEM (" +
                          hydro_run->label + ") at t = 20 [" + chi.label + ", " + g.label + "]",
                      configs / hydro_run->config,
                      {"--model", model, "--init-dem", dir(hydro_dem), "--set",
                       "hydro.output_times=" + list_text(times), "--set",
                       "kinetic.dissipation=" + chi.name, "--set",
                       "kinetic.radial_distribution=" + g.name},
                      {hydro_dem, hydro_run->collide});
        h.dynamic = {{"--set kinetic.restitution=",
                      {hydro_run->collide, "summary.json", hydro_run->e_pointer}}};
        h.alternatives = {{"--integrator", "rk4"}, {"--integrator", "cvode"}};
    };
    const auto& g_default = L.radial_distribution.front();
    for (const auto& chi : L.dissipation)
        for (const auto& model : L.hydro_models)
            add_hydro(model, chi, g_default, ht);

    // How much the paper's steady profile and the hydro at t = 380 move with each radial
    // distribution (issue 15; default dissipation): figure fig12 of the report.
    const auto& chi_default = L.dissipation.front();
    for (std::size_t k = 1; k < L.radial_distribution.size(); ++k) {
        const auto& g = L.radial_distribution[k];
        const Args g_set = {"--set", "kinetic.dissipation=" + chi_default.name, "--set",
                            "kinetic.radial_distribution=" + g.name};
        for (const auto& r : L.runs)
            if (r.key == L.g_steady_run)
                add(L.steady(r.key, L.g_steady_variant, chi_default.suffix, g.suffix), "steady",
                    "steady theory with the paper's fitted p, tau and e (" + r.label + ") [" +
                        g.label + " g]",
                    configs / r.config, g_set);
        add_hydro(L.g_hydro_model, chi_default, g, {20, 60, 380}); // the paper's times only
    }
    P.settings["dissipation_default"] = chi_default.name;
    P.settings["radial_distribution_default"] = g_default.name;
    return P;
}

double read_stage_value(const fs::path& stage_root, const StageValue& v) {
    const fs::path f = stage_root / v.stage / v.file;
    std::ifstream in(f);
    if (!in) throw std::runtime_error(fmt::format("{}: cannot be read", f.string()));
    json j = json::parse(in, nullptr, false);
    if (j.is_discarded()) throw std::runtime_error(fmt::format("{}: not valid JSON", f.string()));
    const json::json_pointer ptr(v.pointer);
    if (!j.contains(ptr) || !j.at(ptr).is_number())
        throw std::runtime_error(fmt::format("{}: no number at {}", f.string(), v.pointer));
    return j.at(ptr).get<double>();
}

// The static inputs of a stage: the canonical configuration text (after the --set options
// among its arguments), the command and its arguments, and the recipes of its dynamic
// arguments.  Dependencies enter through their own hashes.
std::string stage_inputs(const Stage& s) {
    std::string text = "granshear " GRANSHEAR_VERSION "\n" + s.command + "\n";
    if (!s.config.empty()) {
        std::vector<std::string> sets;
        for (std::size_t i = 0; i + 1 < s.args.size(); ++i)
            if (s.args[i] == "--set") sets.push_back(s.args[i + 1]);
        text += load_config(s.config.string(), sets).canonical_text() + "\n";
    }
    text += join(s.args, "\x1f") + "\n";
    for (const auto& [opt, v] : s.dynamic)
        text += opt + "<" + v.stage + ":" + v.file + v.pointer + ">\n";
    for (const auto& alt : s.alternatives)
        text += "alt:" + join(alt, "\x1f") + "\n";
    return text;
}

class Scheduler {
  public:
    Scheduler(Pipeline& p, fs::path out, const ReproduceOptions& o)
        : P_(p), out_(std::move(out)), stage_root_(out_ / "stages"), o_(o) {
        self_ = fs::read_symlink("/proc/self/exe");
        core::ensure_directory(out_ / "logs");
        core::ensure_directory(stage_root_);
        std::ifstream in(out_ / "manifest.json");
        if (in) {
            old_ = json::parse(in, nullptr, false);
            if (old_.is_discarded()) old_ = json::object();
        }
        for (auto& s : P_.stages)
            index_[s.name] = &s;
    }

    void compute_hashes() {
        // stages are listed after their dependencies
        for (auto& s : P_.stages) {
            std::string text = stage_inputs(s);
            for (const auto& d : s.deps)
                text += "dep " + d + " " + index_.at(d)->hash + "\n";
            s.hash = core::hash_hex(text);
        }
    }

    int run() {
        compute_hashes();
        const auto t0 = Clock::now();
        started_iso_ = now_iso();
        auto last_status = Clock::now();
        std::signal(SIGINT, reproduce_on_signal);
        std::signal(SIGTERM, reproduce_on_signal);
        while (true) {
            if (g_stop) {
                interrupt();
                break;
            }
            bool progress = false;
            for (auto& s : P_.stages) {
                if (s.status != "pending") continue;
                bool deps_ok = true, deps_bad = false;
                for (const auto& d : s.deps) {
                    const auto& st = index_.at(d)->status;
                    deps_ok = deps_ok && st == "ok";
                    deps_bad = deps_bad || st == "failed" || st == "skipped";
                }
                if (deps_bad) {
                    s.status = "skipped";
                    s.message = "a stage it depends on did not succeed";
                    log_line(fmt::format("skip  {:<22} (dependency failed)", s.name));
                    progress = true;
                    continue;
                }
                if (!deps_ok) continue;
                if (try_cached(s)) {
                    progress = true;
                    continue;
                }
                if (running_ >= o_.jobs) continue;
                start(s);
                progress = true;
            }
            if (running_ == 0 && !progress) break;
            if (running_ > 0) {
                int wstatus = 0;
                const pid_t pid = waitpid(-1, &wstatus, WNOHANG);
                if (pid > 0) {
                    finish(pid, wstatus);
                } else {
                    std::this_thread::sleep_for(std::chrono::milliseconds(100));
                    if (!o_.quiet && Clock::now() - last_status > std::chrono::seconds(60)) {
                        last_status = Clock::now();
                        std::string r;
                        for (const auto& s : P_.stages)
                            if (s.status == "running")
                                r +=
                                    fmt::format(" {} ({:.0f} s)", s.name, seconds_since(s.started));
                        log_line("running:" + r);
                    }
                }
            }
        }
        wall_seconds_ = seconds_since(t0);
        write_manifest(true);
        int failed = 0;
        for (const auto& s : P_.stages)
            failed += s.status != "ok";
        return failed;
    }

    double wall_seconds() const { return wall_seconds_; }
    const std::string& started_iso() const { return started_iso_; }
    void write_manifest(bool final, double analysis_seconds = -1, int analysis_rc = 0) {
        json m;
        m["command"] = "reproduce";
        m["granshear_version"] = GRANSHEAR_VERSION;
        m["binary"] = self_.string();
        m["source_dir"] = source_dir().string();
        m["mode"] = o_.quick ? "quick" : "full";
        m["jobs"] = o_.jobs;
        m["hardware_threads"] = std::thread::hardware_concurrency();
        m["started"] = started_iso_;
        if (final) {
            m["finished"] = now_iso();
            m["stages_wall_seconds"] = wall_seconds_;
        }
        if (analysis_seconds >= 0) {
            m["analysis_wall_seconds"] = analysis_seconds;
            m["analysis_exit_code"] = analysis_rc;
            m["total_wall_seconds"] = wall_seconds_ + analysis_seconds;
        }
        m["settings"] = P_.settings;
        m["stages"] = json::object();
        for (const auto& s : P_.stages) {
            json j;
            j["command"] = s.command;
            j["description"] = s.description;
            j["config"] = s.config.empty() ? "" : fs::relative(s.config, source_dir()).string();
            j["hash"] = s.hash;
            j["status"] = s.status;
            j["cached"] = s.cached;
            j["exit_code"] = s.exit_code;
            j["wall_seconds"] = s.wall_seconds;
            j["deps"] = s.deps;
            j["out"] = fs::path("stages") / s.name;
            j["log"] = fs::path("logs") / (s.name + ".log");
            j["argv"] = s.argv_used;
            j["command_line"] = s.argv_used.empty() ? "" : shell_command(s.argv_used);
            j["attempts"] = s.attempts;
            if (!s.message.empty()) j["message"] = s.message;
            if (s.cached && old_.contains("stages") && old_["stages"].contains(s.name))
                j["original"] = {
                    {"finished", old_["stages"][s.name].value("finished", "")},
                    {"wall_seconds", old_["stages"][s.name].value("wall_seconds", 0.0)}};
            j["finished"] = s.status == "ok" || s.status == "failed" ? finished_[s.name] : "";
            m["stages"][s.name] = j;
        }
        core::write_json_atomic(out_ / "manifest.json", m);
    }

    bool interrupted() const { return g_stop != 0; }

  private:
    void interrupt() {
        for (auto& s : P_.stages) {
            if (s.status == "running" && s.pid > 0) {
                ::kill(s.pid, SIGTERM);
                int ws = 0;
                ::waitpid(s.pid, &ws, 0);
                s.wall_seconds += seconds_since(s.started);
                s.exit_code = 130;
                s.status = "failed";
                s.message = "interrupted";
                finished_[s.name] = now_iso();
                --running_;
            }
        }
        log_line("interrupted: running stages stopped, manifest written");
    }
    static double seconds_since(Clock::time_point t) {
        return std::chrono::duration<double>(Clock::now() - t).count();
    }
    void log_line(const std::string& s) const {
        if (!o_.quiet) std::fprintf(stderr, "reproduce: %s\n", s.c_str());
    }
    std::string shell_command(const Args& a) const {
        std::string s = "granshear";
        for (std::size_t i = 1; i < a.size(); ++i)
            s += " " + shell_quote(a[i]);
        return s;
    }

    bool try_cached(Stage& s) {
        if (o_.force || !old_.contains("stages") || !old_["stages"].contains(s.name)) return false;
        const auto& o = old_["stages"][s.name];
        if (o.value("hash", "") != s.hash || o.value("status", "") != "ok") return false;
        if (!fs::exists(stage_root_ / s.name / "summary.json")) return false;
        s.status = "ok";
        s.cached = true;
        s.exit_code = 0;
        s.argv_used = o.value("argv", Args{});
        s.attempts = o.value("attempts", json::array());
        s.wall_seconds = 0;
        finished_[s.name] = o.value("finished", "");
        log_line(fmt::format("reuse {:<22} (inputs unchanged, hash {})", s.name, s.hash));
        return true;
    }

    Args build_argv(const Stage& s, const Args& alt) {
        Args a = {self_.string(), s.command};
        if (!s.config.empty()) a.push_back(s.config.string());
        for (const auto& x : s.args)
            a.push_back(x);
        for (const auto& [opt, v] : s.dynamic) {
            const double value = read_stage_value(stage_root_, v);
            const std::string num = fmt::format("{:.17g}", value);
            if (opt.rfind("--set ", 0) == 0) {
                a.push_back("--set");
                a.push_back(opt.substr(6) + num);
            } else {
                a.push_back(opt);
                a.push_back(num);
            }
        }
        for (const auto& x : alt) {
            if (x == "@start=measured") {
                // fit started at the measured wall stresses of the DEM it fits
                const std::string dem = s.deps.front();
                for (const auto& [opt, ptr] :
                     {std::pair{"--p", "/steady_stress/p_wall/mean"},
                      std::pair{"--tau", "/steady_stress/tau_wall/mean"}}) {
                    a.push_back(opt);
                    a.push_back(fmt::format(
                        "{:.17g}", read_stage_value(stage_root_, {dem, "summary.json", ptr})));
                }
                continue;
            }
            a.push_back(x);
        }
        a.insert(a.end(), {"--out", (stage_root_ / s.name).string(), "--force", "-q"});
        return a;
    }

    void start(Stage& s) {
        const auto& alt = s.alternatives.at(s.attempt);
        Args argv;
        try {
            argv = build_argv(s, alt);
        } catch (const std::exception& e) {
            s.status = "failed";
            s.exit_code = -1;
            s.message = e.what();
            finished_[s.name] = now_iso();
            log_line(fmt::format("FAIL  {:<22} {}", s.name, e.what()));
            write_manifest(false);
            return;
        }
        s.argv_used = argv;
        // A stage starts from an empty directory: no file of an earlier run with other
        // settings (say a full run's later profiles under a --quick run) can survive.
        std::error_code ec;
        fs::remove_all(stage_root_ / s.name, ec);
        const fs::path log = out_ / "logs" / (s.name + ".log");
        {
            std::ofstream lf(log, s.attempt == 0 ? std::ios::trunc : std::ios::app);
            lf << "$ " << shell_command(argv) << "\n";
        }
        posix_spawn_file_actions_t fa;
        posix_spawn_file_actions_init(&fa);
        posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
        posix_spawn_file_actions_adddup2(&fa, 1, 2);
        posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
        std::vector<char*> cargv;
        for (auto& x : argv)
            cargv.push_back(x.data());
        cargv.push_back(nullptr);
        pid_t pid = -1;
        const int rc = posix_spawn(&pid, self_.c_str(), &fa, nullptr, cargv.data(), environ);
        posix_spawn_file_actions_destroy(&fa);
        if (rc != 0) {
            s.status = "failed";
            s.exit_code = -1;
            s.message = fmt::format("could not start: {}", std::strerror(rc));
            finished_[s.name] = now_iso();
            return;
        }
        s.pid = pid;
        s.status = "running";
        s.started = Clock::now();
        ++running_;
        log_line(fmt::format("start {:<22} {}", s.name, shell_command(argv)));
    }

    void finish(pid_t pid, int wstatus) {
        Stage* sp = nullptr;
        for (auto& s : P_.stages)
            if (s.pid == pid && s.status == "running") sp = &s;
        if (!sp) return;
        Stage& s = *sp;
        --running_;
        s.pid = -1;
        const double dt = seconds_since(s.started);
        s.wall_seconds += dt;
        s.exit_code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
        s.attempts.push_back(
            {{"argv", s.argv_used}, {"exit_code", s.exit_code}, {"wall_seconds", dt}});
        if (s.exit_code == 0) {
            s.status = "ok";
            finished_[s.name] = now_iso();
            log_line(fmt::format("done  {:<22} {:.1f} s", s.name, dt));
        } else if (s.attempt + 1 < s.alternatives.size() && WIFEXITED(wstatus)) {
            log_line(fmt::format("retry {:<22} exit {} after {:.1f} s; next alternative ({})",
                                 s.name, s.exit_code, dt, join(s.alternatives[s.attempt + 1])));
            ++s.attempt;
            s.status = "pending";
        } else {
            s.status = "failed";
            s.message = fmt::format("exit code {} (log: logs/{}.log)", s.exit_code, s.name);
            finished_[s.name] = now_iso();
            log_line(fmt::format("FAIL  {:<22} exit {} after {:.1f} s (logs/{}.log)", s.name,
                                 s.exit_code, dt, s.name));
        }
        write_manifest(false);
    }

    Pipeline& P_;
    fs::path out_, stage_root_, self_;
    const ReproduceOptions& o_;
    json old_ = json::object();
    std::map<std::string, Stage*> index_;
    std::map<std::string, std::string> finished_;
    int running_ = 0;
    double wall_seconds_ = 0;
    std::string started_iso_;
};

int run_reproduce(const ReproduceOptions& o) {
    if (o.jobs < 1 || o.jobs > 64)
        throw InputError(fmt::format("--jobs: must lie in [1, 64] (got {})", o.jobs));
    const fs::path out = fs::absolute(o.out);
    core::ensure_directory(out);
    const fs::path stage_root = out / "stages";
    auto pipeline = build_pipeline(o, stage_root);
    // Fail early on a configuration error (a missing config file, a bad key).
    for (const auto& s : pipeline.stages)
        if (!s.config.empty()) (void)stage_inputs(s);
    const std::string python = o.no_report ? "" : find_python();

    Scheduler sched(pipeline, out, o);
    const int failed = sched.run();
    if (!o.quiet)
        std::fprintf(stderr, "reproduce: stages finished in %.1f s (%d not successful)\n",
                     sched.wall_seconds(), failed);
    if (sched.interrupted()) return 130;
    if (o.no_report) return failed ? 1 : 0;

    const auto t0 = Clock::now();
    const std::string cmd =
        fmt::format("{} {} {}", python,
                    shell_quote((source_dir() / "analysis" / "reproduce_report.py").string()),
                    shell_quote(out.string()));
    const int sys = std::system(cmd.c_str());
    const int rc = sys == -1 ? 1 : (WIFEXITED(sys) ? WEXITSTATUS(sys) : 1);
    const double t_an = std::chrono::duration<double>(Clock::now() - t0).count();
    sched.write_manifest(true, t_an, rc);
    if (rc != 0) {
        std::fprintf(stderr, "reproduce: error: the report could not be written (%s, exit %d)\n",
                     cmd.c_str(), rc);
        return 1;
    }
    if (!o.quiet)
        std::fprintf(stderr,
                     "reproduce: report %s/report.html (and report.md, summary.json); "
                     "total %.1f s\n",
                     out.string().c_str(), sched.wall_seconds() + t_an);
    return 0;
}

Registrar reg(
    "reproduce",
    "The whole paper in one command: collide, DEM (with/without tangential forces, e_bar = 0.85), "
    "steady theory, hydro; figures 2-11 and a report",
    [](CLI::App& sub) -> Runner {
        auto o = std::make_shared<ReproduceOptions>();
        sub.add_option("--out,-o", o->out, "output directory (default out/paper)");
        sub.add_flag("--quick", o->quick,
                     "smoke test: DEM only to t = 30 with profiles at t = 20 and 30, everything "
                     "else the same");
        sub.add_option("--jobs,-j", o->jobs,
                       "stages run concurrently as separate processes (default 2; each DEM run "
                       "uses one thread)");
        sub.add_flag("--force", o->force, "rerun every stage even if its inputs are unchanged");
        sub.add_flag("--no-report", o->no_report, "run the stages only, no figures or report");
        sub.add_flag("--quiet,-q", o->quiet, "no progress lines");
        sub.footer(
            "Writes DIR/stages/<stage>/ (each stage's own outputs), DIR/logs/<stage>.log, "
            "DIR/manifest.json (per stage: command line, hash of its inputs, status, wall time; "
            "a stage whose hash is unchanged and that succeeded is reused), DIR/figures/fig*.png "
            "(the paper's Figs. 2-11 from our runs), DIR/report.html, DIR/report.md and "
            "DIR/summary.json (every number the paper gives beside ours).  A stage that fails "
            "is recorded in the report and the pipeline goes on.  docs/reproduce.md describes "
            "the stages and the methods of the analysis.");
        return [o] { return run_reproduce(*o); };
    });

} // namespace
} // namespace gs::cli
