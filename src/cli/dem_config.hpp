#pragma once
// Reading the DEM parameters from the configuration (sections system, particle, contact,
// wall, init, neighbor, run).  Used by `dem`, `collide` and `reproduce`.
#include "core/config.hpp"
#include "dem/params.hpp"

namespace gs::cli {

// Throws InputError naming the key for wrong types or impossible values.
dem::DemParams dem_params_from_config(core::Config& cfg);

// Keys of which a configuration gives at most one (dem_params_from_config refuses both): a
// sweep axis over one of them replaces the others in the base configuration (docs/sweep.md).
inline const std::vector<std::vector<std::string>> kAlternativeKeys = {
    {"contact.eta_n", "contact.e_bar"}};

// The sections read by dem_params_from_config.
inline const std::vector<std::string> kDemSections = {"system", "particle", "contact", "wall",
                                                      "init",   "neighbor", "run"};

} // namespace gs::cli
