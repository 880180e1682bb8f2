#include "core/fleet_solve.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <utility>

#include "core/check.h"
#include "core/esta.h"
#include "core/fnv1a.h"
#include "core/partial_order_schedule.h"
#include "core/random.h"
#include "core/solver.h"

namespace roverloop::core {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// What the search minimises: the makespan, then the total completion time.
struct Cost {
  Time makespan = kNoBound;
  Time total_completion = kNoBound;

  bool feasible() const { return makespan < kNoBound; }
  friend bool operator<(const Cost& a, const Cost& b) {
    return std::pair(a.makespan, a.total_completion) < std::pair(b.makespan, b.total_completion);
  }
};

// One assignment scheduled by ESTA.
struct Evaluation {
  Cost cost;
  Schedule schedule;
  /// Per rover, the end of its last arm activity.
  std::vector<Time> rover_end;
  std::string dead_end;
};

std::vector<Time> CalcRoverEnds(const RobotModel& robot, const Schedule& schedule, int num_rovers) {
  std::vector<Time> end(static_cast<size_t>(num_rovers), 0);
  for (size_t a = 0; a < robot.activities.size(); ++a) {
    const int r = robot.activities[a].rover;
    if (r < 0) continue;
    end[static_cast<size_t>(r)] =
        std::max(end[static_cast<size_t>(r)], schedule.start[a] + robot.model.activities[a].duration);
  }
  return end;
}

// A lower bound on a job's own chain, for the greedy order: its processing, loads and
// unloads and trips, for the rover that does it fastest.
Time CalcLeastChain(const RobotProblem& problem, const RobotJob& job) {
  Time best = kNoBound;
  for (size_t r = 0; r < problem.rovers.size(); ++r) {
    const RoverSpec& rover = problem.rovers[r];
    const auto& travel = problem.travel[r];
    Time length = job.on_board ? 0 : rover.load_duration;
    int site = job.origin;
    for (const RobotOperation& op : job.operations) {
      const int next = problem.facilities[static_cast<size_t>(op.facility)].site;
      length += travel[static_cast<size_t>(site)][static_cast<size_t>(next)] + rover.unload_duration +
                op.processing + rover.load_duration;
      site = next;
    }
    length += travel[static_cast<size_t>(site)][static_cast<size_t>(job.destination)] + rover.unload_duration;
    best = std::min(best, length);
  }
  return best;
}

// Rovers that differ only by name: swapping their jobs changes nothing but names. Each
// rover's class is the least index of a rover it is interchangeable with.
std::vector<int> CalcRoverClasses(const RobotProblem& problem) {
  auto same = [&](size_t a, size_t b) {
    const RoverSpec& x = problem.rovers[a];
    const RoverSpec& y = problem.rovers[b];
    return x.depot == y.depot && x.speed == y.speed && x.load_duration == y.load_duration &&
           x.unload_duration == y.unload_duration && x.capacity == y.capacity &&
           x.energy_per_load == y.energy_per_load && x.energy_per_unload == y.energy_per_unload &&
           x.energy_per_metre == y.energy_per_metre && x.battery_capacity == y.battery_capacity &&
           x.usage_threshold == y.usage_threshold && x.initial_level == y.initial_level &&
           x.charge_rate == y.charge_rate && problem.travel[a] == problem.travel[b] &&
           problem.transport_energy[a] == problem.transport_energy[b];
  };
  std::vector<int> out(problem.rovers.size());
  for (size_t r = 0; r < problem.rovers.size(); ++r) {
    out[r] = static_cast<int>(r);
    for (size_t s = 0; s < r; ++s) {
      if (same(s, r)) {
        out[r] = static_cast<int>(s);
        break;
      }
    }
  }
  return out;
}

Status ValidateOptions(const FleetSolveOptions& options) {
  std::string errors;
  auto check = [&errors](bool ok, const std::string& message) {
    if (ok) return;
    if (!errors.empty()) errors += "; ";
    errors += message;
  };
  check(options.max_evaluations >= 0,
        "max_evaluations = " + std::to_string(options.max_evaluations) + ": must be >= 0");
  check(options.iflat_candidates >= 1,
        "iflat_candidates = " + std::to_string(options.iflat_candidates) + ": must be >= 1");
  check(options.iflat_max_iterations >= 0,
        "iflat_max_iterations = " + std::to_string(options.iflat_max_iterations) + ": must be >= 0");
  check(options.iflat_max_fail >= 0, "iflat_max_fail = " + std::to_string(options.iflat_max_fail) + ": must be >= 0");
  check(options.esta_restarts >= 0, "esta_restarts = " + std::to_string(options.esta_restarts) + ": must be >= 0");
  check(std::isfinite(options.time_limit_s) && options.time_limit_s >= 0.0,
        "time_limit_s = " + std::to_string(options.time_limit_s) + ": must be a finite number >= 0");
  return errors.empty() ? Status() : Status::Error("fleet solve options: " + errors);
}

// CompileFleetModel, then, unless items may wait at facilities, every process starts
// as the unload that brings its item ends.
StatusOr<RobotModel> CompileCandidate(const RobotProblem& problem, const std::vector<int>& job_rover,
                                      const FleetSolveOptions& options, const std::vector<JobPrecedence>& precedences) {
  StatusOr<RobotModel> robot = CompileFleetModel(problem, job_rover, options.final_delivery, precedences);
  if (!robot.ok() || options.items_wait_at_facilities) return robot;
  for (const std::vector<ActivityId>& chain : robot->job_activities) {
    for (size_t k = 1; k < chain.size(); ++k) {
      if (robot->activities[static_cast<size_t>(chain[k])].kind != RobotActivityKind::kProcess) continue;
      robot->model.AddConstraint(EndOf(chain[k - 1]), StartOf(chain[k]), 0, 0);
    }
  }
  return robot;
}

// A move of the local search: job `job` to rover `rover`, or (swap) jobs `job` and
// `other` exchange rovers.
struct Move {
  int job = 0;
  int rover = -1;
  int other = -1;
};

// The search over assignments (see fleet_solve.h).
class FleetSearch {
 public:
  FleetSearch(const RobotProblem& problem, const FleetSolveOptions& options, Clock::time_point start)
      : problem_(problem),
        options_(options),
        start_(start),
        num_rovers_(static_cast<int>(problem.rovers.size())),
        classes_(CalcRoverClasses(problem)),
        prng_(Prng::SeedFor(options.seed, "fleet/search")) {
    partial_ = problem;
    partial_.jobs.clear();
  }

