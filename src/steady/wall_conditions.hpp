#pragma once
// The steady problem closed by the Johnson-Jackson wall conditions instead of given stresses
// (docs/paper-readings.md S3): with symmetry, mass and the two wall conditions at y = Delta/2,
//   momentum, eq. (8.4):  -tau = (pi/4) phi nu g theta^(1/2) (1 - u_x)
//   energy,   eq. (8.6):  -q_y = -tau (1 - u_x) - (pi/4) Phi nu g theta^(3/2)   (eq. 8.7)
// (heat entering the gas = slip heating - wall dissipation; signs as in docs/paper-readings.md
// H1), p and tau follow from the theory.  The closure itself (eqs. 8.4, 8.6, 8.7, its prefactor
// c) is kinetic/wall_conditions.hpp, shared with the hydrodynamics.  Derivation (p drops out of
// the energy condition, leaving one equation for epsilon): docs/steady.md.
#include "kinetic/wall_conditions.hpp"
#include "steady/steady_solver.hpp"

#include <vector>

namespace gs::steady {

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
                                                    const kinetic::JohnsonJacksonWall& wall);

} // namespace gs::steady
