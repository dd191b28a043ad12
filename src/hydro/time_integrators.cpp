#include "hydro/time_integrators.hpp"

#include <cmath>
#include <stdexcept>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <fmt/format.h>

namespace gs::hydro {

const char* to_string(IntegratorKind k) {
    return k == IntegratorKind::rk4 ? "rk4" : "cvode";
}
std::optional<IntegratorKind> parse_integrator_kind(std::string_view name) {
    for (auto k : {IntegratorKind::rk4, IntegratorKind::cvode})
        if (name == to_string(k)) return k;
    return std::nullopt;
}

namespace {

// Classical fourth-order Runge-Kutta at a fixed step (the paper's scheme).  The last step
// before t_target is shortened so that reports fall on the requested times.
class Rk4 final : public TimeIntegrator {
  public:
    Rk4(const HydroSystem& sys, double dt, double t0, std::vector<double> y0) : sys_(sys), dt_(dt) {
        if (!(dt > 0.0)) throw std::invalid_argument("rk4: time step must be positive");
        t_ = t0;
        y_ = std::move(y0);
        const std::size_t n = y_.size();
        for (auto* v : {&k1_, &k2_, &k3_, &k4_, &tmp_})
            v->assign(n, 0.0);
    }

    AdvanceStatus advance_to(double t_target) override {
        while (t_target - t_ > 1e-9 * dt_) {
            double dt = dt_;
            const double remaining = t_target - t_;
            // Land on t_target: take the remainder as the last step (merged if it is tiny).
            if (remaining < 1.5 * dt_ && remaining > dt_ * (1.0 + 1e-9)) dt = 0.5 * remaining;
            if (remaining <= dt_ * (1.0 + 1e-9)) dt = remaining;
            std::string why;
            if (!step(dt, why)) {
                message_ = fmt::format(
                    "explicit RK4 (dt = {}) became unstable at t = {:.6g} after {} steps: {}; "
                    "rerun with the stiff integrator (--integrator cvode, or hydro.integrator = "
                    "\"cvode\")",
                    dt_, t_, steps_, why);
                return AdvanceStatus::unstable;
            }
        }
        return AdvanceStatus::ok;
    }

  private:
    bool step(double dt, std::string& why) {
        const std::size_t n = y_.size();
        if (!sys_.rhs(y_.data(), k1_.data(), &why)) return false;
        for (std::size_t i = 0; i < n; ++i)
            tmp_[i] = y_[i] + 0.5 * dt * k1_[i];
        if (!sys_.rhs(tmp_.data(), k2_.data(), &why)) return false;
        for (std::size_t i = 0; i < n; ++i)
            tmp_[i] = y_[i] + 0.5 * dt * k2_[i];
        if (!sys_.rhs(tmp_.data(), k3_.data(), &why)) return false;
        for (std::size_t i = 0; i < n; ++i)
            tmp_[i] = y_[i] + dt * k3_[i];
        if (!sys_.rhs(tmp_.data(), k4_.data(), &why)) return false;
        for (std::size_t i = 0; i < n; ++i)
            tmp_[i] = y_[i] + dt / 6.0 * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
        if (!sys_.valid(tmp_.data(), &why)) return false;
        y_.swap(tmp_);
        t_ += dt;
        ++steps_;
        return true;
    }

    const HydroSystem& sys_;
    double dt_;
    std::vector<double> k1_, k2_, k3_, k4_, tmp_;
};

// CVODE BDF with Newton iterations and a banded difference-quotient Jacobian (the field part of
// the Jacobian is exactly banded).  The running integrals of the energy budget are kept out of
// CVODE: their rows of the Jacobian are dense (an approximate band row there breaks the
// budget's linear invariant), so they are integrated after each internal step by 3-point
// Gauss-Legendre quadrature of their rates along CVODE's interpolating polynomial of that step
// (CVodeGetDky).  The budget then closes to the local error of the BDF solution.  (Plain CVODE,
// not CVODES: other granshear modules link libsundials_cvode, and the two libraries export the
// same symbols.)
class Cvode final : public TimeIntegrator {
  public:
    Cvode(const HydroSystem& sys, const IntegratorSettings& s, double t0, std::vector<double> y0)
        : sys_(sys) {
        t_ = t0;
        y_ = std::move(y0);
        nf_ = sys.field_size();
        const auto n = static_cast<sunindextype>(nf_);
        rate_.assign(y_.size(), 0.0);
        check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
        y_nv_ = N_VNew_Serial(n, ctx_);
        dky_nv_ = N_VNew_Serial(n, ctx_);
        if (!y_nv_ || !dky_nv_) throw std::runtime_error("cvode: N_VNew_Serial failed");
        std::copy(y_.begin(), y_.begin() + nf_, N_VGetArrayPointer(y_nv_));
        mem_ = CVodeCreate(CV_BDF, ctx_);
        if (!mem_) throw std::runtime_error("cvode: CVodeCreate failed");
        check(CVodeInit(mem_, &Cvode::rhs_callback, t0, y_nv_), "CVodeInit");
        check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
        check(CVodeSStolerances(mem_, s.relative_tolerance, s.absolute_tolerance),
              "CVodeSStolerances");
        const sunindextype bw = sys.bandwidth();
        matrix_ = SUNBandMatrix(n, bw, bw, ctx_);
        solver_ = SUNLinSol_Band(y_nv_, matrix_, ctx_);
        if (!matrix_ || !solver_) throw std::runtime_error("cvode: band matrix/solver failed");
        check(CVodeSetLinearSolver(mem_, solver_, matrix_), "CVodeSetLinearSolver");
        check(CVodeSetMaxErrTestFails(mem_, 20), "CVodeSetMaxErrTestFails");
        check(CVodeSetMaxConvFails(mem_, 50), "CVodeSetMaxConvFails");
        // CVODE's own warnings go nowhere: failures are reported through message().
        check(CVodeSetErrHandlerFn(mem_, &Cvode::silent_errors, nullptr), "CVodeSetErrHandlerFn");
        max_steps_ = s.max_steps_per_interval;
    }
    ~Cvode() override {
        if (mem_) CVodeFree(&mem_);
        if (solver_) SUNLinSolFree(solver_);
        if (matrix_) SUNMatDestroy(matrix_);
        if (y_nv_) N_VDestroy(y_nv_);
        if (dky_nv_) N_VDestroy(dky_nv_);
        if (ctx_) SUNContext_Free(&ctx_);
    }