  int64_t evaluations() const { return evaluations_; }
  bool hit_time_limit() const { return hit_time_limit_; }
  const std::string& last_dead_end() const { return last_dead_end_; }

  // Greedy insertion; empty when no partial assignment could be scheduled.
  std::vector<int> Greedy() {
    const int n = static_cast<int>(problem_.jobs.size());
    std::vector<Time> chain(static_cast<size_t>(n));
    for (int j = 0; j < n; ++j) chain[static_cast<size_t>(j)] = CalcLeastChain(problem_, problem_.jobs[static_cast<size_t>(j)]);
    // Jobs after fewer others first (trips of one item in their order), then longer ones.
    std::vector<int> depth(static_cast<size_t>(n), 0);
    for (int round = 0; round < n; ++round) {
      for (const JobPrecedence& p : options_.job_precedences) {
        depth[static_cast<size_t>(p.after)] =
            std::max(depth[static_cast<size_t>(p.after)], depth[static_cast<size_t>(p.before)] + 1);
      }
    }
    std::vector<int> order(static_cast<size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return std::pair(depth[static_cast<size_t>(a)], -chain[static_cast<size_t>(a)]) <
             std::pair(depth[static_cast<size_t>(b)], -chain[static_cast<size_t>(b)]);
    });
    std::vector<int> assignment(static_cast<size_t>(n), -1);
    std::vector<int> placed;
    std::vector<int> load(static_cast<size_t>(num_rovers_), 0);
    for (int job : order) {
      placed.push_back(job);
      int best_rover = -1;
      Cost best_cost;
      if (OutOfTime()) {
        // Past the safety cap: the least loaded rover, unevaluated.
        best_rover = static_cast<int>(std::min_element(load.begin(), load.end()) - load.begin());
      } else {
        std::vector<bool> empty_class_tried(static_cast<size_t>(num_rovers_), false);
        for (int r = 0; r < num_rovers_; ++r) {
          if (load[static_cast<size_t>(r)] == 0) {
            // One empty rover of each interchangeable class is enough.
            if (empty_class_tried[static_cast<size_t>(classes_[static_cast<size_t>(r)])]) continue;
            empty_class_tried[static_cast<size_t>(classes_[static_cast<size_t>(r)])] = true;
          }
          assignment[static_cast<size_t>(job)] = r;
          const Cost cost = EvaluatePartial(placed, assignment);
          if (cost < best_cost) {
            best_cost = cost;
            best_rover = r;
          }
        }
        if (best_rover < 0) return {};
      }
      assignment[static_cast<size_t>(job)] = best_rover;
      ++load[static_cast<size_t>(best_rover)];
    }
    return assignment;
  }

