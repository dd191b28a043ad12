// Lees-Edwards boxes (dem/boundary.hpp, docs/dem.md "Boundaries"): the uniform shear flow in
// both engines.  Checked against things the engines do not compute themselves: a brute-force
// search over all pairs with the offset shear_rate L_y t (mod L_x) written here, the
// conservation of the momentum about the shear profile, the energy budget with the work of
// the sliding boundary, the sweep engine, and a restart from a checkpoint.
#include "dem/simulation.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <tuple>

using namespace gs;

namespace {

// A small uniformly sheared gas of the paper's contact law (N = 600, nu = 0.2, shear rate 1:
// the offset grows by L_y = 48.5 per unit time and wraps past L_x = 48.5 every 2500 steps).
dem::DemParams sheared_box(bool lazy, std::uint64_t seed = 3, double nu = 0.2) {
    dem::DemParams p;
    p.system.boundary = dem::BoundaryKind::lees_edwards;
    p.system.n_particles = 600;
    p.system.area_fraction = nu;
    p.system.shear_rate = 1.0;
    p.init.theta = 2.0;
    p.lazy_free_flight = lazy;
    p.seed = seed;
    p.threads = 1;
    return p;
}

// The offset the images should have: shear_rate L_y t, modulo L_x (independent of the
// engine's own bookkeeping).
double expected_offset(const dem::Simulation& sim) {
    const double l = sim.shear_rate() * sim.box().ly * sim.time();
    return std::fmod(l, sim.box().lx);
}

// Separation x_i - x_k through the images of k with the given offset, written out.
std::tuple<double, double, int> separation(const dem::Simulation& sim, double offset, double dx,
                                           double dy) {
    const double lx = sim.box().lx, ly = sim.box().ly;
    const int b = static_cast<int>(std::lround(dy / ly));
    dy -= b * ly;
    dx -= b * offset;
    dx -= lx * std::round(dx / lx);
    return {dx, dy, b};
}

struct ListingCounts {
    std::int64_t touching = 0, across = 0, reanchors = 0, rebuilds = 0;
    double offset_error = 0;
    bool offset_wrapped = false;
};

// Every `every` steps for `checks` times: every pair in contact (brute force over all pairs
// and their images with the offset above) is in the neighbour list and evaluated as touching
// by the engine, and every pair the engine has touching is in contact.
ListingCounts check_listing(const dem::DemParams& p, int checks, int every) {
    dem::Simulation sim(p);
    const double d = p.system.diameter;
    ListingCounts c;
    double last_offset = 0;
    for (int check = 0; check < checks; ++check) {
        sim.advance(every);
        const double offset = expected_offset(sim);
        double off = sim.image_offset() - offset; // (modulo L_x: 0 and L_x are the same)
        off -= sim.box().lx * std::round(off / sim.box().lx);
        c.offset_error = std::max(c.offset_error, std::fabs(off));
        if (offset < last_offset) c.offset_wrapped = true;
        last_offset = offset;
        const auto& s = sim.particles();
        const auto& nl = sim.neighbor_list();
        const std::size_t n = s.size(), rows = nl.row_pairs();
        auto slot = [&](std::int32_t i, std::int32_t k) -> std::int64_t {
            for (std::int32_t q = nl.start[i]; q < nl.start[i + 1]; ++q)
                if (nl.j[q] == k) return q;
            for (std::size_t e = 0; e < nl.extra_i.size(); ++e)
                if (nl.extra_i[e] == i && nl.j[rows + e] == k) return rows + e;
            return -1;
        };
        std::set<std::pair<std::int32_t, std::int32_t>> brute;
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t k = i + 1; k < n; ++k) {
                const auto [dx, dy, b] = separation(sim, offset, s.x[i] - s.x[k], s.y[i] - s.y[k]);
                if (dx * dx + dy * dy >= d * d) continue;
                const auto ii = static_cast<std::int32_t>(i), kk = static_cast<std::int32_t>(k);
                brute.insert({ii, kk});
                ++c.touching;
                c.across += b != 0;
                const std::int64_t q = slot(ii, kk);
                EXPECT_GE(q, 0) << "touching pair " << i << ", " << k << " (image " << b
                                << ") not listed at step " << sim.step_count();
                if (q >= 0) {
                    EXPECT_TRUE(nl.touching[static_cast<std::size_t>(q)])
                        << "touching pair " << i << ", " << k << " (image " << b
                        << ") not evaluated at step " << sim.step_count();
                }
                if (::testing::Test::HasFailure()) return c;
            }
        for (const auto& ct : sim.contacts())
            EXPECT_TRUE(brute.count({ct.i, ct.j}))
                << "pair " << ct.i << ", " << ct.j << " evaluated as touching but apart at step "
                << sim.step_count();
        if (::testing::Test::HasFailure()) return c;
    }
    c.reanchors = sim.reanchors();
    c.rebuilds = sim.rebuilds();
    return c;
}

