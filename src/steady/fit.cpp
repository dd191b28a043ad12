#include "steady/fit.hpp"

#include "core/error.hpp"
#include "steady/steady_equation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

namespace gs::steady {

ProfileSample sample_profile(const SteadyProfile& pr, const std::vector<double>& ys) {
    ProfileSample s;
    const SteadyEquation eq(pr.summary.restitution, pr.summary.epsilon, pr.summary.closures);
    const std::size_t n = pr.y.size();
    const double y0 = pr.y.front(), dy = (pr.y.back() - pr.y.front()) / double(n - 1);
    for (double y : ys) {
        if (!(y >= y0 - 1e-9 * std::abs(y0) && y <= pr.y.back() + 1e-9 * std::abs(y0)))
            throw InputError(fmt::format("steady fit: y = {} lies outside the channel [{}, {}]", y,
                                         y0, pr.y.back()));
        std::size_t i = std::min<std::size_t>(std::size_t(std::max(0.0, (y - y0) / dy)), n - 2);
        const double h = pr.y[i + 1] - pr.y[i], t = std::clamp((y - pr.y[i]) / h, 0.0, 1.0);
        const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
        const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
        auto hermite = [&](const std::vector<double>& f, const std::vector<double>& df) {
            return h00 * f[i] + h10 * h * df[i] + h01 * f[i + 1] + h11 * h * df[i + 1];
        };
        const double nu = hermite(pr.nu, pr.dnu_dy);
        s.nu.push_back(nu);
        s.theta.push_back(pr.summary.pressure / eq.alpha(nu));
        s.u_x.push_back(hermite(pr.u_x, pr.du_x_dy));
    }
    return s;
}

namespace {

double rms(const Eigen::VectorXd& v) {
    return v.size() ? std::sqrt(v.squaredNorm() / v.size()) : 0;
}

struct Model {
    const MeasuredProfile& data;
    SteadyParameters params;
    double sign; // sign of tau
    double sigma[3];
    int solves = 0;
    // Parameters q = (ln p, ln |tau|).
    SteadyProfile solve(const Eigen::Vector2d& q) {
        SteadyParameters p = params;
        p.pressure = std::exp(q[0]);
        p.shear_stress = sign * std::exp(q[1]);
        ++solves;
        SteadyProfile pr = solve_steady(p);
        params.centre_fraction_guess = pr.summary.nu_center; // warm start the next solve
        return pr;
    }
    // Raw differences model - data, stacked [nu; theta; u_x].
    Eigen::VectorXd differences(const SteadyProfile& pr) const {
        const ProfileSample s = sample_profile(pr, data.y);
        const std::size_t n = data.y.size();
        Eigen::VectorXd d(3 * n);
        for (std::size_t i = 0; i < n; ++i) {
            d[i] = s.nu[i] - data.nu[i];
            d[n + i] = s.theta[i] - data.theta[i];
            d[2 * n + i] = s.u_x[i] - data.u_x[i];
        }
        return d;
    }
    Eigen::VectorXd weighted(const Eigen::VectorXd& d) const {
        const std::size_t n = data.y.size();
        Eigen::VectorXd r = d;
        const bool given = !data.nu_error.empty();
        for (std::size_t i = 0; i < n; ++i) {
            r[i] /= given ? data.nu_error[i] : sigma[0];
            r[n + i] /= given ? data.theta_error[i] : sigma[1];
            r[2 * n + i] /= given ? data.u_x_error[i] : sigma[2];
        }
        return r;
    }
};

void validate(const MeasuredProfile& d) {
    const std::size_t n = d.y.size();
    if (n < 4) throw InputError(fmt::format("steady fit: {} points (need at least 4)", n));
    if (d.nu.size() != n || d.theta.size() != n || d.u_x.size() != n)
        throw InputError("steady fit: columns y, nu, theta, u_x differ in length");
    const bool any_err = !d.nu_error.empty() || !d.theta_error.empty() || !d.u_x_error.empty();
    if (any_err) {
        if (d.nu_error.size() != n || d.theta_error.size() != n || d.u_x_error.size() != n)
            throw InputError("steady fit: give all three error columns (nu_err, theta_err, "
                             "u_x_err) or none");
        for (std::size_t i = 0; i < n; ++i)
            if (!(d.nu_error[i] > 0 && d.theta_error[i] > 0 && d.u_x_error[i] > 0))
                throw InputError(fmt::format("steady fit: error at row {} is not positive", i));
    }
}

} // namespace

SteadyFit fit_steady_profile(const MeasuredProfile& data, const SteadyParameters& start) {
    validate(data);
    const std::size_t n = data.y.size();
    Model m{data, start, start.shear_stress < 0 ? -1.0 : 1.0, {1, 1, 1}};
    // Initial per-quantity scales: the RMS of each measured column.
    auto col_rms = [](const std::vector<double>& v) {
        double s = 0;
        for (double x : v)
            s += x * x;
        return std::sqrt(s / v.size());
    };
    m.sigma[0] = std::max(col_rms(data.nu), 1e-300);
    m.sigma[1] = std::max(col_rms(data.theta), 1e-300);
    m.sigma[2] = std::max(col_rms(data.u_x), 1e-300);
    const bool given = !data.nu_error.empty();

    Eigen::Vector2d q(std::log(start.pressure), std::log(std::abs(start.shear_stress)));
    SteadyProfile pr = m.solve(q);
    Eigen::VectorXd d = m.differences(pr);
    SteadyFit fit;
    Eigen::Matrix2d JtJ = Eigen::Matrix2d::Identity();
    Eigen::MatrixXd J(3 * n, 2);
    const int stages = given ? 1 : 3; // reweighting passes when errors are not given
    for (int stage = 0; stage < stages; ++stage) {
        if (stage > 0) { // weights: each quantity's residual RMS at the current fit
            m.sigma[0] = std::max(rms(d.segment(0, n)), 1e-12 * m.sigma[0]);
            m.sigma[1] = std::max(rms(d.segment(n, n)), 1e-12 * m.sigma[1]);
            m.sigma[2] = std::max(rms(d.segment(2 * n, n)), 1e-12 * m.sigma[2]);
        }
        double lambda = 1e-3;
        Eigen::VectorXd r = m.weighted(d);
        double cost = r.squaredNorm();
        for (int it = 0; it < 40; ++it) {
            ++fit.iterations;
            // Forward-difference Jacobian in (ln p, ln|tau|).
            for (int k = 0; k < 2; ++k) {
                Eigen::Vector2d qk = q;
                const double step = 1e-5;
                qk[k] += step;
                J.col(k) = (m.weighted(m.differences(m.solve(qk))) - r) / step;
            }
            JtJ = J.transpose() * J;
            const Eigen::Vector2d g = J.transpose() * r;
            bool improved = false;
            for (int tries = 0; tries < 12 && !improved; ++tries) {
                Eigen::Matrix2d Aug = JtJ;
                Aug.diagonal() *= 1 + lambda;
                const Eigen::Vector2d dq = -Aug.ldlt().solve(g);
                const Eigen::Vector2d qn = q + dq.cwiseMax(-1.0).cwiseMin(1.0);
                SteadyProfile pn;
                try {
                    pn = m.solve(qn);
                } catch (const std::runtime_error&) {
                    lambda *= 10;
                    continue;
                }
                const Eigen::VectorXd dn = m.differences(pn);
                const Eigen::VectorXd rn = m.weighted(dn);
                const double cn = rn.squaredNorm();
                if (cn < cost) {
                    improved = true;
                    const double rel = (cost - cn) / cost;
                    const double step = dq.norm();
                    q = qn;
                    pr = std::move(pn);
                    d = dn;
                    r = rn;
                    cost = cn;
                    lambda = std::max(lambda * 0.3, 1e-9);
                    if (rel < 1e-10 || step < 1e-9) it = 1000; // converged
                } else {
                    lambda *= 10;
                }
            }
            if (!improved) break; // no descent: at the minimum within rounding
        }
    }
    fit.converged = true;
    fit.points = int(n);
    const Eigen::VectorXd r = m.weighted(d);
    const int dof = int(3 * n) - 2;
    fit.chi2_per_dof = r.squaredNorm() / dof;
    // Covariance of (ln p, ln|tau|); with estimated weights chi2/dof = 1 by construction,
    // with given errors it is scaled by chi2/dof when that exceeds 1.
    Eigen::Matrix2d cov = JtJ.inverse();
    if (given)
        cov *= std::max(1.0, fit.chi2_per_dof);
    else
        cov *= fit.chi2_per_dof;
    fit.pressure = std::exp(q[0]);
    fit.shear_stress = m.sign * std::exp(q[1]);
    fit.pressure_error = fit.pressure * std::sqrt(cov(0, 0));
    fit.shear_stress_error = std::abs(fit.shear_stress) * std::sqrt(cov(1, 1));
    fit.correlation = cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1));
    fit.rms_nu = rms(d.segment(0, n));
    fit.rms_theta = rms(d.segment(n, n));
    fit.rms_u_x = rms(d.segment(2 * n, n));
    fit.sigma_nu = m.sigma[0];
    fit.sigma_theta = m.sigma[1];
    fit.sigma_u_x = m.sigma[2];
    fit.weighting = given ? "given errors" : "per-quantity residual RMS (iterated)";
    fit.profile = std::move(pr);
    return fit;
}

} // namespace gs::steady
