#pragma once
// The boundaries of the DEM box, one type per kind (docs/dem.md, "Boundaries"), used by both
// engines for the images of a pair, the minimum image, the wrapping of positions and (walls)
// the wall contacts:
//   WallsBoundary        the paper's channel: periodic in x, rows of fixed "bumpy" wall disks at
//                        y = +-Delta/2 driven at +-U/2 (Section II.B, docs/paper-readings.md D10);
//   PeriodicBoundary     periodic in x and y (the homogeneous cooling state);
//   LeesEdwardsBoundary  periodic in x; the images above and below the box are shifted in x by
//                        +-offset and slide at +-shear_rate L_y (uniform shear flow u_x =
//                        shear_rate y).  The offset is state: advanced with the positions,
//                        kept in [0, L_x), checkpointed (never rebuilt from t: docs/dem.md).
// The engines are templates on these types (dispatched once per advance()): no virtual call
// in an inner loop.
#include "dem/contact/contact_evaluator.hpp"
#include "dem/params.hpp"
#include "dem/periodic.hpp"
#include "dem/polydisperse.hpp"

#include <cmath>
#include <cstdint>
#include <variant>
#include <vector>

namespace gs::dem {

// The box as the neighbour list sees it: x periodic on [0, lx), y on [-ly/2, ly/2), periodic in
// y without walls; with `sheared` the image above is shifted by +offset in x (Lees-Edwards).
struct Box {
    double lx = 0, ly = 0;
    bool periodic_y = false;
    bool sheared = false;
    double offset = 0;
};

// A wall: a rigid row of disks at y = y_line moving in x.
struct Wall {
    double y_line = 0;   // centre line of the wall disks
    double offset = 0;   // x of disk 0 (mod L_x)
    double velocity = 0; // c_W (x)
    double velocity_prev = 0;
    double accel = 0, accel_prev = 0; // dc_W/dt at steps n and n-1
    double target_velocity = 0;       // +-U/2
    double force_x = 0, force_y = 0;  // force of the gas on the wall at the last step (F_ex)
    double power = 0;                 // power the wall gives to the gas at the last step
    // The lid at constant pressure (WallParams::pressure; zero for a row at a fixed height):
    // its normal velocity, AB2 history and acceleration, and its height at the last rebuild.
    double velocity_y = 0, velocity_y_prev = 0;
    double accel_y = 0, accel_y_prev = 0;
    double y_build = 0;
};

// History of one particle-wall-disk contact, keyed by (particle, wall, disk).
struct WallContact {
    std::int64_t key;
    double stretch, ct_prev;
    double fn, ft, nx, ny; // last force (on the particle) and normal
};

// d made the nearest image of itself in a period l (|d| < 3 l / 2), by branches: the same
// value as adding the image shift, without a division (the distance loops are memory-bound).
inline void nearest_in_period(double& d, double l, double half) {
    if (d > half)
        d += -l;
    else if (d < -half)
        d += l;
}

// Sums of per-step wall observables since the last take_wall_sums().  The rates of the
// wall contacts of each row (a measurement: docs/fields.md, "Wall conditions"), from the
// contact evaluator: normal damping m eta_n v_n^2, tangential damping m eta_t c_t^2 of sticking
// contacts, and the tangential work rate F_t c_t (c_t the contact-point velocity); the
// dissipation in the row's contacts is normal - tangential_work, less the rate of change of
// their tangential spring energy (bounded: zero on average), and the Coulomb sliding part is
// -tangential_work - tangential damping.
struct WallSums {
    std::int64_t steps = 0;
    double fx[2] = {0, 0}, fy[2] = {0, 0}, power[2] = {0, 0};
    double damping_normal[2] = {0, 0}, damping_tangential[2] = {0, 0};
    double tangential_work[2] = {0, 0};
};

// Polydisperse disks (docs/polydisperse.md): per-slot diameters, m_i / m, 1 / m_i, 1 / I_i;
// `diameter` null when monodisperse (the others are then not read).
struct PolySizes {
    const double* diameter;
    const double* mass_factor;
    const double* inv_mass;
    const double* inv_inertia;
};

// Sums over the contacts of one force pass (the engine adds them to the step's totals).
struct ContactSums {
    double power_normal = 0, power_tangential = 0, tangential_work = 0;
    double spring_normal = 0, spring_tangential = 0;
};

// ---- periodic in x, bumpy walls in y ----
class WallsBoundary {
  public:
    static constexpr BoundaryKind kind = BoundaryKind::walls;
    static constexpr bool periodic_y = false, sheared = false;

