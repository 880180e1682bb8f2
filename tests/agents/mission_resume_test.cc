// Taking a mission up part-way (agents/mission_resume.h) on the one-job mission of
// mission_fixture.h: each state of the job's item (delivered, on board, in a facility,
// lying at a site), the rover where it stands, and the errors.

#include "agents/mission_resume.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/agents/fake_functional_layer.h"
#include "tests/agents/mission_fixture.h"

namespace roverloop::agents {
namespace {

proto::PlanRequest RequestAt(core::Time time) {
  proto::PlanRequest request;
  request.set_time(time);
  request.add_jobs("rock");
  return request;
}

void AddDone(proto::PlanRequest& request, proto::ActivityRef::Kind kind, int index, core::Time start, core::Time end,
             const std::string& rover) {
  proto::ExecutedActivity* done = request.add_history();
  *done->mutable_activity() = Ref("rock", kind, index);
  done->set_start(start);
  done->set_end(end);
  done->set_rover(rover);
}

TEST(MakeResumedProblemTest, NothingDoneIsTheJobAsItWas) {
  const core::RobotProblem full = MakeRockProblem();
  const core::StatusOr<ResumedProblem> resumed = MakeResumedProblem(full, 0, RequestAt(5));
  ASSERT_TRUE(resumed.ok()) << resumed.status().message();
  ASSERT_EQ(resumed->jobs, std::vector<int>{0});
  const core::RobotJob& job = resumed->problem.jobs[0];
  EXPECT_EQ(job.origin, 1);
  EXPECT_EQ(job.first_operation, 0);
  EXPECT_FALSE(job.on_board);
  EXPECT_EQ(job.operations.size(), 1u);
  EXPECT_EQ(resumed->problem.rovers[0].depot, 0) << "no state: the rover stays at its depot";
}

TEST(MakeResumedProblemTest, ADeliveredJobIsDropped) {
  proto::PlanRequest request = RequestAt(40);
  AddDone(request, proto::ActivityRef::UNLOAD, 2, 37, -1, "r1");  // U_end started
  const core::StatusOr<ResumedProblem> resumed = MakeResumedProblem(MakeRockProblem(), 0, request);
  ASSERT_TRUE(resumed.ok());
  EXPECT_TRUE(resumed->jobs.empty());
}

TEST(MakeResumedProblemTest, AnItemOnBoardNeedsNoLoad) {
  proto::PlanRequest request = RequestAt(13);
  AddDone(request, proto::ActivityRef::LOAD, 0, 10, 12, "r1");
  const core::StatusOr<ResumedProblem> resumed = MakeResumedProblem(MakeRockProblem(), 0, request);
  ASSERT_TRUE(resumed.ok());
  const core::RobotJob& job = resumed->problem.jobs[0];
  EXPECT_TRUE(job.on_board);
  EXPECT_EQ(job.first_operation, 0);
  EXPECT_EQ(job.operations.size(), 1u);
  // Loaded by another rover: not on this one's board, it lies at the origin.
  proto::PlanRequest other = RequestAt(13);
  AddDone(other, proto::ActivityRef::LOAD, 0, 10, 12, "r2");
  EXPECT_FALSE(MakeResumedProblem(MakeRockProblem(), 0, other)->problem.jobs[0].on_board);
}

// Unloaded at the lab at 19, processing from 19 for 6: taken up after the lab, its load
// released at 25, i.e. 5 after the request's time 20.
TEST(MakeResumedProblemTest, AnItemInAFacilityIsTakenUpWhenItsProcessIsExpectedToEnd) {
  proto::PlanRequest request = RequestAt(20);
  AddDone(request, proto::ActivityRef::LOAD, 0, 10, 12, "r1");
  AddDone(request, proto::ActivityRef::UNLOAD, 1, 17, 19, "r1");
  AddDone(request, proto::ActivityRef::PROCESS, 1, 19, -1, "");
  const core::StatusOr<ResumedProblem> resumed = MakeResumedProblem(MakeRockProblem(), 0, request);
  ASSERT_TRUE(resumed.ok());
  const core::RobotJob& job = resumed->problem.jobs[0];
  EXPECT_EQ(job.first_operation, 1);
  EXPECT_EQ(job.origin, 2) << "the lab";
  EXPECT_TRUE(job.operations.empty());
  EXPECT_EQ(job.release, 5);
  EXPECT_FALSE(job.on_board);
}

TEST(MakeResumedProblemTest, AnItemAFacilityFinishedLiesThere) {
  proto::PlanRequest request = RequestAt(30);
  AddDone(request, proto::ActivityRef::PROCESS, 1, 19, 25, "");
  const core::StatusOr<ResumedProblem> resumed = MakeResumedProblem(MakeRockProblem(), 0, request);
  ASSERT_TRUE(resumed.ok());
  const core::RobotJob& job = resumed->problem.jobs[0];
  EXPECT_EQ(job.first_operation, 1);
  EXPECT_EQ(job.origin, 2);
  EXPECT_EQ(job.release, 0);
  EXPECT_FALSE(job.on_board);
}

// Stopped 5 m east of the depot (as far from the mine): a site of its own, reached via
// the nearest site (the depot, first on the tie), and the battery as sensed.
TEST(MakeResumedProblemTest, TheRoverStartsWhereItStands) {
  proto::PlanRequest request = RequestAt(12);
  request.mutable_state()->set_x(5);
  request.mutable_state()->set_y(0);
  request.mutable_state()->set_battery_level(250);  // above the capacity of 100
  const core::StatusOr<ResumedProblem> resumed = MakeResumedProblem(MakeRockProblem(), 0, request);
  ASSERT_TRUE(resumed.ok());
  const core::RobotProblem& p = resumed->problem;
  ASSERT_EQ(p.sites.size(), 5u);
  EXPECT_EQ(p.sites[4].name, "r1@t=12");
  EXPECT_EQ(p.rovers[0].depot, 4);
  EXPECT_EQ(p.rovers[0].initial_level, 100);
  EXPECT_EQ(p.travel[0][4][1], 10 + 5) << "to the mine via the depot: an upper bound";
  EXPECT_EQ(p.travel[0][1][4], 10 + 5);
  EXPECT_EQ(p.travel[0][4][4], 0);
  // At a site: that site is the depot, no site is added.
  proto::PlanRequest at_lab = RequestAt(12);
  at_lab.mutable_state()->set_at_site("lab");
  const core::StatusOr<ResumedProblem> there = MakeResumedProblem(MakeRockProblem(), 0, at_lab);
  EXPECT_EQ(there->problem.rovers[0].depot, 2);
  EXPECT_EQ(there->problem.sites.size(), 4u);
}

TEST(MakeResumedProblemTest, NamesThatAreNotInTheScenarioAreErrors) {
  proto::PlanRequest request = RequestAt(1);
  request.add_jobs("dust");
  EXPECT_EQ(MakeResumedProblem(MakeRockProblem(), 0, request).status().message(),
            "plan_request.jobs[1] = 'dust': not a job of the scenario");
  proto::PlanRequest history = RequestAt(1);
  *history.add_history()->mutable_activity() = Ref("dust", proto::ActivityRef::LOAD, 0);
  EXPECT_EQ(MakeResumedProblem(MakeRockProblem(), 0, history).status().message(),
            "plan_request.history[0].activity.job = 'dust': not a job of the scenario");
  EXPECT_EQ(MakeResumedProblem(MakeRockProblem(), 1, RequestAt(1)).status().message(), "rover = 1: no such rover");
}

}  // namespace
}  // namespace roverloop::agents
