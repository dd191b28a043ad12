#pragma once
// Stresses of the granular gas (docs/fields.md).
//
// Sign and index convention: P is the pressure tensor (positive in compression) and
// P_xy is the flux in y of x-momentum (the paper's P_yx, whose steady value is tau):
//     P_ab = (1/A) [ sum_i m c'_a c'_b  +  sum_contacts r_b F_a ]      ("P_xy": a = x, b = y)
// with r = x_i - x_j the branch vector and F the force on i (ContactRecord: F = fn n + ft t,
// t = (-n_y, n_x)).  The kinetic part uses velocity fluctuations c' about the local mean.
// A contact's virial is shared among the slabs its branch crosses, in proportion to the
// length of the branch's y-extent in each slab, so the slab values sum exactly to the total.
//
// Walls: the force of the gas on a wall with outward normal n (from the gas) is
// L_x P.n, so tau_top = F_x,top / L_x and tau_bottom = -F_x,bottom / L_x both estimate
// P_xy, and p_top = F_y,top / L_x, p_bottom = -F_y,bottom / L_x estimate P_yy.
//
// Units: simulation units (force per length, m = sigma = 1, time 2 sigma/U).  The paper's
// dimensionless stress is P* = P / (rho_p U^2 / 4) with rho_p = 4 m / (pi sigma^2) and U = 2:
// rho_p U^2/4 = 4/pi, so P* = (pi/4) P (docs/paper-readings.md U1; eq. of state p = nu [1 + (1+e)
// nu g] /2).
#include "dem/particles.hpp"
#include "dem/simulation.hpp"
#include "fields/grid.hpp"

#include <cmath>
#include <vector>

namespace gs::fields {

// rho_p U^2 / 4 in simulation units (m = sigma = 1, U = 2).
inline constexpr double paper_stress_unit = 4.0 / 3.14159265358979323846;
inline double to_paper_stress(double p_sim) {
    return p_sim / paper_stress_unit;
}

// Calls f(slab, fraction) for each slab crossed by the segment from y_end - r_y to y_end,
// with the fraction of its y-extent lying in that slab (the fractions sum to 1).  A segment
// with no y-extent goes to the slab of y_end.  Periodic grids unwrap the segment.
template <class F>
void for_each_slab_crossed(const SlabGrid& g, double y_end, double r_y, F&& f) {
    const double y0 = std::min(y_end, y_end - r_y), y1 = std::max(y_end, y_end - r_y);
    const double a = (y0 - g.y_min) / g.width, b = (y1 - g.y_min) / g.width;
    const double extent = b - a;
    const int k0 = static_cast<int>(std::floor(a)), k1 = static_cast<int>(std::floor(b));
    if (k0 == k1 || !(extent > 0)) {
        f(g.fold(static_cast<int>(std::floor((y_end - g.y_min) / g.width))), 1.0);
        return;
    }
    for (int k = k0; k <= k1; ++k) {
        const double overlap = std::min(b, k + 1.0) - std::max(a, static_cast<double>(k));
        if (overlap > 0) f(g.fold(k), overlap / extent);
    }
}

struct StressTensor {
    double xx = 0, xy = 0, yx = 0, yy = 0; // xy: y-flux of x-momentum; yx: x-flux of y-momentum
    double pressure() const { return 0.5 * (xx + yy); }
};

// Force on particle i of a contact record, and r_b F_a.
inline StressTensor contact_virial(const dem::ContactRecord& c) {
    const double fx = c.fn * c.nx - c.ft * c.ny;
    const double fy = c.fn * c.ny + c.ft * c.nx;
    return {c.branch_x * fx, c.branch_y * fx, c.branch_x * fy, c.branch_y * fy};
}

// The y-momentum balance terms of the whole box at one instant (simulation units):
// kinetic part with the full velocities, sum m c_a c_y / A (the momentum the particles
// carry across a plane y = const; with <u_y> = 0 it equals the fluctuation part up to the
// correlation of the slab-mean velocities), plus the contact virial / A.  Its time average
// equals the wall stresses exactly (docs/fields.md: d/dt sum m c y = A P - wall terms).
struct MomentumFlux {
    double kinetic_xy = 0, kinetic_yy = 0; // sum m c_x c_y / A, sum m c_y^2 / A
    double contact_xy = 0, contact_yy = 0; // sum r_y F_x / A, sum r_y F_y / A
    double xy() const { return kinetic_xy + contact_xy; }
    double yy() const { return kinetic_yy + contact_yy; }
};
MomentumFlux bulk_momentum_flux(const dem::Particles& p,
                                const std::vector<dem::ContactRecord>& contacts, double area,
                                double mass = 1.0);

// Wall stresses (simulation units) from the forces of the gas on the walls (dem::Wall
// force_x/force_y or interval averages of them), in the convention of P: [0] bottom, [1] top.
struct WallStress {
    double tau[2] = {0, 0}; // estimates of P_xy
    double p[2] = {0, 0};   // estimates of P_yy
    double tau_mean() const { return 0.5 * (tau[0] + tau[1]); }
    double p_mean() const { return 0.5 * (p[0] + p[1]); }
};
WallStress wall_stress(double fx_bottom, double fy_bottom, double fx_top, double fy_top, double lx);

} // namespace gs::fields
