// Golden tests of the `roverloop` command line: each runs the built binary and pins
// its exit code (README: 0 ok, 1 bad input, 2 no valid schedule), the main line of its
// error, and the JSON fields README documents for `solve --json` and `plan --json`.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "run_roverloop.h"

namespace {

using namespace roverloop_cli_test;  // NOLINT(build/namespaces): the test helpers

// A 2 x 2 job shop with a known optimum: machine 0 carries 3 + 4, so 7 is the lower
// bound, reached by job 0 then job 1 on machine 0 and job 1 then job 0 on machine 1.
std::string TinyJobShop() {
  const fs::path path = TempDir("jsp") / "tiny2x2";
  std::ofstream(path) << "2 2\n0 3 1 2\n1 2 0 4\n";
  return path.string();
}

// No run of 40 digits: a range error states its limit, not the largest double.
void ExpectNoHugeNumber(const std::string& text) {
  EXPECT_FALSE(std::regex_search(text, std::regex("[0-9]{40}"))) << text;
}

// --- exit codes of the parser's errors -------------------------------------------

TEST(CliExitCodes, HelpExitsZero) {
  const Outcome top = RunRoverloop({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("solve"), std::string::npos);
  const Outcome solve = RunRoverloop({"solve", "--help"});
  EXPECT_EQ(solve.exit_code, 0);
  EXPECT_NE(solve.out.find("--time-limit"), std::string::npos);
}

TEST(CliExitCodes, NoSubcommand) {
  const Outcome o = RunRoverloop({});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err, "roverloop: A subcommand is required\nRun 'roverloop --help' for the options.\n");
}

TEST(CliExitCodes, UnknownFlag) {
  const Outcome o = RunRoverloop({"plan", kScenario, "--bogus"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err,
            "roverloop plan: The following argument was not expected: --bogus\n"
            "Run 'roverloop plan --help' for the options.\n");
}

TEST(CliExitCodes, MissingArgument) {
  const Outcome file = RunRoverloop({"solve", "--format", "jsp"});
  EXPECT_EQ(file.exit_code, 1);
  EXPECT_EQ(FirstLine(file.err), "roverloop solve: FILE is required");
  const Outcome format = RunRoverloop({"solve", "x"});
  EXPECT_EQ(format.exit_code, 1);
  EXPECT_EQ(FirstLine(format.err), "roverloop solve: --format is required");
  const Outcome value = RunRoverloop({"run", kScenario, "--step"});
  EXPECT_EQ(value.exit_code, 1);
  EXPECT_EQ(FirstLine(value.err), "roverloop run: --step: 1 required INT:[1, 1000000] missing");
}

TEST(CliExitCodes, BadChoice) {
  const Outcome o = RunRoverloop({"solve", "x", "--format", "xml"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(FirstLine(o.err), "roverloop solve: --format: xml not in {jsp,rcpsp-max,sdst,scenario,fms}");
  const Outcome strategy = RunRoverloop({"run", kScenario, "--strategy", "best"});
  EXPECT_EQ(strategy.exit_code, 1);
  EXPECT_EQ(FirstLine(strategy.err), "roverloop run: --strategy: best not in {local,global}");
}

TEST(CliExitCodes, OutOfRangeStatesTheLimit) {
  const Outcome fail = RunRoverloop({"plan", kScenario, "--max-fail", "0"});
  EXPECT_EQ(fail.exit_code, 1);
  EXPECT_EQ(FirstLine(fail.err), "roverloop plan: --max-fail: '0': must be a whole number >= 1");
  // A flag still checked by CLI11's PositiveNumber in its file: ours replaces it.
  const Outcome timeout = RunRoverloop({"run", kScenario, "--reply-timeout", "-1"});
  EXPECT_EQ(timeout.exit_code, 1);
  EXPECT_EQ(FirstLine(timeout.err), "roverloop run: --reply-timeout: '-1': must be a finite number in (0, 1e+15]");
  ExpectNoHugeNumber(timeout.err);
  const Outcome huge = RunRoverloop({"plan", kScenario, "--max-fail", "99999999999999999999"});
  EXPECT_EQ(huge.exit_code, 1);
  ExpectNoHugeNumber(huge.err);
}

// --- flag values -----------------------------------------------------------------

TEST(CliFlagValues, TimeLimitMustBeFiniteAndPositive) {
  for (const std::string value : {"nan", "inf", "-inf", "0", "-1", "1e7", "ten"}) {
    for (const std::string command : {"solve", "plan"}) {
      std::vector<std::string> args = {command, kScenario, "--time-limit", value};
      if (command == "solve") args.insert(args.end(), {"--format", "scenario"});
      const Outcome o = RunRoverloop(args);
      EXPECT_EQ(o.exit_code, 1) << command << " " << value;
      EXPECT_EQ(FirstLine(o.err), "roverloop " + command + ": --time-limit: '" + value +
                                      "': must be a finite number in (0, 1e+06] (seconds)");
    }
  }
}

// The limit holds for the whole command: when reading the input spends it, no search
// starts, and the answer names the user's limit (not what was left of it), exit 2.
TEST(CliFlagValues, TimeLimitSpentByReadingAnswersAtOnce) {
  const std::regex said(
      "no schedule within the time limit of 1e-09 s \\(reading the input took [0-9.e-]+ s of it\\): raise the "
      "time limit");
  const Outcome plan = RunRoverloop({"plan", kScenario, "--time-limit", "1e-9"});
  EXPECT_EQ(plan.exit_code, 2);
  EXPECT_TRUE(std::regex_search(plan.out, said)) << plan.out;
  const Outcome solve = RunRoverloop({"solve", TinyJobShop(), "--format", "jsp", "--time-limit", "1e-9"});
  EXPECT_EQ(solve.exit_code, 2);
  EXPECT_TRUE(std::regex_search(solve.out, said)) << solve.out;
  EXPECT_NE(solve.out.find("makespan    none"), std::string::npos) << solve.out;
}

TEST(CliFlagValues, SeedIsNotWrapped) {
  for (const std::string value : {"-1", "18446744073709551616", "1.5", "0x10"}) {
    const Outcome plan = RunRoverloop({"plan", kScenario, "--seed", value});
    EXPECT_EQ(plan.exit_code, 1) << value;
    EXPECT_EQ(FirstLine(plan.err),
              "roverloop plan: --seed: '" + value + "': must be a whole number in [0, 18446744073709551615]");
  }
  // run's --seed is checked by the command-wide rule of main.cc.
  const Outcome run = RunRoverloop({"run", kScenario, "--seed", "-1"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(FirstLine(run.err), "roverloop run: --seed: '-1': must be a whole number in [0, 18446744073709551615]");
  const Outcome generate = RunRoverloop({"generate", "--seed", "-1"});
  EXPECT_EQ(generate.exit_code, 1);
}

TEST(CliFlagValues, BenchCsvThatCannotBeWritten) {
  const fs::path dir = TempDir("bench");
  std::ofstream(dir / "tiny") << "2 2\n0 3 1 2\n1 2 0 4\n";
  const std::string csv = (dir / "no-such-folder" / "out.csv").string();
  const Outcome o = RunRoverloop({"bench", dir.string(), "--format", "jsp", "--time-limit", "1", "--csv", csv});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.out.find("tiny"), std::string::npos) << "the table is still printed: " << o.out;
  EXPECT_EQ(o.out.find("csv: "), std::string::npos) << o.out;
  EXPECT_NE(o.err.find("roverloop bench: could not write '" + csv + "'"), std::string::npos) << o.err;
}

TEST(CliFlagValues, BenchBestKnownRowTooShort) {
  const fs::path dir = TempDir("bench_short");
  std::ofstream(dir / "tiny") << "2 2\n0 3 1 2\n1 2 0 4\n";
  std::ofstream(dir / "BEST_KNOWN.tsv") << "instance\tn_jobs\tn_machines\tlower_bound\tupper_bound\toptimal\tsource\n"
                                         "tiny\t2\t2\t7\n";
  const Outcome o = RunRoverloop({"bench", dir.string(), "--format", "jsp", "--time-limit", "1"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(FirstLine(o.err), "roverloop bench: " + (dir / "BEST_KNOWN.tsv").string() +
                                  ":2: 4 tab-separated cells: expected instance, n_jobs, n_machines, lower_bound, "
                                  "upper_bound, optimal[, source]");
}

// --- unbounded simulated work --------------------------------------------------

TEST(CliRunLimits, StepIsCapped) {
  const Outcome huge = RunRoverloop({"run", kScenario, "--step", "9223372036854775807"});
  EXPECT_EQ(huge.exit_code, 1);
  EXPECT_EQ(FirstLine(huge.err),
            "roverloop run: --step: '9223372036854775807': must be a whole number in [1, 1000000] (time units)");
  EXPECT_EQ(RunRoverloop({"run", kScenario, "--step", "0"}).exit_code, 1);
}

TEST(CliRunLimits, MaxTime) {
  const Outcome zero = RunRoverloop({"run", kScenario, "--max-time", "0"});
  EXPECT_EQ(zero.exit_code, 1);
  EXPECT_EQ(FirstLine(zero.err),
            "roverloop run: --max-time: '0': must be a whole number in [1, 1000000000000] (time units)");
  // lab-single takes 9817 time units: stopped at 100, the mission is not completed.
  const fs::path out = TempDir("max_time");
  const Outcome short_run = RunRoverloop({"run", kScenario, "--max-time", "100", "--out", out.string()});
  EXPECT_EQ(short_run.exit_code, 2);
  EXPECT_EQ(FirstLine(short_run.out), "lab-single: NOT completed 0/6 jobs (local repair, seed 1)");
  EXPECT_NE(short_run.out.find("failure: the mission did not finish by t=100"), std::string::npos) << short_run.out;
}

TEST(CliRunLimits, WallLimitSaysSo) {
  const Outcome bad = RunRoverloop({"run", kScenario, "--wall-limit", "nan"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_EQ(FirstLine(bad.err), "roverloop run: --wall-limit: 'nan': must be a finite number in (0, 1e+06] (seconds)");
  // A limit no run can meet: stopped at once, exit 2, and stderr says why.
  const fs::path out = TempDir("wall_limit");
  const Outcome stopped = RunRoverloop({"run", kScenario, "--wall-limit", "1e-9", "--out", out.string()});
  EXPECT_EQ(stopped.exit_code, 2);
  EXPECT_EQ(FirstLine(stopped.out), "lab-single: NOT completed 0/6 jobs (local repair, seed 1)");
  EXPECT_EQ(FirstLine(stopped.err).rfind("roverloop run: stopped at the wall-clock limit after ", 0), 0u) << stopped.err;
  EXPECT_NE(stopped.err.find("(--wall-limit 1e-09) at t=0, 0/6 jobs delivered"), std::string::npos) << stopped.err;
  // Stopped before the first observation: no battery was sensed, and none is printed.
  EXPECT_NE(stopped.out.find("\nlowest battery robot: n/a (not observed before the run stopped)\n"), std::string::npos)
      << stopped.out;
  const nlohmann::json report = nlohmann::json::parse(ReadAll(out / "report.json"));
  ASSERT_EQ(report["battery"].size(), 1u);
  EXPECT_EQ(report["battery"][0], nlohmann::json({{"rover", "robot"}})) << report["battery"];
}

// --- files ---------------------------------------------------------------------

TEST(CliFiles, DirectoryWhereAFileIsExpected) {
  const std::string dir = TempDir("a_dir").string();
  const Outcome plan = RunRoverloop({"plan", dir});
  EXPECT_EQ(plan.exit_code, 1);
  EXPECT_EQ(plan.err, "roverloop plan: '" + dir + "' is a directory, expected a file\n");
  const Outcome scenario = RunRoverloop({"solve", dir, "--format", "scenario"});
  EXPECT_EQ(scenario.exit_code, 1);
  EXPECT_EQ(scenario.err, "roverloop solve: '" + dir + "' is a directory, expected a file\n");
  const Outcome jsp = RunRoverloop({"solve", dir, "--format", "jsp"});
  EXPECT_EQ(jsp.exit_code, 1);
  EXPECT_EQ(jsp.err, "roverloop solve: '" + dir + "' is a directory, expected a file\n");
  const Outcome fms = RunRoverloop({"solve", dir + "+" + dir, "--format", "fms"});
  EXPECT_EQ(fms.exit_code, 1);
  EXPECT_EQ(fms.err, "roverloop solve: '" + dir + "' is a directory, expected a file\n");
  const Outcome plus = RunRoverloop({"solve", "+", "--format", "fms"});
  EXPECT_EQ(plus.exit_code, 1);
  EXPECT_EQ(FirstLine(plus.err),
            "roverloop solve: '+': an fms instance is a job set and a layout joined by '+', e.g. "
            "dir/Jobset01.txt+Layout1.txt");
}

TEST(CliFiles, DirectoryGivenToRunAndReplay) {
  const std::string dir = TempDir("run_dir").string();
  const Outcome scenario = RunRoverloop({"run", dir});
  EXPECT_EQ(scenario.exit_code, 1);
  EXPECT_EQ(scenario.err, "roverloop run: '" + dir + "' is a directory, expected a file\n");
  const Outcome events = RunRoverloop({"run", kScenario, "--events", dir, "--out", (TempDir("run_dir_out")).string()});
  EXPECT_EQ(events.exit_code, 1);
  EXPECT_EQ(events.err, "roverloop run: '" + dir + "' is a directory, expected a file\n");
  const Outcome replay = RunRoverloop({"replay", dir});
  EXPECT_EQ(replay.exit_code, 1);
  EXPECT_EQ(replay.err, "roverloop replay: '" + dir + "' is a directory, expected a trace file (trace.pb)\n");
}

// An endless stream is refused at a reader's cap, not read until memory runs out.
TEST(CliFiles, DevZeroIsCapped) {
  const Outcome jsp = RunRoverloop({"solve", "/dev/zero", "--format", "jsp"});
  EXPECT_EQ(jsp.exit_code, 1);
  EXPECT_EQ(jsp.err, "roverloop solve: /dev/zero:1: line longer than 67108864 bytes: not a benchmark file\n");
  const Outcome plan = RunRoverloop({"plan", "/dev/zero"});
  EXPECT_EQ(plan.exit_code, 1);
  EXPECT_EQ(plan.err, "roverloop plan: /dev/zero: longer than 268435456 bytes: not a scenario file (or split it)\n");
  const Outcome replay = RunRoverloop({"replay", "/dev/zero"});
  EXPECT_EQ(replay.exit_code, 1);
  EXPECT_EQ(replay.err, "roverloop replay: /dev/zero: record 0 at byte 0 is empty: not a roverloop trace\n");
}

// A scenario that breaks a rule is refused with that rule, once (validated once per
// run: Simulation::Create validates, the world does not again), by every command.
TEST(CliFiles, AnInvalidScenarioIsRefusedOnceWithItsRule) {
  std::ifstream in(kScenario);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string speed = "speed: 0.5";
  ASSERT_NE(text.find(speed), std::string::npos);
  text.replace(text.find(speed), speed.size(), "speed: -1");
  const fs::path path = TempDir("invalid_scenario") / "fast-backwards.textproto";
  std::ofstream(path) << text;
  const std::string rule = path.string() + ": rovers[0] 'robot': speed = -1: must be > 0 and finite\n";
  for (const std::string command : {"run", "coordinator", "plan"}) {
    std::vector<std::string> args = {command, path.string(), "--out", (TempDir("invalid_out") / command).string()};
    if (command == "coordinator") args.insert(args.end(), {"--listen", "127.0.0.1:0"});
    if (command == "plan") args.resize(2);
    const Outcome o = RunRoverloop(args);
    EXPECT_EQ(o.exit_code, 1) << command;
    EXPECT_EQ(o.err, "roverloop " + command + ": " + rule);
  }
}

TEST(CliFiles, MissingFile) {
  const Outcome o = RunRoverloop({"plan", "/nonexistent/x.textproto"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err, "roverloop plan: /nonexistent/x.textproto: cannot open the file for reading\n");
}

// --- view ----------------------------------------------------------------------

TEST(CliView, MissingTrace) {
  const Outcome o = RunRoverloop({"view", "/nonexistent/trace.pb"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err, "roverloop view: cannot open '/nonexistent/trace.pb': No such file or directory\n");
}

TEST(CliView, NotATrace) {
  const fs::path text = TempDir("view_not_a_trace") / "notes.txt";
  std::ofstream(text) << "this is not a trace\n";
  const Outcome o = RunRoverloop({"view", text.string()});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err, "roverloop view: " + text.string() +
                       ": record 0 at byte 0 does not parse: the trace is truncated or not a roverloop trace\n");
  const std::string dir = TempDir("view_dir").string();
  const Outcome directory = RunRoverloop({"view", dir});
  EXPECT_EQ(directory.exit_code, 1);
  EXPECT_EQ(directory.err, "roverloop view: '" + dir + "' is a directory, expected a file\n");
}

// `view` of a run's trace writes the page `run` wrote, byte for byte; a folder that
// does not exist is named.
TEST(CliView, WritesTheViewerOfARun) {
  const fs::path out = TempDir("view_run");
  ASSERT_EQ(RunRoverloop({"run", kScenario, "--out", out.string()}).exit_code, 0);
  const std::string written = ReadAll(out / "viewer.html");
  EXPECT_NE(written.find("<script id=\"roverloop-data\" type=\"application/json\">{"), std::string::npos);
  EXPECT_EQ(written.find("/*ROVERLOOP_"), std::string::npos) << "a placeholder left in the page";
  const Outcome view = RunRoverloop({"view", (out / "trace.pb").string(), "--out", (out / "again.html").string()});
  EXPECT_EQ(view.exit_code, 0) << view.err;
  EXPECT_EQ(view.out, "wrote " + (out / "again.html").string() + " (lab-single, 443 records)\n");
  EXPECT_EQ(ReadAll(out / "again.html"), written);
  const Outcome nowhere = RunRoverloop({"view", (out / "trace.pb").string(), "--out", "/nonexistent/v.html"});
  EXPECT_EQ(nowhere.exit_code, 1);
  EXPECT_EQ(nowhere.err,
            "roverloop view: cannot write '/nonexistent/v.html': check that its folder exists and is writable\n");
}

// Rovers disabled one after another hand their jobs on, part-done: every rover still
// gets its Gantt chart, the taker's drawing what it ran of the jobs it took over.
TEST(CliRunOutput, EveryRoverGetsAGanttAfterRoversAreDisabled) {
  const fs::path out = TempDir("gantt_disabled");
  const std::string scenario = (out / "fleet.textproto").string();
  const Outcome generated = RunRoverloop({"generate", "--family", "shared", "--rovers", "4", "--jobs", "16",
                                          "--facilities", "2", "--battery", "tight", "--seed", "2"});
  ASSERT_EQ(generated.exit_code, 0) << generated.err;
  std::ofstream(scenario) << generated.out;
  std::ofstream(out / "events.textproto") << "random_events { rover_disabled_rate: 0.0005 }\n";
  const Outcome run = RunRoverloop({"run", scenario, "--seed", "2", "--events", (out / "events.textproto").string(),
                                    "--out", (out / "run").string()});
  // Items on board the disabled rovers are lost: the mission is not completed (exit 2).
  ASSERT_EQ(run.exit_code, 2) << run.err;
  ASSERT_NE(run.out.find("rovers disabled 3"), std::string::npos) << run.out;
  EXPECT_EQ(run.err.find("no Gantt chart"), std::string::npos) << run.err;
  for (const char* rover : {"r1", "r2", "r3", "r4"}) {
    const std::string svg = ReadAll(out / "run" / ("gantt-" + std::string(rover) + ".svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos) << rover;
    EXPECT_NE(svg.find("<rect"), std::string::npos) << rover << ": no bar drawn";
  }
}

// --- JSON output -----------------------------------------------------------------

TEST(CliJson, SolveJobShop) {
  const Outcome o = RunRoverloop({"solve", TinyJobShop(), "--format", "jsp", "--json", "--time-limit", "5"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j.at("instance"), "tiny2x2");
  EXPECT_EQ(j.at("format"), "jsp");
  EXPECT_EQ(j.at("makespan"), 7);
  EXPECT_EQ(j.at("valid"), true);
  EXPECT_EQ(j.at("starts"), nlohmann::json::parse("[[0, 3], [0, 3]]"));
  EXPECT_EQ(j.at("lower_bound"), 7);
  EXPECT_TRUE(j.at("first_makespan").is_number_integer());
  EXPECT_TRUE(j.at("iterations").is_number_integer());
  EXPECT_TRUE(j.at("seconds_to_best").is_number());
  EXPECT_TRUE(j.at("stopped").is_string());
  EXPECT_FALSE(j.contains("violations"));
}

TEST(CliJson, PlanScenario) {
  const Outcome o = RunRoverloop({"plan", kScenario, "--json", "--max-fail", "50", "--time-limit", "5"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  EXPECT_TRUE(j.at("makespan").is_number_integer());
  EXPECT_EQ(j.at("valid"), true);
  ASSERT_TRUE(j.at("activities").is_array());
  // 6 jobs: each has a load and an unload per leg and its processes.
  EXPECT_GE(j.at("activities").size(), 18u);
  for (const nlohmann::json& a : j.at("activities")) {
    for (const char* field : {"job", "kind", "location", "facility", "rover", "start", "end"}) {
      EXPECT_TRUE(a.contains(field)) << field << " in " << a.dump();
    }
    const std::string kind = a.at("kind");
    EXPECT_TRUE(kind == "load" || kind == "unload" || kind == "process") << kind;
    EXPECT_LE(a.at("start").get<int64_t>(), a.at("end").get<int64_t>());
    EXPECT_LE(a.at("end").get<int64_t>(), j.at("makespan").get<int64_t>());
  }
  ASSERT_TRUE(j.at("battery").is_array());
  ASSERT_EQ(j.at("battery").size(), 1u);
  EXPECT_TRUE(j.at("problem").is_object());
  EXPECT_TRUE(j.at("problem").contains("sites"));
  EXPECT_TRUE(j.at("problem").contains("jobs"));
}

// The fields of report.json that README documents, on lab-single with one event of
// each kind.
TEST(CliJson, RunReport) {
  const fs::path out = TempDir("run_report");
  const Outcome o = RunRoverloop({"run", kScenario, "--events",
                                  std::string(ROVERLOOP_SCENARIOS_DIR) + "/lab-single-events.textproto", "--out",
                                  out.string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const nlohmann::json r = nlohmann::json::parse(ReadAll(out / "report.json"));
  EXPECT_EQ(r.at("total_jobs"), 6);
  EXPECT_EQ(r.at("completed_jobs"), 6);
  EXPECT_EQ(r.at("makespan_planned"), 8959);
  EXPECT_GE(r.at("makespan_actual").get<int64_t>(), r.at("makespan_planned").get<int64_t>());
  EXPECT_LE(r.at("lower_bound").get<int64_t>(), r.at("makespan_planned").get<int64_t>());
  ASSERT_FALSE(r.at("repairs").empty()) << "the events call for repairs";
  for (const nlohmann::json& repair : r.at("repairs")) {
    for (const char* field : {"time", "rover", "strategy", "cause", "succeeded", "makespan_before", "makespan_after",
                              "work", "latency_ms"}) {
      EXPECT_TRUE(repair.contains(field)) << field << " in " << repair.dump();
    }
  }
  ASSERT_FALSE(r.at("activities").empty());
  for (const nlohmann::json& a : r.at("activities")) {
    for (const char* field : {"job", "kind", "location", "facility", "rover", "start", "end", "planned_start",
                              "planned_end"}) {
      EXPECT_TRUE(a.contains(field)) << field << " in " << a.dump();
    }
  }
  ASSERT_EQ(r.at("jobs").size(), 6u);
  for (const nlohmann::json& job : r.at("jobs")) {
    EXPECT_EQ(job.at("rover"), "robot");
    EXPECT_EQ(job.at("delivered"), true);
    EXPECT_EQ(job.at("why"), "");
  }
  EXPECT_FALSE(r.at("events").empty());
  ASSERT_EQ(r.at("battery").size(), 1u);
  EXPECT_TRUE(r.at("battery")[0].at("lowest").is_number_integer());
  EXPECT_TRUE(r.at("battery")[0].at("lowest_time").is_number_integer());
  for (const char* field : {"observations", "messages", "message_bytes", "agents_lost", "agents_rejoined"}) {
    EXPECT_TRUE(r.at(field).is_number_integer()) << field;
  }
  EXPECT_EQ(r.at("agents_lost"), 0);
  EXPECT_TRUE(r.at("wall_s").is_number());
  EXPECT_TRUE(r.at("cpu_s").at("coordinator").is_number());
  EXPECT_TRUE(r.at("cpu_s").at("agent_processes").is_number());
  for (const char* field : {"dispatch", "dealt", "auction_rounds", "bids", "rovers_disabled"}) {
    EXPECT_TRUE(r.contains(field)) << field;
  }
  // The last line of stdout is the trace hash, the report's too.
  const std::string last = o.out.substr(o.out.rfind("trace-hash: "));
  EXPECT_EQ(last, "trace-hash: " + r.at("trace_hash").get<std::string>() + "\n");
}

}  // namespace
