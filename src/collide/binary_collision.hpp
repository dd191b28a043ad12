#pragma once
// The collision laboratory (paper Section II.A, Appendix, Fig. 11): binary collisions run
// with the DEM engine's own contact code (dem::Simulation with two disks, or one disk and a
// wall row), and the closed forms of the linear spring-dashpot model (docs/collisions.md).
#include "dem/params.hpp"

namespace gs::collide {

// Closed forms for two equal disks (docs/collisions.md).
struct ModelValues {
    double e_bar;            // exp(-pi eta_n / sqrt(2 k_n - eta_n^2))
    double contact_duration; // pi / sqrt(2 k_n - eta_n^2)
    double beta0;            // Walton's sticking restitution of the model
    double a_factor;         // A = 1 + m sigma^2 / (4 I)
    double walton_slope;     // mu (1 + e_bar) A
    double cot_gamma_c;      // (1 + beta0) / (mu (1 + e_bar) A)
    double e_wall; // disk on an immovable wall disk: exp(-pi eta_n / (2 sqrt(k_n - eta_n^2/4)))
};
ModelValues model_values(const dem::DemParams& p);

// Walton's piecewise beta(gamma): beta0 for gamma <= gamma_c, -1 + slope cot gamma beyond.
double walton_beta(const ModelValues& m, double gamma);

// Frames in which the tangential and normal restitution are measured: the line of centres
// turns during the contact.
enum class Frame { first_touch, separation, bisector };

struct CollisionMeasurement {
    double e[3];    // normal restitution -(c'.n)/(c.n) in each frame
    double beta[3]; // tangential restitution -(t.c')/(t.c) of the contact points, each frame
    double duration;
    bool slid; // the Coulomb cap was active at some step
};

// Two equal disks without spin; contact-point relative speed `speed` at incident angle
// gamma (radians, from the line of centres).  `phase` in [0, 1): where between two steps
// the touch happens.
CollisionMeasurement pair_collision(const dem::DemParams& p, double gamma, double speed,
                                    double phase = 0.5);
// Averaged over `phases` uniformly spaced touch phases (as a gas samples them).
CollisionMeasurement pair_collision_averaged(const dem::DemParams& p, double gamma, double speed,
                                             int phases = 8);

// Head-on hit of a disk on a wall disk of the bumpy row (wall at rest in the lab frame of
// the test); returns the normal restitution, averaged over touch phases.
double wall_restitution(const dem::DemParams& p, double speed, int phases = 8);

} // namespace gs::collide
