// Conservation laws of the engine: momentum without walls, energy of an elastic gas, and
// the energy bookkeeping of a sheared run with friction.
#include "two_body.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

using namespace gs;

namespace {

dem::DemParams periodic_gas(int n, double nu, double theta, std::uint64_t seed) {
    dem::DemParams p;
    p.system.boundary = dem::BoundaryKind::periodic;
    p.system.n_particles = n;
    p.system.area_fraction = nu;
    p.init.theta = theta;
    p.seed = seed;
    p.threads = 1;
    return p;
}

struct Momentum {
    double px = 0, py = 0, l = 0;
};
Momentum momentum(const dem::Simulation& sim) {
    Momentum m;
    const auto& s = sim.particles();
    for (std::size_t i = 0; i < s.size(); ++i) {
        m.px += s.vx[i];
        m.py += s.vy[i];
    }
    return m;
}

} // namespace

TEST(Conservation, MomentumIsConservedToRoundOffWithoutWalls) {
    for (bool friction : {false, true}) {
        auto p = periodic_gas(600, 0.3, 2.0, 7);
        p.contact.tangential = friction;
        dem::Simulation sim(p);
        // give the gas a net drift so that a conservation error cannot hide behind zero
        for (auto& v : sim.mutable_particles().vx)
            v += 0.3;
        sim.reset_history();
        const auto m0 = momentum(sim);
        sim.advance(5000);
        const auto m1 = momentum(sim);
        EXPECT_NEAR(m1.px, m0.px, 1e-10 * 600) << "friction " << friction;
        EXPECT_NEAR(m1.py, m0.py, 1e-10 * 600) << "friction " << friction;
    }
}

TEST(Conservation, ElasticFrictionlessGasConservesEnergy) {
    // Elastic (eta_n = 0), frictionless gas in a periodic box, 1e5 steps of dt = 4e-4.  The
    // AB2 error of one contact is second order in dt (about 5e-4 of the pair's normal energy
    // per collision at dt = 4e-4, docs/dem.md); the gas is dilute enough (nu = 0.02,
    // theta = 0.02: under one collision per particle over the run) for the drift to stay
    // below 1e-4.  The stored spring energy is part of the total.  That collisions happen is
    // checked too: their number against the Enskog collision rate of hard disks,
    // N n sigma g sqrt(pi T/m) t (T = theta/2 per unit mass), 74.5 here; a run without contacts
    // would conserve energy trivially.
    auto p = periodic_gas(400, 0.02, 0.02, 3);
    p.contact.eta_n = 0;
    p.contact.tangential = false;
    dem::Simulation sim(p);
    const double e0 = sim.kinetic_energy().total() + sim.spring_energy();
    double max_dev = 0;
    // a contact lasts pi / sqrt(2 k_n) = 51 steps: sampled every 20 steps, each is seen; a pair
    // in contact now and not at the previous sample is a new collision
    std::set<std::pair<int, int>> previous;
    long collisions = 0;
    for (int k = 0; k < 5000; ++k) {
        sim.advance(20);
        std::set<std::pair<int, int>> now;
        for (const auto& c : sim.contacts()) {
            const auto key = std::minmax(sim.ids()[c.i], sim.ids()[c.j]);
            now.insert({static_cast<int>(key.first), static_cast<int>(key.second)});
        }
        for (const auto& pr : now)
            collisions += previous.count(pr) == 0;
        previous = std::move(now);
        if (k % 50 == 49) {
            const double e = sim.kinetic_energy().total() + sim.spring_energy();
            max_dev = std::max(max_dev, std::fabs(e - e0) / e0);
        }
    }
    EXPECT_LT(max_dev, 1e-4);
    const double pi = 3.14159265358979323846, nu = 0.02, T = 0.01;
    const double n = 4 * nu / pi, g = (1 - 7 * nu / 16) / ((1 - nu) * (1 - nu));
    const double expected = 400 * n * g * std::sqrt(pi * T) * 1e5 * p.dt;
    EXPECT_NEAR(static_cast<double>(collisions), expected, 4 * std::sqrt(expected))
        << collisions << " collisions, Enskog " << expected;
    RecordProperty("max_relative_energy_deviation", std::to_string(max_dev));
    RecordProperty("collisions", std::to_string(collisions));
}

TEST(Conservation, EnergyBookkeepingClosesAndConvergesAtSecondOrder) {
    // A sheared run with friction: E(t) - E(0) = wall work - dissipation - change of the
    // stored spring energy, up to the integration error, which shrinks with dt^2.
    auto run = [](double dt, std::uint64_t seed) {
        dem::DemParams p;
        p.system.n_particles = 600;
        p.system.channel_width = 30;
        p.system.area_fraction = 0.25;
        p.init.theta = 1.0;
        p.dt = dt;
        p.seed = seed;
        p.threads = 1;
        dem::Simulation sim(p);
        const double e0 = sim.kinetic_energy().total() + sim.spring_energy();
        sim.advance(static_cast<std::int64_t>(std::llround(0.4 / dt)));
        const auto en = sim.energetics();
        const double turned =
            std::fabs(en.wall_work[0]) + std::fabs(en.wall_work[1]) + en.dissipated();
        const double residual = sim.kinetic_energy().total() + sim.spring_energy() - e0 -
                                (en.wall_work[0] + en.wall_work[1]) + en.dissipated();
        return std::pair{residual, turned};
    };
    double sum_coarse = 0, sum_fine = 0;
    for (std::uint64_t seed : {1, 2, 3}) {
        auto [r1, t1] = run(4e-4, seed);
        auto [r2, t2] = run(2e-4, seed);
        EXPECT_LT(std::fabs(r1), 1e-3 * t1) << "seed " << seed;
        EXPECT_GT(t1, 10.0); // the run really turns energy over
        sum_coarse += std::fabs(r1);
        sum_fine += std::fabs(r2);
    }
    // second order: about fourfold; chaos and the random phase of contact onsets make it
    // noisy, so ask for at least 2.5x
    EXPECT_GT(sum_coarse / sum_fine, 2.5);
    RecordProperty("mismatch_ratio_dt_over_half_dt", std::to_string(sum_coarse / sum_fine));
}
