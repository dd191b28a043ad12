#pragma once
// Yoon-Jenkins renormalized restitution for rough 2D disks, eq. (e_eff):
// e = e_bar - mu + 2 mu^2 (1 + e_bar).  0.798 for e_bar = 0.85, mu = 0.2 (the paper's value).
// Without tangential forces (mu = 0) it returns e_bar.

namespace gs::kinetic {
// Throws std::domain_error if e_bar is outside [0, 1] or mu < 0.
double yoon_jenkins_restitution(double e_bar, double mu);
} // namespace gs::kinetic
