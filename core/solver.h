#pragma once
/// The scheduler as one call: ESTA for a first schedule, IFLAT to improve it, and on
/// sequencing models (job shops, with or without setup times) a tabu search over the
/// machine sequences from the IFLAT schedule. Every phase keeps the model's exact
/// semantics; the result is the best schedule found.

#include <cstdint>

#include "core/iflat.h"
#include "core/model.h"

namespace roverloop::core {

struct SolverOptions {
  /// Seed of the whole run; each phase derives its own stream from it.
  uint64_t seed = 1;
  /// Wall-clock safety cap for the whole solve, seconds (0: none). IFLAT gets
  /// `iflat_share` of it when a local search follows.
  double time_limit_s = 0.0;
  double iflat_share = 0.1;
  /// IFLAT's options (its seed and time limit are set from the above).
  IflatOptions iflat;
  /// On robot models (a reservoir whose transitions are a unary resource's setups, the
  /// battery of CompileRobotProblem), IflatOptions::restart_after when iflat leaves it
  /// at 0. On three families of fifty tiny robot problems (tests/core/robot_exact_test.cc,
  /// seed 7, max_fail 300) the mean gap to the exact optimum goes from 1.06%, 3.59% and
  /// 4.09% (worst 10.0%, 36.7%, 28.4%) without restarts to 0.38%, 0.34% and 0.64% (worst
  /// 10.0%, 5.2%, 11.4%).
  int64_t robot_restart_after = 20;
  /// On robot models with restarts (robot_restart_after > 0), IflatOptions'
  /// arm_move_probability and energy_bound_arm_move_probability when iflat leaves both
  /// at 0. On the same three families (max_fail 300), over solver seeds 7, 1, 2 and 3,
  /// the mean gaps go from 0.32-1.41% to 0.00-0.21% and the worst from 26.9% (six of
  /// the twelve family runs above 10%) to 7.6%; lab-single's plan from 9493 to 8057.
  double robot_arm_move_probability = 0.3;
  double robot_energy_bound_arm_move_probability = 0.5;
  /// The first schedule (IflatOptions::first_solution). A model with a resource of more
  /// than `chaining_above` activities (uses, for a cumulative one) starts from a serial
  /// schedule chained into a partial order (core/chaining.h), with no IFLAT restarts
  /// (each would be an ESTA pass from scratch), and on robot models no IFLAT at all
  /// (see solver.cc); the others start from ESTA, and from
  /// chaining when ESTA's first pass stops at `esta_share` of the time limit or at
  /// `first_pass_max_steps` precedences (0: no such cap). 0: chaining never by size.
  int64_t chaining_above = 1000;
  double esta_share = 0.5;
  int64_t first_pass_max_steps = 0;
  /// Run the tabu search after IFLAT on sequencing models.
  bool local_search = true;
  /// The tabu search's deterministic limits.
  int64_t local_search_max_iterations = int64_t{1} << 40;
  int64_t local_search_max_stall = 1000000;
};

/// Solves `model` for minimum makespan. SolveResult::iterations counts IFLAT
/// iterations; `local_search_iterations` the tabu search's moves.
SolveResult Solve(const Model& model, const SolverOptions& options);

/// The most activities on one unary resource, or uses on one cumulative resource.
int64_t CalcLargestResource(const Model& model);

}  // namespace roverloop::core
