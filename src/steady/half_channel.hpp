#pragma once
// Integration of the steady equation over the half channel 0 <= y <= Delta/2 for a given
// centre value nu(0) = nu0 with the symmetry condition dnu/dy(0) = 0.  Two independent
// methods: the paper's quadrature (eq. steady-sol) and shooting with an ODE integrator in y.
// Both return the same quantities; the driver (steady_solver.hpp) adjusts nu0 to satisfy the
// mass constraint.  Internal interface of granshear_steady.
#include "steady/steady_equation.hpp"

#include <string>
#include <vector>

namespace gs::steady {

// A dilute-centre profile that comes within this distance of nu_c before the wall "jams":
// there is no solution from that nu(0) (both methods stop there).
inline constexpr double jam_margin = 1e-7;

struct HalfChannel {
    bool ok = false;
    std::string failure;        // why there is no monotone solution (when !ok)
    bool centre_maximum = true; // nu decreases away from the centre (dense centre)
    double mean_fraction = 0;   // (2/Delta) int_0^{Delta/2} nu dy
    double nu_wall = 0;         // nu(Delta/2)
    double flux_wall = 0;       // w = F dnu/dy at Delta/2 (q_y = p^(3/2) w)
    double shear_integral = 0;  // J = int_0^{Delta/2} alpha^(1/2)/eta dy (u_x = -2 tau J/sqrt p)
    double dissipation_integral = 0; // int_0^{Delta/2} (1 - e) xi / alpha^(3/2) dy
    // At the requested y >= 0 (ascending): nu, w = F dnu/dy and J(y).
    std::vector<double> nu, flux, shear;
};

// The paper's method: y(nu) = int F / sqrt(2 int F G) (eq. steady-sol), written in the
// variable t = sqrt(|nu0 - nu|) so that the endpoint singularity disappears, and integrated
// by adaptive composite Gauss-Legendre panels with spectral inner integration.
HalfChannel integrate_half_channel_quadrature(const SteadyEquation& eq, double nu0,
                                              double half_width, const std::vector<double>& y_out);

// Independent method: (nu, w = F nu', mass, J, dissipation)' integrated in y with CVODE
// (Adams, tight tolerances) from (nu0, 0, 0, 0, 0).
HalfChannel integrate_half_channel_shooting(const SteadyEquation& eq, double nu0, double half_width,
                                            const std::vector<double>& y_out);

} // namespace gs::steady
