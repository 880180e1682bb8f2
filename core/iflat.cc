#include "core/iflat.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/chaining.h"
#include "core/check.h"

namespace roverloop::core {
namespace {

using Clock = std::chrono::steady_clock;

std::string FormatSeconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", seconds);
  return text;
}

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Which solver precedences are recharge waits, told apart by their shape: ESTA levels a
// reservoir (CollectReservoir) with `t(k) - t(base) >= lag`, lag > 0, from the origin or
// a consumption to a consumption k. Orderings of the transition resource (the arm)
// also run from an end to a start of its activities, with the setup as lag; one with a
// different lag is a wait. Capacity orderings have lag 0.
class RechargeWaits {
 public:
  explicit RechargeWaits(const Model& model)
      : model_(&model), consumes_(static_cast<size_t>(model.num_points()), 0) {
    arm_of_.assign(model.activities.size(), {-1, -1});
    for (const Reservoir& r : model.reservoirs) {
      for (const ReservoirConsumption& c : r.consumptions) consumes_[static_cast<size_t>(c.at)] = 1;
      if (r.transition_resource < 0) continue;
      const UnaryResource& u = model.unary_resources[static_cast<size_t>(r.transition_resource)];
      for (size_t i = 0; i < u.activities.size(); ++i) {
        consumes_[static_cast<size_t>(EndOf(u.activities[i]))] = 1;
        arm_of_[static_cast<size_t>(u.activities[i])] = {r.transition_resource, static_cast<int>(i)};
      }
    }
  }
  bool any() const { return !model_->reservoirs.empty(); }
  bool IsWait(const Precedence& p) const {
    if (p.lag <= 0 || !consumes_[static_cast<size_t>(p.to)]) return false;
    if (p.from != kOrigin && !consumes_[static_cast<size_t>(p.from)]) return false;
    if (p.from == kOrigin || IsStart(p.from) || !IsStart(p.to)) return true;
    const auto [rx, ix] = arm_of_[static_cast<size_t>(ActivityOf(p.from))];
    const auto [ry, iy] = arm_of_[static_cast<size_t>(ActivityOf(p.to))];
    if (rx < 0 || rx != ry) return true;
    const UnaryResource& u = model_->unary_resources[static_cast<size_t>(rx)];
    const Time setup = u.has_setups() ? u.setup_matrix[static_cast<size_t>(u.setup_class[static_cast<size_t>(ix)])]
                                                       [static_cast<size_t>(u.setup_class[static_cast<size_t>(iy)])]
                                      : 0;
    return p.lag != setup;
  }

