// Golden tests of every subcommand's bad flags and values (issue 10): each case pins the
// exit code (1: bad input, README) and the first line of stderr, which names the
// subcommand, the flag, the value and the rule. None of them starts any work.

#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <vector>

#include "run_roverloop.h"

namespace {

using namespace roverloop_cli_test;  // NOLINT(build/namespaces): the test helpers

// One bad command line. In `args` and `first_line`, "{scenario}" stands for lab-single's
// path and "{jsp}" for a 2 x 2 job shop file.
struct BadFlagCase {
  std::vector<std::string> args;
  std::string first_line;
};

void PrintTo(const BadFlagCase& c, std::ostream* out) {
  for (const std::string& a : c.args) *out << a << " ";
}

std::string Substitute(std::string text, const std::string& jsp) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"{scenario}", kScenario}, {"{jsp}", jsp}}) {
    for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
      text.replace(at, from.size(), to);
    }
  }
  return text;
}

const std::string kRange = "must be a whole number in ";

const std::vector<BadFlagCase> kCases = {
    // The first word.
    {{"frobnicate"},
     "roverloop: 'frobnicate' is not a subcommand (subcommands: solve, bench, plan, generate, run, coordinator, "
     "agent, replay, view)"},
    // solve
    {{"solve", "{jsp}", "--format", "jsp", "--seed", "-3"}, "roverloop solve: --seed: '-3': " + kRange + "[0, 18446744073709551615]"},
    {{"solve", "{jsp}", "--format", "jsp", "--max-fail", "x"}, "roverloop solve: --max-fail: 'x': must be a whole number >= 1"},
    {{"solve", "{jsp}", "--format", "jsp", "--vehicles", "0"}, "roverloop solve: --vehicles: '0': " + kRange + "[1, 100]"},
    {{"solve", "{jsp}", "--format", "jsp", "--chaining-above", "-1"},
     "roverloop solve: --chaining-above: '-1': must be a whole number >= 0"},
    {{"solve", "{jsp}", "--format", "jsp", "--vehicles", "2"},
     "roverloop solve: --vehicles and --fms-makespan apply to --format fms only (the format is jsp)"},
    {{"solve", "{jsp}", "--format", "fms", "--fms-makespan", "never"},
     "roverloop solve: --fms-makespan: never not in {delivery,last-operation}"},
    {{"solve", "{jsp}", "--format", "jsp", "--fleet-evaluations", "-1"},
     "roverloop solve: --fleet-evaluations: '-1': " + kRange + "[0, 1099511627776]"},
    {{"solve", "{jsp}", "--format", "jsp", "--fleet-iflat", "0"}, "roverloop solve: --fleet-iflat: '0': " + kRange + "[1, 1000]"},
    {{"solve", "{jsp}", "--format", "jsp", "--json", "extra"}, "roverloop solve: The following argument was not expected: extra"},
    // bench
    {{"bench"}, "roverloop bench: DIR is required"},
    {{"bench", "/nonexistent", "--format", "jsp"},
     "roverloop bench: '/nonexistent' is not a folder: give a folder of instances, e.g. ../shared/benchmarks/jsp"},
    {{"bench", "/tmp", "--format", "jsp", "--time-limit", "0"},
     "roverloop bench: --time-limit: '0': must be a finite number in (0, 1e+06] (seconds)"},
    {{"bench", "/tmp", "--format", "jsp", "--vehicles", "101"}, "roverloop bench: --vehicles: '101': " + kRange + "[1, 100]"},
    {{"bench", "/tmp", "--format", "sql"}, "roverloop bench: --format: sql not in {jsp,rcpsp-max,sdst,scenario,fms}"},
    // plan
    {{"plan"}, "roverloop plan: SCENARIO is required"},
    {{"plan", "{scenario}", "--dispatch", "fastest"}, "roverloop plan: --dispatch: fastest not in {auction,round-robin,central}"},
    {{"plan", "{scenario}", "--dispatch"}, "roverloop plan: --dispatch: 1 required TEXT:{auction,round-robin,central} missing"},
    {{"plan", "{scenario}", "--gantt", "/nonexistent/g.svg"}, "roverloop plan: cannot write '/nonexistent/g.svg'"},
    // generate
    {{"generate", "--jobs", "0"}, "roverloop generate: jobs = 0: must be in [1, 100000]"},
    {{"generate", "--jobs", "-1"}, "roverloop generate: jobs = -1: must be in [1, 100000]"},
    {{"generate", "--jobs", "100001"},
     "roverloop generate: jobs = 100001: must be in [1, 100000] (the most a scenario may have: planning takes "
     "about 1 KB per activity)"},
    {{"generate", "--jobs", "100000", "--facilities", "8", "--max-operations", "6"},
     "roverloop generate: jobs x max_operations = 100000 x 6 = 600000: at most 500000 operations in all (a "
     "scenario's limit); lower jobs or max_operations"},
    {{"generate", "--facilities", "0"}, "roverloop generate: facilities = 0: must be in [1, 1000]"},
    {{"generate", "--capacity", "0"}, "roverloop generate: capacity = 0: must be in [1, 1000]"},
    {{"generate", "--rovers", "101"}, "roverloop generate: rovers = 101: must be in [1, 100]"},
    {{"generate", "--battery", "none"}, "roverloop generate: --battery: none not in {tight,loose}"},
    {{"generate", "--family", "other"}, "roverloop generate: --family: other not in {laboratory,shared}"},
    {{"generate", "--min-operations", "3", "--max-operations", "2"},
     "roverloop generate: max_operations = 2 < min_operations = 3: the range of operations per job is empty"},
    {{"generate", "--rugged-zones", "51"}, "roverloop generate: rugged_zones = 51: must be in [0, 50]"},
    {{"generate", "--out", "/nonexistent/x.textproto"}, "roverloop generate: cannot write '/nonexistent/x.textproto'"},
    // run
    {{"run"}, "roverloop run: SCENARIO is required"},
    {{"run", "{scenario}", "--dispatch", "fastest"}, "roverloop run: --dispatch: fastest not in {auction,round-robin,central}"},
    {{"run", "{scenario}", "--agents", "cloud"}, "roverloop run: --agents: cloud not in {inproc,threads,processes}"},
    {{"run", "{scenario}", "--threads", "0"}, "roverloop run: --threads: '0': must be a whole number in [1, 1024]"},
    {{"run", "{scenario}", "--join-timeout", "0"}, "roverloop run: --join-timeout: '0': must be a finite number in (0, 1e+15]"},
    {{"run", "{scenario}", "--rejoin-wait", "-1"}, "roverloop run: --rejoin-wait: '-1': must be a finite number in [0, 1e+15]"},
    {{"run", "{scenario}", "--events", "/nonexistent.textproto"},
     "roverloop run: /nonexistent.textproto: cannot open the file for reading"},
    // coordinator
    {{"coordinator"}, "roverloop coordinator: SCENARIO is required"},
    {{"coordinator", "{scenario}", "--dispatch", "fastest"},
     "roverloop coordinator: --dispatch: fastest not in {auction,round-robin,central}"},
    {{"coordinator", "{scenario}", "--listen", "nowhere"},
     "roverloop coordinator: --listen = 'nowhere': expected HOST:PORT with PORT in [0, 65535], e.g. 127.0.0.1:7400"},
    {{"coordinator", "{scenario}", "--listen", "127.0.0.1:99999"},
     "roverloop coordinator: --listen = '127.0.0.1:99999': expected HOST:PORT with PORT in [0, 65535], e.g. "
     "127.0.0.1:7400"},
    {{"coordinator", "{scenario}", "--step", "0"}, "roverloop coordinator: --step: '0': " + kRange + "[1, 1000000] (time units)"},
    // agent
    {{"agent", "--connect", "127.0.0.1:x"},
     "roverloop agent: --connect = '127.0.0.1:x': expected HOST:PORT with PORT in [0, 65535], e.g. 127.0.0.1:7400"},
    {{"agent", "extra"}, "roverloop agent: The following argument was not expected: extra"},
    // replay
    {{"replay"}, "roverloop replay: TRACE is required"},
    {{"replay", "/nonexistent/trace.pb"}, "roverloop replay: cannot open '/nonexistent/trace.pb': No such file or directory"},
    {{"replay", "{scenario}", "extra"}, "roverloop replay: The following argument was not expected: extra"},
    // view
    {{"view"}, "roverloop view: TRACE is required"},
    {{"view", "/nonexistent/t.pb", "--out"}, "roverloop view: --out: 1 required TEXT missing"},
    {{"view", "a.pb", "b.pb"}, "roverloop view: The following argument was not expected: b.pb"},
    {{"view", "{scenario}"},
     "roverloop view: {scenario}: record 0 at byte 0 does not parse: the trace is truncated or not a roverloop trace"},
};

