// Binary collisions of the contact law against its closed forms (docs/collisions.md).
#include "two_body.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gs;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Collision {
    double e_measured;    // -(c'.n) / (c.n)
    double beta_measured; // -(c'.t) / (c.t) in the bisector frame
    double duration;      // time with overlap > 0
    double spin_change[2];
    double jn, jt; // normal and tangential impulse on particle 0 (bisector frame)
    double angmom_before, angmom_after;
};

// Two equal disks, contact-point relative speed `speed` at incident angle gamma (radians)
// from the line of centres, no initial spin.
// `phase` in [0, 1) places the moment of first touch between two steps: contact starts
// phase * dt after a step (the O(dt) onset error of any fixed-step DEM depends on it).
Collision collide(dem::DemParams p, double gamma, double speed = 2.0, double phase = 0.5) {
    const double vx = 0.5 * speed * std::cos(gamma), vy = 0.5 * speed * std::sin(gamma);
    // Disk 1 to the right of disk 0 (line of centres along x), gap closed after
    // (1 + phase) steps.
    const double gap = (1.0 + phase) * p.dt * 2.0 * vx;
    auto s = test::make_particles({{{10.0, 20.0, vx, vy, 0}}, {{11.0 + gap, 20.0, -vx, -vy, 0}}});
    dem::Simulation sim(p, s);
    auto normal = [&] {
        const auto& q = sim.particles();
        double nx = q.x[0] - q.x[1], ny = q.y[0] - q.y[1];
        const double r = std::hypot(nx, ny);
        return std::array<double, 3>{nx / r, ny / r, r};
    };
    auto n0 = normal();
    const auto& q = sim.particles();
    const double c0x = q.vx[0] - q.vx[1], c0y = q.vy[0] - q.vy[1];
    auto angmom = [&] {
        double l = 0;
        for (int i = 0; i < 2; ++i)
            l += q.x[i] * q.vy[i] - q.y[i] * q.vx[i] + p.system.inertia * q.omega[i];
        return l;
    };
    Collision out{};
    out.angmom_before = angmom();
    const double px0 = q.vx[0], py0 = q.vy[0];
    int touching_steps = 0;
    bool touched = false;
    std::array<double, 3> n1{};
    for (int k = 0; k < 2000000; ++k) {
        sim.advance(1);
        const auto nn = normal();
        if (nn[2] < 1.0) {
            touched = true;
            ++touching_steps;
        } else if (touched) {
            n1 = nn;
            sim.advance(2); // AB2 applies the last -f/2 dt one step after separation
            break;
        }
    }
    // Bisector of the normals at first touch and at separation.
    double bx = n0[0] + n1[0], by = n0[1] + n1[1];
    const double bl = std::hypot(bx, by);
    bx /= bl;
    by /= bl;
    const double tx = -by, ty = bx;
    const double r = 0.5; // no overlap any more: the lever arm is sigma/2
    const double c1x = q.vx[0] - q.vx[1], c1y = q.vy[0] - q.vy[1];
    const double ct0 = c0x * tx + c0y * ty;                                 // no initial spin
    const double ct1 = c1x * tx + c1y * ty - r * (q.omega[0] + q.omega[1]); // contact point
    out.e_measured = -(c1x * bx + c1y * by) / (c0x * bx + c0y * by);
    out.beta_measured = -ct1 / ct0;
    out.duration = touching_steps * p.dt;
    out.spin_change[0] = q.omega[0];
    out.spin_change[1] = q.omega[1];
    out.jn = (q.vx[0] - px0) * bx + (q.vy[0] - py0) * by;
    out.jt = (q.vx[0] - px0) * tx + (q.vy[0] - py0) * ty;
    out.angmom_after = angmom();
    return out;
}

// Walton's sticking restitution of the model: the tangential stretch obeys
// w'' + 2 A (eta_t w' + k_t w) = 0 (docs/paper-readings.md D6), A = 1 + m sigma^2 / (4 I), during
// the normal contact time t_d = pi / sqrt(2 k_n - eta_n^2).
double beta0_analytic(const dem::DemParams& p) {
    const auto& c = p.contact;
    const double a = 1.0 + p.system.mass * 1.0 / (4.0 * p.system.inertia);
    const double damp = a * c.eta_t;
    const double b = std::sqrt(2.0 * a * c.k_t - damp * damp);
    const double td = dem::contact_duration(c, 2.0);
    return -std::exp(-damp * td) * (std::cos(b * td) - damp / b * std::sin(b * td));
}

} // namespace

// Averages over onset phases: a gas samples them uniformly.
double mean_e(const dem::DemParams& p, double gamma, double speed, double* worst = nullptr,
              double e_ref = 0) {
    double sum = 0;
    const int n = 32;
    for (int k = 0; k < n; ++k) {
        const double e = collide(p, gamma, speed, (k + 0.5) / n).e_measured;
        sum += e;
        if (worst) *worst = std::max(*worst, std::fabs(e - e_ref));
    }
    return sum / n;
}