 private:
  const Model* model_;
  std::vector<uint8_t> consumes_;
  std::vector<std::pair<int, int>> arm_of_;  // activity -> (transition resource, index), or -1
};

// The precedences one relaxation round retracts: each solver precedence on the critical
// path with probability p. A recharge wait on it is always retracted (ESTA derives it
// again from the order it then finds, so a stale wait never outlives its order), and
// the orderings it spans, posted between its base and its consumption, become
// candidates too: the wait holds the path up in their place, so the critical path
// never walks through them, yet they are what decides how much must be recharged.
std::vector<int> DrawRelaxation(const PartialOrderSchedule& pos, const RechargeWaits& waits, double p,
                                Prng& prng) {
  std::vector<int> retract;
  const std::vector<int> critical = pos.CriticalPosted(prng);
  std::vector<uint8_t> chosen(static_cast<size_t>(pos.num_posted()), 0);
  auto take = [&](int i) {
    if (!chosen[static_cast<size_t>(i)]) retract.push_back(i);
    chosen[static_cast<size_t>(i)] = 1;
  };
  for (int i : critical) {
    const Precedence& wait = pos.posted(i);
    if (!waits.any() || !waits.IsWait(wait)) {
      if (prng.Bernoulli(p)) take(i);
      continue;
    }
    take(i);
    const Time from = pos.lb(wait.from);
    const Time to = pos.lb(wait.to);
    for (int k = 0; k < pos.num_posted(); ++k) {
      const Precedence& q = pos.posted(k);
      if (chosen[static_cast<size_t>(k)] || pos.lb(q.from) < from || pos.lb(q.to) > to) continue;
      if (!waits.IsWait(q) && prng.Bernoulli(p)) take(k);
    }
  }
  return retract;
}

// The arms of a robot model (IflatOptions::arm_move_probability): each unary resource
// whose transitions a reservoir pays for, with that reservoir.
// `before` lists the pairs (i, j) of its activities (indices into the unary resource)
// that the model's own constraints order i before j (a job's loads and unloads), found
// through the activities between them (its processes): a move that breaks one is never
// posted.
struct Arm {
  const UnaryResource* unary = nullptr;
  const Reservoir* battery = nullptr;
  std::vector<std::pair<size_t, size_t>> before;
};

std::vector<Arm> FindArms(const Model& model) {
  std::vector<Arm> arms;
  // Activity a precedes b by the model's own minimum lags.
  std::vector<std::vector<ActivityId>> next(model.activities.size());
  for (const TemporalConstraint& c : model.constraints) {
    if (c.from == kOrigin || c.to == kOrigin || c.lo < 0 || c.lo <= -kNoBound) continue;
    if (ActivityOf(c.from) != ActivityOf(c.to)) next[static_cast<size_t>(ActivityOf(c.from))].push_back(ActivityOf(c.to));
  }
  std::vector<int> index_of(model.activities.size(), -1);
  std::vector<uint8_t> seen(model.activities.size(), 0);
  std::vector<ActivityId> stack, visited;
  for (const Reservoir& r : model.reservoirs) {
    if (r.transition_resource < 0) continue;
    const UnaryResource& u = model.unary_resources[static_cast<size_t>(r.transition_resource)];
    if (!u.has_setups() || u.activities.size() < 2) continue;
    Arm arm{&u, &r, {}};
    for (size_t i = 0; i < u.activities.size(); ++i) index_of[static_cast<size_t>(u.activities[i])] = static_cast<int>(i);
    for (size_t i = 0; i < u.activities.size(); ++i) {
      // Forward from activity i through non-arm activities to the first arm ones.
      stack.assign(next[static_cast<size_t>(u.activities[i])].begin(), next[static_cast<size_t>(u.activities[i])].end());
      while (!stack.empty()) {
        const ActivityId a = stack.back();
        stack.pop_back();
        if (seen[static_cast<size_t>(a)]) continue;
        seen[static_cast<size_t>(a)] = 1;
        visited.push_back(a);
        if (index_of[static_cast<size_t>(a)] >= 0) {
          arm.before.push_back({i, static_cast<size_t>(index_of[static_cast<size_t>(a)])});
        } else {
          stack.insert(stack.end(), next[static_cast<size_t>(a)].begin(), next[static_cast<size_t>(a)].end());
        }
      }
      for (ActivityId a : visited) seen[static_cast<size_t>(a)] = 0;
      visited.clear();
    }
    for (ActivityId a : u.activities) index_of[static_cast<size_t>(a)] = -1;
    arms.push_back(std::move(arm));
  }
  return arms;
}

// An arm's activities (indices into its unary resource) in the order of `schedule`.
std::vector<size_t> CalcArmOrder(const Arm& arm, const Schedule& schedule) {
  const std::vector<ActivityId>& activities = arm.unary->activities;
  std::vector<size_t> order(activities.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return std::make_pair(schedule.start[static_cast<size_t>(activities[a])], a) <
           std::make_pair(schedule.start[static_cast<size_t>(activities[b])], b);
  });
  return order;
}

// The transport energy an arm spends visiting its activities in `order`.
int64_t CalcTransportEnergy(const Arm& arm, const std::vector<size_t>& order) {
  auto cls = [&](size_t i) { return static_cast<size_t>(arm.unary->setup_class[i]); };
  int64_t energy = arm.battery->initial_transition.empty() ? 0 : arm.battery->initial_transition[cls(order[0])];
  for (size_t k = 0; k + 1 < order.size(); ++k) energy += arm.battery->transition_energy[cls(order[k])][cls(order[k + 1])];
  return energy;
}

// Appends to `chain` the precedences that order an arm as `order`: each activity, then
// the next after the setup.
void AppendArmChain(const Arm& arm, const std::vector<size_t>& order, std::vector<Precedence>& chain) {
  const UnaryResource& u = *arm.unary;
  for (size_t k = 0; k + 1 < order.size(); ++k) {
    const size_t i = order[k], j = order[k + 1];
    chain.push_back({EndOf(u.activities[i]), StartOf(u.activities[j]),
                     u.setup_matrix[static_cast<size_t>(u.setup_class[i])][static_cast<size_t>(u.setup_class[j])]});
  }
}

