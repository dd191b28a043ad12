// Steady states of the 1D hydrodynamics: consistency with the steady-state theory of Section V
// (solved here by an independent shooting method), grid convergence, and the simplified model.
#include "core/paper_values.hpp"
#include "hydro_test_support.hpp"

#include "kinetic/jenkins_richman.hpp"
#include "kinetic/radial_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

using namespace gs::hydro;
using namespace gs::hydro::test;

namespace {

// Section V with uniform p = P_yy and tau = P_xy: theta = p / alpha(nu), alpha = p(nu) of the
// table (docs/paper-readings.md S1), du_x/dy = -2 tau / (eta theta^1/2), and the energy balance
//   dQ/dy = -2 tau^2 / (eta theta^1/2) + chi,   Q = -q_y = B(nu) dnu/dy,
//   B = theta^3/2 [lambda - kappa alpha'/alpha]  (from q = -kappa theta^1/2 theta' - lambda
//   theta^3/2 nu' with theta' = -theta alpha'/alpha nu'),
// i.e. d/dy[F dnu/dy] = G written as a first-order system.  Symmetric about y = 0
// (dnu/dy = 0 there); nu(0) is shot for the mass.  This is the test's own solver, written
// independently of src/steady (not available when this test was written).
struct SteadyTheory {
    double p, tau, e;
    double chi_factor = 2; // 2: Jenkins-Richman's chi (default), 1: the printed one

    struct Rates {
        double dnu, dq;
    };
    bool rates(double nu, double q, Rates& r) const {
        if (!(nu > 1e-6 && nu < 0.815)) return false;
        const auto c = gs::kinetic::jenkins_richman(nu, e, {});
        const auto dc = gs::kinetic::jenkins_richman_derivative(nu, e, {});
        const double g = gs::kinetic::radial_distribution(nu, e);
        const double theta = p / c.p, st = std::sqrt(theta);
        const double b = theta * st * (c.lambda - c.kappa * dc.p / c.p);
        const double chi = chi_factor * (1.0 - e * e) / std::sqrt(2.0 * std::numbers::pi) * nu *
                           nu * g * theta * st;
        r.dnu = q / b;
        r.dq = -2.0 * tau * tau / (c.eta * st) + chi;
        return true;
    }
    // nu on y = 0, h_out, 2 h_out, ... up to half_width (RK4 with `sub` steps per output step).
    bool profile(double nu0, double half_width, double h_out, std::vector<double>& out,
                 int sub = 20) const {
        out.assign(1, nu0);
        double nu = nu0, q = 0.0;
        const int n = static_cast<int>(half_width / h_out + 0.5);
        const double dy = h_out / sub;
        for (int i = 0; i < n; ++i) {
            for (int k = 0; k < sub; ++k) {
                Rates k1, k2, k3, k4;
                if (!rates(nu, q, k1)) return false;
                if (!rates(nu + 0.5 * dy * k1.dnu, q + 0.5 * dy * k1.dq, k2)) return false;
                if (!rates(nu + 0.5 * dy * k2.dnu, q + 0.5 * dy * k2.dq, k3)) return false;
                if (!rates(nu + dy * k3.dnu, q + dy * k3.dq, k4)) return false;
                nu += dy / 6.0 * (k1.dnu + 2 * k2.dnu + 2 * k3.dnu + k4.dnu);
                q += dy / 6.0 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq);
            }
            out.push_back(nu);
        }
        return true;
    }
    // Simpson-free trapezoid of nu over [0, half_width]; +inf when the profile blows up.
    double half_mass(double nu0, double half_width, double h_out) const {
        std::vector<double> f;
        if (!profile(nu0, half_width, h_out, f)) return INFINITY;
        double m = 0.0;
        for (std::size_t i = 1; i < f.size(); ++i)
            m += 0.5 * (f[i] + f[i - 1]) * h_out;
        return m;
    }
};

// Solves for nu(0) by bisection on the mass (the mass grows with nu(0)).
std::vector<double> shoot(const SteadyTheory& th, double half_mass, double half_width, double h,
                          double lo, double hi) {
    for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (th.half_mass(mid, half_width, h / 4) > half_mass ? hi : lo) = mid;
    }
    std::vector<double> f;
    th.profile(0.5 * (lo + hi), half_width, h, f);
    return f;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b,
                      std::size_t stride_b = 1) {
    double d = 0.0;
    for (std::size_t j = 0; j < a.size(); ++j)
        d = std::max(d, std::abs(a[j] - b[j * stride_b]));
    return d;
}

} // namespace

