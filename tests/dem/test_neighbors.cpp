// The cell list + Verlet list against a brute-force O(N^2) reference (STYLE.md: a readable
// reference path beside the fast one): same contacts, same forces.
#include "dem/rng.hpp"
#include "two_body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>

using namespace gs;

namespace {

using PairSet =
    std::set<std::tuple<int, int>>; // (i, j) with j < 0 for wall disks (-1 - 1000 k - side)

// Brute force: every pair and every wall disk, minimum image in x (and y without walls).
PairSet brute_force_contacts(const dem::Simulation& sim) {
    PairSet out;
    const auto& s = sim.particles();
    const auto& b = sim.box();
    const int n = static_cast<int>(s.size());
    for (int i = 0; i < n; ++i)
        for (int k = i + 1; k < n; ++k) {
            double dx = s.x[i] - s.x[k], dy = s.y[i] - s.y[k];
            dx -= b.lx * std::round(dx / b.lx);
            if (b.periodic_y) dy -= b.ly * std::round(dy / b.ly);
            if (dx * dx + dy * dy < 1.0) out.insert({i, k});
        }
    if (!b.periodic_y) {
        const double reach = 0.5 * (1.0 + sim.params().wall.disk_diameter);
        for (int i = 0; i < n; ++i)
            for (int side = 0; side < 2; ++side)
                for (int k = 0; k < sim.wall_disk_count(); ++k) {
                    const auto& w = sim.wall(side);
                    double dx = s.x[i] - (w.offset + k * sim.wall_disk_spacing());
                    dx -= b.lx * std::round(dx / b.lx);
                    const double dy = s.y[i] - w.y_line;
                    if (dx * dx + dy * dy < reach * reach) out.insert({i, side == 1 ? -2 : -1});
                }
    }
    return out;
}

PairSet engine_contacts(const dem::Simulation& sim) {
    PairSet out;
    for (const auto& c : sim.contacts())
        out.insert({c.i, c.j});
    return out;
}

dem::DemParams channel(double nu, std::uint64_t seed) {
    dem::DemParams p;
    p.system.n_particles = 1500;
    p.system.channel_width = 40;
    p.system.area_fraction = nu;
    p.init.theta = 4.0;
    p.seed = seed;
    p.threads = 1;
    return p;
}

} // namespace

TEST(NeighborList, FindsExactlyTheBruteForceContacts) {
    for (double nu : {0.05, 0.3, 0.45}) {
        for (bool walls : {true, false}) {
            auto p = channel(nu, 11);
            p.system.boundary = walls ? dem::BoundaryKind::walls : dem::BoundaryKind::periodic;
            if (nu > 0.4) p.init.max_attempts = 100000;
            dem::Simulation sim(p);
            std::size_t seen = 0;
            for (int k = 0; k < 20; ++k) {
                sim.advance(250); // several rebuilds, particles cross the periodic boundaries
                const auto ref = brute_force_contacts(sim);
                EXPECT_EQ(engine_contacts(sim), ref) << "nu " << nu << " walls " << walls;
                seen += ref.size();
            }
            EXPECT_GT(seen, 0u) << "the test saw no contact at all";
            EXPECT_GT(sim.rebuilds(), 2);
            // The default engine (lazy free flight) left disks free: its wake-up logic was
            // tested, not bypassed.
            EXPECT_LT(sim.integrated_particle_steps(), 20 * 250 * p.system.n_particles);
        }
    }
}

