#pragma once
/// Compiles the robot problem (DESIGN.md, "The robot problem"; seed paper, sec. 2)
/// into the core Model:
///  - per job, L0 (load at the origin), then per operation i: U_i (unload at the
///    facility), P_i (process, on the facility), L_i (load at the facility); last U_end
///    (unload at the destination);
///  - end(L_{i-1}) + travel(L_{i-1}, U_i) <= start(U_i), end(U_i) <= start(P_i),
///    end(P_i) <= start(L_i);
///  - each facility a unary resource over its P activities;
///  - each rover's arm a unary resource over its L and U activities, with the travel
///    time between their sites as setup, and from its depot as initial setup;
///  - each leg start(L_{i-1}) .. end(U_i) holds one unit of the rover's carrying
///    capacity (a cumulative resource of capacity C);
///  - each rover's battery a reservoir: floor Bat_max * (1 - Bat_thres), ceiling
///    Bat_max, charge rate sigma, loads and unloads consuming at their start, each
///    transport consuming its energy at departure (a transition of the arm).

#include <string>
#include <vector>

#include "core/model.h"
#include "core/robot_problem.h"
#include "core/status.h"

namespace roverloop::core {

enum class RobotActivityKind { kLoad, kUnload, kProcess };
/// "load", "unload", "process".
const char* RobotActivityKindName(RobotActivityKind kind);

/// What a model activity means in the robot problem.
struct RobotActivity {
  RobotActivityKind kind = RobotActivityKind::kLoad;
  int job = 0;
  /// The operation it serves: for L_i, U_i and P_i the operation i (0-based); L0 has -1
  /// and U_end has the number of operations.
  int operation = 0;
  int site = 0;
  int facility = -1;  // for U, P and L at a facility
  int rover = -1;     // for loads and unloads
};

/// The compiled model and what its parts mean. Activity ids index `activities`.
struct RobotModel {
  Model model;
  std::vector<RobotActivity> activities;
  /// Per job, its activities in chain order: L0, U_1, P_1, L_1, ..., U_end.
  std::vector<std::vector<ActivityId>> job_activities;
  /// Per rover: index of its arm in model.unary_resources, of its capacity in
  /// model.cumulative_resources, of its battery in model.reservoirs.
  std::vector<int> arm;
  std::vector<int> capacity;
  std::vector<int> battery;
};

/// Compiles `problem`; job j is served by rover `job_rover[j]` (empty: all by rover 0).
/// Errors: no rover, a job assigned to a rover that does not exist.
StatusOr<RobotModel> CompileRobotProblem(const RobotProblem& problem,
                                         const std::vector<int>& job_rover = {});

/// A lower bound on the makespan of `robot` (compiled from `problem`), the largest of:
///  (a) per job, its chain: the trip from its rover's depot to the origin, then every
///      load, unload, processing time and trip in order;
///  (b) per rover, its arm's total load and unload time plus the least travel of any
///      walk from its depot through the sites of its arm activities (with capacity 1,
///      also: every leg driven loaded, plus the least empty trip into each leg's load;
///      with load or unload time, also: every leg's trip carried, at most C items a
///      trip, so the walk is at least the legs' travel over C; and each site needs a
///      visit per C loads and per C unloads, each visit entered from another site and
///      left at most once: a transportation problem from exits to entries);
///  (c) per facility, the least head (time to bring any of its items there) plus its
///      total processing plus the least tail (time to take any item on and finish);
///  (d) per rover, energy: what it must at least consume (loads, unloads and the least
///      transport energy of any such walk) beyond `initial - floor` can only come from
///      charging, at `charge_rate`, before its last consumption; one unload follows.
/// Travel and energy matrices are first closed under shortest paths, so the bound
/// holds even for matrices without the triangle inequality. 0 for a problem without
/// jobs. Precondition: `robot` is CompileRobotProblem(problem, ...).
Time CalcRobotLowerBound(const RobotProblem& problem, const RobotModel& robot);

}  // namespace roverloop::core
