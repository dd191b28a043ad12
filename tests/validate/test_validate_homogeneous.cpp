// Validate tier (label validate): the homogeneous states of the DEM (docs/homogeneous.md).
//  * Haff's law: the periodic box of configs/hcs.toml (N = 2000, nu = 0.1, frictionless,
//    e_bar = 0.8854, theta0 = 2), t0 fitted on t in [5, t0_JR] (theta^(-1/2) linear in t) and
//    the decay per collision d ln T / dc, four seeds;
//  * the uniform shear flow of configs/usf.toml (N = 400, shear rate 1) at nu = 0.1 and 0.2
//    frictionless: theta and P_xy (from the work of the sliding boundary) over t in [20, 60];
//  * Lees-Edwards, lazy against sweep: the mean theta of four seeds of each engine agree.
// Each against (1) the reference of four other seeds in data/validate/homogeneous.json (mean
// +- error, the two-sample t test at 0.1 % of reference_file.hpp): a change that moves the
// physics shows up here; and (2) the kinetic theory (kinetic/homogeneous_states.hpp), within the
// departures docs/homogeneous.md measures and explains (a few percent), with the printed
// dissipation excluded.
// GRANSHEAR_WRITE_REFERENCE=1 writes the reference (seeds 1-4) instead of checking (seeds 5-8).
#include "dem/simulation.hpp"
#include "kinetic/homogeneous_states.hpp"
#include "reference_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

using namespace gs;

namespace {

const std::string kReference =
    std::string(GRANSHEAR_SOURCE_DIR) + "/data/validate/homogeneous.json";

dem::DemParams box(dem::BoundaryKind kind, int n, double nu, std::uint64_t seed, bool lazy) {
    dem::DemParams p; // the paper's contact law
    p.system.boundary = kind;
    p.system.n_particles = n;
    p.system.area_fraction = nu;
    p.contact.tangential = false;
    p.init.theta = 2.0;
    p.seed = seed;
    p.threads = 1;
    p.lazy_free_flight = lazy;
    return p;
}

double theta_of(const dem::Simulation& sim) {
    return 2.0 * sim.kinetic_energy().translational / static_cast<double>(sim.particles().size());
}

struct Cooling {
    double t0, decay;
};
Cooling cooling(std::uint64_t seed, double t0_theory) {
    auto p = box(dem::BoundaryKind::periodic, 2000, 0.1, seed, true);
    dem::Simulation sim(p);
    std::vector<double> t, inv_sqrt, c, log_t;
    const auto every = static_cast<std::int64_t>(std::llround(0.5 / p.dt));
    while (sim.time() < t0_theory) {
        sim.advance(every);
        if (sim.time() < 5.0) continue;
        const double th = theta_of(sim);
        t.push_back(sim.time());
        inv_sqrt.push_back(1.0 / std::sqrt(th));
        c.push_back(2.0 * static_cast<double>(sim.collisions()) / 2000.0);
        log_t.push_back(std::log(th));
    }
    auto slope_intercept = [](const std::vector<double>& x, const std::vector<double>& y) {
        double mx = 0, my = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
            mx += x[i] / x.size(), my += y[i] / y.size();
        double sxx = 0, sxy = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
            sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
        const double b = sxy / sxx;
        return std::pair{b, my - b * mx};
    };
    const auto [b, a] = slope_intercept(t, inv_sqrt); // theta^(-1/2) = (1 + t/t0) / theta0^(1/2)
    const auto [d, unused] = slope_intercept(c, log_t);
    (void)unused;
    return {a / b, d};
}

struct Shear {
    double theta, p_xy; // p_xy in simulation units (force per length)
};
Shear shear(double nu, std::uint64_t seed, bool lazy) {
    auto p = box(dem::BoundaryKind::lees_edwards, 400, nu, seed, lazy);
    p.system.shear_rate = 1.0;
    dem::Simulation sim(p);
    sim.advance(static_cast<std::int64_t>(std::llround(20.0 / p.dt)));
    const double w0 = sim.boundary_work(), t0 = sim.time();
    double theta = 0;
    int samples = 0;
    const auto every = static_cast<std::int64_t>(std::llround(0.1 / p.dt));
    while (sim.time() < 60.0 - 1e-9) {
        sim.advance(every);
        theta += theta_of(sim);
        ++samples;
    }
    const double area = sim.box().lx * sim.box().ly;
    return {theta / samples, -(sim.boundary_work() - w0) / ((sim.time() - t0) * area)};
}

const double kPi = 3.14159265358979323846;
double to_paper_stress(double p) {
    return p * kPi / 4.0; // P* = P / (rho_p U^2/4) = (pi/4) P_sim
}

} // namespace

