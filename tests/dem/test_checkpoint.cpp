// Checkpoints: interrupt, restore, continue bit-identically; damaged checkpoints refused;
// runs are deterministic for a given seed and thread count.
#include "dem/simulation.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>

using namespace gs;

namespace {

dem::DemParams small_channel(int threads) {
    dem::DemParams p;
    p.system.n_particles = 800;
    p.system.channel_width = 40;
    p.system.area_fraction = 0.2;
    p.threads = threads;
    p.parallel_min_particles = 0; // really use the threads, however small the test system
    return p;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

bool same_state(const dem::Simulation& a, const dem::Simulation& b) {
    const auto &p = a.particles(), &q = b.particles();
    return same_bits(p.x, q.x) && same_bits(p.y, q.y) && same_bits(p.vx, q.vx) &&
           same_bits(p.vy, q.vy) && same_bits(p.omega, q.omega) &&
           a.energetics().dissipated() == b.energetics().dissipated() &&
           a.wall(1).velocity == b.wall(1).velocity && a.step_count() == b.step_count();
}

} // namespace

TEST(Checkpoint, RestoredRunContinuesBitIdenticallyForOneAndTwoThreads) {
    for (int threads : {1, 2}) {
        const auto p = small_channel(threads);
        dem::Simulation a(p);
        a.advance(1500);
        // interrupt in the middle of a contact
        int guard = 0;
        while (a.contacts().empty() && guard++ < 10000)
            a.advance(1);
        ASSERT_FALSE(a.contacts().empty());
        const auto bytes = a.checkpoint();
        auto b = dem::Simulation::from_checkpoint(p, bytes);
        EXPECT_TRUE(same_state(a, b));
        a.advance(2000);
        b.advance(2000);
        EXPECT_TRUE(same_state(a, b)) << "threads " << threads;
    }
}

TEST(Checkpoint, DamagedCheckpointsAreRefused) {
    const auto p = small_channel(1);
    dem::Simulation a(p);
    a.advance(100);
    const auto bytes = a.checkpoint();
    auto truncated = bytes;
    truncated.resize(bytes.size() / 2);
    EXPECT_THROW(dem::Simulation::from_checkpoint(p, truncated), std::invalid_argument);
    auto flipped = bytes;
    flipped[bytes.size() - 100] ^= 0x10;
    EXPECT_THROW(dem::Simulation::from_checkpoint(p, flipped), std::invalid_argument);
    auto magic = bytes;
    magic[0] = 'X';
    EXPECT_THROW(dem::Simulation::from_checkpoint(p, magic), std::invalid_argument);
    auto other = p;
    other.system.n_particles = 801;
    EXPECT_THROW(dem::Simulation::from_checkpoint(other, bytes), std::invalid_argument);
    EXPECT_THROW(dem::Simulation::from_checkpoint(p, {}), std::invalid_argument);
}

TEST(Determinism, SameSeedSameThreadsSameBitsAndThreadCountDoesNotMatter) {
    dem::Simulation a(small_channel(1)), b(small_channel(1)), c(small_channel(2));
    a.advance(1500);
    b.advance(1500);
    c.advance(1500);
    EXPECT_TRUE(same_state(a, b));
    // The contact forces are summed serially in pair order, so even the thread count does
    // not change the result.
    EXPECT_TRUE(same_state(a, c));
    auto other = small_channel(1);
    other.seed = 2;
    dem::Simulation d(other);
    d.advance(10);
    EXPECT_FALSE(same_state(a, d));
}

TEST(Health, BlowUpIsDetectedAndNamed) {
    auto p = small_channel(1);
    dem::Simulation a(p);
    a.advance(10);
    EXPECT_EQ(a.health_problem(0.1), "");
    a.mutable_particles().vx[17] = std::nan("");
    const auto msg = a.health_problem(0.1);
    EXPECT_NE(msg.find("particle 17"), std::string::npos) << msg;
    // Soft contacts and a violent impact: the overlap limit trips.
    auto soft = small_channel(1);
    soft.contact.k_n = 50;
    soft.contact.k_t = 12;
    soft.contact.eta_n = 0.5;
    soft.contact.eta_t = 0.25;
    soft.dt = 1e-3;
    soft.init.theta = 20;
    dem::Simulation b(soft);
    std::string problem;
    for (int k = 0; k < 40 && problem.empty(); ++k) {
        b.advance(50);
        problem = b.health_problem(0.1);
    }
    EXPECT_NE(problem.find("overlaps"), std::string::npos) << problem;
    EXPECT_NE(problem.find("particle"), std::string::npos) << problem;
}