// Positions, velocities and spins in the box (the engines replace a disk by its image at
// different steps), deviation of a from b.
double max_deviation(const dem::Simulation& a, const dem::Simulation& b) {
    const auto sa = a.state_in_box(), sb = b.state_in_box();
    double m = 0;
    const double lx = a.box().lx;
    for (std::size_t i = 0; i < sa.size(); ++i) {
        double dx = sa.x[i] - sb.x[i];
        dx -= lx * std::round(dx / lx);
        for (double v : {dx, sa.y[i] - sb.y[i], sa.vx[i] - sb.vx[i], sa.vy[i] - sb.vy[i],
                         sa.omega[i] - sb.omega[i]})
            m = std::max(m, std::fabs(v));
    }
    return m;
}

std::uint64_t state_hash(const dem::Simulation& sim) {
    const auto& s = sim.particles();
    std::uint64_t h = 1469598103934665603ull;
    for (const auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.omega})
        for (double d : *v) {
            std::uint64_t u;
            std::memcpy(&u, &d, 8);
            h = (h ^ u) * 1099511628211ull;
        }
    return h;
}

} // namespace

TEST(LeesEdwards, EveryPairInContactAcrossTheSlidingBoundaryIsListedSweep) {
    const auto c = check_listing(sheared_box(false), 1500, 2);
    EXPECT_TRUE(c.offset_wrapped);
    EXPECT_LT(c.offset_error, 1e-9);
    EXPECT_GT(c.across, 20); // contacts through the sliding images were checked
    EXPECT_GT(c.touching, 1000);
}

TEST(LeesEdwards, EveryPairInContactAcrossTheSlidingBoundaryIsListedLazyReanchoring) {
    // Re-anchoring with a large budget: most would-be rebuilds are re-anchors of single
    // disks, whose sheared build positions must still find their partners across the seam.
    auto p = sheared_box(true, 5);
    p.neighbor.reanchor_fraction = 0.5;
    const auto c = check_listing(p, 1500, 2);
    EXPECT_TRUE(c.offset_wrapped);
    EXPECT_LT(c.offset_error, 1e-9);
    EXPECT_GT(c.across, 20);
    EXPECT_GT(c.reanchors, 100);
    std::printf("Lees-Edwards listing (lazy): %lld touching pair-steps, %lld across the "
                "boundary, %lld re-anchors, %lld rebuilds\n",
                static_cast<long long>(c.touching), static_cast<long long>(c.across),
                static_cast<long long>(c.reanchors), static_cast<long long>(c.rebuilds));
}

TEST(LeesEdwards, MomentumAboutTheShearProfileIsConserved) {
    for (bool lazy : {false, true}) {
        dem::Simulation sim(sheared_box(lazy));
        auto momentum = [&] {
            const auto s = sim.state_in_box();
            double px = 0, py = 0, scale = 0;
            for (std::size_t i = 0; i < s.size(); ++i) {
                const double cx = s.vx[i] - sim.shear_rate() * s.y[i];
                px += cx;
                py += s.vy[i];
                scale += std::fabs(cx) + std::fabs(s.vy[i]);
            }
            return std::tuple{px, py, scale};
        };
        const auto [px0, py0, s0] = momentum();
        EXPECT_LT(std::fabs(px0) + std::fabs(py0), 1e-10 * s0);
        sim.advance(5000);
        const auto [px, py, s] = momentum();
        EXPECT_LT(std::fabs(px - px0), 1e-10 * s) << "lazy " << lazy;
        EXPECT_LT(std::fabs(py - py0), 1e-10 * s) << "lazy " << lazy;
        EXPECT_GT(sim.collisions(), 500);
    }
}

