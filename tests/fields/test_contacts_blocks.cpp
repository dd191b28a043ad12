// Contact statistics of synthetic contact lists, block averages of series with known
// statistics, and the engine's contact records: their forces add up to the particles'
// accelerations (the sign convention the stresses rely on) and their wall forces to the
// walls' force.
#include "fields/block_average.hpp"
#include "fields/contact_statistics.hpp"

#include "dem/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace gs;

TEST(ContactStatistics, CountsParticlesInContactAndMultiBodyContacts) {
    // 10 particles: chain 0-1-2 (two contacts, both multi-body), isolated pair 3-4 (binary),
    // 5 alone on the bottom wall (binary), 6 touching two top wall disks (both multi-body),
    // 7 touching 8 and the bottom wall (both multi-body); 9 free.
    std::vector<dem::ContactRecord> c = {{0, 1, 1, 0, 1, 0, 1, 0},    {1, 2, 1, 0, 1, 0, 1, 0},
                                         {3, 4, 1, 0, 1, 0, 1, 0},    {5, -1, 1, 0, 0, 1, 0, 1},
                                         {6, -2, 1, 0, 0, -1, 0, -1}, {6, -2, 1, 0, 0, -1, 0, -1},
                                         {7, 8, 1, 0, 1, 0, 1, 0},    {7, -1, 1, 0, 0, 1, 0, 1}};
    const auto s = fields::contact_statistics(10, c);
    EXPECT_EQ(s.contacts, 8);
    EXPECT_EQ(s.wall_contacts, 4);
    EXPECT_EQ(s.in_contact, 9);        // all but 9
    EXPECT_EQ(s.in_contact_mobile, 7); // 0,1,2,3,4,7,8
    EXPECT_EQ(s.multibody_contacts, 6);
    EXPECT_DOUBLE_EQ(s.contact_fraction(), 0.9);
    EXPECT_DOUBLE_EQ(s.contact_fraction_mobile(), 0.7);
    EXPECT_DOUBLE_EQ(s.multibody_fraction(), 6.0 / 8.0);
    EXPECT_DOUBLE_EQ(s.coordination(), (2.0 * 4 + 4) / 10);
    const auto none = fields::contact_statistics(5, {});
    EXPECT_EQ(none.contact_fraction(), 0.0);
    EXPECT_EQ(none.multibody_fraction(), 0.0);
}

TEST(BlockAverage, StandardErrorOfACorrelatedSeriesMatchesTheory) {
    // AR(1) x_k = phi x_{k-1} + noise: the variance of the mean of n samples is
    // s^2 (1 + phi)/(1 - phi) / n with s^2 = var(x).  Independent repeats check the estimate.
    const double phi = 0.9, s2 = 1.0;
    const int n = 20000, repeats = 40;
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g(0.0, std::sqrt(s2 * (1 - phi * phi)));
    double se2 = 0, naive2 = 0;
    for (int r = 0; r < repeats; ++r) {
        std::vector<double> x(n);
        double v = g(rng) / std::sqrt(1 - phi * phi);
        for (auto& xi : x) {
            v = phi * v + g(rng);
            xi = 2.0 + v;
        }
        const auto e = fields::block_average(x, 20);
        EXPECT_EQ(e.blocks, 20);
        se2 += e.standard_error * e.standard_error / repeats;
        naive2 += fields::blocking_standard_errors(x).front() *
                  fields::blocking_standard_errors(x).front() / repeats;
        const auto levels = fields::blocking_standard_errors(x);
        EXPECT_GT(levels[6], 2.5 * levels[0]); // blocks of 64 >> correlation time 10
    }
    const double exact = std::sqrt(s2 * (1 + phi) / (1 - phi) / n);
    EXPECT_NEAR(std::sqrt(se2), exact, 0.1 * exact);
    EXPECT_NEAR(std::sqrt(naive2), exact / std::sqrt((1 + phi) / (1 - phi)), 0.05 * exact);
}

