#pragma once
/// A rover's plan in the goal auction (DESIGN.md, "Many rovers", "Goals"): the jobs it
/// has been awarded, in award order, and the precedences extended ESTA posted for them.
///
/// A bid is the cost of inserting one more job into that plan: the job's activities
/// are compiled after the plan's (CompileRobotProblem adds a job's activities in job
/// order, so every kept precedence names the same time points), the plan's
/// precedences are posted again, and extended ESTA levels what the new job brings.
/// When that dead-ends (the plan's orderings leave the new item no room in the
/// carrying capacity: on a 40-job plan this happened at every bid, and a fresh ESTA
/// took a second), the job is appended: it starts once every job of the plan has
/// ended, the plan's orderings kept. When that dead-ends too (the battery), ESTA plans
/// the whole set afresh, then randomized ESTA restarts (deterministic work, seeded
/// from the run's seed and the rover's name). Commit()
/// makes the plan exactly what the bid computed, so a bid is what the plan becomes.

#include <cstdint>
#include <string>
#include <vector>

#include "core/partial_order_schedule.h"
#include "core/robot_problem.h"
#include "core/status.h"

namespace roverloop::agents {

/// What a plan costs: its makespan, then its total completion time (the sum of its
/// jobs' last ends) as a tie-break. Lower is better.
struct PlanCost {
  core::Time makespan = 0;
  core::Time total_completion = 0;
  friend bool operator==(const PlanCost&, const PlanCost&) = default;
};

/// Makespan first, then total completion.
inline bool operator<(const PlanCost& a, const PlanCost& b) {
  return a.makespan != b.makespan ? a.makespan < b.makespan : a.total_completion < b.total_completion;
}

/// A plan with one more job, not yet committed.
struct Insertion {
  /// The job inserted (an index into the problem's jobs).
  int job = -1;
  PlanCost cost;
  /// The precedences that make the plan.
  std::vector<core::Precedence> posted;
};

/// Restarts of the randomized ESTA when insertion, appending and a fresh ESTA dead-end.
inline constexpr int64_t kAuctionRestarts = 200;

/// Plans `jobs` (indices into `problem.jobs`, in that order) for rover `rover` of
/// `problem` alone with extended ESTA, the precedences `kept` posted first (those that
/// no longer fit are dropped); see the file comment for the fallbacks. `job` of the
/// result is jobs.back() (-1 when `jobs` is empty). Errors: bad rover or job indices,
/// or no schedule (the solver's reason).
core::StatusOr<Insertion> PlanJobs(const core::RobotProblem& problem, int rover, const std::vector<int>& jobs,
                                   const std::vector<core::Precedence>& kept, uint64_t seed);

/// One rover's auction plan (see the file comment).
class AuctionPlan {
 public:
  /// The empty plan of rover `rover` of `problem`; `problem` must outlive it. `seed`
  /// is the run's seed.
  AuctionPlan(const core::RobotProblem& problem, int rover, uint64_t seed);

  /// The plan with job `job` inserted; the plan does not change. Errors: the job is
  /// not one of the problem's or is in the plan already; no schedule.
  core::StatusOr<Insertion> CalcInsertion(int job) const;

  /// Takes `insertion`, computed by CalcInsertion on the plan as it stands.
  void Commit(Insertion insertion);

  /// The jobs awarded, in award order.
  const std::vector<int>& jobs() const { return jobs_; }
  /// The cost of the plan as it stands (zero when empty).
  const PlanCost& cost() const { return cost_; }

 private:
  const core::RobotProblem* problem_;
  int rover_;
  uint64_t seed_;
  std::vector<int> jobs_;
  std::vector<core::Precedence> posted_;
  PlanCost cost_;
};

}  // namespace roverloop::agents
