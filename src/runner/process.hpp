#pragma once
// Starting and waiting for child processes (posix_spawn), for the stage runner and for the
// commands it calls once (sbatch).  No physics, no printing.
#include <filesystem>
#include <string>
#include <vector>

#include <sys/types.h>

namespace gs::runner {

using Args = std::vector<std::string>;

// Starts the program `exec_path` (argv[0] when empty) with argv, stdin from /dev/null, stdout
// and stderr appended to `log` (created).  Returns the pid, or -1 with `error` set (the reason,
// e.g. "No such file or directory").
pid_t spawn_logged(const Args& argv, const std::filesystem::path& log, std::string& error,
                   const std::string& exec_path = "");

struct ProcessResult {
    int exit_code = -1; // exit status, 128 + signal, or -1 when it could not start
    std::string output; // stdout and stderr together (the first `max_output` bytes)
    std::string error;  // why it could not start
};

// Runs argv to completion (stdout and stderr captured together, stdin /dev/null); the extra
// `env` entries ("NAME=value") are added to this process's environment for the child.
ProcessResult run_captured(const Args& argv, const std::vector<std::string>& env = {},
                           bool search_path = false, std::size_t max_output = 1 << 20);

// Runs each command line of `commands` with run_captured, at most `jobs` at a time, and returns
// their results in the same order.
std::vector<ProcessResult> run_all_captured(const std::vector<Args>& commands,
                                            const std::vector<std::string>& env, int jobs);

// The exit code of a waitpid() status: the exit status, or 128 + the signal.
int exit_code_of(int wait_status);

// "granshear dem 'a b'": a command line for logs, quoted for a POSIX shell where needed.
std::string shell_quote(const std::string& s);
// The executable `name` (no '/') in PATH, or "" when none is there.
std::string find_in_path(const std::string& name);
std::string shell_command(const Args& argv);

} // namespace gs::runner