TEST(BlockAverage, ConstantSeriesRatiosAndProfiles) {
    const std::vector<double> x(101, 3.0);
    const auto e = fields::block_average(x, 10);
    EXPECT_DOUBLE_EQ(e.mean, 3.0);
    EXPECT_DOUBLE_EQ(e.standard_error, 0.0);
    EXPECT_TRUE(std::isnan(fields::block_average({1.0}, 10).standard_error));
    const std::vector<double> num = {1, 2, 3, 4}, den = {2, 2, 2, 2};
    const auto r = fields::block_ratio(num, den, 2);
    EXPECT_DOUBLE_EQ(r.mean, 10.0 / 8.0);
    EXPECT_NEAR(r.standard_error, 0.5, 1e-15); // block ratios 0.75, 1.75
    const auto se = fields::standard_error_over_blocks({{1, 5}, {3, 5}});
    EXPECT_NEAR(se[0], 1.0, 1e-15);
    EXPECT_NEAR(se[1], 0.0, 1e-15);
    EXPECT_THROW(fields::block_average(x, 0), std::invalid_argument);
}

TEST(ContactRecords, ForcesAddUpToTheAccelerationsAndTheWallForces) {
    // A dense sheared channel with friction: every particle's acceleration is the sum of the
    // forces of its contact records (F = fn n + ft t on i, the opposite on j), and the wall
    // contacts' forces are minus the force of the gas on each wall.
    dem::DemParams p;
    p.system.n_particles = 400;
    p.system.channel_width = 20;
    p.system.area_fraction = 0.3;
    p.init.theta = 1.0;
    p.threads = 1;
    p.seed = 9;
    dem::Simulation sim(p);
    auto has_wall_contact = [](const std::vector<dem::ContactRecord>& cs) {
        for (const auto& c : cs)
            if (c.j < 0) return true;
        return false;
    };
    std::vector<dem::ContactRecord> contacts;
    for (int chunk = 0; chunk < 50; ++chunk) { // until a wall contact is present
        sim.advance(500);
        contacts = sim.contacts();
        if (contacts.size() >= 5 && has_wall_contact(contacts)) break;
    }
    const auto& s = sim.particles();
    ASSERT_GE(contacts.size(), 5u);
    std::vector<double> fx(s.size(), 0.0), fy(s.size(), 0.0);
    double wall_fx[2] = {0, 0}, wall_fy[2] = {0, 0};
    int wall_contacts = 0;
    for (const auto& c : contacts) {
        const double ex = c.fn * c.nx - c.ft * c.ny, ey = c.fn * c.ny + c.ft * c.nx;
        fx[c.i] += ex;
        fy[c.i] += ey;
        if (c.j >= 0) {
            fx[c.j] -= ex;
            fy[c.j] -= ey;
            // the branch is the minimum-image separation x_i - x_j
            EXPECT_NEAR(c.branch_y, s.y[c.i] - s.y[c.j], 1e-12);
            EXPECT_NEAR(c.branch_x, sim.min_image_x(s.x[c.i] - s.x[c.j]), 1e-12);
        } else {
            ++wall_contacts;
            const int side = c.j == -1 ? 0 : 1;
            wall_fx[side] -= ex;
            wall_fy[side] -= ey;
            EXPECT_NEAR(s.y[c.i] - c.branch_y, sim.wall(side).y_line, 1e-2);
        }
    }
    ASSERT_GT(wall_contacts, 0);
    double worst = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
        worst = std::max({worst, std::fabs(fx[i] - s.ax[i]), std::fabs(fy[i] - s.ay[i])});
    EXPECT_LT(worst, 1e-9);
    for (int side = 0; side < 2; ++side) {
        EXPECT_NEAR(wall_fx[side], sim.wall(side).force_x, 1e-9);
        EXPECT_NEAR(wall_fy[side], sim.wall(side).force_y, 1e-9);
    }
}
