#include "agents/auction_plan.h"

#include <algorithm>

#include "core/chaining.h"
#include "core/esta.h"
#include "core/iflat.h"
#include "core/random.h"
#include "core/robot_model.h"

namespace roverloop::agents {
namespace {

PlanCost CostOf(const core::RobotModel& robot, const core::Schedule& schedule) {
  PlanCost cost;
  for (const std::vector<core::ActivityId>& chain : robot.job_activities) {
    if (chain.empty()) continue;
    const size_t last = static_cast<size_t>(chain.back());
    const core::Time end = schedule.start[last] + robot.model.activities[last].duration;
    cost.makespan = std::max(cost.makespan, end);
    cost.total_completion += end;
  }
  cost.makespan = std::max(cost.makespan, schedule.makespan);
  return cost;
}

}  // namespace

core::StatusOr<Insertion> PlanJobs(const core::RobotProblem& problem, int rover, const std::vector<int>& jobs,
                                   const std::vector<core::Precedence>& kept, uint64_t seed) {
  Insertion out;
  out.job = jobs.empty() ? -1 : jobs.back();
  if (jobs.empty()) return out;
  core::StatusOr<core::RobotProblem> own = core::MakeRoverProblem(problem, rover, jobs);
  if (!own.ok()) return own.status();
  core::StatusOr<core::RobotModel> robot = core::CompileRobotProblem(*own);
  if (!robot.ok()) return robot.status();
  const core::Model& model = robot->model;
  // Insertion (the plan's own orderings, ESTA levels what is left), then appending (the
  // same, the new job after every job of the plan), then ESTA from scratch.
  std::vector<core::Precedence> appended = kept;
  const core::ActivityId first = robot->job_activities.back().front();
  for (size_t j = 0; j + 1 < robot->job_activities.size(); ++j) {
    appended.push_back({core::EndOf(robot->job_activities[j].back()), core::StartOf(first), 0});
  }
  const std::vector<core::Precedence>* const postings[] = {&kept, &appended, nullptr};
  for (const std::vector<core::Precedence>* posting : postings) {
    if (posting != nullptr && kept.empty()) continue;
    core::StatusOr<core::PartialOrderSchedule> made = core::PartialOrderSchedule::Make(model);
    if (!made.ok()) return made.status();
    core::PartialOrderSchedule& pos = made.value();
    if (posting != nullptr) (void)pos.PostKept(*posting);
    if (core::RunEsta(pos, core::EstaOptions{}, nullptr).solved) {
      out.cost = CostOf(*robot, pos.EarliestSchedule());
      out.posted = pos.AllPosted();
      return out;
    }
  }
  core::IflatOptions restarts;
  restarts.seed = core::Prng::SeedFor(seed, "auction/" + own->rovers[0].name);
  restarts.max_fail = 0;
  restarts.max_iterations = 0;
  restarts.initial_attempts = kAuctionRestarts;
  const core::SolveResult solved = core::SolveIflat(model, restarts);
  if (!solved.found) return core::Status::Error("no plan for " + std::to_string(jobs.size()) + " jobs: " + solved.message);
  out.cost = CostOf(*robot, solved.schedule);
  out.posted = core::MakeChainPrecedences(model, solved.schedule);
  return out;
}

AuctionPlan::AuctionPlan(const core::RobotProblem& problem, int rover, uint64_t seed)
    : problem_(&problem), rover_(rover), seed_(seed) {}

core::StatusOr<Insertion> AuctionPlan::CalcInsertion(int job) const {
  if (job < 0 || static_cast<size_t>(job) >= problem_->jobs.size()) {
    return core::Status::Error("job " + std::to_string(job) + ": not a job of the scenario");
  }
  if (std::find(jobs_.begin(), jobs_.end(), job) != jobs_.end()) {
    return core::Status::Error("job '" + problem_->jobs[static_cast<size_t>(job)].name + "' is in the plan already");
  }
  std::vector<int> grown = jobs_;
  grown.push_back(job);
  return PlanJobs(*problem_, rover_, grown, posted_, seed_);
}

void AuctionPlan::Commit(Insertion insertion) {
  jobs_.push_back(insertion.job);
  posted_ = std::move(insertion.posted);
  cost_ = insertion.cost;
}

}  // namespace roverloop::agents