// One arm move (IflatOptions::arm_move_probability) from the arm orders of `schedule`
// into `pos`, which holds no solver precedence: a segment of one arm's order moves, and
// every arm's order is posted. With `energy_bound`, only moves that keep the moved
// arm's transport energy at most what it was. False when none of the draws posts.
bool PostArmMove(const std::vector<Arm>& arms, const Schedule& schedule, bool energy_bound,
                 PartialOrderSchedule& pos, Prng& prng) {
  const size_t moved = static_cast<size_t>(prng.UniformInt(0, static_cast<int64_t>(arms.size()) - 1));
  const Arm& arm = arms[moved];
  const std::vector<size_t> from_order = CalcArmOrder(arm, schedule);
  const int64_t energy = CalcTransportEnergy(arm, from_order);
  const int64_t n = static_cast<int64_t>(from_order.size());
  std::vector<Precedence> others;
  for (size_t a = 0; a < arms.size(); ++a) {
    if (a != moved) AppendArmChain(arms[a], CalcArmOrder(arms[a], schedule), others);
  }
  std::vector<size_t> position(from_order.size());
  std::vector<Precedence> chain;
  auto chain_of = [&](const std::vector<size_t>& order) -> const std::vector<Precedence>& {
    chain = others;
    AppendArmChain(arm, order, chain);
    return chain;
  };
  for (int draw = 0; draw < 50; ++draw) {
    // Or-opt: `length` activities from `from` go to position `to` of the rest.
    const int64_t length = prng.UniformInt(1, std::min<int64_t>(4, n - 1));
    const int64_t from = prng.UniformInt(0, n - length);
    int64_t to = prng.UniformInt(0, n - length - 1);
    if (to >= from) ++to;
    std::vector<size_t> order = from_order;
    const std::vector<size_t> segment(order.begin() + from, order.begin() + from + length);
    order.erase(order.begin() + from, order.begin() + from + length);
    order.insert(order.begin() + to, segment.begin(), segment.end());
    if (energy_bound && CalcTransportEnergy(arm, order) > energy) continue;
    for (size_t k = 0; k < order.size(); ++k) position[order[k]] = k;
    if (std::any_of(arm.before.begin(), arm.before.end(),
                    [&](const std::pair<size_t, size_t>& b) { return position[b.first] > position[b.second]; })) {
      continue;
    }
    // PostAll changes nothing when the orders cannot be met (e.g. within the horizon).
    if (pos.PostAll(chain_of(order))) return true;
  }
  return false;
}

}  // namespace

// Tails are longest paths of minimum lags from each point to the end of the schedule
// (every activity's end reaches it with length 0), by Bellman-Ford: a consistent
// network has no positive cycle of minimum lags. A tail read off the latest times
// (horizon - ub) would be wrong: a deadline lowers ub without any work after it.
Time CalcMakespanLowerBound(const PartialOrderSchedule& pos) {
  const Model& model = pos.model();
  Time bound = pos.CalcMakespan();
  const int n = model.num_points();
  std::vector<Time> tail(static_cast<size_t>(n), std::numeric_limits<Time>::min() / 4);
  for (ActivityId a = 0; a < static_cast<ActivityId>(model.activities.size()); ++a) tail[EndOf(a)] = 0;
  struct Lag {
    PointId from;
    PointId to;
    Time lo;
  };
  std::vector<Lag> lags;
  for (ActivityId a = 0; a < static_cast<ActivityId>(model.activities.size()); ++a) {
    lags.push_back({StartOf(a), EndOf(a), model.activities[a].duration});
  }
  for (const TemporalConstraint& c : model.constraints) {
    if (c.lo > -kNoBound && c.from != kOrigin && c.to != kOrigin) lags.push_back({c.from, c.to, c.lo});
  }
  for (int round = 0; round < n; ++round) {
    bool changed = false;
    for (const Lag& lag : lags) {
      if (tail[lag.to] + lag.lo > tail[lag.from]) {
        tail[lag.from] = tail[lag.to] + lag.lo;
        changed = true;
      }
    }
    if (!changed) break;
  }
  for (const UnaryResource& r : model.unary_resources) {
    if (r.activities.empty()) continue;
    Time head = std::numeric_limits<Time>::max();
    Time least_tail = std::numeric_limits<Time>::max();
    Time work = 0;
    for (ActivityId a : r.activities) {
      head = std::min(head, pos.lb(StartOf(a)));
      least_tail = std::min(least_tail, tail[EndOf(a)]);
      work += model.activities[a].duration;
    }
    bound = std::max(bound, head + work + least_tail);
  }
  return bound;
}