    WallsBoundary(const DemParams& p, double lx, double ly);

    // The separation x_i - x_k made the minimum image; returns the y-image of k it belongs
    // to (always 0 here).
    int min_image(double& dx, double& /*dy*/) const {
        nearest_in_period(dx, lx_, half_lx_);
        return 0;
    }
    // The velocity of the image `b` of a particle relative to the particle (x; y is 0).
    static constexpr double image_velocity(int) { return 0.0; }
    double wrap_y(double y) const { return y; }

    // Wall positions and velocities, AB2 like the disks (the wall equation of motion).
    void advance(double dt);
    // After a force pass: the wall equation of motion (x), M_w dc_W/dt = -m gamma_w (c_W -
    // U/2) + F_ex, and the sums of the wall observables.
    void finish_force_pass(double particle_mass, const WallParams& w, const double power[2]);
    // The lid at constant pressure (docs/pressure-wall.md): the top row moves in y.
    bool lid_moves() const { return lid_; }
    // How far the lid moved since the last rebuild (0 without a lid).
    double lid_drift() const { return lid_ ? std::fabs(rows[1].y_line - rows[1].y_build) : 0.0; }
    // The extent the neighbour list bins: |y| <= half of it holds both rows.
    double list_height() const {
        return 2.0 * std::max(std::fabs(rows[0].y_line), std::fabs(rows[1].y_line));
    }
    // The lid's energy: its kinetic energy, the work of the applied pressure on it
    // (-P L_x (y - y_0)) and the work of its damping since t = 0, for the balance of the
    // disks and the lid (docs/pressure-wall.md).
    double lid_kinetic_energy(double particle_mass) const {
        return lid_ ? 0.5 * normal_mass_ * particle_mass * rows[1].velocity_y * rows[1].velocity_y
                    : 0.0;
    }
    double lid_pressure_work() const {
        return lid_ ? -pressure_ * lx_ * (rows[1].y_line - lid_y0_) : 0.0;
    }
    // The work of the lid's damping since t = 0, the integral of -M_n m gamma_n v^2 (trapezoid
    // rule per force pass), and the power at the last pass (state: checkpointed).
    struct LidState {
        double damping_work = 0, damping_power_prev = 0;
        std::int64_t passes = 0;
    } lid;
    double lid_normal_mass() const { return normal_mass_; }

    // The contacts of the particles in `near` with the wall disks, through the contact
    // evaluator: forces and torques added to the particles (v: dem/state_access.hpp), the
    // force on each row and the power each row gives the gas, the sums of the rates.
    // take(i) says whether particle i is evaluated (the lazy engine wakes a free disk within
    // reach of a row there, and skips the others).  Contacts in particle order, rows in order:
    // the same sums for any engine.  reset = false: the rows' forces and the pass sums go on
    // from the values they hold (the decomposition's fold across ranks, docs/mpi.md).
    template <class Access, class Take>
    void contact_pass(const Access& v, const ContactParams& cp, double radius, double inv_m,
                      double inv_i, double dt, std::int64_t step, Take&& take, ContactSums& sums,
                      double wall_power[2], double& max_overlap, std::int32_t& max_particle,
                      const PolySizes& sizes, bool reset = true);

    Wall rows[2];
    int disk_count = 0;
    double disk_spacing = 1.0;
    double disk_diameter = 1.0;
    // (sigma + sigma_w) / 2: centre distance at touch (of the largest disk when polydisperse:
    // the disks near a row are those within it; the contact uses each disk's own)
    double reach = 0;
    std::vector<std::int32_t> near; // particles that may touch a row before the next rebuild
    std::vector<WallContact> contacts, contacts_next;
    WallSums sums;
    // The rates of each row's contacts at this force pass (WallSums), added to `sums` by
    // finish_force_pass().
    double pass_damping_normal[2] = {0, 0}, pass_damping_tangential[2] = {0, 0};
    double pass_tangential_work[2] = {0, 0};

