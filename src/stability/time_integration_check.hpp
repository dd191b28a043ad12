#pragma once
// The independent check of the eigenvalues (docs/stability.md section 7): a small perturbation
// along an eigenvector, integrated in time with the NONLINEAR 1D hydrodynamic equations of
// src/hydro on a periodic (HCS) or sheared-periodic (USF, u_x - gamma y periodic) domain of
// one wavelength, and its growth rate measured from the run, next to the eigenvalue.
#include "kinetic/closures.hpp"

#include <string>
#include <vector>

namespace gs::stability {

enum class HcsMode { shear, heat };
const char* to_string(HcsMode m);

struct GrowthCheck {
    std::string state, mode;
    double nu = 0, e = 0, k = 0;
    double predicted = 0; // the eigenvalue's real part (per unit tau for the HCS, per 1/gamma USF)
    double measured = 0;  // least-squares slope of ln |amplitude| over the fit window
    double relative_error = 0;
    double fit_start = 0, fit_end = 0; // the fit window (tau, or gamma t)
    double amplitude_start = 0, amplitude_end = 0;
    int grid_points = 0;
    long steps = 0;
    std::vector<double> time, amplitude; // the measured series (tau or gamma t; |amplitude|)
};

struct TimeIntegrationSettings {
    int points_per_wavelength = 64;
    double amplitude = 1e-4;       // of the eigenvector (relative density, thermal units)
    double window = 0;             // length of the run in tau (HCS) or gamma t (USF); 0: 4 / |s|
    double time_step_factor = 0.2; // RK4 dt = factor h^2 / (largest diffusivity), capped
    int outputs = 400;
};

// HCS: the period L = 2 pi / k; the shear mode measured by the Fourier coefficient of
// u_x / theta_mean^(1/2), the heat mode by that of nu, against tau = int theta_mean^(1/2) dt.
GrowthCheck hcs_growth_by_time_integration(double nu, double e, const kinetic::Closures& cl,
                                           HcsMode mode, double k,
                                           const TimeIntegrationSettings& s = {});
// USF, gamma = 1: the layering mode with the largest real part at k (k_x = 0); amplitude
// the Fourier coefficient of nu (of theta when the mode carries no density).
GrowthCheck usf_growth_by_time_integration(double nu, double e, const kinetic::Closures& cl,
                                           double k, const TimeIntegrationSettings& s = {});

} // namespace gs::stability