SolveResult SolveIflat(const Model& model, const IflatOptions& options) {
  const Clock::time_point start = Clock::now();
  SolveResult result;
  const double first_limit_s =
      options.first_solution_time_limit_s > 0.0 ? options.first_solution_time_limit_s : options.time_limit_s;
  auto after = [&](double seconds) {
    return start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  };
  // Past the limit while building (a large model): no schedule within it.
  auto no_time = [&] {
    result.hit_time_limit = true;
    result.message = "no schedule within the time limit of " + FormatSeconds(first_limit_s) + " s: raise the time limit";
    result.seconds = SecondsSince(start);
    return result;
  };
  StatusOr<PartialOrderSchedule> made =
      PartialOrderSchedule::Make(model, first_limit_s > 0.0 ? after(first_limit_s) : Clock::time_point::max());
  if (!made.ok()) {
    if (first_limit_s > 0.0 && SecondsSince(start) >= first_limit_s) return no_time();
    result.message = made.status().message();
    return result;
  }
  PartialOrderSchedule current = std::move(made).value();
  result.lower_bound = std::max(CalcMakespanLowerBound(current), options.target_makespan);
  Prng prng(Prng::DeriveSeed(options.seed, 1));
  auto out_of_time = [&] {
    return options.time_limit_s > 0.0 && SecondsSince(start) >= options.time_limit_s;
  };
  // The network with no solver precedence, kept only when something starts again from
  // it (a copy costs as much as the network: not on a chained first schedule alone).
  std::optional<PartialOrderSchedule> empty;
  if (options.first_solution != FirstSolution::kChaining || options.restart_after > 0) empty = current;
  auto reset = [&] {
    if (empty) {
      current = *empty;
      return;
    }
    std::vector<int> all(static_cast<size_t>(current.num_posted()));
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    current.Retract(all);
  };

  // Every pass stops at the time limit too, the first one included: on a large
  // problem one pass may take longer than the whole limit.
  EstaOptions esta = options.esta;
  if (first_limit_s > 0.0) esta.deadline = after(first_limit_s);
  if (first_limit_s > 0.0 && SecondsSince(start) >= first_limit_s) return no_time();
  // A serial schedule chained into a partial order (core/chaining.h).
  auto chain = [&] {
    ChainingOptions chaining;
    chaining.deadline = esta.deadline;
    StatusOr<Schedule> serial = MakeSerialSchedule(model, chaining);
    if (serial.ok() && ChainSchedule(*serial, current, options.horizon_margin, chaining.deadline).ok()) return true;
    reset();
    return false;
  };
  // First solution: the deterministic ESTA, then randomized restarts if it dead-ends.
  bool chained = options.first_solution == FirstSolution::kChaining && chain();
  EstaResult pass;
  if (!chained) {
    EstaOptions first = esta;
    if (options.first_solution == FirstSolution::kEstaThenChaining) {
      if (first_limit_s > 0.0) first.deadline = after(options.esta_share * first_limit_s);
      if (options.first_pass_max_steps > 0) first.max_steps = std::min(first.max_steps, options.first_pass_max_steps);
    }
    pass = RunEsta(current, first, &prng);
    const bool stopped = !pass.solved && (pass.hit_time_limit || pass.steps >= first.max_steps);
    if (options.first_solution == FirstSolution::kEstaThenChaining && stopped) {
      reset();
      chained = chain();
      // What is left of the limit goes to a whole ESTA pass when chaining fails too.
      if (!chained) pass = RunEsta(current, esta, &prng);
    }
  }
  EstaOptions restart = esta;
  restart.randomization = std::max(restart.randomization, 0.1);
  for (int64_t attempt = 0; !chained && !pass.solved && !pass.hit_time_limit && attempt < options.initial_attempts;
       ++attempt) {
    if (first_limit_s > 0.0 && SecondsSince(start) >= first_limit_s) {
      pass.hit_time_limit = true;
      break;
    }
    reset();
    pass = RunEsta(current, restart, &prng);
  }
  if (chained) pass.solved = true;
  if (!pass.solved) {
    result.hit_time_limit = pass.hit_time_limit;
    result.message = pass.hit_time_limit
                         ? "no schedule within the time limit of " + FormatSeconds(first_limit_s) +
                               " s: raise the time limit"
                         : "no schedule found: " + pass.dead_end;
    result.seconds = SecondsSince(start);
    return result;
  }
  if (options.time_limit_s > 0.0) esta.deadline = after(options.time_limit_s);
  result.found = true;
  result.schedule = current.EarliestSchedule();
  result.first_makespan = result.schedule.makespan;
  result.first_chained = chained;
  result.seconds_to_best = SecondsSince(start);

  // From here on the horizon follows the best makespan plus a margin: slacks then
  // measure room under a meaningful deadline, while the walk may still accept somewhat
  // worse schedules (a margin of 0 makes it stall on plateaus; measured on ft10, la40,
  // abz7, 0.1 did best).
  auto deadline = [&](Time makespan) {
    return makespan + static_cast<Time>(options.horizon_margin * static_cast<double>(makespan));
  };
  ROVERLOOP_CHECK(current.TightenHorizon(deadline(result.schedule.makespan)));
  PartialOrderSchedule accepted = current;
  const RechargeWaits waits(model);
  EstaOptions restart_esta = esta;
  restart_esta.randomization = std::max(restart_esta.randomization, options.restart_randomization);
  const std::vector<Arm> arms =
      options.arm_move_probability > 0.0 || options.energy_bound_arm_move_probability > 0.0 ? FindArms(model)
                                                                                             : std::vector<Arm>();
  // Whether the current schedule waits for charge on its critical path.
  auto energy_bound = [&] {
    for (int i : current.CriticalPosted(prng)) {
      if (waits.IsWait(current.posted(i))) return true;
    }
    return false;
  };
  int64_t fails = 0;
  while (fails < options.max_fail && result.iterations < options.max_iterations &&
         result.schedule.makespan > result.lower_bound) {
    if (out_of_time()) {
      result.hit_time_limit = true;
      break;
    }
    ++result.iterations;
    bool improving_only = false;  // an arm move while the battery does not bind
    if (options.restart_after > 0 && fails > 0 && fails % options.restart_after == 0) {
      // A restart (IflatOptions::restart_after): from no solver precedence, randomized.
      current = *empty;
      ROVERLOOP_CHECK(current.TightenHorizon(deadline(result.schedule.makespan)));
      pass = RunEsta(current, restart_esta, &prng);
    } else if (const bool bound = !arms.empty() && energy_bound();
               !arms.empty() && prng.Bernoulli(bound ? options.energy_bound_arm_move_probability
                                                     : options.arm_move_probability)) {
      // An arm move (IflatOptions::arm_move_probability), from the current schedule.
      const Schedule from = current.EarliestSchedule();
      improving_only = !bound;
      reset();
      ROVERLOOP_CHECK(current.TightenHorizon(deadline(result.schedule.makespan)));
      pass = PostArmMove(arms, from, bound, current, prng) ? RunEsta(current, esta, &prng) : EstaResult{};
    } else {
      // Critical-path relaxations; when they draw nothing, a wide one (IflatOptions).
      size_t retracted = 0;
      for (int round = 0; round < options.relax_rounds; ++round) {
        const std::vector<int> retract = DrawRelaxation(current, waits, options.relax_probability, prng);
        retracted += retract.size();
        current.Retract(retract);
      }
      if (retracted == 0) {
        std::vector<int> retract;
        for (int i = 0; i < current.num_posted(); ++i) {
          if (prng.Bernoulli(options.wide_relax_probability)) retract.push_back(i);
        }
        current.Retract(retract);
      }
      pass = RunEsta(current, esta, &prng);
    }
    if (pass.hit_time_limit) {
      current = accepted;
      result.hit_time_limit = true;
      break;
    }
    if (!pass.solved) {
      current = accepted;
      ++fails;
      continue;
    }
    const Time makespan = current.CalcMakespan();
    if (makespan < result.schedule.makespan) {
      ROVERLOOP_CHECK(current.TightenHorizon(deadline(makespan)));
      result.schedule = current.EarliestSchedule();
      result.iteration_of_best = result.iterations;
      result.seconds_to_best = SecondsSince(start);
      fails = 0;
    } else {
      ++fails;
      // Such an arm move is not taken when it makes the walk worse (IflatOptions).
      if (improving_only && makespan > accepted.CalcMakespan()) {
        current = accepted;
        continue;
      }
    }
    accepted = current;
  }
  result.seconds = SecondsSince(start);
  if (result.hit_time_limit) {
    result.message = "stopped at the time limit";
  } else if (result.schedule.makespan <= result.lower_bound) {
    result.message = "optimal: the makespan meets the lower bound";
  } else if (fails >= options.max_fail) {
    result.message = "stopped after max_fail iterations without improvement";
  } else {
    result.message = "stopped at the iteration limit";
  }
  return result;
}

}  // namespace roverloop::core
