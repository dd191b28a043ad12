#pragma once
// Yoon-Jenkins renormalized restitution for rough 2D disks, eq. (e_eff):
// e = e_bar - mu + 2 mu^2 (1 + e_bar): the paper's e from its e_bar and mu
// (data/paper_values.json; docs/paper-readings.md D9).
// Without tangential forces (mu = 0) it returns e_bar.

namespace gs::kinetic {
// Throws std::domain_error if e_bar is outside [0, 1] or mu < 0.
double yoon_jenkins_restitution(double e_bar, double mu);
} // namespace gs::kinetic
