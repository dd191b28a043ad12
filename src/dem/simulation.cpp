#include "dem/simulation.hpp"

#include <stdexcept>
#include <type_traits>

namespace gs::dem {

namespace {
std::unique_ptr<Engine> make_engine(const DemParams& p) {
    return p.lazy_free_flight ? make_lazy_engine(p) : make_sweep_engine(p);
}
} // namespace

Simulation::Simulation(const DemParams& params) : engine_(make_engine(params)) {
    engine_->place_random();
    engine_->reset_history();
}

Simulation::Simulation(const DemParams& params, const Particles& initial)
    : engine_(make_engine(params)) {
    engine_->set_state(initial);
    engine_->reset_history();
}

Simulation::Simulation(const DemParams& params, RestoreTag) : engine_(make_engine(params)) {}

const WallsBoundary& Simulation::walls() const {
    const auto* w = walls_or_null();
    if (!w) throw std::logic_error("dem::Simulation: this box has no walls");
    return *w;
}

const std::vector<WallContact>& Simulation::wall_contacts() const {
    static const std::vector<WallContact> none;
    const auto* w = walls_or_null();
    return w ? w->contacts : none;
}

double Simulation::image_offset() const {
    const auto* le = std::get_if<LeesEdwardsBoundary>(&engine_->boundary());
    return le ? le->offset : 0.0;
}

int Simulation::min_image(double& dx, double& dy) const {
    return std::visit([&](const auto& b) { return b.min_image(dx, dy); }, engine_->boundary());
}

double Simulation::min_image_x(double dx) const {
    const double lx = box().lx;
    return dx - lx * std::round(dx / lx);
}

Particles Simulation::state_in_box() const {
    Particles s = particles();
    const double lx = box().lx;
    std::visit(
        [&](const auto& b) {
            using B = std::decay_t<decltype(b)>;
            for (std::size_t i = 0; i < s.size(); ++i) {
                if constexpr (B::sheared) {
                    const int image = b.image_of(s.y[i]);
                    s.y[i] -= image * box().ly;
                    s.x[i] -= image * b.offset;
                    s.vx[i] -= b.image_velocity(image);
                    s.vx_prev[i] -= b.image_velocity(image);
                } else if constexpr (B::periodic_y) {
                    s.y[i] = b.wrap_y(s.y[i]);
                }
                s.x[i] = wrap(s.x[i], lx);
            }
        },
        engine_->boundary());
    return s;
}

double Simulation::boundary_work() const {
    return engine_->energetics().boundary_work;
}

} // namespace gs::dem