// The main consistency check between the two solvers: the steady state of the full hydro
// model is the Section V profile for the p and tau the hydro solution itself has.
TEST(HydroSteady, FullModelMatchesSteadyStateTheoryForItsOwnStresses) {
    // with each form of the collisional dissipation (the test's own solver writes chi out)
    for (auto form :
         {gs::kinetic::DissipationModel::jenkins_richman, gs::kinetic::DissipationModel::printed}) {
        SCOPED_TRACE(gs::kinetic::to_string(form));
        const auto r = steady_run(HydroModel::full, 1.0, 1.0, 4e6, form);
        const auto& s = r.summary;
        ASSERT_TRUE(s.steady) << s.residual_norm;
        // steady: uniform stresses (to round-off of the discrete fluxes)
        EXPECT_LT(s.p_yy_spread, 1e-8 * s.p_yy_mean);
        EXPECT_LT(s.p_xy_spread, 1e-8 * std::abs(s.p_xy_mean));
        const auto& d = r.profiles.back().profile;
        const int n = static_cast<int>(d.y.size()) - 1; // 180 intervals, centre node n/2
        SteadyTheory th{s.p_yy_mean, s.p_xy_mean, gs::paper::restitution};
        th.chi_factor = form == gs::kinetic::DissipationModel::printed ? 1.0 : 2.0;
        const std::vector<double> upper(d.nu.begin() + n / 2, d.nu.end()); // y = 0 .. 90
        double hydro_half_mass = 0.0;
        for (int j = n / 2; j < n; ++j)
            hydro_half_mass += 0.5 * (d.nu[j] + d.nu[j + 1]);
        const auto theory = shoot(th, hydro_half_mass, 90.0, 1.0, 0.01, 0.5);
        ASSERT_EQ(theory.size(), upper.size());
        const double peak = *std::max_element(d.nu.begin(), d.nu.end());
        const double diff = max_difference(upper, theory);
        EXPECT_LT(diff, 0.02 * peak)
            << "nu(0): hydro " << upper.front() << " theory " << theory.front();
        // the other form of chi does not fit this steady state
        SteadyTheory other = th;
        other.chi_factor = 3.0 - th.chi_factor;
        const auto wrong = shoot(other, hydro_half_mass, 90.0, 1.0, 0.01, 0.5);
        if (wrong.size() == upper.size()) {
            EXPECT_GT(max_difference(upper, wrong), 0.05 * peak);
        }
        // symmetric solution
        for (int j = 0; j <= n; ++j)
            EXPECT_NEAR(d.nu[j], d.nu[n - j], 1e-9);
        RecordProperty(std::string("steady_theory_max_dnu_over_peak_") +
                           gs::kinetic::to_string(form),
                       std::to_string(diff / peak));
    }
}

TEST(HydroSteady, GridRefinementChangesTheSteadyProfileLittle) {
    const auto a = steady_run(HydroModel::full, 1.0, 1.0);
    const auto b = steady_run(HydroModel::full, 0.5, 1.0);
    ASSERT_TRUE(a.summary.steady);
    ASSERT_TRUE(b.summary.steady);
    const auto& pa = a.profiles.back().profile.nu;
    const auto& pb = b.profiles.back().profile.nu;
    ASSERT_EQ(pb.size(), 2 * pa.size() - 1);
    const double peak = *std::max_element(pa.begin(), pa.end());
    EXPECT_LT(max_difference(pa, pb, 2), 0.02 * peak);
}

// The steady equations of the simplified model are those of the full model once the lambda
// heat flux (and the div-u part of chi, zero when u_y = 0) are kept: the full steady state is
// then a steady state of the simplified model and it stays there.  With the paper's reduction
// (lambda dropped) it is not: the lambda flux is part of the steady heat balance.
TEST(HydroSteady, SimplifiedModelSharesTheFullSteadyStateOnlyWithTheLambdaFlux) {
    const auto full = steady_run(HydroModel::full, 1.0, 1.0);
    ASSERT_TRUE(full.summary.steady);
    HydroParameters p = paper_parameters(HydroModel::simplified, IntegratorKind::cvode, 1.0);
    const auto f = full.profiles.back().profile;
    for (bool keep : {true, false}) {
        p.physics.simplified_keeps_inelastic_gradients = keep;
        HydroSystem sys(p.model, p.grid, p.physics);
        auto y = sys.pack(f);
        std::vector<double> rate(y.size());
        ASSERT_TRUE(sys.rhs(y.data(), rate.data()));
        const double res = sys.residual_norm(rate.data());
        if (keep) {
            EXPECT_LT(res, 1e-10);
            p.output_times = {20.0, 5020.0};
            p.report_interval = 500.0;
            const auto r = run_hydro(p, f);
            const double peak = full.summary.nu_peak;
            EXPECT_LT(max_difference(r.profiles.back().profile.nu, f.nu), 1e-3 * peak);
        } else {
            EXPECT_GT(res, 1e-8); // the lambda flux is missing from the heat balance
        }
    }
}
