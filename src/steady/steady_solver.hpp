#pragma once
// Steady state of the hydrodynamic equations across the channel (paper Section V).
// Given the uniform stresses p = P_yy and tau = P_yx (or the wall parameters of
// Johnson-Jackson, wall_conditions.hpp), solves d/dy[F(nu) dnu/dy] = G(nu) with
// dnu/dy(0) = 0 and (1/Delta) int nu dy = nu_bar, then theta = p / alpha(nu) and
// u_x = -2 tau int_0^y alpha^(1/2) / (eta sqrt p) dy  (u_x(0) = 0).
// A plain library call: parameters in, profile and summary out; no I/O.
#include "core/paper_values.hpp"
#include "kinetic/closures.hpp"

#include <string>
#include <vector>

namespace gs::steady {

enum class SteadyMethod {
    quadrature, // the paper's quadrature with shooting on nu(0)
    shooting    // independent: ODE integration in y (CVODE) with shooting on nu(0)
};
enum class ClusterShape {
    automatic, // a dense centre if one exists, otherwise dense walls
    centre,    // nu maximal at y = 0 (the paper's DEM)
    walls      // nu minimal at y = 0: dense layers at the walls around a dilute centre
};
std::string to_string(SteadyMethod m);
std::string to_string(ClusterShape s);
// Throw gs::InputError naming the accepted values.
SteadyMethod parse_steady_method(const std::string& s);
ClusterShape parse_cluster_shape(const std::string& s);

// Defaults: the paper's values (data/paper_values.json), p and tau those fitted without
// tangential forces.
struct SteadyParameters {
    double mean_fraction = paper::mean_area_fraction; // nu_bar
    double channel_width = paper::channel_width;      // Delta (walls at y = +-Delta/2)
    double restitution = paper::restitution;          // e (hydrodynamic, Yoon-Jenkins)
    kinetic::Closures closures;                       // g(nu), form of chi (kinetic/closures.hpp)
    double pressure = paper::pressure_frictionless;   // p = P_yy, in rho_p U^2 / 4
    double shear_stress = paper::shear_stress; // tau = P_yx (negative: top wall moves at +U/2)
    SteadyMethod method = SteadyMethod::quadrature;
    ClusterShape shape = ClusterShape::automatic;
    int grid_points = 1801; // output grid on [-Delta/2, Delta/2]
    // Optional warm start for repeated solves (fits, parameter scans): the centre value of a
    // nearby solution; <= 0 means none.
    double centre_fraction_guess = 0;
};

// Energy budget of one half channel (0 <= y <= Delta/2), per unit length in x, in units of
// rho_p U^3 / 8 (docs/paper-readings.md S2).  Wall speed 1 (U/2).
struct EnergyBudget {
    double heat_in_per_wall = 0;  // -q_y(Delta/2) = -p^(3/2) F nu' at the wall
    double dissipation = 0;       // int_0^{Delta/2} chi dy (the closure's chi)
    double viscous_heating = 0;   // int_0^{Delta/2} -tau du_x/dy dy = -tau u_x(Delta/2)
    double wall_work = 0;         // |tau| * 1: the most a wall can supply
    double slip_heating = 0;      // -tau (1 - u_x(Delta/2)) = wall_work - viscous_heating
    double implied_wall_loss = 0; // slip_heating - heat_in: Gamma, must be >= 0
    double balance_residual = 0;  // heat_in - (dissipation - viscous_heating), relative
};

struct SteadySummary {
    double nu_center = 0, nu_wall = 0, theta_center = 0, theta_wall = 0, u_x_wall = 0;
    double cluster_width = 0; // total width where nu > nu_bar
    double epsilon = 0, pressure = 0, shear_stress = 0, restitution = 0;
    kinetic::Closures closures; // those of the solve
    double mean_fraction = 0;   // (1/Delta) int nu dy of the solution (mass constraint)
    SteadyMethod method = SteadyMethod::quadrature;
    ClusterShape shape = ClusterShape::centre; // the shape found (centre or walls)
    bool uniform = false;                      // G(nu_bar) = 0: the uniform state
    // ODE residual on the grid in integral (cell-balance) form: the larger of
    // max_k |w(y_k+1) - w(y_k) - int G dy| / (h max|G|) and
    // max_k |nu(y_k+1) - nu(y_k) - int w/F dy| / (h max|dnu/dy|), w = F dnu/dy, integrals by
    // 5-point Gauss-Legendre on the solution inside each cell.
    double residual = 0;
    // The pointwise residual with 4th-order central differences (includes O(h^4) truncation
    // of the difference formula: ~1e-4 at h = 0.1 for the paper's case, 1e-8 at h = 0.01).
    double residual_fd4 = 0;
    int mass_iterations = 0; // evaluations of the half-channel integration
    double solve_seconds = 0;
    EnergyBudget energy;
};

struct SteadyProfile {
    std::vector<double> y, nu, theta, u_x, du_x_dy;
    std::vector<double> dnu_dy, heat_flux; // dnu/dy and q_y = p^(3/2) F dnu/dy
    SteadySummary summary;
};

// Throws gs::InputError naming the parameter when it is invalid (nu_bar outside the closure's
// range, Delta <= 0, e outside [0, 1], p <= 0, tau not finite, fewer than 11 grid points).
// solve_steady calls it; a command calls it before writing anything.
void check_parameters(const SteadyParameters& params);

// Solves for the given p and tau.  Throws gs::InputError for invalid parameters and
// std::runtime_error when no solution of the requested shape exists (the message says why).
SteadyProfile solve_steady(const SteadyParameters& params);

// Only the shape of nu(y): it depends on p and tau only through epsilon = (tau/p)^2.
// Returns nu(0) satisfying the mass constraint (used by the wall-condition mode and fits).
struct CentreSolution {
    double nu_center;
    bool centre_maximum;
    int evaluations;
};
CentreSolution solve_centre_fraction(double epsilon, const SteadyParameters& params);

} // namespace gs::steady
