#pragma once
// The 1D hydrodynamics of src/hydro (full model, staggered grid) linearised about a state, in
// primitive variables, and its extension to perturbations exp(i k_x x) f(y)
// (docs/stability.md section 4).
//
// Layout: the HydroSystem's interleaved one, with primitive variables
//   [nu_j, u_x,j, theta_j] on the nodes (index_nu, index_a, index_b) and u_y on the faces
//   (index_face_uy); the running integrals are not part of it.
//
//  * jacobian(): d/dt of the primitive fields, linearised by central differences of
//    HydroSystem::rhs (the conservative state packed from the primitive one, the rates
//    unpacked): exactly the linearisation of the scheme `granshear hydro` integrates (k_x = 0).
//  * mass_matrix(): B = diag(1, nu_j, nu_j/2, nu_f), the factors of d/dt in
//    d_t nu = ..., nu D_t u = ..., (nu/2) D_t theta = ... .
//  * x_terms(k_x): A_x, the terms with d_x -> i k_x (written out in docs/stability.md), in the
//    B-form: B df/dt = (B J + A_x(k_x)) f.
//  * operator_at(k_x) = J + B^-1 A_x(k_x): the generalised problem A f = s B f with
//    A = B J + A_x, reduced by the (diagonal, positive) B.
#include "hydro/hydro_system.hpp"

#include <vector>

#include <Eigen/Core>

namespace gs::stability {

class LinearisedHydro {
  public:
    // `state`: a HydroSystem state (fields; running integrals ignored) with u_y = 0 everywhere
    // (the base states of this analysis).  Throws std::invalid_argument otherwise.
    LinearisedHydro(const hydro::HydroSystem& system, const std::vector<double>& state);

    const hydro::HydroSystem& system() const { return sys_; }
    std::size_t size() const { return n_; }
    const Eigen::MatrixXd& jacobian() const { return jac_; }
    const Eigen::VectorXd& mass_matrix() const { return mass_; }
    Eigen::MatrixXcd x_terms(double kx) const;
    Eigen::MatrixXcd operator_at(double kx) const;

    // The base in primitive variables (layout above).
    const std::vector<double>& primitive_base() const { return base_; }
    // d(primitive fields)/dt at a primitive state (the wrapper the Jacobian differentiates).
    void primitive_rate(const std::vector<double>& prim, std::vector<double>& rate) const;
    std::vector<double> to_conservative(const std::vector<double>& prim) const;

  private:
    double node_uy(const std::vector<double>& faces_source, int j) const;
    const hydro::HydroSystem& sys_;
    std::size_t n_ = 0;
    std::vector<double> base_;
    Eigen::MatrixXd jac_;
    Eigen::VectorXd mass_;
};

} // namespace gs::stability
