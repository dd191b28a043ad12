#include "hydro/time_integrators.hpp"

#include <cmath>
#include <stdexcept>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include <fmt/format.h>

namespace gs::hydro {

const char* to_string(IntegratorKind k) {
    return k == IntegratorKind::rk4 ? "rk4" : "cvode";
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
// the Jacobian is exactly banded).  The running integrals of the energy budget are CVODE
// quadratures (the CVODES variant of the solver): they are integrated by the same BDF formula
// from the converged fields but kept out of the Newton system, whose band could not hold their
// dense Jacobian rows (an approximate row there breaks the budget's linear invariant).
class Cvode final : public TimeIntegrator {
  public:
    Cvode(const HydroSystem& sys, const IntegratorSettings& s, double t0, std::vector<double> y0)
        : sys_(sys) {
        t_ = t0;
        y_ = std::move(y0);
        nf_ = sys.field_size();
        const auto n = static_cast<sunindextype>(nf_);
        const auto nq = static_cast<sunindextype>(y_.size() - nf_);
        rate_.assign(y_.size(), 0.0);
        check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
        y_nv_ = N_VNew_Serial(n, ctx_);
        q_nv_ = N_VNew_Serial(nq, ctx_);
        if (!y_nv_ || !q_nv_) throw std::runtime_error("cvode: N_VNew_Serial failed");
        std::copy(y_.begin(), y_.begin() + nf_, N_VGetArrayPointer(y_nv_));
        std::copy(y_.begin() + nf_, y_.end(), N_VGetArrayPointer(q_nv_));
        mem_ = CVodeCreate(CV_BDF, ctx_);
        if (!mem_) throw std::runtime_error("cvode: CVodeCreate failed");
        check(CVodeInit(mem_, &Cvode::rhs_callback, t0, y_nv_), "CVodeInit");
        check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
        check(CVodeSStolerances(mem_, s.relative_tolerance, s.absolute_tolerance),
              "CVodeSStolerances");
        check(CVodeQuadInit(mem_, &Cvode::quadrature_callback, q_nv_), "CVodeQuadInit");
        check(CVodeSetQuadErrCon(mem_, SUNFALSE), "CVodeSetQuadErrCon");
        const sunindextype bw = sys.bandwidth();
        matrix_ = SUNBandMatrix(n, bw, bw, ctx_);
        solver_ = SUNLinSol_Band(y_nv_, matrix_, ctx_);
        if (!matrix_ || !solver_) throw std::runtime_error("cvode: band matrix/solver failed");
        check(CVodeSetLinearSolver(mem_, solver_, matrix_), "CVodeSetLinearSolver");
        check(CVodeSetMaxNumSteps(mem_, s.max_steps_per_interval), "CVodeSetMaxNumSteps");
        check(CVodeSetMaxErrTestFails(mem_, 20), "CVodeSetMaxErrTestFails");
        check(CVodeSetMaxConvFails(mem_, 50), "CVodeSetMaxConvFails");
        // CVODE's own warnings go nowhere: failures are reported through message().
        check(CVodeSetErrHandlerFn(mem_, &Cvode::silent_errors, nullptr), "CVodeSetErrHandlerFn");
    }
    ~Cvode() override {
        if (mem_) CVodeFree(&mem_);
        if (solver_) SUNLinSolFree(solver_);
        if (matrix_) SUNMatDestroy(matrix_);
        if (y_nv_) N_VDestroy(y_nv_);
        if (q_nv_) N_VDestroy(q_nv_);
        if (ctx_) SUNContext_Free(&ctx_);
    }

    AdvanceStatus advance_to(double t_target) override {
        if (t_target <= t_) return AdvanceStatus::ok;
        check(CVodeSetStopTime(mem_, t_target), "CVodeSetStopTime");
        sunrealtype tret = t_;
        const int flag = CVode(mem_, t_target, y_nv_, &tret, CV_NORMAL);
        long nst = 0;
        CVodeGetNumSteps(mem_, &nst);
        steps_ = nst;
        if (flag < 0) {
            message_ =
                fmt::format("CVODE failed at t = {:.6g} ({}){}", tret, CVodeGetReturnFlagName(flag),
                            last_reason_.empty() ? "" : "; last rejected state: " + last_reason_);
            // Keep the last good state (CVODE leaves y at its last successful step).
            std::string why;
            if (sys_.valid(N_VGetArrayPointer(y_nv_), &why)) copy_out(tret);
            return AdvanceStatus::failed;
        }
        copy_out(tret);
        return AdvanceStatus::ok;
    }

  private:
    void copy_out(sunrealtype tret) {
        const double* p = N_VGetArrayPointer(y_nv_);
        std::copy(p, p + nf_, y_.begin());
        sunrealtype tq = tret;
        if (CVodeGetQuad(mem_, &tq, q_nv_) >= 0) {
            const double* q = N_VGetArrayPointer(q_nv_);
            std::copy(q, q + (y_.size() - nf_), y_.begin() + nf_);
        }
        t_ = tret;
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
    static int quadrature_callback(sunrealtype, N_Vector y, N_Vector qdot, void* user) {
        auto* self = static_cast<Cvode*>(user);
        if (!self->sys_.rhs(N_VGetArrayPointer(y), self->rate_.data())) return 1;
        std::copy(self->rate_.begin() + self->nf_, self->rate_.end(), N_VGetArrayPointer(qdot));
        return 0;
    }
    static void silent_errors(int, const char*, const char*, char*, void*) {}
    static void check(int flag, const char* what) {
        if (flag < 0) throw std::runtime_error(fmt::format("cvode: {} failed ({})", what, flag));
    }

    const HydroSystem& sys_;
    SUNContext ctx_ = nullptr;
    N_Vector y_nv_ = nullptr, q_nv_ = nullptr;
    std::size_t nf_ = 0;
    std::vector<double> rate_;
    void* mem_ = nullptr;
    SUNMatrix matrix_ = nullptr;
    SUNLinearSolver solver_ = nullptr;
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
    return std::make_unique<Cvode>(system, settings, t0, std::move(y0));
}

} // namespace gs::hydro
