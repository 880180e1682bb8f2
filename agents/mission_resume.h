#pragma once
/// Taking a mission up part-way (DESIGN.md, "Faults"): an agent that rejoins after it
/// was lost, or that is given jobs another rover could not finish, plans from the
/// state the coordinator sends (PlanRequest: the time, its jobs, what has been done of
/// them by any rover, and how its rover stands). The resumed problem counts time from
/// the request's time (the session shifts every message by it), starts the rover
/// where it stands with the battery it has, and holds each job from where its item is:
///  - delivered (its final unload started): dropped;
///  - on board this rover (a load started, the next unload not): on board, no load;
///  - in a facility (an unload there started, the process not done): taken up after
///    that operation, its load released at the process's expected end;
///  - lying at a site (its origin, or a facility that finished it): taken up there.

#include <string>
#include <vector>

#include "core/robot_problem.h"
#include "core/status.h"
#include "proto/link.pb.h"

namespace roverloop::agents {

struct ResumedProblem {
  /// The whole problem as resumed: every job of the original, those of the request
  /// rewritten from their state, the rover's depot where it stands (a site named
  /// "<rover>@t=<time>" when it stands at none) and its battery as sensed.
  core::RobotProblem problem;
  /// Indices into problem.jobs of the jobs to plan (those of the request that are not
  /// delivered), in the request's order.
  std::vector<int> jobs;
};

/// The problem rover `rover` of `full` resumes for `request` (request.time() > 0 or a
/// history). Errors: a job name that is not in `full`; a history entry naming an
/// activity that the job does not have.
core::StatusOr<ResumedProblem> MakeResumedProblem(const core::RobotProblem& full, int rover,
                                                  const proto::PlanRequest& request);

}  // namespace roverloop::agents
