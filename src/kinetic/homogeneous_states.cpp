#include "kinetic/homogeneous_states.hpp"

#include "kinetic/jenkins_richman.hpp"

#include <cmath>
#include <stdexcept>

namespace gs::kinetic {

UniformShearState uniform_shear_state(double nu, double e, const Closures& c) {
    const auto tc = jenkins_richman(nu, e, c);
    const double k = uniform_dissipation_coefficient(nu, e, c);
    if (!(k > 0))
        throw std::domain_error("uniform_shear_state: no steady uniform shear flow without "
                                "dissipation (e = 1)");
    UniformShearState s{};
    s.theta = tc.eta / (2.0 * k); // (eta/2) theta^(1/2) rate^2 = K theta^(3/2)
    s.p_xx = s.p_yy = tc.p * s.theta;
    s.p_xy = -0.5 * tc.eta * std::sqrt(s.theta);
    return s;
}

double haff_time(double nu, double e, double theta0, const Closures& c) {
    if (!(theta0 > 0)) throw std::domain_error("haff_time: theta_0 must be positive");
    const double k = uniform_dissipation_coefficient(nu, e, c);
    if (!(k > 0)) throw std::domain_error("haff_time: no cooling without dissipation (e = 1)");
    return nu / (k * std::sqrt(theta0));
}

} // namespace gs::kinetic
