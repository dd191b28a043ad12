// Validate tier (label validate): the equation of state of the elastic, frictionless gas
// (tests/fields/equilibrium_gas.hpp) at nu = 0.05, 0.121, 0.3, four seeds each, against
//  (1) the reference of four other seeds stored in data/validate/equation_of_state.json
//      (mean +- error, two-sample t test at 0.1 %): a change of the contact law, the
//      integrator or the stress measurement that moves the pressure shows up here;
//  (2) the kinetic theory, p = (1/2) nu [1 + 2 nu g] theta with the paper's g: the collisional
//      part within the soft-contact shift (at most 3.5 sqrt(theta/k_n), docs/fields.md) plus
//      the statistical error.
// GRANSHEAR_WRITE_REFERENCE=1 writes the reference (seeds 1-4) instead of checking (seeds 5-8).
#include "fields/equilibrium_gas.hpp"
#include "reference_file.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>

using namespace gs;

namespace {
const std::string kReference =
    std::string(GRANSHEAR_SOURCE_DIR) + "/data/validate/equation_of_state.json";
struct Point {
    double nu, t_measure;
};
const Point kPoints[] = {{0.05, 40.0}, {0.121, 25.0}, {0.3, 15.0}};
constexpr double kTheta = 1.0, kStiffness = 1.2e4;

struct Measured {
    std::vector<double> ratio, collisional;
};
Measured measure(double nu, double t_measure, int first_seed) {
    Measured m;
    for (int s = first_seed; s < first_seed + 4; ++s) {
        const auto r = test::measure_equilibrium_pressure(2000, nu, kTheta, kStiffness, 4.0,
                                                          t_measure, 10, 100 + s);
        m.ratio.push_back(r.ratio());
        m.collisional.push_back(r.collisional_ratio());
    }
    return m;
}
} // namespace

TEST(ValidateEquationOfState, PressureOfTheElasticGasAgainstReferenceAndTheory) {
    const bool write = std::getenv("GRANSHEAR_WRITE_REFERENCE") != nullptr;
    nlohmann::json out, ref;
    if (!write) ref = test::read_json_file(kReference);
    for (const auto& pt : kPoints) {
        const std::string key = fmt::format("{:g}", pt.nu);
        const auto m = measure(pt.nu, pt.t_measure, write ? 1 : 5);
        const auto ratio = test::sample_stats(m.ratio), coll = test::sample_stats(m.collisional);
        std::printf(
            "nu = %s: P/(p theta) = %.4f +- %.4f, collisional part / theory = %.4f +- %.4f\n",
            key.c_str(), ratio.mean, ratio.se(), coll.mean, coll.se());
        if (write) {
            out["points"][key] = {{"ratio", m.ratio},
                                  {"collisional_ratio", m.collisional},
                                  {"t_measure", pt.t_measure}};
            continue;
        }
        for (const char* q : {"ratio", "collisional_ratio"}) {
            const auto r = test::sample_stats(ref["points"][key][q].get<std::vector<double>>());
            const auto& t = std::string(q) == "ratio" ? ratio : coll;
            const double tol = test::difference_tolerance(t, r);
            EXPECT_LE(std::abs(t.mean - r.mean), tol)
                << "nu " << key << " " << q << ": " << t.mean << " vs reference " << r.mean;
        }
        const double soft = 3.5 * std::sqrt(kTheta / kStiffness);
        EXPECT_LE(std::abs(coll.mean - 1.0), soft + test::t_quantile_9995(3) * coll.se())
            << "nu " << key;
    }
    if (write) {
        out["about"] =
            "Reference of ValidateEquationOfState (tests/validate/test_validate_eos.cpp): the "
            "elastic frictionless gas, 2000 disks, theta = 1, k_n = 1.2e4, seeds 101-104. "
            "Regenerate: GRANSHEAR_WRITE_REFERENCE=1 build/release/tests/validate/"
            "test_validate_eos (writes this file).";
        out["theta"] = kTheta;
        out["k_n"] = kStiffness;
        out["seeds"] = {101, 102, 103, 104};
        std::time_t now = std::time(nullptr);
        char buf[64];
        std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S%z", std::localtime(&now));
        out["generated"] = buf;
        if (const char* c = std::getenv("GRANSHEAR_REFERENCE_COMMIT")) out["git_commit"] = c;
        if (const char* c = std::getenv("GRANSHEAR_REFERENCE_MACHINE")) out["machine"] = c;
        std::ofstream(kReference) << out.dump(1) << "\n";
        std::printf("reference written: %s\n", kReference.c_str());
    }
}
