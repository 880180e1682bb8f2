// Fuzzes what a user's scenario file reaches: the text parser, then (for a parsed
// scenario) validation and MakeRobotProblem, then (for a valid one) the robot compile
// and the lower bound that `roverloop plan` prints. Bad input must come back as a
// Status with a message; a crash, a leak, a sanitizer report or a failed
// ROVERLOOP_CHECK is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/check.h"
#include "core/robot_model.h"
#include "proto/scenario_loader.h"

using namespace roverloop;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  core::StatusOr<proto::Scenario> scenario = proto::ParseScenarioText(text, "fuzz");
  if (!scenario.ok()) {
    ROVERLOOP_CHECK(!scenario.status().message().empty());
    return 0;
  }
  core::StatusOr<core::RobotProblem> problem = proto::MakeRobotProblem(*scenario);
  if (!problem.ok()) {
    ROVERLOOP_CHECK(!problem.status().message().empty());
    return 0;
  }
  core::StatusOr<core::RobotModel> robot = core::CompileRobotProblem(*problem);
  if (!robot.ok()) {
    ROVERLOOP_CHECK(!robot.status().message().empty());
    return 0;
  }
  const core::Time bound = core::CalcRobotLowerBound(*problem, *robot);
  ROVERLOOP_CHECK(bound >= 0);
  return 0;
}
