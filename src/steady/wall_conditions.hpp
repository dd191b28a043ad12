#pragma once
// The steady problem closed by the Johnson-Jackson wall conditions instead of given stresses
// (PAPER-NOTES 5b): with symmetry, mass and the two wall conditions at y = Delta/2,
//   momentum, eq. (8.4):  -tau = (pi/4) phi nu g theta^(1/2) (1 - u_x)
//   energy,   eq. (8.6):  -q_y = -tau (1 - u_x) - (pi/4) Phi nu g theta^(3/2)   (eq. 8.7)
// (heat entering the gas = slip heating - wall dissipation; signs as in PAPER-NOTES 4),
// p and tau follow from the theory.  Derivation (p drops out of the energy condition, leaving
// one equation for epsilon): docs/steady.md.
#include "steady/steady_solver.hpp"

#include <vector>

namespace gs::steady {

struct JohnsonJacksonWall {
    double roughness = 0.20; // phi (paper's fitted value)
    double hardness = 0.24;  // Phi
};

struct JohnsonJacksonSolution {
    SteadyProfile profile; // with summary.pressure, summary.shear_stress solved for
    // Relative residuals of the two wall conditions evaluated on the final profile.
    double momentum_residual = 0, energy_residual = 0;
    std::vector<double> epsilon_roots; // every sign change of the energy condition found
    int evaluations = 0;
};

// params.pressure and params.shear_stress are ignored (they are the unknowns).  Throws
// std::runtime_error when no epsilon satisfies the energy condition.
JohnsonJacksonSolution solve_steady_johnson_jackson(const SteadyParameters& params,
                                                    const JohnsonJacksonWall& wall);

} // namespace gs::steady