  private:
    double lx_, half_lx_;
    bool lid_ = false;
    double pressure_ = 0, normal_mass_ = 0, normal_damping_ = 0, lid_y0_ = 0, dt_ = 0;
};

// ---- periodic in x and y ----
class PeriodicBoundary {
  public:
    static constexpr BoundaryKind kind = BoundaryKind::periodic;
    static constexpr bool periodic_y = true, sheared = false;

    PeriodicBoundary(double lx, double ly)
        : lx_(lx), ly_(ly), half_lx_(0.5 * lx), half_ly_(0.5 * ly) {}

    int min_image(double& dx, double& dy) const {
        nearest_in_period(dx, lx_, half_lx_);
        nearest_in_period(dy, ly_, half_ly_);
        return 0;
    }
    static constexpr double image_velocity(int) { return 0.0; }
    double wrap_y(double y) const { return wrap(y + half_ly_, ly_) - half_ly_; }
    void advance(double) {}

  private:
    double lx_, ly_, half_lx_, half_ly_;
};

// ---- Lees-Edwards: periodic in x, sliding images in y ----
// The image b of particle k (b = +-1 above / below) sits at (x_k + b offset, y_k + b L_y) and
// moves at v_k + (b shear_rate L_y, 0).  A particle that crosses y = +-L_y/2 is replaced by
// its image: x -+= offset, u_x -+= shear_rate L_y (every velocity-like quantity: the AB2
// history too), so that the velocity about the shear profile, u - shear_rate y e_x, is
// continuous.  Its contacts keep their history (it is carried by the pair, not the image).
class LeesEdwardsBoundary {
  public:
    static constexpr BoundaryKind kind = BoundaryKind::lees_edwards;
    static constexpr bool periodic_y = true, sheared = true;

    LeesEdwardsBoundary(double lx, double ly, double shear_rate)
        : shear_rate(shear_rate), lx_(lx), ly_(ly), half_lx_(0.5 * lx), half_ly_(0.5 * ly),
          image_speed_(shear_rate * ly) {}

    int min_image(double& dx, double& dy) const {
        int b = 0;
        if (dy > half_ly_) { // k's image above: (x_k + offset, y_k + L_y)
            dy += -ly_;
            dx -= offset;
            b = 1;
        } else if (dy < -half_ly_) {
            dy += ly_;
            dx += offset;
            b = -1;
        }
        // (x is not wrapped between rebuilds and the offset is up to L_x: any distance)
        dx -= lx_ * std::nearbyint(dx / lx_);
        return b;
    }
    double image_velocity(int b) const { return b * image_speed_; }
    // The image index of a particle at height y (0 inside [-L_y/2, L_y/2)).
    int image_of(double y) const { return static_cast<int>(std::floor((y + half_ly_) / ly_)); }
    double wrap_y(double y) const { return y; } // (y is wrapped with x and u_x: wrap_state)
    void advance(double dt) {
        offset += image_speed_ * dt;
        offset = wrap(offset, lx_);
    }
    double image_speed() const { return image_speed_; }
    // The box at constant pressure: a new height (the images above and below follow).
    void set_height(double ly) {
        ly_ = ly;
        half_ly_ = 0.5 * ly;
        image_speed_ = shear_rate * ly;
    }

    double shear_rate;
    double offset = 0; // x shift of the image above, in [0, L_x)

