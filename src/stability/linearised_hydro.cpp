#include "stability/linearised_hydro.hpp"

#include "kinetic/jenkins_richman.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

namespace gs::stability {

using hydro::HydroSystem;

namespace {
constexpr double pi = std::numbers::pi;
}

double LinearisedHydro::node_uy(const std::vector<double>& s, int j) const {
    const auto& g = sys_.grid();
    const int N = g.intervals;
    double vl, vr;
    if (g.periodic()) {
        vl = s[HydroSystem::index_face_uy(j > 0 ? j - 1 : N - 1)];
        vr = s[HydroSystem::index_face_uy(j)];
    } else {
        vl = j > 0 ? s[HydroSystem::index_face_uy(j - 1)] : -s[HydroSystem::index_face_uy(0)];
        vr = j < N ? s[HydroSystem::index_face_uy(j)] : -s[HydroSystem::index_face_uy(N - 1)];
    }
    return 0.5 * (vl + vr);
}

std::vector<double> LinearisedHydro::to_conservative(const std::vector<double>& prim) const {
    std::vector<double> s(sys_.state_size(), 0.0);
    for (int f = 0; f < sys_.grid().intervals; ++f)
        s[HydroSystem::index_face_uy(f)] = prim[HydroSystem::index_face_uy(f)];
    for (int j = 0; j < sys_.grid().nodes(); ++j) {
        const double nu = prim[HydroSystem::index_nu(j)], ux = prim[HydroSystem::index_a(j)];
        const double th = prim[HydroSystem::index_b(j)], uy = node_uy(prim, j);
        s[HydroSystem::index_nu(j)] = nu;
        s[HydroSystem::index_a(j)] = nu * ux;
        s[HydroSystem::index_b(j)] = 0.5 * nu * (ux * ux + uy * uy + th);
    }
    return s;
}

void LinearisedHydro::primitive_rate(const std::vector<double>& prim,
                                     std::vector<double>& rate) const {
    const auto s = to_conservative(prim);
    std::vector<double> r(sys_.state_size());
    std::string why;
    if (!sys_.rhs(s.data(), r.data(), &why))
        throw std::runtime_error("linearised hydro: state outside the model: " + why);
    rate.assign(n_, 0.0);
    for (int f = 0; f < sys_.grid().intervals; ++f)
        rate[HydroSystem::index_face_uy(f)] = r[HydroSystem::index_face_uy(f)];
    for (int j = 0; j < sys_.grid().nodes(); ++j) {
        const double nu = prim[HydroSystem::index_nu(j)], ux = prim[HydroSystem::index_a(j)];
        const double th = prim[HydroSystem::index_b(j)], uy = node_uy(prim, j);
        const double dnu = r[HydroSystem::index_nu(j)];
        const double dux = (r[HydroSystem::index_a(j)] - ux * dnu) / nu;
        const double duy = node_uy(r, j);
        const double dth = (2.0 * r[HydroSystem::index_b(j)] - (ux * ux + uy * uy + th) * dnu -
                            2.0 * nu * (ux * dux + uy * duy)) /
                           nu;
        rate[HydroSystem::index_nu(j)] = dnu;
        rate[HydroSystem::index_a(j)] = dux;
        rate[HydroSystem::index_b(j)] = dth;
    }
}

LinearisedHydro::LinearisedHydro(const HydroSystem& system, const std::vector<double>& state)
    : sys_(system), n_(system.field_size()) {
    if (system.model() != hydro::HydroModel::full)
        throw std::invalid_argument("linearised hydro: the full model only");
    const auto f = system.unpack(state.data());
    base_.assign(n_, 0.0);
    for (int fc = 0; fc < system.grid().intervals; ++fc) {
        const double v = state[HydroSystem::index_face_uy(fc)];
        if (v != 0.0) throw std::invalid_argument("linearised hydro: the base must have u_y = 0");
    }
    double theta_mean = 0, nu_mean = 0;
    for (int j = 0; j < system.grid().nodes(); ++j) {
        base_[HydroSystem::index_nu(j)] = f.nu[j];
        base_[HydroSystem::index_a(j)] = f.u_x[j];
        base_[HydroSystem::index_b(j)] = f.theta[j];
        theta_mean += f.theta[j];
        nu_mean += f.nu[j];
    }
    theta_mean /= system.grid().nodes();
    nu_mean /= system.grid().nodes();
    // Central differences, steps relative to each variable's scale (nu, the wall speed or
    // the base velocity range, theta, theta^(1/2) for u_y).
    double u_scale = std::abs(system.parameters().wall_velocity);
    for (double u : f.u_x)
        u_scale = std::max(u_scale, std::abs(u));
    if (!(u_scale > 0)) u_scale = std::sqrt(theta_mean);
    auto step = [&](std::size_t i) {
        const std::size_t k = i % 4;
        const double scale = k == 0   ? nu_mean
                             : k == 1 ? u_scale
                             : k == 2 ? theta_mean
                                      : std::sqrt(theta_mean);
        return 1e-6 * scale;
    };
    jac_.setZero(n_, n_);
    std::vector<double> xp = base_, rp, rm;
    for (std::size_t i = 0; i < n_; ++i) {
        const double d = step(i);
        xp[i] = base_[i] + d;
        primitive_rate(xp, rp);
        xp[i] = base_[i] - d;
        primitive_rate(xp, rm);
        xp[i] = base_[i];
        for (std::size_t r = 0; r < n_; ++r)
            jac_(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(i)) =
                (rp[r] - rm[r]) / (2.0 * d);
    }
    mass_.setZero(n_);
    const auto& g = system.grid();
    for (int j = 0; j < g.nodes(); ++j) {
        mass_(HydroSystem::index_nu(j)) = 1.0;
        mass_(HydroSystem::index_a(j)) = f.nu[j];
        mass_(HydroSystem::index_b(j)) = 0.5 * f.nu[j];
    }
    for (int fc = 0; fc < g.intervals; ++fc) {
        const int r = g.periodic() && fc == g.intervals - 1 ? 0 : fc + 1;
        mass_(HydroSystem::index_face_uy(fc)) = 0.5 * (f.nu[fc] + f.nu[r]);
    }
}

// A_x(k_x) of docs/stability.md section 4 (the B-form: multiply d/dt by B).
Eigen::MatrixXcd LinearisedHydro::x_terms(double kx) const {
    using cd = std::complex<double>;
    const auto& g = sys_.grid();
    const auto& par = sys_.parameters();
    const double e = par.restitution, h = g.spacing(), k2 = kx * kx;
    const cd ik(0.0, kx);
    const int N = g.intervals, nodes = g.nodes();
    const bool periodic = g.periodic();
    const double seam = g.boundary == hydro::HydroBoundary::sheared_periodic
                            ? par.shear_rate * g.channel_width
                            : 0.0;
    struct Node {
        double nu, u, th, st, p, dp, xi, eta, deta, kappa, lambda, C, E;
    };
    std::vector<Node> nd(nodes);
    for (int j = 0; j < nodes; ++j) {
        auto& q = nd[j];
        q.nu = base_[HydroSystem::index_nu(j)];
        q.u = base_[HydroSystem::index_a(j)];
        q.th = base_[HydroSystem::index_b(j)];
        q.st = std::sqrt(q.th);
        const auto c = kinetic::jenkins_richman(q.nu, e, par.closures);
        const auto dc = kinetic::jenkins_richman_derivative(q.nu, e, par.closures);
        q.p = c.p, q.dp = dc.p, q.xi = c.xi, q.eta = c.eta, q.deta = dc.eta, q.kappa = c.kappa;
        q.lambda = c.lambda;
        q.C = kinetic::collisional_dissipation_coefficient(q.nu, e, par.closures);
        q.E = c.eta * q.st; // eta theta^(1/2)
    }
    auto nu_i = [](int j) { return static_cast<Eigen::Index>(HydroSystem::index_nu(j)); };
    auto a_i = [](int j) { return static_cast<Eigen::Index>(HydroSystem::index_a(j)); };
    auto t_i = [](int j) { return static_cast<Eigen::Index>(HydroSystem::index_b(j)); };
    auto v_i = [](int f) { return static_cast<Eigen::Index>(HydroSystem::index_face_uy(f)); };
    auto right = [&](int f) { return periodic && f == N - 1 ? 0 : f + 1; };
    // Base on the faces: x-velocity seen from the left node (seam shift), its difference,
    // the shear stress tau_f = -(1/4)(E_l + E_r) U'_f of the 1D scheme.
    auto face_u = [&](int f) { return 0.5 * (nd[f].u + nd[right(f)].u + (f == N - 1 ? seam : 0)); };
    auto face_du = [&](int f) { return (nd[right(f)].u + (f == N - 1 ? seam : 0) - nd[f].u) / h; };
    auto face_E = [&](int f) { return 0.5 * (nd[f].E + nd[right(f)].E); };
    auto face_tau = [&](int f) { return -0.5 * face_E(f) * face_du(f); };

    const auto n = static_cast<Eigen::Index>(n_);
    Eigen::MatrixXcd A = Eigen::MatrixXcd::Zero(n, n);
    // nodes
    for (int j = 0; j < nodes; ++j) {
        const auto& q = nd[j];
        const double w = g.weight(j);
        const bool has_left = periodic || j > 0, has_right = periodic || j < N;
        const int fl = j > 0 ? j - 1 : N - 1, fr = j;
        // continuity: -i k_x (U n + nu a)
        A(nu_i(j), nu_i(j)) += -ik * q.u;
        A(nu_i(j), a_i(j)) += -ik * q.nu;
        // x-momentum
        A(a_i(j), a_i(j)) += -ik * q.nu * q.u - k2 * (q.xi + q.eta) * q.st;
        A(a_i(j), nu_i(j)) += -ik * q.dp * q.th;
        A(a_i(j), t_i(j)) += -ik * q.p;
        //   + i k_x xi Theta^(1/2) (d_y v)_node, mirror faces at the walls
        const cd bulk = ik * q.xi * q.st / h;
        if (periodic) {
            A(a_i(j), v_i(fr)) += bulk;
            A(a_i(j), v_i(fl)) -= bulk;
        } else if (j == 0) {
            A(a_i(j), v_i(0)) += 2.0 * bulk;
        } else if (j == N) {
            A(a_i(j), v_i(N - 1)) -= 2.0 * bulk;
        } else {
            A(a_i(j), v_i(fr)) += bulk;
            A(a_i(j), v_i(fl)) -= bulk;
        }
        //   + i k_x d_y((eta/2) Theta^(1/2) v): face fluxes G_f = (1/2) <E>_f v_f, 0 at walls
        if (has_right) A(a_i(j), v_i(fr)) += ik * 0.5 * face_E(fr) / (w * h);
        if (has_left) A(a_i(j), v_i(fl)) -= ik * 0.5 * face_E(fl) / (w * h);
        // energy
        A(t_i(j), t_i(j)) += -ik * 0.5 * q.nu * q.u - k2 * q.kappa * q.st;
        A(t_i(j), nu_i(j)) += -k2 * q.lambda * q.th * q.st;
        A(t_i(j), a_i(j)) += -ik * q.p * q.th + ik * 3.0 * std::sqrt(pi / 2.0) * q.C * q.th;
        //   -2 i k_x tau v, each face's share (h/2) to each of its nodes
        if (has_right) A(t_i(j), v_i(fr)) += -ik * face_tau(fr) / w;
        if (has_left) A(t_i(j), v_i(fl)) += -ik * face_tau(fl) / w;
    }
    // faces: y-momentum
    for (int f = 0; f < N; ++f) {
        const int l = f, r = right(f);
        const double nuf = 0.5 * (nd[l].nu + nd[r].nu), du = face_du(f);
        A(v_i(f), v_i(f)) += -ik * nuf * face_u(f) - k2 * 0.5 * face_E(f);
        // -i k_x dP_xy^(0): dP = -(1/4)(dE_l + dE_r) U'_f - (1/4)(E_l + E_r)(a_r - a_l)/h
        for (int m : {l, r}) {
            const auto& q = nd[m];
            A(v_i(f), nu_i(m)) += ik * 0.25 * q.deta * q.st * du;
            A(v_i(f), t_i(m)) += ik * 0.25 * q.eta / (2.0 * q.st) * du;
        }
        A(v_i(f), a_i(r)) += ik * 0.5 * face_E(f) / h;
        A(v_i(f), a_i(l)) -= ik * 0.5 * face_E(f) / h;
        // + i k_x d_y(xi Theta^(1/2) a)
        A(v_i(f), a_i(r)) += ik * nd[r].xi * nd[r].st / h;
        A(v_i(f), a_i(l)) -= ik * nd[l].xi * nd[l].st / h;
    }
    return A;
}

Eigen::MatrixXcd LinearisedHydro::operator_at(double kx) const {
    Eigen::MatrixXcd L = jac_.cast<std::complex<double>>();
    if (kx != 0.0) L += mass_.cwiseInverse().asDiagonal() * x_terms(kx);
    return L;
}

} // namespace gs::stability
