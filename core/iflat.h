#pragma once
/// Iterative flattening, IFLAT (Cesta, Oddi & Smith 2000; Oddi, Cesta, Policella &
/// Smith 2010): from an ESTA solution, repeatedly retract part of the solver-posted
/// precedences on the critical path and flatten again with ESTA, keeping the best
/// makespan, until MaxFail iterations in a row bring no improvement.

#include <cstdint>
#include <string>

#include "core/esta.h"
#include "core/model.h"

namespace roverloop::core {

/// How SolveIflat makes its first schedule.
enum class FirstSolution {
  /// ESTA's first pass, then randomized passes if it dead-ends.
  kEsta,
  /// A serial schedule chained into a partial order (core/chaining.h); ESTA when the
  /// serial schedule fails (e.g. on maximum time lags).
  kChaining,
  /// ESTA, and chaining when its first pass stops at `esta_share` of the first
  /// schedule's time limit or at `first_pass_max_steps` precedences.
  kEstaThenChaining,
};

struct IflatOptions {
  /// Seed of the run: relaxations draw from Prng(Prng::DeriveSeed(seed, 1)).
  uint64_t seed = 1;
  /// Probability of retracting each solver precedence on the critical path.
  double relax_probability = 0.2;
  /// Relaxations (each on the then-current critical path) before each flattening, as
  /// in Michel & Van Hentenryck's IRelax.
  int relax_rounds = 2;
  /// An iteration whose critical-path rounds retract nothing retracts instead each
  /// solver precedence, anywhere, with this probability: flattening the same partial
  /// order again gives the same schedule, a wasted iteration, and the critical path
  /// alone misses orderings that decide the makespan elsewhere. On the fifty tiny robot
  /// instances (tests/core/robot_exact_test.cc) this takes the mean gap to the optimum
  /// from 6.53% (worst 39.3%) to 1.22% (worst 10.0%) at seed 7.
  double wide_relax_probability = 0.3;
  /// Every restart_after iterations in a row without a better makespan, one iteration
  /// flattens from no solver precedence at all, with ESTA randomized by
  /// restart_randomization (the probability of resolving a random conflict at each
  /// step), under the horizon of the best makespan; the walk goes on from there when
  /// it succeeds (0: never). Relaxations alone keep most of the first pass's orderings:
  /// on tiny robot problems they often re-flatten to the same schedule 300 times in a
  /// row (SolverOptions turns restarts on for robot models).
  int64_t restart_after = 0;
  double restart_randomization = 1.0;
  /// On models whose reservoirs pay for the transitions of unary resources (the
  /// robot's battery and arm, CompileRobotProblem), the probability that an iteration
  /// is an arm move instead of a relaxation (0: never): in the current schedule's order
  /// of one arm, a segment of one to four consecutive activities moves elsewhere, every
  /// arm's order is posted as a chain from no solver precedence, and ESTA levels the
  /// rest (facilities, capacity, battery). For a given arm order, ESTA's recharge waits
  /// are exact (with the exact optimum's arm and facility orders posted, one pass
  /// reaches the optimum on all 150 tiny instances of tests/core/robot_exact_test.cc);
  /// what the battery costs is decided by the order, and relaxations re-flatten into
  /// the orders ESTA ranked by slack alone, blind to the battery it levels last.
  /// Such a move is taken only when it does not make the walk's makespan worse (taking
  /// worse ones took the loose C=3 scenarios of the generated family from 2.38 to 2.50
  /// times the lower bound).
  double arm_move_probability = 0.0;
  /// The same when the current schedule is bound by energy (a recharge wait on its
  /// critical path). Then a move is drawn only among those that do not raise the arm's
  /// transport energy (up to 50 draws; none: the iteration fails), and the walk goes on
  /// from it whatever its makespan, as from a relaxation.
  double energy_bound_arm_move_probability = 0.0;
  /// Stop after this many iterations in a row without a better makespan.
  int64_t max_fail = 5000;
  /// Deterministic work limit: at most this many iterations in all.
  int64_t max_iterations = int64_t{1} << 40;
  /// A safety net in wall-clock seconds (0: none). A run that hits it says so; its
  /// result then depends on the machine's speed.
  double time_limit_s = 0.0;
  /// The cap on finding the first schedule, seconds (0: time_limit_s). A first pass
  /// that does not finish within it ends the solve with no schedule and
  /// SolveResult::hit_time_limit.
  double first_solution_time_limit_s = 0.0;
  FirstSolution first_solution = FirstSolution::kEsta;
  /// kEstaThenChaining: the share of the first schedule's limit ESTA's first pass gets,
  /// and a deterministic cap on its precedences (0: none but EstaOptions::max_steps).
  double esta_share = 0.5;
  int64_t first_pass_max_steps = 0;
  /// Stop as soon as the makespan reaches this value (e.g. a known lower bound).
  Time target_makespan = 0;
  /// After the first schedule, the horizon is (1 + margin) x the best makespan.
  double horizon_margin = 0.1;
  /// Attempts of a randomized ESTA when the first, deterministic pass dead-ends.
  int64_t initial_attempts = 5000;
  EstaOptions esta;
};

/// The result of a solve.
struct SolveResult {
  /// True when a schedule satisfying every constraint was found.
  bool found = false;
  Schedule schedule;
  /// The makespan of the first schedule (one ESTA pass, or chaining), for comparison.
  Time first_makespan = 0;
  /// True when the first schedule came from chaining (IflatOptions::first_solution).
  bool first_chained = false;
  /// A lower bound on the makespan (CalcMakespanLowerBound).
  Time lower_bound = 0;
  int64_t iterations = 0;
  int64_t iteration_of_best = 0;
  /// Moves of the local search that may follow IFLAT (Solve), and whether it improved.
  int64_t local_search_iterations = 0;
  bool improved_by_local_search = false;
  /// Wall seconds to the best schedule (reporting only).
  double seconds_to_best = 0.0;
  double seconds = 0.0;
  bool hit_time_limit = false;
  /// Why the run stopped, or why no schedule was found.
  std::string message;
};

/// Solves `model` for minimum makespan with ESTA then IFLAT.
SolveResult SolveIflat(const Model& model, const IflatOptions& options);

/// A lower bound on the makespan: the longest path of the temporal constraints alone,
/// and for each unary resource its least head plus its total work plus its least tail.
Time CalcMakespanLowerBound(const PartialOrderSchedule& unflattened);

}  // namespace roverloop::core
