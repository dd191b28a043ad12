#pragma once
// Reading the DEM parameters from the configuration (sections system, particle, contact,
// wall, init, neighbor, run).  Used by `dem`, `collide` and `reproduce`.
#include "core/config.hpp"
#include "dem/params.hpp"

#include <cstdint>
#include <vector>

namespace gs::cli {

// Throws InputError naming the key for wrong types or impossible values.
dem::DemParams dem_params_from_config(core::Config& cfg);

// The run control of `granshear dem` (sections run, output, fields): durations and times as
// given, and the step counts they become, every one range-checked here (InputError naming the
// key, before anything is written): finite, not negative, at most core::max_step_count steps,
// an interval at least one step, at most 1e6 slabs and 1e6 cells of the coarse-graining grids.
struct FieldOptions {
    bool enabled = true;
    double sample_interval = 0.1; // 250 steps at dt = 4e-4
    std::vector<double> times = {20, 60, 380};
    double window = 2.0;
    double steady_start = 0; // derived default: t_end / 2
    int steady_blocks = 10;
    double slab_width = 1.0, cell_size = 1.0;
    std::int64_t sample_every = 0; // steps between samples
    std::int64_t slabs = 0, cells = 0;
};
struct DemRunControl {
    double t_end = 380.0;
    std::int64_t steps_total = 0;
    double energy_interval = 0.1;
    std::int64_t energy_every = 0;
    std::vector<double> snapshot_times = {0, 20, 60, 380};
    std::vector<std::int64_t> snapshot_steps; // of the times, in their order (not sorted)
    double checkpoint_interval = 20.0;        // 0: none
    std::int64_t checkpoint_every = 0;        // 0: none
    double max_overlap = 0.1;
    FieldOptions fields;
};
// dt and the box (L_x, L_y) from dem_params_from_config.
DemRunControl dem_run_control_from_config(core::Config& cfg, double dt, double box_lx,
                                          double box_ly);

// The sections read by dem_params_from_config.
inline const std::vector<std::string> kDemSections = {"system", "particle", "contact", "wall",
                                                      "init",   "neighbor", "run"};

} // namespace gs::cli
