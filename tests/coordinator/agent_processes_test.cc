#include "coordinator/agent_processes.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>

namespace roverloop::coordinator {
namespace {

using std::chrono::milliseconds;

// A stand-in agent: writes its arguments to "<script>.<rover>.args", then waits (or
// exits with `exit_code` when given).
class FakeAgent {
 public:
  explicit FakeAgent(const std::string& body) {
    dir_ = std::filesystem::temp_directory_path() /
           ("roverloop_agent_processes_" + std::to_string(::getpid()) + "_" +
            std::to_string(counter_++));
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "agent.sh").string();
    std::ofstream script(path_);
    script << "#!/bin/sh\nprintf '%s\\n' \"$@\" > \"$0.$5.tmp\" && mv \"$0.$5.tmp\" \"$0.$5.args\"\n"
           << body << "\n";
    script.close();
    ::chmod(path_.c_str(), 0755);
  }
  // A killed shell's `mv` may still be renaming in its folder (a grandchild the agent
  // processes do not reap): clean up without throwing, again until the folder is gone.
  ~FakeAgent() {
    std::error_code error;
    for (int i = 0; i < 100 && std::filesystem::exists(dir_); ++i) {
      std::filesystem::remove_all(dir_, error);
      if (std::filesystem::exists(dir_)) std::this_thread::sleep_for(milliseconds(10));
    }
  }
  const std::string& path() const { return path_; }
  // The arguments rover `rover`'s process was given, once it wrote them (empty after 20 s).
  std::string ArgumentsOf(const std::string& rover) const {
    const std::string file = path_ + "." + rover + ".args";
    for (int i = 0; i < 4000 && !std::filesystem::exists(file); ++i) {
      std::this_thread::sleep_for(milliseconds(5));
    }
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

 private:
  static inline int counter_ = 0;
  std::filesystem::path dir_;
  std::string path_;
};

TEST(AgentProcesses, StartsOneProcessPerRoverWithItsCommandLine) {
  FakeAgent fake("exit 3");
  AgentProcessOptions options{fake.path(), "127.0.0.1", 4242, "tok"};
  core::StatusOr<std::unique_ptr<AgentProcesses>> processes =
      AgentProcesses::Start(options, {"a", "b"});
  ASSERT_TRUE(processes.ok()) << processes.status().message();
  EXPECT_EQ(fake.ArgumentsOf("a"), "agent\n--connect\n127.0.0.1:4242\n--rover\na\n--token\ntok\n");
  EXPECT_EQ(fake.ArgumentsOf("b"), "agent\n--connect\n127.0.0.1:4242\n--rover\nb\n--token\ntok\n");
  const std::vector<AgentExit> exits = (*processes)->WaitAll(milliseconds(20000));
  ASSERT_EQ(exits.size(), 2u);
  EXPECT_EQ(exits[0].Describe(), "rover 'a': exited with 3");
  EXPECT_EQ(exits[1].Describe(), "rover 'b': exited with 3");
  EXPECT_EQ((*processes)->pid(0), -1);
}

TEST(AgentProcesses, KillRestartAndWait) {
  FakeAgent fake("exec sleep 60");
  core::StatusOr<std::unique_ptr<AgentProcesses>> started =
      AgentProcesses::Start(AgentProcessOptions{fake.path(), "127.0.0.1", 1, ""}, {"a", "b"});
  ASSERT_TRUE(started.ok()) << started.status().message();
  AgentProcesses& processes = **started;
  ASSERT_NE(fake.ArgumentsOf("a"), "");  // its shell has become `sleep`
  const pid_t first = processes.pid(0);
  ASSERT_GT(first, 0);
  ASSERT_TRUE(processes.Kill(0, SIGTERM).ok());
  // Wait until rover a's process is reaped (b's runs on).
  std::vector<AgentExit> exits = processes.WaitAll(milliseconds(50));
  for (int i = 0; i < 400 && exits[0].running; ++i) exits = processes.WaitAll(milliseconds(50));
  EXPECT_EQ(exits[0].Describe(), "rover 'a': killed by signal 15 (Terminated)");
  EXPECT_EQ(exits[1].Describe(), "rover 'b': still running");
  EXPECT_EQ(processes.Kill(0, SIGTERM).message(), "rover 'a': its agent process already ended");
  EXPECT_EQ(processes.Kill(5, SIGTERM).message(), "rover = 5: not one of the 2 agent processes");

  ASSERT_TRUE(processes.Restart(0).ok());
  EXPECT_GT(processes.pid(0), 0);
  EXPECT_NE(processes.pid(0), first);
  ASSERT_TRUE(processes.Restart(1).ok());  // a running one is killed first
  // The destructor kills and reaps what remains.
}

TEST(AgentProcesses, ProgramThatCannotStart) {
  const core::StatusOr<std::unique_ptr<AgentProcesses>> processes = AgentProcesses::Start(
      AgentProcessOptions{"/nonexistent/roverloop", "127.0.0.1", 1, ""}, {"a"});
  ASSERT_FALSE(processes.ok());
  EXPECT_EQ(processes.status().message(),
            "rover 'a': cannot start '/nonexistent/roverloop' (No such file or directory)");
}

}  // namespace
}  // namespace roverloop::coordinator
