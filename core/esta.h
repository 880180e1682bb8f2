#pragma once
/// ESTA, the Earliest Start Time Algorithm (Cesta, Oddi & Smith 2002), extended to
/// unary resources with sequence-dependent setup times (SP-PCP, Oddi et al. 2009):
/// repeatedly take the earliest-start schedule of a PartialOrderSchedule, find its
/// resource conflicts, and post the precedence that levels the most urgent one, until
/// the earliest-start schedule satisfies every resource.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "core/partial_order_schedule.h"
#include "core/random.h"

namespace roverloop::core {

/// How Minimal Critical Sets are drawn from a contention peak of a cumulative resource.
enum class McsSampling {
  /// Peak activities by decreasing demand; from each start index, the first prefix
  /// that over-commits.
  kLinear,
  /// The same from each pair of activities.
  kQuadratic,
};

struct EstaOptions {
  McsSampling sampling = McsSampling::kLinear;
  /// Probability, at each step, of resolving a random conflict (with a random feasible
  /// ordering) instead of the most urgent one. 0 gives the deterministic ESTA; a small
  /// value diversifies restarts on problems where ESTA dead-ends.
  double randomization = 0.0;
  /// Upper bound on precedences posted in one pass (a deterministic work limit).
  int64_t max_steps = int64_t{1} << 40;
  /// Keep each cumulative resource's contention peaks from step to step, sweeping again
  /// only from the earliest time a use moved. Off, every step sweeps each profile from
  /// scratch: the reference that tests hold the incremental sweep to. The decisions are
  /// the same either way.
  bool reuse_sweeps = true;
  /// Where capacity conflicts are levelled before unary ones (robot models: the arm
  /// anchors the carried legs), skip the unary resources at a step with a capacity
  /// conflict when none of their orderings can be the only feasible one (every latest
  /// start at least the largest setup after every earliest end): only such an ordering
  /// would come first. When no capacity conflict can be forced either, the capacity
  /// sweep stops at its first conflict. Off, every step ranks the unary rows and sweeps
  /// every profile to its end: the reference that tests hold this to. The decisions
  /// are the same either way.
  bool skip_unforced_rows = true;
  /// Skip the cumulative resources that CalcCapacityMayBind clears: no schedule can
  /// hold them over their capacity. Off, their profiles are swept at every step: the
  /// reference that tests hold this to. The decisions are the same either way.
  bool skip_unbinding_resources = true;
  /// A wall-clock safety cap: the pass stops (unsolved, EstaResult::hit_time_limit)
  /// once this time has passed, checked at every step and during long conflict scans.
  /// A pass that hits it depends on the machine's speed.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
};

/// What one pass did.
struct EstaResult {
  /// True when the earliest-start schedule now satisfies every resource.
  bool solved = false;
  /// Precedences posted by this pass.
  int64_t steps = 0;
  /// When not solved: why, naming the conflict that could not be resolved.
  std::string dead_end;
  /// True when the pass stopped at EstaOptions::deadline.
  bool hit_time_limit = false;
};

/// One resource conflict of the earliest-start schedule and the precedences, any one
/// of which resolves it. For a unary resource the conflict is a pair of activities; for
/// a cumulative one a Minimal Critical Set; for a reservoir the first consumption that
/// takes it below its floor.
struct ResourceConflict {
  std::vector<Precedence> options;
  std::string resource;
};

/// The conflicts of the current earliest-start schedule on every resource; reservoir
/// conflicts (each with the one precedence that lets it recharge in time, or none when
/// nothing can) only when no other resource is in conflict.
std::vector<ResourceConflict> CalcResourceConflicts(const PartialOrderSchedule& schedule,
                                                    McsSampling sampling);

/// Per cumulative resource of `model`, whether some schedule could hold it over its
/// capacity. False proves that none can: the model's own constraints order its uses
/// into chains, each use ending no later than the next of its chain starts, whose
/// largest amounts sum to at most the capacity (a chain holds it with one use at a
/// time), as for a rover with as many holders as jobs. True may be a missed proof.
std::vector<bool> CalcCapacityMayBind(const Model& model);

/// Runs ESTA on `schedule` (which keeps the precedences posted). On a dead end the
/// schedule keeps what was posted up to it; callers restore a copy. `prng` is used
/// only when options.randomization > 0 (it may then not be null).
EstaResult RunEsta(PartialOrderSchedule& schedule, const EstaOptions& options, Prng* prng);

}  // namespace roverloop::core
