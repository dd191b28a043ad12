#include "runner/process.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace gs::runner {

namespace fs = std::filesystem;

namespace {

// environ with `extra` ("NAME=value") added, an entry of the same name replaced.
std::vector<std::string> environment_with(const std::vector<std::string>& extra) {
    std::vector<std::string> env;
    for (char** e = environ; e && *e; ++e) {
        const std::string entry = *e;
        const auto name = entry.substr(0, entry.find('='));
        bool replaced = false;
        for (const auto& x : extra)
            replaced = replaced || x.substr(0, x.find('=')) == name;
        if (!replaced) env.push_back(entry);
    }
    env.insert(env.end(), extra.begin(), extra.end());
    return env;
}

std::vector<char*> c_strings(std::vector<std::string>& v) {
    std::vector<char*> out;
    for (auto& x : v)
        out.push_back(x.data());
    out.push_back(nullptr);
    return out;
}

pid_t spawn_to(const Args& argv, const fs::path& log, const std::vector<std::string>* env,
               bool search_path, std::string& error, const std::string& exec_path = "") {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    Args a = argv;
    auto cargv = c_strings(a);
    std::vector<std::string> e = env ? *env : std::vector<std::string>{};
    auto cenv = c_strings(e);
    pid_t pid = -1;
    const char* prog = exec_path.empty() ? a.at(0).c_str() : exec_path.c_str();
    const int rc =
        search_path
            ? posix_spawnp(&pid, prog, &fa, nullptr, cargv.data(), env ? cenv.data() : environ)
            : posix_spawn(&pid, prog, &fa, nullptr, cargv.data(), env ? cenv.data() : environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        error = std::strerror(rc);
        return -1;
    }
    return pid;
}

} // namespace

int exit_code_of(int ws) {
    return WIFEXITED(ws) ? WEXITSTATUS(ws) : (WIFSIGNALED(ws) ? 128 + WTERMSIG(ws) : 1);
}

pid_t spawn_logged(const Args& argv, const fs::path& log, std::string& error,
                   const std::string& exec_path) {
    return spawn_to(argv, log, nullptr, false, error, exec_path);
}

std::vector<ProcessResult> run_all_captured(const std::vector<Args>& commands,
                                            const std::vector<std::string>& env, int jobs) {
    std::vector<ProcessResult> results(commands.size());
    const auto full_env = environment_with(env);
    char tmpl[] = "/tmp/granshear-run-XXXXXX";
    const char* dir = ::mkdtemp(tmpl);
    if (!dir) {
        for (auto& r : results)
            r.error = std::string("cannot create a temporary directory: ") + std::strerror(errno);
        return results;
    }
    const fs::path tmp = dir;
    struct Running {
        pid_t pid;
        std::size_t index;
    };
    std::vector<Running> running;
    std::size_t next = 0;
    auto out_file = [&](std::size_t k) { return tmp / (std::to_string(k) + ".out"); };
    auto collect = [&](std::size_t k, int ws) {
        results[k].exit_code = exit_code_of(ws);
        std::ifstream in(out_file(k), std::ios::binary);
        std::ostringstream ss;
        ss << in.rdbuf();
        results[k].output = ss.str().substr(0, 1 << 20);
    };
    while (next < commands.size() || !running.empty()) {
        while (next < commands.size() && static_cast<int>(running.size()) < std::max(1, jobs)) {
            std::string err;
            const pid_t pid = spawn_to(commands[next], out_file(next), &full_env, false, err);
            if (pid < 0)
                results[next].error = err;
            else
                running.push_back({pid, next});
            ++next;
        }
        bool reaped = false;
        for (std::size_t i = 0; i < running.size(); ++i) {
            int ws = 0;
            if (::waitpid(running[i].pid, &ws, WNOHANG) == running[i].pid) {
                collect(running[i].index, ws);
                running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
                reaped = true;
                break;
            }
        }
        if (!reaped && !running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::error_code ec;
    fs::remove_all(tmp, ec);
    return results;
}

ProcessResult run_captured(const Args& argv, const std::vector<std::string>& env, bool search_path,
                           std::size_t max_output) {
    if (!search_path) {
        auto r = run_all_captured({argv}, env, 1).front();
        r.output.resize(std::min(r.output.size(), max_output));
        return r;
    }
    // A name looked up in PATH (sbatch): resolve it here so that run_all_captured can spawn it.
    Args a = argv;
    if (a.at(0).find('/') == std::string::npos) {
        a[0] = find_in_path(a[0]);
        if (a[0].empty()) {
            ProcessResult r;
            r.error = "not found in PATH";
            return r;
        }
    }
    return run_captured(a, env, false, max_output);
}

std::string find_in_path(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::stringstream ss(path ? path : "/usr/bin:/bin");
    std::string d;
    while (std::getline(ss, d, ':'))
        if (!d.empty() && ::access((fs::path(d) / name).c_str(), X_OK) == 0)
            return (fs::path(d) / name).string();
    return {};
}

std::string shell_quote(const std::string& s) {
    if (!s.empty() && s.find_first_of(" '\"$[]*?;&|<>()\\`!#~{}\t\n") == std::string::npos)
        return s;
    std::string q = "'";
    for (char c : s)
        q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string shell_command(const Args& a) {
    std::string s = "granshear";
    for (std::size_t i = 1; i < a.size(); ++i) {
        s += ' ';
        s += shell_quote(a[i]);
    }
    return s;
}

} // namespace gs::runner
