#pragma once
// Structure-of-arrays particle data.  Accelerations are force / m and torque / I.
#include <cstddef>
#include <vector>

namespace gs::dem {

struct Particles {
    // State at the current step n.
    std::vector<double> x, y, vx, vy, omega;
    // AB2 history: derivatives at step n-1 (velocities for the positions, accelerations for
    // the velocities, angular accelerations for the spins).
    std::vector<double> vx_prev, vy_prev, ax_prev, ay_prev, alpha_prev;
    // Derivatives at step n (filled by the force pass).
    std::vector<double> ax, ay, alpha;

    std::size_t size() const { return x.size(); }
    void resize(std::size_t n) {
        for (auto* v : {&x, &y, &vx, &vy, &omega, &vx_prev, &vy_prev, &ax_prev, &ay_prev,
                        &alpha_prev, &ax, &ay, &alpha})
            v->assign(n, 0.0);
    }
};

} // namespace gs::dem
