#pragma once
// Small sweeps for the tests of `granshear sweep`: the paper's channel run for a few time units.
#include "cli_runner.hpp"

#include <chrono>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gs::test {

namespace fs = std::filesystem;
using json = nlohmann::json;

inline std::string slurp(const fs::path& f) {
    std::ifstream in(f, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

inline json read_json(const fs::path& f) {
    return json::parse(slurp(f));
}

// Runs a shell command line, stdout and stderr together.
inline CliResult run_shell(const std::string& cmd) {
    FILE* f = popen((cmd + " 2>&1").c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, f))
        out += buf;
    const int st = pclose(f);
    return {WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), out};
}

// A DEM sweep over contact.e_bar (on configs/paper.toml, which gives contact.eta_n) and seeds.
inline std::string dem_spec(double t_end, const std::string& values = "[0.8, 0.9]",
                            const std::string& seeds = "[1, 2]", const std::string& extra = "") {
    std::ostringstream s;
    s << "[sweep]\nname = \"tiny\"\nbase = \"" << paper_config() << "\"\nseeds = " << seeds
      << "\n[sweep.set]\n\"run.t_end\" = " << t_end << "\n\"fields.times\" = [" << t_end / 2 << ", "
      << t_end << "]\n\"output.snapshot_times\" = [0]\n\"fields.cell_size\" = 10.0\n"
      << extra << "[[axis]]\nkey = \"contact.e_bar\"\nvalues = " << values << "\n";
    return s.str();
}

inline fs::path write_spec(const fs::path& dir, const std::string& name, const std::string& text) {
    fs::create_directories(dir);
    const fs::path f = dir / name;
    std::ofstream(f) << text;
    return f;
}

// results.csv as rows of column -> text, without the columns that depend on the machine.
inline std::vector<std::map<std::string, std::string>> table_without_times(const fs::path& csv) {
    std::ifstream in(csv);
    std::string line;
    std::vector<std::string> head;
    std::vector<std::map<std::string, std::string>> rows;
    auto split = [](const std::string& l) {
        std::vector<std::string> out;
        std::string cur;
        bool q = false;
        for (char c : l) {
            if (c == '"')
                q = !q;
            else if (c == ',' && !q) {
                out.push_back(cur);
                cur.clear();
            } else
                cur += c;
        }
        out.push_back(cur);
        return out;
    };
    if (!std::getline(in, line)) return rows;
    head = split(line);
    while (std::getline(in, line)) {
        const auto v = split(line);
        std::map<std::string, std::string> r;
        for (std::size_t i = 0; i < head.size() && i < v.size(); ++i)
            if (head[i] != "wall_seconds" && head[i] != "stage_wall_seconds" &&
                head[i] != "stage_cpu_seconds")
                r[head[i]] = v[i];
        rows.push_back(r);
    }
    return rows;
}

// The files of a DEM point that must be bit-identical between two runs of it (summary.json
// holds wall times).
inline const std::vector<std::string>& deterministic_outputs() {
    static const std::vector<std::string> f = {"config.toml",  "energy.csv", "wall.csv",
                                               "contacts.csv", "stress.csv", "steady_profile.csv"};
    return f;
}

} // namespace gs::test
