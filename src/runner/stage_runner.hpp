#pragma once
// The stage runner shared by `granshear reproduce` and `granshear sweep` (docs/reproduce.md,
// docs/sweep.md): each stage is the granshear binary run as a subprocess with an explicit
// `--out <stage dir> --force -q`, concurrently up to `jobs`; a stage whose inputs are unchanged
// (the hash of its configuration text, arguments, the binary's own bytes and the hashes of the
// stages it depends on) and whose last run succeeded is reused; a failed one is rerun; SIGINT
// and SIGTERM stop the running stages cleanly.  Each stage directory holds `stage.json` (its
// hash, status, command line, attempts, wall time and what the caller put in `info`); the
// runner also writes `manifest.json` over all stages.  Machinery only: no physics, and no
// printing except through the `log` callback.
#include "runner/process.hpp"

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace gs::runner {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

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
    std::string name; // also the stage directory below the stage root (may contain '/')
    std::string command;
    std::string description;
    fs::path config; // empty: no configuration file
    Args args;
    std::vector<std::pair<std::string, StageValue>> dynamic;
    // Started through a launcher (`mpirun -np R`, docs/mpi.md) before the binary; not part of
    // the stage's hash (a run on R ranks has the bits of one process).
    Args launcher;
    std::vector<Args> alternatives{Args{}};
    std::vector<std::string> deps;
    json info = json::object(); // recorded in stage.json and the manifest (sweep: parameters)
    std::string output = "summary.json"; // a finished run leaves this file (reuse needs it)

    // filled in by the runner
    std::string hash;
    std::string status = "pending"; // pending, running, ok, failed, skipped
    bool cached = false;
    int exit_code = 0;
    std::size_t attempt = 0;
    pid_t pid = -1;
    Clock::time_point started{};
    double wall_seconds = 0;
    double cpu_seconds = 0; // user + system time of the stage's process (all attempts)
    Args argv_used;
    std::string message;
    json attempts = json::array();
    std::string finished; // ISO time the last run ended
    json original;        // when cached: when the reused run finished and how long it took
};

// A special argument of an alternative (reproduce's "@start=measured"): the callback appends
// the arguments it stands for to `argv` and returns true, or returns false when it does not
// know the token (which is then passed on as it is).  It may throw std::runtime_error when a
// value it needs cannot be read (the stage then fails with that message).
using ExpandToken = std::function<bool(const Stage&, const std::string& token,
                                       const fs::path& stage_root, Args& argv)>;

struct RunnerOptions {
    fs::path out;        // logs/<stage>.log and manifest.json are written here
    fs::path stage_root; // stage directories: stage_root/<stage name>
    int jobs = 2;
    bool force = false;                          // rerun every stage
    std::function<void(const std::string&)> log; // progress lines; none when empty
    ExpandToken expand;
    bool write_manifest = true;            // false: only stage.json per stage (Slurm array tasks)
    json manifest_fields = json::object(); // merged into manifest.json (command, mode, ...)
    fs::path config_base;                  // manifest "config" paths are relative to this
    double status_interval = 60;           // seconds between "running: ..." lines
    fs::path executable;                   // the granshear binary to run; empty: this process's own
};

// The static inputs of a stage: the granshear version, the canonical configuration text (after
// the --set options among its arguments), the command and its arguments, and the recipes of its
// dynamic arguments.  Throws InputError naming the file or key when the configuration is bad.
std::string stage_inputs(const Stage& s);

// Reads the number `v` from the stage outputs below `stage_root`; throws std::runtime_error
// naming the file and pointer.
double read_stage_value(const fs::path& stage_root, const StageValue& v);

// FNV-1a hash (16 hex digits) of a file's bytes, computed once per path and process; the runner
// hashes the binary it starts, so a rebuilt binary (a change of the physics) reruns every stage.
// Throws InputError when the file cannot be read.
std::string file_hash(const fs::path& file);

// The executable of this process (/proc/self/exe resolved).
fs::path self_executable();

// "2024-05-01T12:00:00+0000".
std::string now_iso();

class StageRunner {
  public:
    StageRunner(std::vector<Stage>& stages, RunnerOptions options);
    // Runs the pending stages; returns the number of stages that did not succeed.  After an
    // interruption (SIGINT, SIGTERM) the running stages are stopped and recorded as failed
    // ("interrupted") and interrupted() is true.
    int run();
    bool interrupted() const;
    double wall_seconds() const { return wall_seconds_; }
    const std::string& started_iso() const { return started_iso_; }
    const std::string& binary_hash() const { return binary_hash_; }
    // Hashes of every stage (dependencies first); run() calls it.
    void compute_hashes();
    // Writes manifest.json; `extra` entries are added at the top level.
    void write_manifest(bool final, const json& extra = json::object());

  private:
    void interrupt();
    void log_line(const std::string& s) const;
    bool try_cached(Stage& s);
    Args build_argv(const Stage& s, const Args& alt);
    void start(Stage& s);
    void finish(pid_t pid, int wstatus, double cpu_seconds);
    void write_stage_record(const Stage& s) const;
    fs::path stage_dir(const Stage& s) const { return opt_.stage_root / s.name; }
    fs::path log_path(const Stage& s) const { return opt_.out / "logs" / (s.name + ".log"); }
    json stage_json(const Stage& s) const;

    std::vector<Stage>& stages_;
    RunnerOptions opt_;
    fs::path self_, exec_path_;
    std::string binary_hash_;
    std::map<std::string, Stage*> index_;
    int running_ = 0;
    double wall_seconds_ = 0;
    std::string started_iso_;
};

} // namespace gs::runner
