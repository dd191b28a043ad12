// Independent method: the steady equation as a first-order system in y,
//   nu' = w / F(nu),  w' = G(nu),  m' = nu,  J' = alpha^(1/2)/eta,  X' = chi*/p^(3/2),
// from (nu0, 0, 0, 0, 0) at y = 0, integrated with CVODE (Adams-Moulton, rtol 1e-12).
// w = F dnu/dy is the variable H' of the paper's first integral.
#include "steady/half_channel.hpp"

#include "kinetic/radial_distribution.hpp"

#include <cmath>
#include <memory>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <fmt/format.h>

namespace gs::steady {
namespace {

struct ShootingData {
    const SteadyEquation* eq;
};

// Root: nu reaches nu_c - jam_margin (a dense wall layer jams before the wall).
int jam_root(sunrealtype, N_Vector state, sunrealtype* g, void* user) {
    const auto* d = static_cast<ShootingData*>(user);
    g[0] = d->eq->max_fraction() - jam_margin - N_VGetArrayPointer(state)[0];
    return 0;
}

// Physics modules print nothing: CVODE's messages are dropped, its return flags reported.
void silent_error_handler(int, const char*, const char*, char*, void*) {}

int steady_rhs(sunrealtype, N_Vector state, N_Vector rate, void* user) {
    const auto* d = static_cast<ShootingData*>(user);
    const double* s = N_VGetArrayPointer(state);
    double* r = N_VGetArrayPointer(rate);
    const double nu = s[0];
    if (!(nu > 0 && nu < d->eq->max_fraction())) return 1; // recoverable: retry
    const double F = d->eq->diffusivity(nu);
    const double heating = d->eq->heating_per_epsilon(nu);
    const double dissipation = d->eq->dissipation(nu);
    r[0] = s[1] / F;
    r[1] = d->eq->epsilon * heating - dissipation;
    r[2] = nu;
    r[3] = 0.5 * heating;
    r[4] = dissipation;
    return 0;
}

// RAII holders for the SUNDIALS objects.
struct Sundials {
    SUNContext ctx = nullptr;
    N_Vector y = nullptr;
    SUNMatrix A = nullptr;
    SUNLinearSolver LS = nullptr;
    void* mem = nullptr;
    ~Sundials() {
        if (mem) CVodeFree(&mem);
        if (LS) SUNLinSolFree(LS);
        if (A) SUNMatDestroy(A);
        if (y) N_VDestroy(y);
        if (ctx) SUNContext_Free(&ctx);
    }
};

} // namespace

HalfChannel integrate_half_channel_shooting(const SteadyEquation& eq, double nu0, double half_width,
                                            const std::vector<double>& y_out) {
    HalfChannel out;
    const double G0 = eq.source(nu0);
    out.centre_maximum = G0 <= 0;
    ShootingData data{&eq};
    Sundials s;
    if (SUNContext_Create(nullptr, &s.ctx) != 0) throw std::runtime_error("SUNContext_Create");
    s.y = N_VNew_Serial(5, s.ctx);
    double* v = N_VGetArrayPointer(s.y);
    v[0] = nu0;
    v[1] = v[2] = v[3] = v[4] = 0;
    s.mem = CVodeCreate(CV_ADAMS, s.ctx);
    if (!s.mem) throw std::runtime_error("CVodeCreate failed");
    CVodeInit(s.mem, steady_rhs, 0.0, s.y);
    CVodeSetUserData(s.mem, &data);
    CVodeSetErrHandlerFn(s.mem, silent_error_handler, nullptr);
    // Absolute tolerances per component: nu, w, mass, J, X.
    N_Vector atol = N_VNew_Serial(5, s.ctx);
    double* at = N_VGetArrayPointer(atol);
    // w's natural scale: heating or dissipation (not |G|, which vanishes near uniform shear)
    const double wscale =
        (eq.epsilon * eq.heating_per_epsilon(nu0) + eq.dissipation(nu0)) * half_width;
    at[0] = 1e-14;
    at[1] = 1e-13 * wscale;
    at[2] = 1e-14 * half_width;
    at[3] = 1e-14 * half_width;
    at[4] = 1e-14 * half_width;
    CVodeSVtolerances(s.mem, 1e-12, atol);
    N_VDestroy(atol);
    s.A = SUNDenseMatrix(5, 5, s.ctx);
    s.LS = SUNLinSol_Dense(s.y, s.A, s.ctx);
    CVodeSetLinearSolver(s.mem, s.LS, s.A);
    CVodeSetMaxNumSteps(s.mem, 2000000);
    CVodeSetStopTime(s.mem, half_width);
    if (!out.centre_maximum) CVodeRootInit(s.mem, 1, jam_root);
    CVodeSetMaxStep(s.mem, half_width / 50);
    CVodeSetInitStep(s.mem, 1e-4 * std::min(1.0, half_width));

    const double sign = out.centre_maximum ? 1.0 : -1.0;
    auto record = [&](double y) {
        out.nu.push_back(v[0]);
        out.flux.push_back(v[1]);
        out.shear.push_back(v[3]);
        (void)y;
    };
    double t = 0;
    auto advance = [&](double target) -> bool {
        if (target <= t) return true;
        const int flag = CVode(s.mem, target, s.y, &t, CV_NORMAL);
        if (flag == CV_ROOT_RETURN) {
            out.failure = fmt::format("the profile reaches close packing nu_c = {} before the "
                                      "wall (at y = {:.6g}, nu(0) = {:.10g})",
                                      eq.max_fraction(), t, nu0);
            return false;
        }
        if (flag < 0 && !out.centre_maximum &&
            v[0] > eq.max_fraction() - 1e-4) { // failed while jamming
            out.failure = fmt::format("the profile reaches close packing nu_c = {} before the "
                                      "wall (at y = {:.6g}, nu(0) = {:.10g})",
                                      eq.max_fraction(), t, nu0);
            return false;
        }
        if (flag < 0) {
            out.failure = fmt::format("CVODE failed ({}) at y = {:.6g}, nu = {:.6g}",
                                      CVodeGetReturnFlagName(flag), t, v[0]);
            return false;
        }
        // A monotone profile keeps sign(w) = -sign; w crossing zero is a turning point.
        if (sign * v[1] > 1e-10 * wscale) { // beyond the integration noise of w
            out.failure =
                fmt::format("turning point before y = {:.6g} (nu = {:.6g})", target, v[0]);
            return false;
        }
        return true;
    };
    for (double y : y_out) {
        if (y <= 0) {
            out.nu.push_back(nu0);
            out.flux.push_back(0.0);
            out.shear.push_back(0.0);
            continue;
        }
        if (!advance(std::min(y, half_width))) return out;
        record(y);
    }
    if (!advance(half_width)) return out;
    out.ok = true;
    out.nu_wall = v[0];
    out.flux_wall = v[1];
    out.mean_fraction = v[2] / half_width;
    out.shear_integral = v[3];
    out.dissipation_integral = v[4];
    return out;
}

} // namespace gs::steady