    AdvanceStatus advance_to(double t_target) override {
        if (t_target <= t_) return AdvanceStatus::ok;
        check(CVodeSetStopTime(mem_, t_target), "CVodeSetStopTime");
        long taken = 0;
        while (t_ < t_target) {
            sunrealtype tret = t_;
            const int flag = CVode(mem_, t_target, y_nv_, &tret, CV_ONE_STEP);
            if (flag < 0 || ++taken > max_steps_) {
                message_ = fmt::format(
                    "CVODE failed at t = {:.6g} ({}){}", t_,
                    flag < 0 ? CVodeGetReturnFlagName(flag) : "too many steps",
                    last_reason_.empty() ? "" : "; last rejected state: " + last_reason_);
                // The state stays that of the last successful step (copied below each step).
                return AdvanceStatus::failed;
            }
            if (!integrate_budget(t_, tret)) {
                message_ = fmt::format("CVODE: the interpolated state left the model's domain "
                                       "between t = {:.6g} and {:.6g}",
                                       t_, tret);
                return AdvanceStatus::failed;
            }
            const double* p = N_VGetArrayPointer(y_nv_);
            std::copy(p, p + nf_, y_.begin());
            t_ = tret;
            ++steps_;
        }
        return AdvanceStatus::ok;
    }

  private:
    // 3-point Gauss-Legendre quadrature of the running-integral rates over [ta, tb] along the
    // step's interpolating polynomial.
    bool integrate_budget(double ta, double tb) {
        static const double node[3] = {-0.7745966692414833770, 0.0, 0.7745966692414833770};
        static const double weight[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
        const double mid = 0.5 * (ta + tb), half = 0.5 * (tb - ta);
        const std::size_t nq = y_.size() - nf_;
        std::vector<double> sum(nq, 0.0);
        for (int k = 0; k < 3; ++k) {
            if (CVodeGetDky(mem_, mid + half * node[k], 0, dky_nv_) < 0) return false;
            if (!sys_.rhs(N_VGetArrayPointer(dky_nv_), rate_.data())) return false;
            for (std::size_t i = 0; i < nq; ++i)
                sum[i] += weight[k] * rate_[nf_ + i];
        }
        for (std::size_t i = 0; i < nq; ++i)
            y_[nf_ + i] += half * sum[i];
        return true;
    }
    // HydroSystem::rhs reads only the fields and writes fields and running integrals.
    static int rhs_callback(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
        auto* self = static_cast<Cvode*>(user);
        std::string why;
        // A state outside the model's domain is a recoverable error: CVODE retries a
        // smaller step.
        if (!self->sys_.rhs(N_VGetArrayPointer(y), self->rate_.data(), &why)) {
            self->last_reason_ = why;
            return 1;
        }
        std::copy(self->rate_.begin(), self->rate_.begin() + self->nf_, N_VGetArrayPointer(ydot));
        return 0;
    }
    static void silent_errors(int, const char*, const char*, char*, void*) {}
    static void check(int flag, const char* what) {
        if (flag < 0) throw std::runtime_error(fmt::format("cvode: {} failed ({})", what, flag));
    }

    const HydroSystem& sys_;
    SUNContext ctx_ = nullptr;
    N_Vector y_nv_ = nullptr, dky_nv_ = nullptr;
    std::size_t nf_ = 0;
    std::vector<double> rate_;
    void* mem_ = nullptr;
    SUNMatrix matrix_ = nullptr;
    SUNLinearSolver solver_ = nullptr;
    long max_steps_ = 0;
    std::string last_reason_;
};

} // namespace

std::unique_ptr<TimeIntegrator> make_integrator(const HydroSystem& system,
                                                const IntegratorSettings& settings, double t0,
                                                std::vector<double> y0) {
    if (y0.size() != system.state_size())
        throw std::invalid_argument("make_integrator: state size does not match the system");
    if (settings.kind == IntegratorKind::rk4)
        return std::make_unique<Rk4>(system, settings.time_step, t0, std::move(y0));
    if (system.grid().periodic())
        throw std::invalid_argument("cvode: its banded Jacobian does not cover the seam of a "
                                    "periodic domain; use rk4");
    return std::make_unique<Cvode>(system, settings, t0, std::move(y0));
}

} // namespace gs::hydro
