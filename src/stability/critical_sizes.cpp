#include "stability/critical_sizes.hpp"

#include "stability/homogeneous_cooling.hpp"
#include "stability/uniform_shear.hpp"

#include <numbers>

namespace gs::stability {

CriticalSizeRow critical_size_row(double nu, double e, const kinetic::Closures& cl, double size,
                                  double strain_window) {
    CriticalSizeRow r;
    r.nu = nu;
    r.e = e;
    r.closures = cl;
    r.size = size;
    r.strain_window = strain_window;
    if (e >= 1.0) return r; // elastic: equilibrium, no cooling and no steady shear flow
    const auto h = hcs_critical_sizes(nu, e, cl);
    r.hcs_shear = h.shear;
    r.hcs_heat = h.heat;
    const auto u = layering_critical(nu, e, cl);
    r.usf_layering_unstable = u.unstable;
    r.usf_layering = u.size;
    r.usf_k_fastest = u.k_fastest;
    r.usf_growth_fastest = u.growth_fastest;
    if (strain_window > 0) {
        const auto w =
            shearing_wave_amplification(nu, e, cl, 2.0 * std::numbers::pi / size, strain_window);
        r.shearing_gain = w.max_gain;
        r.shearing_density_gain = w.max_density_gain;
    }
    return r;
}

} // namespace gs::stability
