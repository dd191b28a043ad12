#include "fields/contact_statistics.hpp"

namespace gs::fields {

double ContactStatistics::contact_fraction() const {
    return particles > 0 ? static_cast<double>(in_contact) / static_cast<double>(particles) : 0.0;
}
double ContactStatistics::contact_fraction_mobile() const {
    return particles > 0 ? static_cast<double>(in_contact_mobile) / static_cast<double>(particles)
                         : 0.0;
}
double ContactStatistics::multibody_fraction() const {
    return contacts > 0 ? static_cast<double>(multibody_contacts) / static_cast<double>(contacts)
                        : 0.0;
}
double ContactStatistics::coordination() const {
    return particles > 0 ? static_cast<double>(2 * (contacts - wall_contacts) + wall_contacts) /
                               static_cast<double>(particles)
                         : 0.0;
}

ContactStatistics contact_statistics(std::size_t n_particles,
                                     const std::vector<dem::ContactRecord>& contacts) {
    ContactStatistics s;
    s.particles = static_cast<std::int64_t>(n_particles);
    s.contacts = static_cast<std::int64_t>(contacts.size());
    std::vector<std::int32_t> degree(n_particles, 0), mobile_degree(n_particles, 0);
    for (const auto& c : contacts) {
        ++degree[c.i];
        if (c.j >= 0) {
            ++degree[c.j];
            ++mobile_degree[c.i];
            ++mobile_degree[c.j];
        } else {
            ++s.wall_contacts;
        }
    }
    for (std::size_t i = 0; i < n_particles; ++i) {
        if (degree[i] > 0) ++s.in_contact;
        if (mobile_degree[i] > 0) ++s.in_contact_mobile;
    }
    for (const auto& c : contacts)
        if (degree[c.i] > 1 || (c.j >= 0 && degree[c.j] > 1)) ++s.multibody_contacts;
    return s;
}

} // namespace gs::fields
