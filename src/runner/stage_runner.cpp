#include "runner/stage_runner.hpp"

#include "core/config.hpp"
#include "core/io.hpp"

#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <fmt/format.h>

namespace gs::runner {

namespace {

// Set by SIGINT/SIGTERM: the runner stops its children and records them as interrupted.
volatile std::sig_atomic_t g_stop = 0;
extern "C" void runner_on_signal(int) {
    g_stop = 1;
}

std::string join(const Args& a, const char* sep = " ") {
    std::string s;
    for (const auto& x : a)
        s += (s.empty() ? "" : sep) + x;
    return s;
}

double seconds_since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

json read_json_file(const fs::path& f) {
    std::ifstream in(f);
    if (!in) return json();
    json j = json::parse(in, nullptr, false);
    return j.is_discarded() ? json() : j;
}

} // namespace

std::string now_iso() {
    std::time_t t = std::time(nullptr);
    char buf[64];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&t));
    return buf;
}

fs::path self_executable() {
    auto p = fs::read_symlink("/proc/self/exe").string();
    // the link of a binary rebuilt since it started reads "<path> (deleted)"
    const std::string deleted = " (deleted)";
    if (p.size() > deleted.size() &&
        p.compare(p.size() - deleted.size(), deleted.size(), deleted) == 0)
        p.resize(p.size() - deleted.size());
    return p;
}

