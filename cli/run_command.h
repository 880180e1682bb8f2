#pragma once
/// `roverloop run` (a mission in the world, with faults and repairs) and `roverloop
/// replay` (run a recorded trace again and check every record).

#include <CLI/CLI.hpp>

namespace roverloop::cli {

/// Registers `run` and `replay` on `app`.
void AddRunCommands(CLI::App& app);

}  // namespace roverloop::cli
