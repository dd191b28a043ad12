#include "fields/stress.hpp"

namespace gs::fields {

MomentumFlux bulk_momentum_flux(const dem::Particles& p,
                                const std::vector<dem::ContactRecord>& contacts, double area,
                                double mass) {
    MomentumFlux f;
    for (std::size_t i = 0; i < p.size(); ++i) {
        f.kinetic_xy += p.vx[i] * p.vy[i];
        f.kinetic_yy += p.vy[i] * p.vy[i];
    }
    f.kinetic_xy *= mass / area;
    f.kinetic_yy *= mass / area;
    for (const auto& c : contacts) {
        const auto v = contact_virial(c);
        f.contact_xy += v.xy;
        f.contact_yy += v.yy;
    }
    f.contact_xy /= area;
    f.contact_yy /= area;
    return f;
}

WallStress wall_stress(double fx_bottom, double fy_bottom, double fx_top, double fy_top,
                       double lx) {
    WallStress w;
    w.tau[0] = -fx_bottom / lx;
    w.p[0] = -fy_bottom / lx;
    w.tau[1] = fx_top / lx;
    w.p[1] = fy_top / lx;
    return w;
}

} // namespace gs::fields
