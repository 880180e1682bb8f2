#include "agents/rescheduling_manager.h"

#include <algorithm>
#include <chrono>

#include "core/chaining.h"
#include "core/esta.h"
#include "core/random.h"
#include "core/reservoir.h"
#include "core/solver.h"
#include "core/validator.h"

namespace roverloop::agents {
namespace {

using core::Time;
using Clock = std::chrono::steady_clock;

std::vector<Time> DurationsOf(const core::Model& model) {
  std::vector<Time> out;
  out.reserve(model.activities.size());
  for (const core::Activity& a : model.activities) out.push_back(a.duration);
  return out;
}

// What a local repair keeps of a fixed-time schedule: the resource chains, and the
// recharge waits that keep the battery at its floor in the order the chains fix (all
// necessary in that order, so ESTA would post them again one step at a time).
std::vector<core::Precedence> MakeKeptOrderings(const core::Model& model, const core::Schedule& schedule) {
  std::vector<core::Precedence> kept = core::MakeChainPrecedences(model, schedule);
  const std::vector<core::Precedence> waits = core::MakeReservoirPrecedences(model, schedule);
  kept.insert(kept.end(), waits.begin(), waits.end());
  return kept;
}

}  // namespace

const char* RepairStrategyName(RepairStrategy strategy) {
  return strategy == RepairStrategy::kGlobal ? "global" : "local";
}

ReschedulingManager::ReschedulingManager(ReschedulingOptions options, int mission_activities)
    : options_(options), mission_activities_(mission_activities) {}

Time ReschedulingManager::CalcMissionMakespan(const core::Schedule& schedule) const {
  Time makespan = 0;
  const size_t n = std::min({static_cast<size_t>(mission_activities_), schedule.start.size(), durations_.size()});
  for (size_t a = 0; a < n; ++a) makespan = std::max(makespan, schedule.start[a] + durations_[a]);
  return makespan;
}

core::Status ReschedulingManager::Plan(const core::Model& model, const core::Schedule* hint) {
  core::SolverOptions solver;
  solver.seed = options_.seed;
  solver.local_search = false;
  solver.iflat.max_fail = options_.plan_max_fail;
  solver.iflat.max_iterations = options_.plan_max_iterations;
  solver.chaining_above = options_.plan_chaining_above;
  solver.first_pass_max_steps = options_.plan_first_pass_max_steps;
  const core::SolveResult result = core::Solve(model, solver);
  durations_ = DurationsOf(model);
  const bool take_hint = hint != nullptr && core::ValidateSchedule(model, *hint).valid &&
                         (!result.found || CalcMissionMakespan(*hint) <= CalcMissionMakespan(result.schedule));
  if (!result.found && !take_hint) return core::Status::Error("no initial plan: " + result.message);
  schedule_ = take_hint ? *hint : result.schedule;
  kept_ = MakeKeptOrderings(model, schedule_);
  return core::Status();
}

core::StatusOr<bool> ReschedulingManager::Propagate(const core::Model& model) {
  core::StatusOr<core::PartialOrderSchedule> made = core::PartialOrderSchedule::Make(model);
  if (!made.ok()) return made.status();
  core::PartialOrderSchedule& pos = made.value();
  // A kept ordering that the new facts contradict is dropped; the conflict check says
  // whether the rest still levels every resource.
  (void)pos.PostKept(kept_);
  if (!core::CalcResourceConflicts(pos, core::McsSampling::kLinear).empty()) return false;
  schedule_ = pos.EarliestSchedule();
  durations_ = DurationsOf(model);
  kept_ = pos.AllPosted();
  return true;
}

core::SolveResult ReschedulingManager::SolveWithBudget(const core::Model& model, bool iflat) const {
  core::IflatOptions options;
  options.seed = core::Prng::SeedFor(options_.seed, "repair/" + std::to_string(repairs_));
  options.max_fail = iflat ? options_.repair_max_fail : 0;
  options.max_iterations = iflat ? options_.repair_max_iterations : 0;
  options.initial_attempts = options_.repair_restarts;
  return core::SolveIflat(model, options);
}

std::vector<RepairOutcome> ReschedulingManager::Repair(const core::Model& model, Time now,
                                                      const std::string& cause) {
  std::vector<RepairOutcome> out;
  out.push_back(RepairOnce(model, now, cause, options_.strategy));
  if (!out.back().record.succeeded() && options_.strategy == RepairStrategy::kLocal &&
      out.back().record.failure().rfind("temporal", 0) != 0) {
    out.push_back(RepairOnce(model, now, cause + " (after a failed local repair)", RepairStrategy::kGlobal));
  }
  return out;
}

RepairOutcome ReschedulingManager::RepairOnce(const core::Model& model, Time now,
                                              const std::string& cause, RepairStrategy strategy) {
  const Clock::time_point started = Clock::now();
  ++repairs_;
  RepairOutcome outcome;
  proto::RepairRecord& record = outcome.record;
  record.set_time(now);
  record.set_strategy(strategy == RepairStrategy::kGlobal ? proto::RepairRecord::GLOBAL
                                                          : proto::RepairRecord::LOCAL);
  record.set_cause(cause);
  record.set_makespan_before(mission_makespan());
  auto finish = [&](bool succeeded, int64_t work, std::string failure) {
    record.set_succeeded(succeeded);
    record.set_work(work);
    record.set_failure(std::move(failure));
    record.set_makespan_after(mission_makespan());
    outcome.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return outcome;
  };

  core::StatusOr<core::PartialOrderSchedule> made = core::PartialOrderSchedule::Make(model);
  if (!made.ok()) return finish(false, 0, "temporal inconsistency: " + made.status().message());
  core::PartialOrderSchedule& pos = made.value();

  core::Schedule candidate;
  std::vector<core::Precedence> candidate_kept;
  int64_t work = 0;
  if (strategy == RepairStrategy::kLocal) {
    // A kept ordering that the new facts contradict is dropped; ESTA re-levels its conflict.
    (void)pos.PostKept(kept_);
    const core::EstaResult esta = core::RunEsta(pos, core::EstaOptions{}, nullptr);
    work = esta.steps + pos.network().propagation_work();
    if (!esta.solved) return finish(false, work, "extended ESTA found no repair: " + esta.dead_end);
    candidate = pos.EarliestSchedule();
    candidate_kept = pos.AllPosted();
  } else {
    const core::SolveResult solved = SolveWithBudget(model, options_.iflat_after_repair);
    work = pos.network().propagation_work() + solved.iterations;
    if (!solved.found) return finish(false, work, solved.message);
    candidate = solved.schedule;
    candidate_kept = MakeKeptOrderings(model, candidate);
  }
  // IFLAT after a local repair: kept only when it shortens the mission.
  const std::vector<Time> previous_durations = durations_;
  durations_ = DurationsOf(model);
  if (strategy == RepairStrategy::kLocal && options_.iflat_after_repair) {
    const core::SolveResult improved = SolveWithBudget(model, true);
    work += improved.iterations;
    if (improved.found && CalcMissionMakespan(improved.schedule) < CalcMissionMakespan(candidate)) {
      candidate = improved.schedule;
      candidate_kept = MakeKeptOrderings(model, candidate);
    }
  }
  durations_ = previous_durations;
  schedule_ = std::move(candidate);
  durations_ = DurationsOf(model);
  kept_ = std::move(candidate_kept);
  return finish(true, work, "");
}

}  // namespace roverloop::agents
