#pragma once
// Subcommands register themselves here (one file per command in cli/), so main.cpp never
// changes when a command is added.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace gs::cli {

// A setup function adds the subcommand's options to `sub` and returns the function that
// runs it (after parsing) and gives the exit code.
using Runner = std::function<int()>;
using Setup = std::function<Runner(CLI::App& sub)>;

struct Command {
    std::string name;
    std::string description;
    Setup setup;
};

std::vector<Command>& registry();

struct Registrar {
    Registrar(std::string name, std::string description, Setup setup) {
        registry().push_back({std::move(name), std::move(description), std::move(setup)});
    }
};

} // namespace gs::cli
