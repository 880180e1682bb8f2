#pragma once
/// `roverloop plan` (schedule a scenario) and `roverloop generate` (write a scenario of a
/// generated family).

#include <CLI/CLI.hpp>

namespace roverloop::cli {

/// Registers `plan` and `generate` on `app`.
void AddPlanCommands(CLI::App& app);

}  // namespace roverloop::cli
