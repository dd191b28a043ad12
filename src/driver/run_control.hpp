#pragma once
// What a DEM run does besides stepping (docs/dem.md, "Runs"): how long, what it writes and
// when, what it measures.  Durations and times as given and the step counts they become;
// filled and range-checked by the CLI's configuration reader (cli/dem_config.hpp), so that
// every count is known to be sane before anything is written.
#include <cstdint>
#include <vector>

namespace gs::driver {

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

} // namespace gs::driver