TEST(LeesEdwards, EnergyBudgetClosesAndConvergesWithTheStep) {
    // E_kin (about the shear profile) + E_spring - E(0) = W - D, W the work of the sliding
    // boundary (the integral of -shear_rate A P_xy): to 1e-3 of the energy turned over, and
    // the residual shrinks with dt^2 (noisy: chaos and the random phase of contact onsets, as
    // in Conservation.EnergyBookkeepingClosesAndConvergesAtSecondOrder: three seeds, 2.5x).
    for (bool lazy : {false, true}) {
        double sum[2] = {0, 0};
        for (std::uint64_t seed : {1, 2, 3})
            for (int k = 0; k < 2; ++k) {
                auto p = sheared_box(lazy, seed);
                p.dt = k == 0 ? 4e-4 : 2e-4;
                dem::Simulation sim(p);
                const double e0 = sim.kinetic_energy().total() + sim.spring_energy();
                sim.advance(static_cast<std::int64_t>(std::llround(0.5 / p.dt)));
                const double e = sim.kinetic_energy().total() + sim.spring_energy();
                const double w = sim.boundary_work(), dis = sim.energetics().dissipated();
                const double turned_over = std::fabs(w) + dis;
                const double residual = e - e0 - (w - dis);
                EXPECT_GT(turned_over, 100.0);
                EXPECT_GT(w, 0.0); // the shear heats the gas
                EXPECT_LT(std::fabs(residual), 1e-3 * turned_over)
                    << "lazy " << lazy << " dt " << p.dt << " seed " << seed;
                sum[k] += std::fabs(residual);
            }
        EXPECT_GT(sum[0] / sum[1], 2.5) << "lazy " << lazy;
        std::printf("Lees-Edwards energy budget (%s): residual %.3g at dt = 4e-4, %.3g at 2e-4 "
                    "(three seeds)\n",
                    lazy ? "lazy" : "sweep", sum[0], sum[1]);
    }
}

TEST(LeesEdwards, LazyAgreesWithTheSweepToRoundOff) {
    dem::Simulation warm(sheared_box(false));
    warm.advance(2500); // t = 1: collisions under way, the offset has wrapped
    const dem::Particles state = warm.state_in_box();
    auto lp = sheared_box(true), sp = sheared_box(false);
    // (Both start from the warm state with the offset 0: one clock.)
    dem::Simulation lazy(lp, state), sweep(sp, state);
    lazy.advance(125); // 0.05 time units
    sweep.advance(125);
    EXPECT_LT(max_deviation(lazy, sweep), 1e-9);
    EXPECT_EQ(lazy.contacts().size(), sweep.contacts().size());
    EXPECT_NEAR(lazy.boundary_work(), sweep.boundary_work(),
                1e-9 * (1 + std::fabs(sweep.boundary_work())));
    EXPECT_NEAR(lazy.energetics().dissipated(), sweep.energetics().dissipated(),
                1e-9 * (1 + sweep.energetics().dissipated()));
}

TEST(LeesEdwards, CheckpointTakenMidContactAcrossTheBoundaryResumesBitIdentically) {
    for (bool lazy : {false, true}) {
        auto p = sheared_box(lazy);
        dem::Simulation sim(p);
        // Advance until a pair touches through the sliding images.
        bool across = false;
        for (int k = 0; k < 20000 && !across; ++k) {
            sim.advance(1);
            for (const auto& c : sim.contacts()) {
                const auto& s = sim.particles();
                if (std::fabs(s.y[c.i] - s.y[c.j]) > 0.5 * sim.box().ly) across = true;
            }
        }
        ASSERT_TRUE(across);
        const auto bytes = sim.checkpoint();
        auto restored = dem::Simulation::from_checkpoint(p, bytes);
        EXPECT_EQ(restored.image_offset(), sim.image_offset());
        sim.advance(3000);
        restored.advance(3000);
        EXPECT_EQ(state_hash(sim), state_hash(restored)) << "lazy " << lazy;
        EXPECT_EQ(sim.boundary_work(), restored.boundary_work());
        EXPECT_EQ(sim.energetics().dissipated(), restored.energetics().dissipated());
    }
}

