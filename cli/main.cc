/// roverloop: one command with subcommands. See README.md for each with an example.
///
/// Exit codes (README): 0 ok, 1 bad input, 2 no valid schedule. A command-line error of
/// any kind (an unknown flag, a missing argument, a value out of range, a bad choice)
/// is bad input: exit 1 with CLI11's message and a hint to --help, never CLI11's own
/// codes 104-114. `--help` exits 0.

#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/flag_checks.h"
#include "cli/plan_command.h"
#include "cli/run_command.h"
#include "cli/solve_command.h"
#include "cli/view_command.h"

int main(int argc, char** argv) {
  CLI::App app{"roverloop: autonomous planetary rovers that plan, act and repair their schedules"};
  app.require_subcommand(1);
  roverloop::cli::AddSolveCommands(app);
  roverloop::cli::AddPlanCommands(app);
  roverloop::cli::AddRunCommands(app);
  roverloop::cli::AddViewCommand(app);
  roverloop::cli::CheckNumbersBeforeConversion(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    // A subcommand ran: its exit code, its messages already printed.
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    // --help and --help-all print the help and succeed.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    const std::vector<CLI::App*> chosen = app.get_subcommands();
    // A first word that names no subcommand: say so (CLI11 says "A subcommand is required").
    if (chosen.empty() && argc > 1 && argv[1][0] != '-') {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        names += (names.empty() ? "" : ", ") + sub->get_name();
      }
      std::cerr << "roverloop: '" << argv[1] << "' is not a subcommand (subcommands: " << names << ")\n"
                << "Run 'roverloop --help' for the options.\n";
      return 1;
    }
    const std::string command = "roverloop" + (chosen.empty() ? "" : " " + chosen.front()->get_name());
    std::cerr << command << ": " << e.what() << "\n"
              << "Run '" << command << " --help' for the options.\n";
    return 1;
  }
  return 0;
}
