#pragma once
// Runs the built `roverloop` binary for the command-line tests: its exit code, stdout
// and stderr, each test's files in a fresh temporary folder.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace roverloop_cli_test {

namespace fs = std::filesystem;

struct Outcome {
  int exit_code = -1;
  std::string out;
  std::string err;
};

inline std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh folder for one test's files.
inline fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("roverloop_cli_test_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Runs `roverloop args...`, stdout and stderr to files (no pipe to fill), and waits.
inline Outcome RunRoverloop(const std::vector<std::string>& args) {
  static int runs = 0;
  const fs::path dir = TempDir("run" + std::to_string(++runs));
  const std::string out_path = (dir / "stdout").string(), err_path = (dir / "stderr").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> argv_text = {ROVERLOOP_EXE};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  Outcome outcome;
  pid_t pid = 0;
  if (posix_spawn(&pid, ROVERLOOP_EXE, &actions, nullptr, argv.data(), environ) != 0) {
    ADD_FAILURE() << "cannot start " << ROVERLOOP_EXE;
    posix_spawn_file_actions_destroy(&actions);
    return outcome;
  }
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  waitpid(pid, &status, 0);
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  outcome.out = ReadAll(out_path);
  outcome.err = ReadAll(err_path);
  return outcome;
}

inline std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

inline const std::string kScenario = std::string(ROVERLOOP_SCENARIOS_DIR) + "/lab-single.textproto";

}  // namespace roverloop_cli_test