TEST(ValidateHomogeneous, HaffLawUniformShearAndLeesEdwardsEnginesAgainstReferenceAndTheory) {
    const bool write = std::getenv("GRANSHEAR_WRITE_REFERENCE") != nullptr;
    const int first = write ? 1 : 5;
    nlohmann::json out, ref;
    if (!write) ref = test::read_json_file(kReference);
    const double e = 0.8853566524033247; // the contact law's e_bar (checked below)
    const kinetic::Closures jr{};
    kinetic::Closures printed;
    printed.chi.model = kinetic::DissipationModel::printed;
    {
        dem::DemParams p;
        ASSERT_NEAR(dem::restitution_normal(p.contact, 2.0), e, 1e-12);
    }
    auto compare = [&](const std::string& key, const std::vector<double>& v) {
        const auto s = test::sample_stats(v);
        out[key] = v;
        if (write) return s;
        const auto r = test::sample_stats(ref.at(key).get<std::vector<double>>());
        const double tol = test::difference_tolerance(s, r);
        EXPECT_LT(std::fabs(s.mean - r.mean), tol)
            << key << ": " << s.mean << " +- " << s.se() << " against the reference " << r.mean
            << " +- " << r.se();
        std::printf("%s: %.5f +- %.5f (reference %.5f +- %.5f, band %.5f)\n", key.c_str(), s.mean,
                    s.se(), r.mean, r.se(), tol);
        return s;
    };
    // Haff's law
    const double t0_jr = kinetic::haff_time(0.1, e, 2.0, jr);
    const double t0_pr = kinetic::haff_time(0.1, e, 2.0, printed);
    std::vector<double> t0s, decays;
    for (int s = first; s < first + 4; ++s) {
        const auto m = cooling(static_cast<std::uint64_t>(s), t0_jr);
        t0s.push_back(m.t0);
        decays.push_back(m.decay);
    }
    const auto t0 = compare("haff_t0", t0s);
    const auto decay = compare("decay_per_collision", decays);
    if (!write) {
        // docs/homogeneous.md: soft disks cool 3 % slower than the hard-disk Enskog rate; the
        // printed dissipation would give twice the Haff time.
        EXPECT_NEAR(t0.mean / t0_jr, 1.0, 0.06);
        EXPECT_GT(std::fabs(t0.mean / t0_pr - 1.0), 0.4);
        EXPECT_NEAR(decay.mean / (-(1 - e * e) / 2), 1.0, 0.05);
    }
    // Uniform shear flow, and lazy against sweep under Lees-Edwards
    for (double nu : {0.1, 0.2}) {
        std::vector<double> th, pxy, th_sweep;
        for (int s = first; s < first + 4; ++s) {
            const auto m = shear(nu, static_cast<std::uint64_t>(s), true);
            th.push_back(m.theta);
            pxy.push_back(to_paper_stress(m.p_xy));
            if (nu == 0.1)
                th_sweep.push_back(shear(nu, static_cast<std::uint64_t>(s), false).theta);
        }
        const std::string k = nu == 0.1 ? "usf_0.1" : "usf_0.2";
        const auto theta = compare(k + "_theta", th);
        const auto p_xy = compare(k + "_P_xy", pxy);
        if (write) continue;
        const auto st = kinetic::uniform_shear_state(nu, e, jr);
        const auto sp = kinetic::uniform_shear_state(nu, e, printed);
        EXPECT_NEAR(theta.mean / st.theta, 1.0, 0.08) << nu; // softness +4 % at nu = 0.1
        EXPECT_NEAR(p_xy.mean / st.p_xy, 1.0, 0.08) << nu;
        EXPECT_GT(std::fabs(theta.mean / sp.theta - 1.0), 0.4) << nu;
        if (nu == 0.1) {
            // the two engines: the same statistics (different realisations: the lazy engine
            // sums some forces in another order, and chaos does the rest)
            const auto sw = test::sample_stats(th_sweep);
            EXPECT_LT(std::fabs(theta.mean - sw.mean), test::difference_tolerance(theta, sw))
                << "lazy " << theta.mean << " sweep " << sw.mean;
            std::printf("Lees-Edwards, nu = 0.1: theta lazy %.4f +- %.4f, sweep %.4f +- %.4f\n",
                        theta.mean, theta.se(), sw.mean, sw.se());
        }
    }
    if (write) {
        char when[64];
        const std::time_t now = std::time(nullptr);
        std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%S%z", std::gmtime(&now));
        out["about"] =
            "Reference of ValidateHomogeneous (tests/validate/test_validate_homogeneous.cpp): "
            "Haff fits of the periodic box (N = 2000, nu = 0.1, frictionless) and the "
            "uniform shear flow (N = 400, shear rate 1, nu = 0.1, 0.2, frictionless), "
            "seeds 1-4, the lazy engine. Regenerate: GRANSHEAR_WRITE_REFERENCE=1 "
            "build/release/tests/validate/test_validate_homogeneous (writes this file).";
        out["generated"] = when;
        std::ofstream(kReference) << out.dump(1) << "\n";
        std::printf("wrote %s\n", kReference.c_str());
    }
}
