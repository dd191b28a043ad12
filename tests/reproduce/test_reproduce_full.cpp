// The full default pipeline (label validate, about 15 minutes on 2 cores): every figure and
// table row, the paper's profile times, and the wall time the README states.
#include "report_checks.hpp"

#include <unistd.h>

using namespace reproduce_test;

namespace {

TEST(ReproduceFull, DefaultPipelineWritesACompleteReportInUnderTwentyMinutes) {
    const fs::path dir =
        fs::temp_directory_path() / ("granshear_reproduce_full_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const auto r = run(std::string(GRANSHEAR_BINARY) + " reproduce -q --out " + dir.string());
    ASSERT_EQ(r.code, 0) << r.output;
    check_report(dir);
    const json m = json::parse(slurp(dir / "manifest.json"));
    EXPECT_EQ(m["mode"], "full");
    EXPECT_LT(m["total_wall_seconds"].get<double>(), 20 * 60.0);
    for (const char* t : {"t=20.csv", "t=60.csv", "t=380.csv", "t=3000.csv"})
        EXPECT_TRUE(fs::exists(dir / "stages" / "dem_rot" / "profiles" / t)) << t;
    fs::remove_all(dir);
}

} // namespace
