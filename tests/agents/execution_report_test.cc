// The execution report (agents/execution_report.h): its count of successful repairs and
// its text, one line per activity, event and repair.

#include "agents/execution_report.h"

#include <gtest/gtest.h>

#include <string>

namespace roverloop::agents {
namespace {

ExecutionReport TwoActivitiesOneRepairEach() {
  ExecutionReport report;
  report.rover = "r1";
  report.planned_makespan = 12;
  report.actual_makespan = 15;
  ActivityExecution load;
  load.name = "rock.L0";
  load.planned_start = 10;
  load.planned_end = 12;
  load.actual_start = 11;
  load.actual_end = 15;
  ActivityExecution unload;
  unload.name = "rock.Uend";
  unload.planned_start = 20;
  unload.planned_end = 22;
  report.activities = {load, unload};
  proto::RepairRecord ok;
  ok.set_time(11);
  ok.set_strategy(proto::RepairRecord::LOCAL);
  ok.set_cause("rock.L0 started at 11 instead of 10");
  ok.set_succeeded(true);
  ok.set_makespan_before(12);
  ok.set_makespan_after(15);
  ok.set_work(40);
  proto::RepairRecord failed = ok;
  failed.set_strategy(proto::RepairRecord::GLOBAL);
  failed.set_succeeded(false);
  failed.set_failure("no schedule");
  report.repairs = {ok, failed};
  report.propagations = 3;
  return report;
}

TEST(ExecutionReportTest, CountsTheRepairsThatFoundASchedule) {
  ExecutionReport report = TwoActivitiesOneRepairEach();
  EXPECT_EQ(report.CountSucceededRepairs(), 1);
  report.repairs.clear();
  EXPECT_EQ(report.CountSucceededRepairs(), 0);
}

TEST(ExecutionReportTest, TextHasALinePerActivityAndRepair) {
  ExecutionReport report = TwoActivitiesOneRepairEach();
  report.done = true;
  EXPECT_EQ(report.ToText(),
            "rover r1: done, makespan planned 12 actual 15\n"
            "  rock.L0 planned [10, 12) actual [11, 15)\n"
            "  rock.Uend planned [20, 22) actual [-, -)\n"
            "  repair at 11 (local) rock.L0 started at 11 instead of 10: ok, makespan 12 -> 15, work 40\n"
            "  repair at 11 (global) rock.L0 started at 11 instead of 10: failed, makespan 12 -> 15, work 40, "
            "no schedule\n"
            "  propagations without repair: 3\n");
}

TEST(ExecutionReportTest, AFailedMissionSaysWhyAndARunningOneSaysSo) {
  ExecutionReport report;
  report.rover = "r1";
  EXPECT_EQ(report.ToText().substr(0, report.ToText().find('\n')), "rover r1: running, makespan planned 0 actual 0");
  report.failed = true;
  report.failure = "temporal inconsistency";
  const std::string text = report.ToText();
  EXPECT_EQ(text.rfind("rover r1: failed, makespan planned 0 actual 0\n  failure: temporal inconsistency\n", 0), 0u)
      << text;
  proto::Event event;
  event.set_time(7);
  event.mutable_energy_loss()->set_rover("r1");
  event.mutable_energy_loss()->set_amount(5);
  report.events = {event};
  EXPECT_NE(report.ToText().find("  event at 7: "), std::string::npos);
}

}  // namespace
}  // namespace roverloop::agents
