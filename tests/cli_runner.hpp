#pragma once
// Runs the granshear binary (GRANSHEAR_BINARY) as a user would, capturing stdout and stderr
// together, for the tests of the commands.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

namespace gs::test {

struct CliResult {
    int code;           // exit code, or 128 + signal
    std::string output; // stdout and stderr, the first 100 kB
};

inline CliResult run_cli(const std::string& args) {
    const std::string cmd = std::string(GRANSHEAR_BINARY) + " " + args + " 2>&1";
    FILE* f = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, f))
        if (out.size() < 100000) out += buf;
    const int status = pclose(f);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

// The paper's configuration in the source tree.
inline std::string paper_config() {
    return std::string(GRANSHEAR_SOURCE_DIR) + "/configs/paper.toml";
}

// An empty-to-be directory under the system's temporary folder, unique to this process
// (whatever an earlier run left there is removed).
inline std::filesystem::path fresh_temp_dir(const std::string& name) {
    auto d = std::filesystem::temp_directory_path() /
             ("granshear_test_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    return d;
}

} // namespace gs::test