TEST(LeesEdwards, ThreadCountDoesNotChangeTheBits) {
    // (the periodic box too: the boundaries share the engines' parallel passes)
    for (auto kind : {dem::BoundaryKind::lees_edwards, dem::BoundaryKind::periodic})
        for (bool lazy : {false, true}) {
            std::uint64_t h[2];
            for (int t = 1; t <= 2; ++t) {
                auto p = sheared_box(lazy);
                p.system.boundary = kind;
                if (kind == dem::BoundaryKind::periodic) p.system.shear_rate = 0;
                p.threads = t;
                p.parallel_min_particles = 0;
                p.parallel_min_active = 0;
                omp_set_num_threads(t);
                dem::Simulation sim(p);
                sim.advance(3000);
                h[t - 1] = state_hash(sim);
            }
            EXPECT_EQ(h[0], h[1]) << "lazy " << lazy << " " << dem::to_string(kind);
        }
}

TEST(LeesEdwards, ContactAcrossTheSeamKeepsItsHistoryWhenAPartnerIsReplacedByItsImage) {
    // Two rough disks collide obliquely through the sliding images while one of them leaves
    // the box: with a tiny skin the list is rebuilt every few steps, so the disk is replaced by
    // its image (x - offset, u_x + U) in the middle of the contact and the pair's image index
    // changes.  The collision must be the one two disks have far from any seam in a plain
    // periodic box (the same geometry translated), to round-off: the image velocity, the
    // offset and the tangential history all enter.
    const double l = 20.0, rate = 0.5, u = rate * l;
    auto params = [&](dem::BoundaryKind kind, bool lazy) {
        dem::DemParams p;
        p.system.boundary = kind;
        p.system.n_particles = 2;
        p.system.area_fraction = 2 * 3.14159265358979323846 / 4.0 / (l * l);
        p.system.shear_rate = kind == dem::BoundaryKind::lees_edwards ? rate : 0.0;
        p.neighbor.skin = 0.02;
        p.lazy_free_flight = lazy;
        p.threads = 1;
        return p;
    };
    for (bool lazy : {false, true}) {
        dem::Particles le, ref;
        le.resize(2);
        ref.resize(2);
        // disk 0 below the top seam, disk 1 just above the bottom one, moving down: its image
        // above (offset 0 at t = 0, moving at +U) approaches disk 0; it leaves the box at the
        // bottom while they touch
        le.x = {5.0, 5.3};
        le.y = {0.5 * l - 1.2, -0.5 * l + 0.21};
        le.vx = {0.3, -u - 0.2};
        le.vy = {0.5, -0.5};
        const double shift = -(0.5 * l - 0.6); // the reference: translated into the interior
        ref.x = {5.0, 5.3};
        ref.y = {le.y[0] + shift, le.y[1] + l + shift};
        ref.vx = {0.3, -0.2};
        ref.vy = {0.5, -0.5};
        dem::Simulation a(params(dem::BoundaryKind::lees_edwards, lazy), le);
        dem::Simulation b(params(dem::BoundaryKind::periodic, lazy), ref);
        bool touched = false, wrapped_in_contact = false;
        const auto rebuilds0 = a.rebuilds();
        for (int k = 0; k < 4000; ++k) {
            a.advance(1);
            b.advance(1);
            const bool touching = !a.contacts().empty();
            touched = touched || touching;
            if (touching && a.particles().y[1] > 0) wrapped_in_contact = true;
        }
        ASSERT_TRUE(touched) << "lazy " << lazy;
        EXPECT_TRUE(wrapped_in_contact) << "lazy " << lazy;
        EXPECT_GT(a.rebuilds() - rebuilds0, 10);
        const auto& sa = a.particles();
        const auto& sb = b.particles();
        EXPECT_GT(std::fabs(sb.omega[0]), 0.01); // the contact was rough: friction spun them
        EXPECT_NEAR(sa.vx[0], sb.vx[0], 1e-10) << "lazy " << lazy;
        EXPECT_NEAR(sa.vy[0], sb.vy[0], 1e-10) << "lazy " << lazy;
        EXPECT_NEAR(sa.omega[0], sb.omega[0], 1e-10) << "lazy " << lazy;
        EXPECT_NEAR(sa.omega[1], sb.omega[1], 1e-10) << "lazy " << lazy;
        // disk 1 (above or below, as its last replacement left it): its velocity is the
        // reference's up to the image velocity U
        const double dvx = sa.vx[1] - sb.vx[1];
        EXPECT_NEAR(dvx - u * std::round(dvx / u), 0.0, 1e-10) << "lazy " << lazy;
        EXPECT_NEAR(sa.vy[1], sb.vy[1], 1e-10) << "lazy " << lazy;
    }
}
