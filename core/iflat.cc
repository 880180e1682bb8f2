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
  int64_t fails = 0;
  while (fails < options.max_fail && result.iterations < options.max_iterations &&
         result.schedule.makespan > result.lower_bound) {
    if (out_of_time()) {
      result.hit_time_limit = true;
      break;
    }
    ++result.iterations;
    if (options.restart_after > 0 && fails > 0 && fails % options.restart_after == 0) {
      // A restart (IflatOptions::restart_after): from no solver precedence, randomized.
      current = *empty;
      ROVERLOOP_CHECK(current.TightenHorizon(deadline(result.schedule.makespan)));
      pass = RunEsta(current, restart_esta, &prng);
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