  private:
    double lx_, ly_, half_lx_, half_ly_, image_speed_;
};

template <class Access, class Take>
void WallsBoundary::contact_pass(const Access& v, const ContactParams& cp, double radius,
                                 double inv_m, double inv_i, double dt, std::int64_t step,
                                 Take&& take, ContactSums& sums, double wall_power[2],
                                 double& max_overlap, std::int32_t& max_particle,
                                 const PolySizes& sizes, bool reset) {
    const double reach2_all = reach * reach;
    const int nw = disk_count;
    if (reset) {
        for (auto& w : rows)
            w.force_x = w.force_y = 0;
        for (int side = 0; side < 2; ++side)
            pass_damping_normal[side] = pass_damping_tangential[side] = pass_tangential_work[side] =
                0;
    }
    contacts_next.clear();
    std::size_t old = 0;
    for (const std::int32_t i : near) {
        if (!take(i)) continue;
        const double xi = v.x(i), yi = v.y(i);
        // (Polydisperse: this disk's reach, radius, mass and inertia.)
        double reach_i = reach, reach2 = reach2_all, radius_i = radius, inv_m_i = inv_m,
               inv_i_i = inv_i;
        ContactParams cp_i = cp;
        if (sizes.diameter) {
            radius_i = 0.5 * sizes.diameter[i];
            reach_i = radius_i + 0.5 * disk_diameter;
            reach2 = reach_i * reach_i;
            inv_m_i = sizes.inv_mass[i];
            inv_i_i = sizes.inv_inertia[i];
            cp_i.eta_n = contact_eta_n(cp, wall_mass_ratio(sizes.mass_factor[i]), 1.0);
        }
        for (int side = 0; side < 2; ++side) {
            Wall& w = rows[side];
            const double dy = yi - w.y_line;
            if (dy * dy >= reach2) continue;
            double rel = std::fmod(xi - w.offset, lx_);
            if (rel < 0) rel += lx_;
            const int k0 = static_cast<int>(std::floor(rel / disk_spacing));
            int ks[4];
            int nk = 0;
            for (int o = -1; o <= 2; ++o)
                ks[nk++] = ((k0 + o) % nw + nw) % nw;
            // (the four indices in order: an insertion sort, no library call)
            for (int a = 1; a < nk; ++a)
                for (int b = a; b > 0 && ks[b - 1] > ks[b]; --b)
                    std::swap(ks[b - 1], ks[b]);
            for (int a = 0; a < nk; ++a) {
                const int k = ks[a];
                if (a > 0 && ks[a - 1] == k) continue;
                double dx = xi - (w.offset + k * disk_spacing);
                dx -= lx_ * std::round(dx / lx_);
                const double r2 = dx * dx + dy * dy;
                if (r2 >= reach2) continue;
                const std::int64_t key = (static_cast<std::int64_t>(i) * 2 + side) * nw + k;
                while (old < contacts.size() && contacts[old].key < key)
                    ++old;
                const bool known = old < contacts.size() && contacts[old].key == key;
                ContactHistory h{};
                if (known) h = {contacts[old].stretch, contacts[old].ct_prev};
                const double r = std::sqrt(r2);
                const double overlap = reach_i - r;
                // n from the wall disk to the particle; lever arm: centre to contact point.
                const ContactGeometry g{dx, dy, r, overlap, radius_i - 0.5 * overlap};
                const ContactForces f =
                    evaluate_contact(cp_i, dt, g, v.vx(i) - w.velocity, v.vy(i) - w.velocity_y,
                                     v.omega(i), !known, h);
                if (overlap > max_overlap) {
                    max_overlap = overlap;
                    max_particle = i;
                }
                v.ax(i) += f.fx * inv_m_i;
                v.ay(i) += f.fy * inv_m_i;
                v.forced(i) = step;
                v.alpha(i) += f.torque * inv_i_i;
                w.force_x -= f.fx;
                w.force_y -= f.fy;
                wall_power[side] += f.fx * w.velocity;
                if (lid_ && side == 1) wall_power[side] += f.fy * w.velocity_y;
                sums.power_normal += f.power_normal;
                sums.power_tangential += f.power_tangential;
                sums.tangential_work += f.tangential_work_rate;
                sums.spring_normal += f.spring_normal;
                sums.spring_tangential += f.spring_tangential;
                pass_damping_normal[side] += f.power_normal;
                pass_damping_tangential[side] += f.power_tangential;
                pass_tangential_work[side] += f.tangential_work_rate;
                contacts_next.push_back({key, h.stretch, h.ct_prev, f.fn, f.ft, f.nx, f.ny});
            }
        }
    }
    contacts.swap(contacts_next);
}

using BoundaryState = std::variant<WallsBoundary, PeriodicBoundary, LeesEdwardsBoundary>;

BoundaryState make_boundary(const DemParams& p);

} // namespace gs::dem