class BadFlagTest : public ::testing::TestWithParam<BadFlagCase> {};

TEST_P(BadFlagTest, ExitsOneNamingTheFlagAndTheRule) {
  const fs::path jsp = TempDir("bad_flag_jsp") / "tiny";
  std::ofstream(jsp) << "2 2\n0 3 1 2\n1 2 0 4\n";
  std::vector<std::string> args;
  for (const std::string& a : GetParam().args) args.push_back(Substitute(a, jsp.string()));
  const Outcome o = RunRoverloop(args);
  EXPECT_EQ(o.exit_code, 1) << o.err;
  EXPECT_EQ(FirstLine(o.err), Substitute(GetParam().first_line, jsp.string()));
  EXPECT_EQ(o.out, "") << "bad input starts no work and prints nothing on stdout";
}

INSTANTIATE_TEST_SUITE_P(EverySubcommand, BadFlagTest, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadFlagCase>& param_info) {
                           // A stable name: the subcommand and the case's index.
                           return param_info.param.args.front() + "_" + std::to_string(param_info.index);
                         });

// The same flag with a good value is accepted, so the cases above fail on the value.
TEST(CliDispatch, EveryChoiceIsAcceptedByPlan) {
  for (const std::string dispatch : {"auction", "round-robin", "central"}) {
    const Outcome o = RunRoverloop({"plan", kScenario, "--dispatch", dispatch, "--max-fail", "10"});
    EXPECT_EQ(o.exit_code, 0) << dispatch << ": " << o.err;
    EXPECT_EQ(FirstLine(o.out).rfind("lab-single: 6 jobs, 5 facilities, 1 rover(s)", 0), 0u) << o.out;
  }
}

}  // namespace
