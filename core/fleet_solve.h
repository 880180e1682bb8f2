#pragma once
/// One joint plan over all the rovers of a robot problem: the `central` dispatch, the
/// quality reference for the auction (DESIGN.md, "Many rovers"). It searches over
/// job-to-rover assignments; each candidate is compiled with CompileRobotProblem (every
/// rover's arm, capacity and battery its own, the facilities shared) and scheduled by
/// extended ESTA, so no facility ever processes two items at once across rovers.
///
/// The search: a greedy insertion (jobs after fewer others first, see JobPrecedence,
/// then by decreasing least chain length; each goes to the rover where the joint ESTA
/// makespan, then the total completion time, grows least; of interchangeable rovers
/// without jobs only the first is tried), then an iterated local search over moves (one job to another rover) and
/// swaps (two jobs of different rovers), first improvement in a seeded order, with a
/// random kick from the best assignment at each local optimum. Last, IFLAT improves
/// the joint plans of the best few assignments (through core::Solve, so with its
/// restarts on robot models, as the agents plan) and the best result is kept.
///
/// Cost: the greedy schedules up to jobs x rovers candidates, each a whole ESTA pass
/// over the joint model, so large fleets (tens of rovers, hundreds of jobs) take long:
/// set `time_limit_s` there (past it, the remaining jobs go to the least loaded rover).
/// Per-rover plans: RobotModel::activities[a].rover names the rover of each load and
/// unload of `schedule`.

#include <cstdint>
#include <vector>

#include "core/model.h"
#include "core/robot_model.h"
#include "core/robot_problem.h"
#include "core/status.h"

namespace roverloop::core {

/// Job `after` starts (its first load) only once the last operation of job `before`
/// has ended (for a job without operations: its unload at the destination). One item
/// carried in several trips, each trip its own job, so that each trip may go to another
/// rover (SplitIntoTrips, core/fms_reader.h). Indices into RobotProblem::jobs.
struct JobPrecedence {
  int before = 0;
  int after = 0;
};

/// Limits and seed of SolveFleet. The result is a function of the problem and these
/// options; `time_limit_s` changes it only when it is hit (FleetPlan::hit_time_limit).
struct FleetSolveOptions {
  /// Seed of the search (move order, kicks, ESTA restarts, IFLAT).
  uint64_t seed = 1;
  /// Deterministic work limit of the local search: candidate assignments scheduled by
  /// ESTA after the greedy insertion (which always completes: at most jobs x rovers
  /// candidates, fewer when rovers are interchangeable). 0: the greedy result alone.
  int64_t max_evaluations = 1000;
  /// IFLAT on the joint plan of each of the best `iflat_candidates` assignments: at
  /// most `iflat_max_iterations` iterations, stopping after `iflat_max_fail` without
  /// improvement. 0 iterations: the ESTA plan.
  int iflat_candidates = 3;
  int64_t iflat_max_iterations = 2000;
  int64_t iflat_max_fail = 300;
  /// Randomized ESTA restarts for a candidate whose deterministic pass dead-ends.
  int64_t esta_restarts = 10;
  /// Wall-clock safety cap in seconds (0: none).
  double time_limit_s = 0.0;
  /// False: a job ends with its last operation, as in the Bilge & Ulusoy literature (see
  /// CompileFleetModel). True: it ends with the unload at its destination.
  bool final_delivery = true;
  /// Precedences between jobs, added to every candidate's model (CompileFleetModel).
  std::vector<JobPrecedence> job_precedences;
  /// False: no item waits at a facility, each process starts as the unload that brings
  /// its item ends, so no two items are ever at one facility at once and items are
  /// processed in arrival order (as the world processes them, and as agents plan
  /// around other rovers' facility reservations: the central dispatch).
  bool items_wait_at_facilities = true;
};

/// The joint plan.
struct FleetPlan {
  /// The rover (index into RobotProblem::rovers) of each job.
  std::vector<int> job_rover;
  /// The model compiled for job_rover (CompileFleetModel) and its schedule, which
  /// satisfies every constraint of it (ValidateSchedule).
  RobotModel robot;
  Schedule schedule;
  /// The schedule's makespan and the sum over jobs of their last activity's end.
  Time makespan = 0;
  Time total_completion = 0;
  /// Per rover: the end of its last load or unload (0 for a rover without jobs).
  std::vector<Time> rover_makespan;
  /// ESTA's makespan for the greedy assignment and for the best one the search found.
  Time greedy_makespan = 0;
  Time esta_makespan = 0;
  /// Candidate assignments scheduled by ESTA (greedy and local search).
  int64_t evaluations = 0;
  bool hit_time_limit = false;
  /// Wall seconds of the whole solve (reporting only).
  double seconds = 0.0;
};

/// Plans every job of `problem` over all its rovers (see the file comment). A problem
/// without jobs gives an empty plan. Errors: no rover; options out of range (a job
/// precedence naming a job that does not exist, or a cycle of them); no
/// assignment found for which ESTA (with its restarts) reaches a schedule, with
/// ESTA's reason.
StatusOr<FleetPlan> SolveFleet(const RobotProblem& problem, const FleetSolveOptions& options);

/// CompileRobotProblem(problem, job_rover); with `final_delivery` false, each job with
/// operations then ends at its last operation: its final load and its unload at the
/// destination stay in the model (so the chain keeps its shape) but take no place on
/// the arm, hold no capacity, consume no energy, and follow the last processing without
/// the trip; the makespan is then the completion of the last operation, and the trip
/// back is not counted. Each of `job_precedences` adds end(last P of before) <=
/// start(first activity of after) (end of U_end when `before` has no operation).
/// Errors: those of CompileRobotProblem, a precedence naming a job that does not exist.
StatusOr<RobotModel> CompileFleetModel(const RobotProblem& problem, const std::vector<int>& job_rover,
                                       bool final_delivery, const std::vector<JobPrecedence>& job_precedences = {});

/// The sum over jobs of the end of their last activity (U_end) under `schedule`.
Time CalcTotalCompletion(const RobotModel& robot, const Schedule& schedule);

}  // namespace roverloop::core
