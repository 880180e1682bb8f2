/// roverloop: one command with subcommands. See README.md for each with an example.

#include <CLI/CLI.hpp>

#include "cli/plan_command.h"
#include "cli/run_command.h"
#include "cli/solve_command.h"

int main(int argc, char** argv) {
  CLI::App app{"roverloop: autonomous planetary rovers that plan, act and repair their schedules"};
  app.require_subcommand(1);
  roverloop::cli::AddSolveCommands(app);
  roverloop::cli::AddPlanCommands(app);
  roverloop::cli::AddRunCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return 0;
}
