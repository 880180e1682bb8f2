#pragma once
/// `roverloop solve` and `roverloop bench`: the scheduler alone on benchmark files.

#include <CLI/CLI.hpp>

namespace roverloop::cli {

/// Registers `solve` and `bench` on `app`.
void AddSolveCommands(CLI::App& app);

}  // namespace roverloop::cli
