// Reference hashes of DEM trajectories (FNV-1a over x, y, v_x, v_y, omega after a fixed number
// of steps): the check that a refactoring of src/dem changed no bit (docs/dem.md, "Reference
// hashes").  Usage: dem_state_hash [case ...] (default: all cases), one line per case.
#include "dem/simulation.hpp"

#include <omp.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

using namespace gs;

namespace {

std::uint64_t fnv(const dem::Particles& s) {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&](const std::vector<double>& v) {
        for (double d : v) {
            unsigned char b[8];
            std::memcpy(b, &d, 8);
            for (unsigned char c : b) {
                h ^= c;
                h *= 1099511628211ull;
            }
        }
    };
    mix(s.x);
    mix(s.y);
    mix(s.vx);
    mix(s.vy);
    mix(s.omega);
    return h;
}

struct Case {
    std::string name;
    std::function<dem::DemParams()> params;
    std::vector<long> chunks; // advance() calls
};

dem::DemParams paper(bool lazy, int threads, double reanchor) {
    dem::DemParams p;
    p.lazy_free_flight = lazy;
    p.threads = threads;
    p.parallel_min_particles = threads > 1 ? 0 : -1;
    p.neighbor.reanchor_fraction = reanchor;
    return p;
}

dem::DemParams large(dem::DemParams p) { // N = 60000 in a channel of the paper's density
    p.system.n_particles = 60000;
    p.system.channel_width = 360;
    return p;
}

dem::DemParams box(dem::DemParams p) { // the periodic equilibrium box of the tests
    p.system.boundary = dem::BoundaryKind::periodic;
    p.system.n_particles = 2000;
    p.system.area_fraction = 0.2;
    p.contact.tangential = true;
    return p;
}

} // namespace

int main(int argc, char** argv) {
    const std::vector<Case> cases = {
        {"sweep-5000", [] { return paper(false, 1, 1.0 / 64); }, {6000}},
        {"sweep-5000-2threads", [] { return paper(false, 2, 1.0 / 64); }, {6000}},
        {"lazy-5000-plain", [] { return paper(true, 1, 0); }, {6000}},
        {"lazy-5000", [] { return paper(true, 1, 1.0 / 64); }, {6000}},
        {"lazy-5000-2threads", [] { return paper(true, 2, 1.0 / 64); }, {6000}},
        {"lazy-5000-long", [] { return paper(true, 1, 1.0 / 64); }, {20000, 30000}},
        {"lazy-60000", [] { return large(paper(true, 1, 1.0 / 64)); }, {700, 800}},
        {"lazy-60000-2threads", [] { return large(paper(true, 2, 1.0 / 64)); }, {700, 800}},
        {"sweep-60000", [] { return large(paper(false, 1, 1.0 / 64)); }, {1500}},
        {"sweep-periodic-2000", [] { return box(paper(false, 1, 1.0 / 64)); }, {3000}},
        {"lazy-periodic-2000", [] { return box(paper(true, 1, 1.0 / 64)); }, {3000}},
    };
    std::vector<std::string> want(argv + 1, argv + argc);
    for (const auto& c : cases) {
        if (!want.empty() && std::find(want.begin(), want.end(), c.name) == want.end()) continue;
        const auto p = c.params();
        omp_set_num_threads(p.threads);
        dem::Simulation sim(p);
        for (long k : c.chunks)
            sim.advance(k);
        std::printf("%-22s step %-7lld %016llx  E = %.17g\n", c.name.c_str(),
                    static_cast<long long>(sim.step_count()),
                    static_cast<unsigned long long>(fnv(sim.particles())),
                    sim.kinetic_energy().total());
        std::fflush(stdout);
    }
}
