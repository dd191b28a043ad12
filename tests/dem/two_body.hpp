#pragma once
// Helpers for few-body DEM tests: a large periodic box (no walls) holding a few disks.
#include "dem/simulation.hpp"

#include <array>
#include <cmath>

namespace gs::test {

inline dem::DemParams few_body_params(int n, double box = 40.0) {
    dem::DemParams p;
    p.system.boundary = dem::BoundaryKind::periodic;
    p.system.n_particles = n;
    // area fraction chosen so that the square box has side `box`
    p.system.area_fraction = n * 3.14159265358979323846 / 4.0 / (box * box);
    p.threads = 1;
    return p;
}

inline dem::Particles make_particles(std::initializer_list<std::array<double, 5>> rows) {
    dem::Particles s;
    s.resize(rows.size());
    std::size_t i = 0;
    for (const auto& r : rows) {
        s.x[i] = r[0];
        s.y[i] = r[1];
        s.vx[i] = r[2];
        s.vy[i] = r[3];
        s.omega[i] = r[4];
        ++i;
    }
    return s;
}

} // namespace gs::test
