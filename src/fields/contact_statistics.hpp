#pragma once
// Contact statistics of one instant (docs/fields.md; the paper reports 1.014 % of the
// particles in contact and 2.4 % of the contacts multi-body, Section II.B).
//
// Definitions: a contact is a touching pair (mobile-mobile) or a mobile particle touching a
// wall disk.  A mobile particle is "in contact" when it touches any particle, wall disks
// included (they are the paper's "fixed particles on the wall").  A contact is multi-body
// when either of its mobile partners has another contact at the same instant (a wall disk
// is rigid and is not counted as a partner that makes two wall contacts multi-body).  The
// coordination number is the mean number of contacts per mobile particle.
#include "dem/simulation.hpp"

#include <cstdint>
#include <vector>

namespace gs::fields {

struct ContactStatistics {
    std::int64_t particles = 0;             // mobile particles
    std::int64_t contacts = 0;              // all contacts (mobile pairs + wall)
    std::int64_t wall_contacts = 0;         // of which with a wall disk
    std::int64_t in_contact = 0;            // mobile particles with at least one contact
    std::int64_t in_contact_mobile = 0;     // ... with at least one mobile partner
    std::int64_t multibody_contacts = 0;    // contacts with a partner that has another contact
    double contact_fraction() const;        // in_contact / particles
    double contact_fraction_mobile() const; // in_contact_mobile / particles
    double multibody_fraction() const;      // multibody_contacts / contacts (0 without contacts)
    double coordination() const;            // (2 mobile contacts + wall contacts) / particles
};

ContactStatistics contact_statistics(std::size_t n_particles,
                                     const std::vector<dem::ContactRecord>& contacts);

} // namespace gs::fields
