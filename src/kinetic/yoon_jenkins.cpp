#include "kinetic/yoon_jenkins.hpp"

#include <stdexcept>

#include <fmt/format.h>

namespace gs::kinetic {
// eq. (e_eff)
double yoon_jenkins_restitution(double e_bar, double mu) {
    if (!(e_bar >= 0.0 && e_bar <= 1.0))
        throw std::domain_error(
            fmt::format("yoon_jenkins_restitution: e_bar = {} is outside [0, 1]", e_bar));
    if (!(mu >= 0.0))
        throw std::domain_error(fmt::format("yoon_jenkins_restitution: mu = {} < 0", mu));
    return e_bar - mu + 2.0 * mu * mu * (1.0 + e_bar);
}
} // namespace gs::kinetic
