#pragma once
// The steady-state equation of Section V, eq. (2nd-eq):  d/dy [F(nu) dnu/dy] = G(nu),
// with F and G derived in docs/steady.md (PAPER-NOTES 5: alpha(nu) = nu [1 + (1+e) nu g]/2,
// the table's p(nu), not its printed inverse, and r = (1 + e)/2).
//
// In the steady state P_yy = p and P_yx = tau are uniform (eq. du/dy-theta):
//   theta = p / alpha(nu),   du_x/dy = -2 tau / (eta(nu) theta^(1/2)),
// and the heat flux is q_y = p^(3/2) F(nu) dnu/dy.

namespace gs::steady {

struct SteadyEquation {
    double restitution; // e, hydrodynamic (Yoon-Jenkins) restitution
    double epsilon;     // (tau / p)^2

    // alpha(nu) = nu [1 + (1 + e) nu g] / 2  (PAPER-NOTES 5; = p(nu) of the table)
    double alpha(double nu) const;
    // F(nu) = alpha^(-3/2) [(1/2 + r d(nu^2 g)/dnu) kappa / alpha - lambda],  r = (1+e)/2
    double diffusivity(double nu) const;
    // G(nu) = epsilon 2 alpha^(1/2) / eta - (1 - e) xi / alpha^(3/2)
    // (viscous heating minus collisional dissipation, both divided by p^(3/2))
    double source(double nu) const;
    // The two parts of G separately: viscous heating 2 alpha^(1/2)/eta (per unit epsilon)
    // and dissipation (1 - e) xi / alpha^(3/2).
    double heating_per_epsilon(double nu) const;
    double dissipation(double nu) const;
};

// epsilon for which heating balances dissipation at nu: G(nu) = 0, i.e.
// epsilon = (1 - e) xi eta / (2 alpha^2).  Uniform shear flow at area fraction nu.
double uniform_shear_epsilon(double nu, double e);

} // namespace gs::steady
