#include "core/solver.h"

#include <algorithm>
#include <chrono>

#include "core/tabu_search.h"

namespace roverloop::core {

int64_t CalcLargestResource(const Model& model) {
  size_t largest = 0;
  for (const UnaryResource& r : model.unary_resources) largest = std::max(largest, r.activities.size());
  for (const CumulativeResource& r : model.cumulative_resources) largest = std::max(largest, r.uses.size());
  return static_cast<int64_t>(largest);
}

SolveResult Solve(const Model& model, const SolverOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const bool local_search = options.local_search && IsSequencingModel(model);
  IflatOptions iflat = options.iflat;
  iflat.seed = options.seed;
  const bool robot = std::any_of(model.reservoirs.begin(), model.reservoirs.end(),
                                 [](const Reservoir& r) { return r.transition_resource >= 0; });
  if (robot && iflat.restart_after == 0) iflat.restart_after = options.robot_restart_after;
  if (robot && options.robot_restart_after > 0 && iflat.arm_move_probability == 0.0 &&
      iflat.energy_bound_arm_move_probability == 0.0) {
    iflat.arm_move_probability = options.robot_arm_move_probability;
    iflat.energy_bound_arm_move_probability = options.robot_energy_bound_arm_move_probability;
  }
  if (options.chaining_above > 0 && CalcLargestResource(model) > options.chaining_above) {
    iflat.first_solution = FirstSolution::kChaining;
    iflat.restart_after = 0;
    // On a robot model of thousands of arm activities one IFLAT retraction takes
    // seconds (TemporalNetwork::RecomputeAll sweeps again downstream of every zero-lag
    // tie whose point ids run backward, and the arm chain is full of them), so IFLAT
    // could not stop within the limit: the chained schedule is the answer.
    if (robot) iflat.max_iterations = 0;
  } else {
    iflat.first_solution = FirstSolution::kEstaThenChaining;
    iflat.esta_share = options.esta_share;
    iflat.first_pass_max_steps = options.first_pass_max_steps;
  }
  iflat.time_limit_s = options.time_limit_s * (local_search ? options.iflat_share : 1.0);
  // The first schedule may use the whole limit: without it there is nothing to improve.
  iflat.first_solution_time_limit_s = options.time_limit_s;
  SolveResult result = SolveIflat(model, iflat);
  if (!local_search || !result.found || result.schedule.makespan <= result.lower_bound) {
    return result;
  }
  TabuSearchOptions tabu;
  tabu.seed = options.seed;
  tabu.max_iterations = options.local_search_max_iterations;
  tabu.max_stall = options.local_search_max_stall;
  tabu.target_makespan = result.lower_bound;
  if (options.time_limit_s > 0.0) {
    tabu.time_limit_s = std::max(0.0, options.time_limit_s - result.seconds);
    if (tabu.time_limit_s <= 0.0) return result;
  }
  const TabuSearchResult improved = RunTabuSearch(model, result.schedule, tabu);
  result.local_search_iterations = improved.iterations;
  if (improved.schedule.makespan < result.schedule.makespan) {
    result.schedule = improved.schedule;
    result.seconds_to_best = result.seconds + improved.seconds_to_best;
    result.improved_by_local_search = true;
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const bool at_bound = result.schedule.makespan <= result.lower_bound;
  result.hit_time_limit = !at_bound && options.time_limit_s > 0.0 &&
                          improved.iterations < tabu.max_iterations &&
                          improved.iterations - improved.iteration_of_best < tabu.max_stall;
  result.message = at_bound ? "optimal: the makespan meets the lower bound"
                   : result.hit_time_limit ? "stopped at the time limit"
                                           : "stopped at the local search's work limit";
  return result;
}

}  // namespace roverloop::core