TEST(Collision, HeadOnRestitutionAndDurationMatchTheDampedOscillator) {
    auto p = test::few_body_params(2);
    const double e_analytic = std::exp(
        -kPi * p.contact.eta_n / std::sqrt(2 * p.contact.k_n - p.contact.eta_n * p.contact.eta_n));
    EXPECT_NEAR(e_analytic, 0.8853566, 1e-6);
    EXPECT_NEAR(dem::restitution_normal(p.contact), e_analytic, 1e-12);
    double worst = 0;
    const double e = mean_e(p, 0.0, 2.0, &worst, e_analytic);
    EXPECT_NEAR(e, e_analytic, 1e-3);
    // A single collision carries the O(dt) error of where between two steps the contact
    // starts and ends (the damping force jumps there): at most about eta_n dt (= 2.4e-3)
    // at each end (docs/collisions.md).
    EXPECT_LT(worst, 2.0 * p.contact.eta_n * p.dt);
    RecordProperty("e_bar_phase_mean", std::to_string(e));
    RecordProperty("e_bar_worst_phase_error", std::to_string(worst));
    const auto c = collide(p, 0.0);
    EXPECT_NEAR(c.duration, dem::contact_duration(p.contact), p.dt);
    // The linear law's e_bar does not depend on the impact speed.
    EXPECT_NEAR(mean_e(p, 0.0, 0.05), e, 2e-4);
}

TEST(Collision, RestitutionFromEbarInvertsTheClosedForm) {
    const double eta = dem::eta_n_from_restitution(1.2e4, 0.85);
    dem::ContactParams c;
    c.eta_n = eta;
    EXPECT_NEAR(dem::restitution_normal(c), 0.85, 1e-12);
    auto p = test::few_body_params(2);
    p.contact.eta_n = eta;
    EXPECT_NEAR(mean_e(p, 0.0, 2.0), 0.85, 1e-3);
}

TEST(Collision, ObliqueStickingGivesWaltonsBeta0) {
    auto p = test::few_body_params(2);
    p.contact.mu = 1e4; // never slides: the sticking branch of Walton's model
    const double beta0 = beta0_analytic(p);
    EXPECT_NEAR(beta0, 0.7821, 1e-3); // docs/paper-readings.md D8
    // At the default impact speed U the line of centres turns by about U t_d / sigma during
    // the contact, which moves the measured beta by a few 1e-2 depending on the frame
    // (docs/collisions.md); at low speed the frame no longer matters and the DEM must give
    // the model's beta_0.
    for (double gdeg : {5.0, 10.0, 20.0}) {
        double sum = 0;
        for (int k = 0; k < 8; ++k)
            sum += collide(p, gdeg * kPi / 180.0, 0.02, (k + 0.5) / 8).beta_measured;
        EXPECT_NEAR(sum / 8, beta0, 2e-3) << "gamma = " << gdeg;
    }
}

TEST(Collision, FullySlidingSpinChangeIsThatOfADisk) {
    auto p = test::few_body_params(2);
    p.contact.mu = 0.2;
    // gamma = 70 degrees: far beyond gamma_c (cot gamma_c ~ 1.6), sliding throughout; low
    // impact speed so that the turning of the line of centres does not blur beta
    const auto c = collide(p, 70.0 * kPi / 180.0, 0.02);
    // On particle 0: J_t = mu J_n (opposing slip); spin change (sigma/2) J_t / I in the
    // sense of the torque -R F_t on each partner.
    const double i = p.system.inertia, r = 0.5, m = p.system.mass;
    const double jn = m * c.jn, jt = m * c.jt;
    EXPECT_NEAR(std::fabs(jt), p.contact.mu * std::fabs(jn), 2e-3 * std::fabs(jn));
    EXPECT_NEAR(c.spin_change[0], -r * jt / i, 1e-2 * std::fabs(r * jt / i));
    EXPECT_NEAR(c.spin_change[1], -r * jt / i, 1e-2 * std::fabs(r * jt / i));
    // Walton's sliding branch: beta = -1 + mu (1 + e) A cot gamma, A = 3 for a disk.
    const double beta_walton =
        -1.0 + p.contact.mu * (1 + c.e_measured) * 3.0 / std::tan(70.0 * kPi / 180.0);
    EXPECT_NEAR(c.beta_measured, beta_walton, 0.02);
    // The contact forces and torques (lever arm r/2) conserve the pair's angular momentum;
    // what remains is the AB2 integration error.
    EXPECT_NEAR(c.angmom_after, c.angmom_before, 1e-8 * (1 + std::fabs(c.angmom_before)));
    const auto fast = collide(p, 70.0 * kPi / 180.0, 2.0);
    EXPECT_NEAR(fast.angmom_after, fast.angmom_before, 1e-6 * (1 + std::fabs(fast.angmom_before)));
}

TEST(Collision, FrictionNeverAddsEnergy) {
    auto p = test::few_body_params(2);
    for (double gdeg = 1; gdeg < 90; gdeg += 4) {
        auto s = test::make_particles({{{10.0, 20.0, 1, 0, 0}}, {{11.0, 20.0, -1, 0, 0}}});
        const double g = gdeg * kPi / 180.0;
        s.vx[0] = std::cos(g);
        s.vy[0] = std::sin(g);
        s.vx[1] = -s.vx[0];
        s.vy[1] = -s.vy[0];
        dem::Simulation sim(p, s);
        const double e0 = sim.kinetic_energy().total();
        sim.advance(500);
        EXPECT_LT(sim.kinetic_energy().total(), e0) << "gamma = " << gdeg;
        EXPECT_GE(sim.energetics().dissipated_sliding, -1e-6) << "gamma = " << gdeg;
    }
}
