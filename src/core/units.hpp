#pragma once
// Simulation units of granshear (docs/paper-readings.md U1).
//
//   length  sigma = 1      (particle diameter)
//   mass    m     = 1      (particle mass)
//   time    tau0  = 2 sigma / U = 1
//
// Hence the shear speed U = 2: the walls move at x-velocity +1 (top, y = +Delta/2) and -1
// (bottom), and velocities are already in the paper's unit U/2.  The paper's stiffness
// k_n = 3.0e3 (U/sigma)^2 is 1.2e4 here, eta_n = 3.0 U/sigma is 6.0, and so on: the
// conversion is done once, in configs/paper.toml, next to each value.
//
// Energy: the paper plots E in units of m U^2 / 2 = 2 (simulation units).
// Temperature: theta = T / (U^2/8) with T = <|c - v|^2>/2 (per unit mass), so
// theta = <|c - v|^2> in simulation units.
namespace gs::units {
inline constexpr double shear_speed_U = 2.0;                                     // U in sim units
inline constexpr double energy_unit_paper = 0.5 * shear_speed_U * shear_speed_U; // m U^2/2
inline constexpr double pi = 3.14159265358979323846;
} // namespace gs::units
