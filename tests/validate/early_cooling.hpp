#pragma once
// The early cooling of the paper's channel (frictionless, so the restitution is the exact
// e_bar of the contact law), measured in the bulk of the DEM and compared with the Haff law
// of the kinetic theory's collisional dissipation (docs/kinetic.md, "Check against the DEM").
//
// In the uniform bulk, before the walls' influence arrives, the energy equation (hydro3) is
// (1/2) nu d theta/dt = -chi* = -X(nu) theta^(3/2), X = kinetic::uniform_dissipation_coefficient,
// so theta^(-1/2)(t) - theta^(-1/2)(0) = (X / nu) t: a straight line whose slope is fixed by
// the closure (Jenkins-Richman's X is twice the printed one).  Measured: theta = <|c - <c>|^2>
// of the disks with |y| < bulk_half_width (the mean over that whole region, ~3300 disks, so the
// mean-subtraction bias is 3e-4), averaged over +- 0.1 around each time.  (The 1-sigma slabs of
// src/fields subtract each slab's instantaneous mean, ~28 disks: theta 3.6 % low; not used.)
// Second method: the DEM's total normal-damping dissipation rate against the closure's chi
// integrated over 5-sigma bins of the whole channel (theta of a bin relative to its mean over
// the window); this one includes the collisions with the wall disks.
#include "dem/contact/linear_spring_dashpot.hpp"
#include "dem/simulation.hpp"
#include "kinetic/jenkins_richman.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace gs::test {

struct CoolingMeasurement {
    double e_bar = 0, nu_bulk = 0;
    std::vector<double> t, theta; // bulk theta(t)
    double slope = 0;             // least squares of theta^-1/2 - theta0^-1/2 against t
    std::vector<double> rate_dem; // d(dissipated_normal)/dt between consecutive times
    std::vector<double> rate_jr, rate_printed; // closure's integral of chi over the channel
};

inline CoolingMeasurement measure_early_cooling(std::uint64_t seed, double t_end = 5.0,
                                                double dt_sample = 0.5,
                                                double bulk_half_width = 60.0) {
    dem::DemParams p; // the paper's system (configs/paper-frictionless.toml)
    p.contact.tangential = false;
    p.seed = seed;
    p.threads = 1;
    dem::Simulation sim(p);
    const auto& box = sim.box();
    const double dt = p.dt;
    const double bin = 5.0;
    const int nbins = static_cast<int>(std::lround(box.ly / bin));
    CoolingMeasurement m;
    m.e_bar = dem::restitution_normal(p.contact, 2.0);
    const kinetic::Closures jr{},
        printed{{}, kinetic::Dissipation{kinetic::DissipationModel::printed}};
    const double pi = std::numbers::pi;
    const double chi_unit = 4.0 / pi; // rho_p U^3 / (8 sigma) in simulation units
    const double disk_area = pi / 4;
    const int half_window = 10, every = 25; // samples every 0.01, window +- 0.1
    const auto sample_steps = static_cast<std::int64_t>(std::llround(dt_sample / dt));
    double d_prev = 0, t_prev = 0;
    for (int k = 0; k * dt_sample <= t_end + 1e-9; ++k) {
        const std::int64_t centre = k * sample_steps;
        // per sample: the bulk's theta; over the window: per bin n, sum c, sum |c|^2
        std::vector<double> n(nbins, 0), cx(nbins, 0), cy(nbins, 0), c2(nbins, 0);
        double theta_sum = 0, bulk_n = 0;
        int samples = 0;
        const std::int64_t first = std::max<std::int64_t>(0, centre - half_window * every);
        for (std::int64_t s = first; s <= centre + half_window * every; s += every) {
            if (sim.step_count() < s) sim.advance(s - sim.step_count());
            const auto& ps = sim.particles();
            double q = 0, mx = 0, my = 0, nb = 0;
            for (std::size_t i = 0; i < ps.size(); ++i) {
                const int b =
                    std::clamp(static_cast<int>((ps.y[i] + box.ly / 2) / bin), 0, nbins - 1);
                n[b] += 1;
                cx[b] += ps.vx[i];
                cy[b] += ps.vy[i];
                c2[b] += ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i];
                if (std::abs(ps.y[i]) >= bulk_half_width) continue;
                q += ps.vx[i] * ps.vx[i] + ps.vy[i] * ps.vy[i];
                mx += ps.vx[i];
                my += ps.vy[i];
                nb += 1;
            }
            theta_sum += q / nb - (mx * mx + my * my) / (nb * nb);
            bulk_n += nb;
            ++samples;
        }
        m.t.push_back(k * dt_sample);
        m.theta.push_back(theta_sum / samples);
        if (k == 0) m.nu_bulk = bulk_n / samples * disk_area / (box.lx * 2 * bulk_half_width);
        double chi_jr = 0, chi_pr = 0;
        for (int b = 0; b < nbins; ++b) {
            if (n[b] < 2) continue;
            const double area = bin * box.lx;
            const double nu_b = n[b] / samples * disk_area / area;
            const double th_b = c2[b] / n[b] - (cx[b] * cx[b] + cy[b] * cy[b]) / (n[b] * n[b]);
            chi_jr +=
                area * chi_unit * kinetic::collisional_dissipation(nu_b, th_b, 0.0, m.e_bar, jr);
            chi_pr += area * chi_unit *
                      kinetic::collisional_dissipation(nu_b, th_b, 0.0, m.e_bar, printed);
        }
        // the DEM's dissipation rate over the interval from the previous time
        const double d_now = sim.energetics().dissipated_normal, t_now = sim.time();
        if (k > 0) {
            m.rate_dem.push_back((d_now - d_prev) / (t_now - t_prev));
            m.rate_jr.push_back(chi_jr);
            m.rate_printed.push_back(chi_pr);
        }
        d_prev = d_now;
        t_prev = t_now;
    }
    // slope of theta^-1/2 - theta0^-1/2 against t (through the origin)
    double sxy = 0, sxx = 0;
    for (std::size_t i = 1; i < m.t.size(); ++i) {
        const double yv = 1 / std::sqrt(m.theta[i]) - 1 / std::sqrt(m.theta[0]);
        sxy += m.t[i] * yv;
        sxx += m.t[i] * m.t[i];
    }
    m.slope = sxy / sxx;
    return m;
}

} // namespace gs::test
