#include "stability/homogeneous_cooling.hpp"

#include "stability/critical_search.hpp"
#include "stability/linear_coefficients.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace gs::stability {

namespace {
constexpr double pi = std::numbers::pi;
}

// docs/stability.md section 2, the four equations written out there (k along y).
Eigen::Matrix4cd hcs_matrix(double nu, double e, const kinetic::Closures& cl, double k) {
    const auto l = linear_coefficients(nu, e, cl);
    const auto& c = l.c;
    const double K = l.dissipation, dK = l.dissipation_derivative, k2 = k * k;
    const std::complex<double> ik(0.0, k);
    Eigen::Matrix4cd m = Eigen::Matrix4cd::Zero();
    // d delta nu/dtau = -nu i k w_y
    m(0, 2) = -nu * ik;
    // nu dw_x/dtau = (K - eta k^2/2) w_x
    m(1, 1) = (K - 0.5 * c.eta * k2) / nu;
    // nu dw_y/dtau = (K - (eta + xi) k^2) w_y - i k (p' delta nu + p delta T)
    m(2, 0) = -ik * l.dc.p / nu;
    m(2, 2) = (K - (c.eta + c.xi) * k2) / nu;
    m(2, 3) = -ik * c.p / nu;
    // (nu/2) d delta T/dtau = (K/nu - K' - lambda k^2) delta nu - (K/2 + kappa k^2) delta T
    //                         + i k ((3/4) sqrt(pi/2) K - p) w_y
    const double two_over_nu = 2.0 / nu;
    m(3, 0) = two_over_nu * (K / nu - dK - c.lambda * k2);
    m(3, 2) = two_over_nu * ik * (0.75 * std::sqrt(pi / 2.0) * K - c.p);
    m(3, 3) = -two_over_nu * (0.5 * K + c.kappa * k2);
    return m;
}

HcsModes hcs_modes(double nu, double e, const kinetic::Closures& cl, double k) {
    Eigen::ComplexEigenSolver<Eigen::Matrix4cd> es(hcs_matrix(nu, e, cl, k));
    if (es.info() != Eigen::Success) throw std::runtime_error("hcs_modes: eigen solver failed");
    HcsModes m;
    // The shear mode is the eigenvector along w_x (it decouples exactly).
    int shear = 0;
    double best = -1;
    for (int i = 0; i < 4; ++i) {
        const auto v = es.eigenvectors().col(i);
        const double share = std::norm(v(1)) / v.squaredNorm();
        if (share > best) best = share, shear = i;
    }
    m.shear = es.eigenvalues()(shear).real();
    int n = 0;
    for (int i = 0; i < 4; ++i)
        if (i != shear) m.longitudinal[n++] = es.eigenvalues()(i);
    std::sort(m.longitudinal.begin(), m.longitudinal.end(),
              [](auto a, auto b) { return a.real() > b.real(); });
    return m;
}

HcsCriticalSizes hcs_critical_sizes(double nu, double e, const kinetic::Closures& cl) {
    const auto l = linear_coefficients(nu, e, cl);
    const auto& c = l.c;
    const double K = l.dissipation, dK = l.dissipation_derivative;
    if (!(K > 0)) throw std::domain_error("hcs_critical_sizes: no cooling at e = 1");
    HcsCriticalSizes s;
    s.k_shear = std::sqrt(2.0 * K / c.eta);
    const double num = c.p * dK - c.p * K / nu - 0.5 * l.dc.p * K;
    const double den = l.dc.p * c.kappa - c.p * c.lambda;
    s.k_heat = std::sqrt(num / den);
    s.shear = 2.0 * pi / s.k_shear;
    s.heat = 2.0 * pi / s.k_heat;
    return s;
}

HcsCriticalSizes hcs_critical_sizes_numerical(double nu, double e, const kinetic::Closures& cl,
                                              double rel_tol) {
    HcsCriticalSizes s;
    s.k_shear =
        last_unstable_wavenumber([&](double k) { return hcs_modes(nu, e, cl, k).shear; }, rel_tol);
    s.k_heat = last_unstable_wavenumber(
        [&](double k) { return hcs_modes(nu, e, cl, k).longitudinal[0].real(); }, rel_tol);
    s.shear = 2.0 * pi / s.k_shear;
    s.heat = 2.0 * pi / s.k_heat;
    return s;
}

} // namespace gs::stability
