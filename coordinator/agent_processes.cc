#include "coordinator/agent_processes.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>
#include <thread>
#include <utility>

extern char** environ;

namespace roverloop::coordinator {

std::string AgentExit::Describe() const {
  const std::string who = "rover '" + rover + "': ";
  if (running) return who + "still running";
  if (exited) return who + "exited with " + std::to_string(exit_code);
  const char* name = strsignal(signal);
  return who + "killed by signal " + std::to_string(signal) +
         (name != nullptr ? std::string(" (") + name + ")" : std::string());
}

core::StatusOr<std::unique_ptr<AgentProcesses>> AgentProcesses::Start(
    AgentProcessOptions options, std::vector<std::string> rovers) {
  if (options.exe.empty()) return core::Status::Error("options.exe is empty: the program to start");
  std::unique_ptr<AgentProcesses> processes(new AgentProcesses(std::move(options)));
  for (std::string& rover : rovers) {
    processes->children_.push_back(Child{std::move(rover), -1, std::nullopt});
    // On an error, the destructor kills the ones already started.
    if (core::Status status = processes->Spawn(processes->children_.back()); !status.ok()) {
      return status;
    }
  }
  return processes;
}

AgentProcesses::~AgentProcesses() {
  for (Child& child : children_) {
    if (child.pid < 0 || child.wait_status) continue;
    ::kill(child.pid, SIGKILL);
    Reap(child, /*block=*/true);
  }
}

std::vector<std::string> AgentProcesses::Arguments(int rover) const {
  if (!CheckRover(rover).ok()) return {};
  std::vector<std::string> arguments = {options_.exe, "agent", "--connect",
                                        options_.host + ":" + std::to_string(options_.port),
                                        "--rover", children_[static_cast<size_t>(rover)].rover};
  if (!options_.token.empty()) {
    arguments.push_back("--token");
    arguments.push_back(options_.token);
  }
  return arguments;
}

pid_t AgentProcesses::pid(int rover) const {
  if (!CheckRover(rover).ok()) return -1;
  const Child& child = children_[static_cast<size_t>(rover)];
  return child.wait_status ? -1 : child.pid;
}

core::Status AgentProcesses::CheckRover(int rover) const {
  if (rover >= 0 && rover < static_cast<int>(children_.size())) return core::Status();
  return core::Status::Error("rover = " + std::to_string(rover) + ": not one of the " +
                             std::to_string(children_.size()) + " agent processes");
}

core::Status AgentProcesses::Spawn(Child& child) {
  const int rover = static_cast<int>(&child - children_.data());
  std::vector<std::string> arguments = Arguments(rover);
  std::vector<char*> argv;
  for (std::string& argument : arguments) argv.push_back(argument.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, options_.exe.c_str(), nullptr, nullptr, argv.data(), environ);
  if (error != 0) {
    child.pid = -1;
    child.wait_status.reset();
    return core::Status::Error("rover '" + child.rover + "': cannot start '" + options_.exe +
                               "' (" + std::strerror(error) + ")");
  }
  child.pid = pid;
  child.wait_status.reset();
  return core::Status();
}

void AgentProcesses::Reap(Child& child, bool block) {
  if (child.pid < 0 || child.wait_status) return;
  int status = 0;
  pid_t reaped;
  do {
    reaped = ::waitpid(child.pid, &status, block ? 0 : WNOHANG);
  } while (reaped < 0 && errno == EINTR);
  if (reaped == child.pid) {
    child.wait_status = status;
  } else if (reaped < 0) {
    child.wait_status = 0;  // not our child any more (ECHILD): nothing to wait for
  }
}

core::Status AgentProcesses::Kill(int rover, int signal) {
  if (core::Status status = CheckRover(rover); !status.ok()) return status;
  Child& child = children_[static_cast<size_t>(rover)];
  if (child.pid < 0 || child.wait_status) {
    return core::Status::Error("rover '" + child.rover + "': its agent process already ended");
  }
  if (::kill(child.pid, signal) != 0) {
    return core::Status::Error("rover '" + child.rover + "': kill(" + std::to_string(child.pid) +
                               ", " + std::to_string(signal) + ") failed (" +
                               std::strerror(errno) + ")");
  }
  return core::Status();
}

core::Status AgentProcesses::Restart(int rover) {
  if (core::Status status = CheckRover(rover); !status.ok()) return status;
  Child& child = children_[static_cast<size_t>(rover)];
  if (child.pid >= 0 && !child.wait_status) {
    ::kill(child.pid, SIGKILL);
    Reap(child, /*block=*/true);
  }
  return Spawn(child);
}

std::vector<AgentExit> AgentProcesses::WaitAll(std::chrono::milliseconds timeout) {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool all_done = true;
    for (Child& child : children_) {
      Reap(child, /*block=*/false);
      all_done = all_done && (child.pid < 0 || child.wait_status.has_value());
    }
    if (all_done || std::chrono::steady_clock::now() >= give_up) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::vector<AgentExit> exits;
  for (const Child& child : children_) {
    AgentExit exit;
    exit.rover = child.rover;
    if (child.pid < 0) {
      exit.exited = true;
      exit.exit_code = -1;  // never started
    } else if (!child.wait_status) {
      exit.running = true;
    } else if (WIFEXITED(*child.wait_status)) {
      exit.exited = true;
      exit.exit_code = WEXITSTATUS(*child.wait_status);
    } else if (WIFSIGNALED(*child.wait_status)) {
      exit.signal = WTERMSIG(*child.wait_status);
    }
    exits.push_back(std::move(exit));
  }
  return exits;
}

}  // namespace roverloop::coordinator
