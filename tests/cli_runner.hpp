#pragma once
// Runs the granshear binary (GRANSHEAR_BINARY) as a user would, capturing stdout and stderr
// together, for the tests of the commands.
#include <sys/wait.h>

#include <cstdio>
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

} // namespace gs::test
