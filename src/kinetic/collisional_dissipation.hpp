#pragma once
// Collisional energy loss chi of a 2D granular gas: a closure of its own with two forms
// (docs/kinetic.md, "The collisional dissipation"; docs/paper-readings.md, reading K2).
//
//   chi* = c (1 - e^2) nu^2 g theta^(1/2) [4 theta - 3 sqrt(pi/2) theta^(1/2) div u]
//
//  * jenkins_richman (default): c = 1/(2 sqrt(2 pi)).  Jenkins and Richman (1985) for disks,
//    (4/sqrt(pi)) rho_p (1 - e^2) nu^2 g T^(3/2)/sigma without compression, the 2D Enskog
//    cooling rate zeta n T (derived in docs/kinetic.md, checked against our DEM).
//  * printed: c = 1/(4 sqrt(2 pi)), Section III of the paper as printed (half of the above);
//    kept to redraw the paper.
// Units: chi* in rho_p U^3/(8 sigma), theta = T/(U^2/8), div u in (U/2)/sigma.
#include <string>

namespace gs::kinetic {

enum class DissipationModel { jenkins_richman, printed };

struct Dissipation {
    DissipationModel model = DissipationModel::jenkins_richman;
    // c above: 1/(2 sqrt(2 pi)) (jenkins_richman) or 1/(4 sqrt(2 pi)) (printed).
    double prefactor() const;
};

// "jenkins_richman", "printed".
const char* to_string(DissipationModel m);
// Throws gs::InputError naming the accepted values.
DissipationModel parse_dissipation(const std::string& name);

} // namespace gs::kinetic
