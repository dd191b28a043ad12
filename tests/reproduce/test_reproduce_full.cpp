// The full default pipeline (label validate; about 3 minutes on the 2-core development machine,
// docs/reproduce.md): every figure and table row at the paper's profile times (check_report),
// and the numbers of its DEM run with tangential forces against the four-seed reference of the
// validate tier (data/validate/paper_run.json, the same DEM settings): a single run must lie in
// the reference's 99.9 % prediction band, t * sd * sqrt(1 + 1/n).
#include "report_checks.hpp"

#include "validate/reference_file.hpp"

#include <cmath>
#include <map>
#include <unistd.h>

using namespace reproduce_test;

namespace {

TEST(ReproduceFull, DefaultPipelineWritesACompleteReportWithTheReferencesNumbers) {
    const fs::path dir =
        fs::temp_directory_path() / ("granshear_reproduce_full_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const auto r = run(std::string(GRANSHEAR_BINARY) + " reproduce -q --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
    check_report(dir);
    const json m = json::parse(slurp(dir / "manifest.json"));
    EXPECT_EQ(m["mode"], "full");
    // (No wall-time bound here: the pipeline's time is measured and reported in the manifest;
    // a timed assertion would fail on a busy machine, not on slow code.)
    EXPECT_GT(m["total_wall_seconds"].get<double>(), 0.0);
    const auto& L = stage_list();
    for (const char* t : {"t=20.csv", "t=60.csv", "t=380.csv", "t=3000.csv"})
        EXPECT_TRUE(fs::exists(dir / "stages" / L.dem("rot") / "profiles" / t)) << t;

    // The run with tangential forces against the reference (seeds 1-4; this run is seed 1).
    const json ref = gs::test::read_json_file(std::string(GRANSHEAR_SOURCE_DIR) +
                                              "/data/validate/paper_run.json");
    // the reference was made with the settings of these DEM stages (or it is stale)
    std::string args;
    const auto& ra = ref["dem_arguments"];
    for (std::size_t i = 0; i + 2 < ra.size(); ++i) // the last pair is the seed
    {
        if (!args.empty()) args += ' ';
        args += ra[i].get<std::string>();
    }
    ASSERT_EQ(args, m["settings"]["dem"]["arguments"].get<std::string>());
    const fs::path dem = dir / "stages" / L.dem("rot");
    const json s = json::parse(slurp(dem / "summary.json"));
    std::ifstream energy(dem / "energy.csv");
    std::string line;
    std::getline(energy, line); // header: t, ..., E_kin_paper is the fifth column
    std::map<double, double> e_at;
    while (std::getline(energy, line)) {
        std::stringstream ss(line);
        std::string cell;
        std::vector<double> v;
        while (std::getline(ss, cell, ','))
            v.push_back(std::stod(cell));
        for (double t : {20.0, 60.0, 380.0})
            if (std::abs(v[0] - t) < 1e-6) e_at[t] = v[4];
    }
    const json summary = json::parse(slurp(dir / "summary.json"));
    const json& run = summary["analysis"]["runs"]["rot"];
    const double onset = run["first_compact_central_cluster"].is_number()
                             ? run["first_compact_central_cluster"].get<double>()
                             : 3100.0;
    const std::map<std::string, double> measured = {
        {"E_t20", e_at.at(20.0)},
        {"E_t60", e_at.at(60.0)},
        {"E_t380", e_at.at(380.0)},
        {"cluster_onset", onset},
        {"contact_fraction", s["contact_statistics"]["contact_fraction"]["mean"].get<double>()},
        {"p_wall", s["steady_stress"]["p_wall"]["mean"].get<double>()},
        {"tau_wall", s["steady_stress"]["tau_wall"]["mean"].get<double>()}};
    for (const auto& [q, x] : measured) {
        const auto& st = ref["statistics"][q];
        const int n = st["n"].get<int>();
        const double band =
            gs::test::t_quantile_9995(n - 1) * st["sd"].get<double>() * std::sqrt(1.0 + 1.0 / n);
        EXPECT_LE(std::abs(x - st["mean"].get<double>()), band)
            << q << ": " << x << " against the reference " << st["mean"] << " +- " << band;
    }
    fs::remove_all(dir);
}

} // namespace