std::string file_hash(const fs::path& file) {
    static std::map<std::string, std::string> cache;
    const auto key = file.string();
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot be read (to hash it)", key));
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(fmt::format("{}: read error", key));
    return cache[key] = core::hash_hex(ss.str());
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

std::string stage_inputs(const Stage& s) {
    std::string text = "granshear " GRANSHEAR_VERSION "\n" + s.command + "\n";
    if (!s.config.empty()) {
        auto cfg = core::Config::load(s.config.string());
        for (std::size_t i = 0; i + 1 < s.args.size(); ++i)
            if (s.args[i] == "--set") cfg.set_override(s.args[i + 1]);
        text += cfg.canonical_text() + "\n";
    }
    text += join(s.args, "\x1f") + "\n";
    for (const auto& [opt, v] : s.dynamic)
        text += opt + "<" + v.stage + ":" + v.file + v.pointer + ">\n";
    for (const auto& alt : s.alternatives)
        text += "alt:" + join(alt, "\x1f") + "\n";
    return text;
}

StageRunner::StageRunner(std::vector<Stage>& stages, RunnerOptions options)
    : stages_(stages), opt_(std::move(options)) {
    // This process's own binary is started as /proc/self/exe: a rebuild while the stages run
    // (the linker writes a new file) cannot slip another binary under the hash.
    self_ = opt_.executable.empty() ? self_executable() : fs::absolute(opt_.executable);
    exec_path_ = opt_.executable.empty() ? fs::path("/proc/self/exe") : self_;
    binary_hash_ = file_hash(exec_path_);
    if (opt_.stage_root.empty()) opt_.stage_root = opt_.out / "stages";
    core::ensure_directory(opt_.out / "logs");
    core::ensure_directory(opt_.stage_root);
    for (auto& s : stages_)
        index_[s.name] = &s;
}

void StageRunner::compute_hashes() {
    // stages are listed after their dependencies; the binary's bytes enter every hash
    for (auto& s : stages_) {
        std::string text = stage_inputs(s) + "binary " + binary_hash_ + "\n";
        for (const auto& d : s.deps)
            text += "dep " + d + " " + index_.at(d)->hash + "\n";
        s.hash = core::hash_hex(text);
    }
}

bool StageRunner::interrupted() const {
    return g_stop != 0;
}

int StageRunner::run() {
    compute_hashes();
    const auto t0 = Clock::now();
    started_iso_ = now_iso();
    auto last_status = Clock::now();
    g_stop = 0;
    auto old_int = std::signal(SIGINT, runner_on_signal);
    auto old_term = std::signal(SIGTERM, runner_on_signal);
    while (true) {
        if (g_stop) {
            interrupt();
            break;
        }
        bool progress = false;
        for (auto& s : stages_) {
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
            if (running_ >= opt_.jobs) continue;
            start(s);
            progress = true;
        }
        if (running_ == 0 && !progress) break;
        if (running_ > 0) {
            int wstatus = 0;
            struct rusage ru {};
            const pid_t pid = ::wait4(-1, &wstatus, WNOHANG, &ru);
            if (pid > 0) {
                finish(pid, wstatus,
                       double(ru.ru_utime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec) +
                           double(ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_stime.tv_usec));
            } else {
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
                if (Clock::now() - last_status >
                    std::chrono::duration<double>(opt_.status_interval)) {
                    last_status = Clock::now();
                    std::string r;
                    for (const auto& s : stages_)
                        if (s.status == "running")
                            r += fmt::format(" {} ({:.0f} s)", s.name, seconds_since(s.started));
                    log_line("running:" + r);
                }
            }
        }
    }
    wall_seconds_ = seconds_since(t0);
    if (opt_.write_manifest) write_manifest(true);
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
    int failed = 0;
    for (const auto& s : stages_)
        failed += s.status != "ok";
    return failed;
}

json StageRunner::stage_json(const Stage& s) const {
    json j;
    j["command"] = s.command;
    j["description"] = s.description;
    j["config"] = s.config.empty()           ? ""
                  : opt_.config_base.empty() ? s.config.string()
                                             : fs::relative(s.config, opt_.config_base).string();
    j["hash"] = s.hash;
    j["status"] = s.status;
    j["cached"] = s.cached;
    j["exit_code"] = s.exit_code;
    j["wall_seconds"] = s.wall_seconds;
    j["cpu_seconds"] = s.cpu_seconds;
    j["deps"] = s.deps;
    j["out"] = fs::relative(stage_dir(s), opt_.out).string();
    j["log"] = fs::relative(log_path(s), opt_.out).string();
    j["argv"] = s.argv_used;
    j["command_line"] = s.argv_used.empty() ? "" : shell_command(s.argv_used);
    j["attempts"] = s.attempts;
    if (!s.message.empty()) j["message"] = s.message;
    if (s.cached && !s.original.is_null()) j["original"] = s.original;
    j["finished"] = s.status == "ok" || s.status == "failed" ? s.finished : "";
    if (!s.info.empty()) j["info"] = s.info;
    return j;
}

void StageRunner::write_manifest(bool final, const json& extra) {
    json m = opt_.manifest_fields;
    m["granshear_version"] = GRANSHEAR_VERSION;
    m["binary"] = self_.string();
    m["binary_hash"] = binary_hash_;
    m["jobs"] = opt_.jobs;
    m["hardware_threads"] = std::thread::hardware_concurrency();
    m["started"] = started_iso_;
    if (final) {
        m["finished"] = now_iso();
        m["stages_wall_seconds"] = wall_seconds_;
    }
    for (const auto& [k, v] : extra.items())
        m[k] = v;
    m["stages"] = json::object();
    for (const auto& s : stages_)
        m["stages"][s.name] = stage_json(s);
    core::write_json_atomic(opt_.out / "manifest.json", m);
}

// The stage's own record, beside its outputs: what ran, its hash and how it ended.  A stage
// directory is emptied when the stage starts, so a record there is never older than the files.
void StageRunner::write_stage_record(const Stage& s) const {
    json j = stage_json(s);
    j["binary_hash"] = binary_hash_;
    j["granshear_version"] = GRANSHEAR_VERSION;
    core::ensure_directory(stage_dir(s));
    core::write_json_atomic(stage_dir(s) / "stage.json", j);
}

void StageRunner::interrupt() {
    for (auto& s : stages_) {
        if (s.status == "running" && s.pid > 0) {
            ::kill(s.pid, SIGTERM);
            int ws = 0;
            ::waitpid(s.pid, &ws, 0);
            s.wall_seconds += seconds_since(s.started);
            s.exit_code = 130;
            s.status = "failed";
            s.message = "interrupted";
            s.finished = now_iso();
            --running_;
            write_stage_record(s);
        }
    }
    log_line("interrupted: running stages stopped, manifest written");
}

void StageRunner::log_line(const std::string& s) const {
    if (opt_.log) opt_.log(s);
}

bool StageRunner::try_cached(Stage& s) {
    if (opt_.force) return false;
    const json o = read_json_file(stage_dir(s) / "stage.json");
    if (!o.is_object()) return false;
    if (o.value("hash", "") != s.hash || o.value("status", "") != "ok") return false;
    if (!fs::exists(stage_dir(s) / s.output)) return false;
    s.status = "ok";
    s.cached = true;
    s.exit_code = 0;
    s.argv_used = o.value("argv", Args{});
    s.attempts = o.value("attempts", json::array());
    s.wall_seconds = 0;
    s.finished = o.value("finished", "");
    s.original = o.contains("original") ? o["original"]
                                        : json{{"finished", o.value("finished", "")},
                                               {"wall_seconds", o.value("wall_seconds", 0.0)},
                                               {"cpu_seconds", o.value("cpu_seconds", 0.0)}};
    log_line(fmt::format("reuse {:<22} (inputs unchanged, hash {})", s.name, s.hash));
    return true;
}

Args StageRunner::build_argv(const Stage& s, const Args& alt) {
    Args a = s.launcher;
    a.insert(a.end(), {self_.string(), s.command});
    if (!s.config.empty()) a.push_back(s.config.string());
    for (const auto& x : s.args)
        a.push_back(x);
    for (const auto& [opt, v] : s.dynamic) {
        const double value = read_stage_value(opt_.stage_root, v);
        const std::string num = fmt::format("{:.17g}", value);
        if (opt.rfind("--set ", 0) == 0) {
            a.push_back("--set");
            a.push_back(opt.substr(6) + num);
        } else {
            a.push_back(opt);
            a.push_back(num);
        }
    }
    for (const auto& x : alt)
        if (!opt_.expand || !opt_.expand(s, x, opt_.stage_root, a)) a.push_back(x);
    a.insert(a.end(), {"--out", stage_dir(s).string(), "--force", "-q"});
    return a;
}

void StageRunner::start(Stage& s) {
    const auto& alt = s.alternatives.at(s.attempt);
    Args argv;
    try {
        argv = build_argv(s, alt);
    } catch (const std::exception& e) {
        s.status = "failed";
        s.exit_code = -1;
        s.message = e.what();
        s.finished = now_iso();
        log_line(fmt::format("FAIL  {:<22} {}", s.name, e.what()));
        write_stage_record(s);
        if (opt_.write_manifest) write_manifest(false);
        return;
    }
    s.argv_used = argv;
    // A stage starts from an empty directory: no file of an earlier run with other
    // settings (say a full run's later profiles under a --quick run) can survive.
    std::error_code ec;
    fs::remove_all(stage_dir(s), ec);
    s.status = "running";
    write_stage_record(s);
    const fs::path log = log_path(s);
    core::ensure_directory(log.parent_path());
    {
        std::ofstream lf(log, s.attempt == 0 ? std::ios::trunc : std::ios::app);
        lf << "$ " << shell_command(argv) << "\n";
    }
    std::string err;
    const pid_t pid =
        spawn_logged(argv, log, err, s.launcher.empty() ? exec_path_.string() : argv.front());
    if (pid < 0) {
        s.status = "failed";
        s.exit_code = -1;
        s.message = fmt::format("could not start: {}", err);
        s.finished = now_iso();
        write_stage_record(s);
        return;
    }
    s.pid = pid;
    s.started = Clock::now();
    ++running_;
    log_line(fmt::format("start {:<22} {}", s.name, shell_command(argv)));
}

void StageRunner::finish(pid_t pid, int wstatus, double cpu_seconds) {
    Stage* sp = nullptr;
    for (auto& s : stages_)
        if (s.pid == pid && s.status == "running") sp = &s;
    if (!sp) return;
    Stage& s = *sp;
    --running_;
    s.pid = -1;
    const double dt = seconds_since(s.started);
    s.wall_seconds += dt;
    s.cpu_seconds += cpu_seconds;
    s.exit_code = exit_code_of(wstatus);
    s.attempts.push_back({{"argv", s.argv_used},
                          {"exit_code", s.exit_code},
                          {"wall_seconds", dt},
                          {"cpu_seconds", cpu_seconds}});
    if (s.exit_code == 0) {
        s.status = "ok";
        s.finished = now_iso();
        log_line(fmt::format("done  {:<22} {:.1f} s", s.name, dt));
    } else if (s.attempt + 1 < s.alternatives.size() && WIFEXITED(wstatus)) {
        log_line(fmt::format("retry {:<22} exit {} after {:.1f} s; next alternative ({})", s.name,
                             s.exit_code, dt, join(s.alternatives[s.attempt + 1])));
        ++s.attempt;
        s.status = "pending";
    } else {
        s.status = "failed";
        s.message = fmt::format("exit code {} (log: {})", s.exit_code,
                                fs::relative(log_path(s), opt_.out).string());
        s.finished = now_iso();
        log_line(fmt::format("FAIL  {:<22} exit {} after {:.1f} s ({})", s.name, s.exit_code, dt,
                             fs::relative(log_path(s), opt_.out).string()));
    }
    if (s.status != "pending") write_stage_record(s);
    if (opt_.write_manifest) write_manifest(false);
}

} // namespace gs::runner