  // Iterated local search from `start`; returns the best assignment found.
  std::vector<int> LocalSearch(std::vector<int> start) {
    std::vector<int> current = std::move(start);
    Cost current_cost = EvaluateFull(current).cost;
    std::vector<int> best = current;
    Cost best_cost = current_cost;
    int idle_kicks = 0;
    while (evaluations_ < budget_end_ && !OutOfTime()) {
      const int64_t before = evaluations_;
      bool improved = false;
      for (const Move& move : Neighbourhood(current)) {
        if (evaluations_ >= budget_end_ || OutOfTime()) break;
        std::vector<int> candidate = Apply(current, move);
        const Cost cost = EvaluateFull(candidate).cost;
        if (cost < current_cost) {
          current = std::move(candidate);
          current_cost = cost;
          improved = true;
          break;
        }
      }
      if (current_cost < best_cost) {
        best = current;
        best_cost = current_cost;
      }
      if (improved) continue;
      // A local optimum: kick the best assignment with two random moves.
      current = best;
      for (int k = 0; k < 2 && num_rovers_ > 1; ++k) {
        const int job = static_cast<int>(prng_.UniformInt(0, static_cast<int64_t>(current.size()) - 1));
        const int shift = static_cast<int>(prng_.UniformInt(1, num_rovers_ - 1));
        current[static_cast<size_t>(job)] = (current[static_cast<size_t>(job)] + shift) % num_rovers_;
      }
      current_cost = EvaluateFull(current).cost;
      // Every neighbour and kick already seen, many times over: nothing new to learn.
      idle_kicks = evaluations_ == before ? idle_kicks + 1 : 0;
      if (idle_kicks >= 50 || num_rovers_ == 1) break;
    }
    return best;
  }

  void SetBudget(int64_t local_search_evaluations) { budget_end_ = evaluations_ + local_search_evaluations; }

  // The ESTA outcome of a whole assignment (memoised).
  const Evaluation& EvaluateFull(const std::vector<int>& assignment) {
    auto it = memo_.find(assignment);
    if (it != memo_.end()) return it->second;
    std::vector<int> all(problem_.jobs.size());
    std::iota(all.begin(), all.end(), 0);
    Evaluation evaluation = Evaluate(problem_, all, assignment);
    return memo_.emplace(assignment, std::move(evaluation)).first->second;
  }

