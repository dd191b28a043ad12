#include "kinetic/collisional_dissipation.hpp"

#include "core/error.hpp"
#include "kinetic/closures.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace gs::kinetic {

// Jenkins-Richman's chi is twice the printed one (docs/kinetic.md derives both constants).
double Dissipation::prefactor() const {
    const double printed = 1.0 / (4.0 * std::sqrt(2.0 * std::numbers::pi));
    return model == DissipationModel::printed ? printed : 2.0 * printed;
}

const char* to_string(DissipationModel m) {
    return m == DissipationModel::printed ? "printed" : "jenkins_richman";
}

DissipationModel parse_dissipation(const std::string& name) {
    if (name == "jenkins_richman") return DissipationModel::jenkins_richman;
    if (name == "printed") return DissipationModel::printed;
    throw InputError(fmt::format("dissipation '{}': expected \"jenkins_richman\" (Jenkins and "
                                 "Richman 1985, the default) or \"printed\" (the paper's Section "
                                 "III, half of it)",
                                 name));
}

std::string describe(const Closures& c) {
    return fmt::format("g={} chi={}", to_string(c.g.model), to_string(c.chi.model));
}

} // namespace gs::kinetic
