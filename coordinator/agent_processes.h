#pragma once
/// Agents in their own processes (DESIGN.md, "Many rovers", "Faults"): one child per
/// rover, started as `EXE agent --connect HOST:PORT --rover NAME [--token T]`, so that
/// it joins a LinkServer. Tests and fault campaigns kill and restart them.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/status.h"

namespace roverloop::coordinator {

/// What to start and where it connects.
struct AgentProcessOptions {
  /// The program (a path, not looked up in PATH), e.g. /proc/self/exe's target.
  std::string exe;
  /// The coordinator's address, passed as --connect HOST:PORT.
  std::string host = "127.0.0.1";
  uint16_t port = 0;
  /// Passed as --token when not empty.
  std::string token;
};

/// How one rover's process ended, as WaitAll saw it.
struct AgentExit {
  std::string rover;
  /// Still running when WaitAll gave up.
  bool running = false;
  /// It exited (exit_code is its status) or was killed (signal is the signal's number).
  bool exited = false;
  int exit_code = 0;
  int signal = 0;

  /// E.g. "rover 'a': exited with 0", "rover 'b': killed by signal 9 (Killed)",
  /// "rover 'c': still running".
  std::string Describe() const;
};

/// The rovers' agent processes. Not thread-safe: one owner drives it.
class AgentProcesses {
 public:
  /// Starts one process per rover in `rovers`, in order. Error: options.exe is empty
  /// or a process cannot be started (the message names the rover and why); the ones
  /// already started are killed.
  static core::StatusOr<std::unique_ptr<AgentProcesses>> Start(AgentProcessOptions options,
                                                               std::vector<std::string> rovers);

  /// Kills (SIGKILL) and reaps every process still running.
  ~AgentProcesses();
  AgentProcesses(const AgentProcesses&) = delete;
  AgentProcesses& operator=(const AgentProcesses&) = delete;

  /// The command line of rover `rover`'s process (argv, the program first).
  std::vector<std::string> Arguments(int rover) const;

  /// Rover `rover`'s process id; -1 once it was reaped (or for no such rover).
  pid_t pid(int rover) const;

  /// Sends `signal` to rover `rover`'s process (it is reaped by WaitAll or Restart).
  /// Errors: no such rover; its process was already reaped; kill(2) failed.
  core::Status Kill(int rover, int signal);

  /// Starts rover `rover`'s process again (killing and reaping the old one first if it
  /// still runs). Errors: no such rover; the process cannot be started.
  core::Status Restart(int rover);

  /// Waits up to `timeout` for every process to end; returns each rover's outcome, in
  /// rover order (the processes still running are reported as such, not killed).
  std::vector<AgentExit> WaitAll(std::chrono::milliseconds timeout);

 private:
  struct Child {
    std::string rover;
    pid_t pid = -1;
    std::optional<int> wait_status;  // set once reaped
  };

  explicit AgentProcesses(AgentProcessOptions options) : options_(std::move(options)) {}
  core::Status Spawn(Child& child);
  /// Reaps `child` if it ended (waiting for it when `block`).
  void Reap(Child& child, bool block);
  core::Status CheckRover(int rover) const;

  AgentProcessOptions options_;
  std::vector<Child> children_;
};

}  // namespace roverloop::coordinator
