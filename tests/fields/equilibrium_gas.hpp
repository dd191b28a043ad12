#pragma once
// An elastic, frictionless, homogeneous gas in a periodic box (no walls): its pressure
// measured by the slab profiles (kinetic part plus the contact virial) against the equation
// of state p = (1/2) nu [1 + (1 + e) nu g(nu)] theta at e = 1 (docs/paper-readings.md S1;
// kinetic/).
#include "fields/slab_profiles.hpp"
#include "fields/stress.hpp"

#include "dem/simulation.hpp"
#include "kinetic/jenkins_richman.hpp"

#include <cmath>

namespace gs::test {

struct EquilibriumPressure {
    double nu = 0;             // exact area fraction of the box
    double theta = 0;          // measured at the same samples as the pressure
    double pressure = 0;       // P* = (pi/4) (P_xx + P_yy)/2, box average
    double kinetic = 0;        // its kinetic part
    double theory = 0;         // p(nu) theta
    double theory_kinetic = 0; // nu theta / 2
    double pressure_xy = 0;    // P*_xy box average (zero in equilibrium)
    double theta_global = 0;   // <|c - <c>_box|^2> at the same samples (no local mean)
    double collisional_ratio() const { return (pressure - kinetic) / (theory - theory_kinetic); }
    double ratio() const { return pressure / theory; }
};

inline EquilibriumPressure measure_equilibrium_pressure(int n, double nu, double theta0, double k_n,
                                                        double t_equilibrate, double t_measure,
                                                        int sample_every, std::uint64_t seed) {
    dem::DemParams p;
    p.system.boundary = dem::BoundaryKind::periodic;
    p.system.n_particles = n;
    p.system.area_fraction = nu;
    p.contact.k_n = k_n;
    p.contact.eta_n = 0;
    p.contact.tangential = false;
    p.init.theta = theta0;
    p.seed = seed;
    p.threads = 1;
    dem::Simulation sim(p);
    const auto& box = sim.box();
    const double dt = p.dt;
    sim.advance(static_cast<std::int64_t>(std::llround(t_equilibrate / dt)));
    const auto grid = fields::SlabGrid::spanning(-box.ly / 2, box.ly, 1.0, true);
    fields::SlabProfileAccumulator acc(grid, box.lx);
    const auto steps = static_cast<std::int64_t>(std::llround(t_measure / dt));
    double theta_sum = 0;
    int theta_samples = 0;
    for (std::int64_t s = 0; s < steps; s += sample_every) {
        sim.advance(sample_every);
        acc.add_sample(sim.particles(), sim.contacts());
        const auto& ps = sim.particles();
        double mx = 0, my = 0, q = 0;
        for (std::size_t i = 0; i < ps.size(); ++i) {
            mx += ps.vx[i];
            my += ps.vy[i];
            q += ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i];
        }
        const double nn = static_cast<double>(ps.size());
        theta_sum += q / nn - (mx * mx + my * my) / (nn * nn);
        ++theta_samples;
    }
    const auto pr = acc.profile();
    EquilibriumPressure r;
    constexpr double pi = 3.14159265358979323846;
    r.nu = static_cast<double>(n) * pi / 4 / (box.lx * box.ly);
    double w = 0, pxx = 0, pyy = 0, kxx = 0, kyy = 0, pxy = 0;
    for (int k = 0; k < grid.n; ++k) {
        r.theta += pr.theta[k] * pr.counts[k];
        w += pr.counts[k];
        pxx += pr.P_xx[k] / grid.n;
        pyy += pr.P_yy[k] / grid.n;
        kxx += pr.P_xx_kinetic[k] / grid.n;
        kyy += pr.P_yy_kinetic[k] / grid.n;
        pxy += pr.P_xy[k] / grid.n;
    }
    r.theta /= w;
    r.theta_global = theta_sum / theta_samples;
    r.pressure = fields::to_paper_stress(0.5 * (pxx + pyy));
    r.kinetic = fields::to_paper_stress(0.5 * (kxx + kyy));
    r.pressure_xy = fields::to_paper_stress(pxy);
    r.theory = kinetic::jenkins_richman(r.nu, 1.0, {}).p * r.theta;
    r.theory_kinetic = 0.5 * r.nu * r.theta;
    return r;
}

} // namespace gs::test
