#pragma once
// Helpers shared by the subcommands: configuration loading with --set overrides, output
// directory handling, progress printing.
#include "cli/config_files.hpp" // load_config, prepare_output_dir, source_dir (granshear_config)
#include "core/config.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace gs::cli {

// A python interpreter that has numpy and matplotlib (Debian's /usr/bin/python3 first).
std::string find_python();

} // namespace gs::cli