  // The evaluated assignments, best first (ties by the assignment itself).
  std::vector<std::pair<Cost, std::vector<int>>> Ranked() const {
    std::vector<std::pair<Cost, std::vector<int>>> out;
    for (const auto& [assignment, evaluation] : memo_) {
      if (evaluation.cost.feasible()) out.emplace_back(evaluation.cost, assignment);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  bool OutOfTime() {
    if (options_.time_limit_s > 0.0 && SecondsSince(start_) >= options_.time_limit_s) hit_time_limit_ = true;
    return hit_time_limit_;
  }

 private:
  // Schedules the jobs `jobs` of `source` with their rovers from `assignment`.
  Evaluation Evaluate(const RobotProblem& source, const std::vector<int>& jobs, const std::vector<int>& assignment) {
    ++evaluations_;
    Evaluation out;
    const RobotProblem* problem = &source;
    std::vector<int> job_rover;
    Fnv1a hash;
    for (int j : jobs) {
      job_rover.push_back(assignment[static_cast<size_t>(j)]);
      hash.AddWord(static_cast<uint64_t>(j));
      hash.AddWord(static_cast<uint64_t>(assignment[static_cast<size_t>(j)]));
    }
    if (jobs.size() != source.jobs.size()) {
      partial_.jobs.clear();
      for (int j : jobs) partial_.jobs.push_back(source.jobs[static_cast<size_t>(j)]);
      problem = &partial_;
    }
    // The precedences between placed jobs, renumbered as in `problem`.
    std::vector<JobPrecedence> precedences;
    if (problem == &source) {
      precedences = options_.job_precedences;
    } else {
      std::vector<int> position(source.jobs.size(), -1);
      for (size_t i = 0; i < jobs.size(); ++i) position[static_cast<size_t>(jobs[i])] = static_cast<int>(i);
      for (const JobPrecedence& p : options_.job_precedences) {
        const int before = position[static_cast<size_t>(p.before)], after = position[static_cast<size_t>(p.after)];
        if (before >= 0 && after >= 0) precedences.push_back({before, after});
      }
    }
    StatusOr<RobotModel> robot = CompileCandidate(*problem, job_rover, options_, precedences);
    ROVERLOOP_CHECK(robot.ok());  // SolveFleet checked the rovers and the problem compiles.
    StatusOr<PartialOrderSchedule> empty = PartialOrderSchedule::Make(robot->model);
    if (!empty.ok()) {
      out.dead_end = empty.status().message();
      last_dead_end_ = out.dead_end;
      return out;
    }
    PartialOrderSchedule pos = *empty;
    EstaResult pass = RunEsta(pos, EstaOptions{}, nullptr);
    // Restarts draw from a stream of the assignment itself: its cost does not depend on
    // when the search meets it.
    Prng prng(Prng::DeriveSeed(Prng::SeedFor(options_.seed, "fleet/esta"), hash.value()));
    EstaOptions restart;
    restart.randomization = 0.1;
    for (int64_t attempt = 0; !pass.solved && attempt < options_.esta_restarts; ++attempt) {
      pos = *empty;
      pass = RunEsta(pos, restart, &prng);
    }
    if (!pass.solved) {
      out.dead_end = pass.dead_end;
      last_dead_end_ = out.dead_end;
      return out;
    }
    out.schedule = pos.EarliestSchedule();
    out.cost = {out.schedule.makespan, CalcTotalCompletion(*robot, out.schedule)};
    out.rover_end = CalcRoverEnds(*robot, out.schedule, num_rovers_);
    return out;
  }

  Cost EvaluatePartial(const std::vector<int>& jobs, const std::vector<int>& assignment) {
    return Evaluate(problem_, jobs, assignment).cost;
  }

  // Every move and swap from `assignment`, in a seeded order, those that touch a rover
  // that ends at the makespan first (only they can shorten it directly). A move to an
  // empty rover is kept for one empty rover of each interchangeable class.
  std::vector<Move> Neighbourhood(const std::vector<int>& assignment) {
    const Evaluation& evaluation = EvaluateFull(assignment);
    std::vector<bool> critical(static_cast<size_t>(num_rovers_), false);
    for (int r = 0; r < num_rovers_; ++r) {
      critical[static_cast<size_t>(r)] = evaluation.cost.feasible() &&
                                         evaluation.rover_end[static_cast<size_t>(r)] == evaluation.cost.makespan;
    }
    std::vector<int> load(static_cast<size_t>(num_rovers_), 0);
    for (int r : assignment) ++load[static_cast<size_t>(r)];
    std::vector<Move> moves;
    const int n = static_cast<int>(assignment.size());
    for (int j = 0; j < n; ++j) {
      std::vector<bool> empty_class_tried(static_cast<size_t>(num_rovers_), false);
      for (int r = 0; r < num_rovers_; ++r) {
        if (r == assignment[static_cast<size_t>(j)]) continue;
        if (load[static_cast<size_t>(r)] == 0) {
          if (empty_class_tried[static_cast<size_t>(classes_[static_cast<size_t>(r)])]) continue;
          empty_class_tried[static_cast<size_t>(classes_[static_cast<size_t>(r)])] = true;
        }
        moves.push_back({j, r, -1});
      }
      for (int k = j + 1; k < n; ++k) {
        if (assignment[static_cast<size_t>(j)] != assignment[static_cast<size_t>(k)]) moves.push_back({j, -1, k});
      }
    }
    // Fisher-Yates with our generator, then the critical moves first (stable).
    for (size_t i = moves.size(); i > 1; --i) {
      std::swap(moves[i - 1], moves[static_cast<size_t>(prng_.UniformInt(0, static_cast<int64_t>(i) - 1))]);
    }
    auto touches_critical = [&](const Move& m) {
      if (critical[static_cast<size_t>(assignment[static_cast<size_t>(m.job)])]) return true;
      return m.other >= 0 && critical[static_cast<size_t>(assignment[static_cast<size_t>(m.other)])];
    };
    std::stable_partition(moves.begin(), moves.end(), touches_critical);
    return moves;
  }

  static std::vector<int> Apply(std::vector<int> assignment, const Move& move) {
    if (move.other >= 0) {
      std::swap(assignment[static_cast<size_t>(move.job)], assignment[static_cast<size_t>(move.other)]);
    } else {
      assignment[static_cast<size_t>(move.job)] = move.rover;
    }
    return assignment;
  }

  const RobotProblem& problem_;
  const FleetSolveOptions& options_;
  const Clock::time_point start_;
  const int num_rovers_;
  const std::vector<int> classes_;
  Prng prng_;
  // A copy of the problem whose jobs are replaced for partial assignments.
  RobotProblem partial_;
  std::map<std::vector<int>, Evaluation> memo_;
  int64_t evaluations_ = 0;
  int64_t budget_end_ = 0;
  bool hit_time_limit_ = false;
  std::string last_dead_end_;
};

}  // namespace

StatusOr<RobotModel> CompileFleetModel(const RobotProblem& problem, const std::vector<int>& job_rover,
                                       bool final_delivery, const std::vector<JobPrecedence>& job_precedences) {
  StatusOr<RobotModel> compiled = CompileRobotProblem(problem, job_rover);
  if (!compiled.ok()) return compiled;
  RobotModel& robot = *compiled;
  Model& model = robot.model;
  const int num_jobs = static_cast<int>(problem.jobs.size());
  for (size_t i = 0; i < job_precedences.size(); ++i) {
    const JobPrecedence& p = job_precedences[i];
    if (p.before < 0 || p.before >= num_jobs || p.after < 0 || p.after >= num_jobs || p.before == p.after) {
      return Status::Error("job_precedences[" + std::to_string(i) + "] = (" + std::to_string(p.before) + ", " +
                           std::to_string(p.after) + "): both must be distinct jobs in 0.." +
                           std::to_string(num_jobs - 1));
    }
    const std::vector<ActivityId>& before = robot.job_activities[static_cast<size_t>(p.before)];
    const std::vector<ActivityId>& after = robot.job_activities[static_cast<size_t>(p.after)];
    // The chain ends ..., P_n, L_n, U_end: its last processing is third from the end.
    const bool processed = !problem.jobs[static_cast<size_t>(p.before)].operations.empty();
    const ActivityId last = processed ? before[before.size() - 3] : before.back();
    model.AddPrecedence(EndOf(last), StartOf(after.front()));
  }
  if (final_delivery) return compiled;
  std::vector<bool> dropped(model.activities.size(), false);
  for (size_t j = 0; j < robot.job_activities.size(); ++j) {
    const std::vector<ActivityId>& chain = robot.job_activities[j];
    if (problem.jobs[j].operations.empty() || chain.size() < 2) continue;
    const ActivityId last_load = chain[chain.size() - 2];
    const ActivityId drop = chain.back();
    dropped[static_cast<size_t>(last_load)] = dropped[static_cast<size_t>(drop)] = true;
    // The trip to the destination no longer separates them.
    for (TemporalConstraint& c : model.constraints) {
      if (c.from == EndOf(last_load) && c.to == StartOf(drop)) c.lo = 0;
    }
  }
  auto is_dropped_point = [&](PointId p) {
    return p != kOrigin && dropped[static_cast<size_t>(ActivityOf(p))];
  };
  for (int arm : robot.arm) {
    UnaryResource& resource = model.unary_resources[static_cast<size_t>(arm)];
    UnaryResource kept = resource;
    kept.activities.clear();
    kept.setup_class.clear();
    for (size_t i = 0; i < resource.activities.size(); ++i) {
      if (dropped[static_cast<size_t>(resource.activities[i])]) continue;
      kept.activities.push_back(resource.activities[i]);
      if (resource.has_setups()) kept.setup_class.push_back(resource.setup_class[i]);
    }
    resource = std::move(kept);
  }
  for (int c : robot.capacity) {
    auto& uses = model.cumulative_resources[static_cast<size_t>(c)].uses;
    uses.erase(std::remove_if(uses.begin(), uses.end(), [&](const ResourceUse& u) { return is_dropped_point(u.to); }),
               uses.end());
  }
  for (int b : robot.battery) {
    auto& consumptions = model.reservoirs[static_cast<size_t>(b)].consumptions;
    consumptions.erase(std::remove_if(consumptions.begin(), consumptions.end(),
                                      [&](const ReservoirConsumption& c) { return is_dropped_point(c.at); }),
                       consumptions.end());
  }
  return compiled;
}

Time CalcTotalCompletion(const RobotModel& robot, const Schedule& schedule) {
  Time total = 0;
  for (const std::vector<ActivityId>& chain : robot.job_activities) {
    if (chain.empty()) continue;
    const ActivityId last = chain.back();
    total += schedule.start[static_cast<size_t>(last)] + robot.model.activities[static_cast<size_t>(last)].duration;
  }
  return total;
}

StatusOr<FleetPlan> SolveFleet(const RobotProblem& problem, const FleetSolveOptions& options) {
  const Clock::time_point start = Clock::now();
  if (Status valid = ValidateOptions(options); !valid.ok()) return valid;
  // Compiling everything on rover 0 checks the problem once (and that it has a rover),
  // and the temporal network a cycle of job precedences.
  StatusOr<RobotModel> check = CompileFleetModel(problem, {}, options.final_delivery, options.job_precedences);
  if (!check.ok()) return check.status();
  if (StatusOr<PartialOrderSchedule> network = PartialOrderSchedule::Make(check->model); !network.ok()) {
    return Status::Error("no joint plan: the problem's own time constraints are inconsistent (" +
                         network.status().message() + ")");
  }
  const int num_rovers = static_cast<int>(problem.rovers.size());

  FleetPlan plan;
  if (problem.jobs.empty()) {
    plan.robot = std::move(*check);
    plan.schedule.start.assign(plan.robot.model.activities.size(), 0);
    plan.rover_makespan.assign(static_cast<size_t>(num_rovers), 0);
    plan.seconds = SecondsSince(start);
    return plan;
  }

  FleetSearch search(problem, options, start);
  std::vector<int> greedy = search.Greedy();
  if (greedy.empty()) {
    return Status::Error("no joint plan: extended ESTA dead-ends for every rover a job could go to: " +
                         search.last_dead_end());
  }
  plan.greedy_makespan = search.EvaluateFull(greedy).cost.makespan;
  search.SetBudget(options.max_evaluations);
  search.LocalSearch(greedy);

  // IFLAT on the best few assignments; the first that is best wins ties.
  const std::vector<std::pair<Cost, std::vector<int>>> ranked = search.Ranked();
  if (ranked.empty()) {
    return Status::Error("no joint plan: extended ESTA found no schedule for the greedy assignment: " +
                         search.last_dead_end());
  }
  plan.esta_makespan = ranked.front().first.makespan;
  Cost best;
  const size_t candidates = std::min(ranked.size(), static_cast<size_t>(options.iflat_candidates));
  for (size_t k = 0; k < candidates; ++k) {
    const std::vector<int>& assignment = ranked[k].second;
    StatusOr<RobotModel> robot = CompileCandidate(problem, assignment, options, options.job_precedences);
    ROVERLOOP_CHECK(robot.ok());
    Schedule schedule = search.EvaluateFull(assignment).schedule;
    if (options.iflat_max_iterations > 0 && !search.OutOfTime()) {
      // Solve, as an agent plans: IFLAT with its restarts on robot models.
      SolverOptions solver;
      solver.seed = Prng::SeedFor(options.seed, "fleet/iflat/" + std::to_string(k));
      solver.local_search = false;
      solver.iflat.max_iterations = options.iflat_max_iterations;
      solver.iflat.max_fail = options.iflat_max_fail;
      solver.iflat.initial_attempts = options.esta_restarts;
      if (options.time_limit_s > 0.0) solver.time_limit_s = std::max(1e-3, options.time_limit_s - SecondsSince(start));
      const SolveResult improved = Solve(robot->model, solver);
      plan.hit_time_limit = plan.hit_time_limit || improved.hit_time_limit;
      if (improved.found && improved.schedule.makespan < schedule.makespan) schedule = improved.schedule;
    }
    const Cost cost{schedule.makespan, CalcTotalCompletion(*robot, schedule)};
    if (cost < best) {
      best = cost;
      plan.job_rover = assignment;
      plan.rover_makespan = CalcRoverEnds(*robot, schedule, num_rovers);
      plan.robot = std::move(*robot);
      plan.schedule = std::move(schedule);
    }
  }
  plan.makespan = best.makespan;
  plan.total_completion = best.total_completion;
  plan.evaluations = search.evaluations();
  plan.hit_time_limit = plan.hit_time_limit || search.hit_time_limit();
  plan.seconds = SecondsSince(start);
  return plan;
}

}  // namespace roverloop::core