TEST(NeighborList, ForcesMatchTheAllPairsReference) {
    // Random overlapping configuration, random velocities and spins: the forces of the first
    // pass (zero history) against a plain all-pairs evaluation of the same contact law.
    auto p = channel(0.3, 5);
    dem::Simulation sim0(p);
    dem::Particles s = sim0.particles();
    dem::Rng rng(99);
    for (std::size_t i = 0; i < s.size(); ++i) {
        s.x[i] += 0.2 * (rng.uniform() - 0.5);
        s.y[i] += 0.2 * (rng.uniform() - 0.5);
        s.omega[i] = 3.0 * (rng.uniform() - 0.5);
    }
    dem::Simulation sim(p, s);
    const auto& q = sim.particles();
    const int n = static_cast<int>(q.size());
    std::vector<double> ax(n, 0), ay(n, 0), al(n, 0);
    const auto& b = sim.box();
    auto add = [&](int i, int k, double dx, double dy, double vxk, double vyk, double omk,
                   double reach, bool wall) {
        const double r = std::hypot(dx, dy);
        if (r >= reach) return;
        const double nx = dx / r, ny = dy / r, tx = -ny, ty = nx;
        const double dvx = q.vx[i] - vxk, dvy = q.vy[i] - vyk;
        const double vn = dvx * nx + dvy * ny;
        // lever arm: centre to contact point, reach/2 - overlap/2 (docs/dem.md)
        const double arm = 0.5 * reach - 0.5 * (reach - r);
        const double ct = dvx * tx + dvy * ty - arm * (q.omega[i] + (wall ? 0.0 : omk));
        const double w0 = dem::initial_tangential_stretch(reach - r, vn, ct, p.dt);
        const auto o = dem::linear_spring_dashpot(p.contact, reach - r, vn, ct, w0);
        const double fx = o.fn * nx + o.ft * tx, fy = o.fn * ny + o.ft * ty;
        ax[i] += fx;
        ay[i] += fy;
        al[i] += -arm * o.ft / p.system.inertia;
        if (!wall) {
            ax[k] -= fx;
            ay[k] -= fy;
            al[k] += -arm * o.ft / p.system.inertia;
        }
    };
    for (int i = 0; i < n; ++i)
        for (int k = i + 1; k < n; ++k) {
            double dx = q.x[i] - q.x[k];
            dx -= b.lx * std::round(dx / b.lx);
            add(i, k, dx, q.y[i] - q.y[k], q.vx[k], q.vy[k], q.omega[k], 1.0, false);
        }
    for (int i = 0; i < n; ++i)
        for (int side = 0; side < 2; ++side)
            for (int k = 0; k < sim.wall_disk_count(); ++k) {
                const auto& w = sim.wall(side);
                double dx = q.x[i] - (w.offset + k * sim.wall_disk_spacing());
                dx -= b.lx * std::round(dx / b.lx);
                add(i, -1, dx, q.y[i] - w.y_line, w.velocity, 0, 0, 1.0, true);
            }
    int touched = 0;
    for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(q.ax[i], ax[i], 1e-9 * (1 + std::fabs(ax[i])));
        EXPECT_NEAR(q.ay[i], ay[i], 1e-9 * (1 + std::fabs(ay[i])));
        EXPECT_NEAR(q.alpha[i], al[i], 1e-9 * (1 + std::fabs(al[i])));
        touched += ax[i] != 0;
    }
    EXPECT_GT(touched, 100);
}

TEST(NeighborList, SpatialSortingChangesNoPhysics) {
    // The same gas with and without reordering by cell at every rebuild: the summation order
    // changes, so the trajectories agree to round-off before chaos amplifies it (t = 0.05),
    // and the contacts are those of the brute-force search throughout.
    auto p = channel(0.3, 21);
    auto sorted = p;
    sorted.neighbor.sort_min_particles = 0;
    sorted.neighbor.sort_interval = 1;
    sorted.neighbor.skin = 0.02; // many rebuilds (and sorts) within t = 0.05
    p.neighbor.skin = 0.02;
    dem::Simulation a(p), b(sorted);
    for (int k = 0; k < 5; ++k) {
        a.advance(25);
        b.advance(25);
        EXPECT_EQ(engine_contacts(b), brute_force_contacts(b));
    }
    EXPECT_GT(b.rebuilds(), 3);
    const auto& qa = a.particles();
    const auto& qb = b.particles();
    bool permuted = false;
    double worst = 0;
    for (std::size_t slot = 0; slot < qb.size(); ++slot) {
        const auto id = static_cast<std::size_t>(b.ids()[slot]);
        permuted = permuted || id != slot;
        double dx = qa.x[id] - qb.x[slot];
        dx -= a.box().lx * std::round(dx / a.box().lx);
        worst = std::max({worst, std::fabs(dx), std::fabs(qa.y[id] - qb.y[slot]),
                          std::fabs(qa.vx[id] - qb.vx[slot]),
                          std::fabs(qa.omega[id] - qb.omega[slot])});
    }
    EXPECT_TRUE(permuted);
    EXPECT_LT(worst, 1e-9);
    RecordProperty("max_deviation_sorted_vs_unsorted_t0.05", std::to_string(worst));
    // history survives the reordering: a checkpoint of the sorted run restores bit-identically
    auto c = dem::Simulation::from_checkpoint(sorted, b.checkpoint());
    b.advance(200);
    c.advance(200);
    EXPECT_EQ(
        std::memcmp(b.particles().x.data(), c.particles().x.data(), qb.size() * sizeof(double)), 0);
}
