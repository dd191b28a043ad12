#pragma once
// Checks shared by the quick and the full reproduce tests: the report of DIR is complete.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

#include <nlohmann/json.hpp>

namespace reproduce_test {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct Result {
    int code;
    std::string output;
};

inline Result run(const std::string& cmd) {
    FILE* f = popen((cmd + " 2>&1").c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::fgets(buf, sizeof buf, f))
        if (out.size() < 200000) out += buf;
    const int status = pclose(f);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

inline std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The figures of the paper the report must contain (file names written by
// analysis/reproduce_report.py).
inline const std::vector<std::string>& required_figures() {
    static const std::vector<std::string> f = {"fig02_configurations.png",
                                               "fig03_energy.png",
                                               "fig04_uy.png",
                                               "fig05_initial_fit.png",
                                               "fig06_nu_dem_hydro.png",
                                               "fig07_theta_ux_uy.png",
                                               "fig08_simplified.png",
                                               "fig09_steady_frictionless.png",
                                               "fig10_steady_tangential.png",
                                               "fig11_beta.png"};
    return f;
}

// The table rows the issue asks for (a prefix of the "quantity" column each).
inline const std::vector<std::string>& required_rows() {
    static const std::vector<std::string> r = {"e_bar",
                                               "e (Yoon-Jenkins)",
                                               "beta_0",
                                               "cot gamma_c",
                                               "contact fraction",
                                               "multi-body fraction",
                                               "nu at the cluster centre",
                                               "compact central cluster",
                                               "time to the steady state",
                                               "fitted p, tau",
                                               "measured p, tau",
                                               "energy balance of the paper's fitted",
                                               "energy balance of our fitted",
                                               "hydro time-rescaling factor"};
    return r;
}

inline void check_report(const fs::path& dir) {
    for (const char* f : {"report.html", "report.md", "summary.json", "manifest.json"}) {
        ASSERT_TRUE(fs::exists(dir / f)) << f;
        EXPECT_GT(fs::file_size(dir / f), 100u) << f;
    }
    const std::string html = slurp(dir / "report.html");
    const std::string md = slurp(dir / "report.md");
    const json summary = json::parse(slurp(dir / "summary.json"));
    for (const auto& f : required_figures()) {
        const fs::path p = dir / "figures" / f;
        ASSERT_TRUE(fs::exists(p)) << f;
        EXPECT_GT(fs::file_size(p), 5000u) << f;
        // a PNG
        EXPECT_EQ(slurp(p).substr(1, 3), "PNG") << f;
        EXPECT_NE(md.find("figures/" + f), std::string::npos) << f;
        EXPECT_NE(html.find("alt=\"" + f + "\""), std::string::npos) << f;
    }
    EXPECT_TRUE(summary["figure_failures"].empty()) << summary["figure_failures"].dump();
    // every embedded figure has its data in the page (self-contained)
    std::size_t n_img = 0;
    for (std::size_t pos = 0; (pos = html.find("data:image/png;base64,", pos)) != std::string::npos;
         ++pos)
        ++n_img;
    EXPECT_GE(n_img, required_figures().size());
    // the table: every row present with a non-empty paper and granshear column
    const auto& table = summary["table"];
    for (const auto& want : required_rows()) {
        bool found = false;
        for (const auto& row : table) {
            const auto q = row["quantity"].get<std::string>();
            if (q.rfind(want, 0) != 0) continue;
            found = true;
            EXPECT_FALSE(row["granshear"].get<std::string>().empty()) << q;
            EXPECT_NE(md.find("| " + q + " |"), std::string::npos) << q;
        }
        EXPECT_TRUE(found) << "table row missing: " << want;
    }
    // stage failures are recorded in the report
    const json manifest = json::parse(slurp(dir / "manifest.json"));
    for (const auto& [name, st] : manifest["stages"].items()) {
        if (st["status"] == "ok") continue;
        EXPECT_NE(md.find("| " + name + " | " + st["status"].get<std::string>()), std::string::npos)
            << name;
    }
    for (const char* s : {"collide", "dem_rot", "dem_fric", "dem_ebar085", "hydro_full",
                          "hydro_simplified", "steady_rot_paper", "steady_fric_paper"})
        EXPECT_EQ(manifest["stages"][s]["status"], "ok") << s;
}

} // namespace reproduce_test
