#pragma once
// The critical sizes of the homogeneous states side by side, for a system of a given size
// (docs/stability.md section 10: the table answering the paper's sentence "USF is always
// unstable for enough large systems, but can be stable if the system size is enough small
// near e = 1").
#include "kinetic/closures.hpp"

namespace gs::stability {

struct CriticalSizeRow {
    double nu = 0, e = 0;
    kinetic::Closures closures;
    double size = 0;                    // the system size compared with (the paper's Delta = 180)
    double hcs_shear = 0;               // L_perp (0 when e = 1: no instability)
    double hcs_heat = 0;                // L_par
    bool usf_layering_unstable = false; // R'(nu) > 0
    double usf_layering = 0;            // L_USF (0 when stable at every size)
    double usf_k_fastest = 0, usf_growth_fastest = 0;
    // shearing wave k_x = 2 pi / size over the strain window: largest gain (scaled norm)
    double shearing_gain = 0, shearing_density_gain = 0, strain_window = 0;
    bool hcs_shear_unstable_at_size() const { return hcs_shear > 0 && size > hcs_shear; }
    bool hcs_heat_unstable_at_size() const { return hcs_heat > 0 && size > hcs_heat; }
    bool usf_unstable_at_size() const { return usf_layering_unstable && size > usf_layering; }
};

// strain_window <= 0 skips the shearing wave.  e = 1 gives no HCS or USF (zeros).
CriticalSizeRow critical_size_row(double nu, double e, const kinetic::Closures& cl, double size,
                                  double strain_window);

} // namespace gs::stability
