#pragma once
/// The level of a reservoir (the battery) along its consumptions in time order, and the
/// simple temporal constraints that keep it at or above its floor: the producer/consumer
/// reduction (Simonis & Cornelissens 1995) made exact under saturation. With a constant
/// production rate and saturation at the ceiling, the level after consumption k is
///   min over j <= k of (B_j + rate * (t_k - t_j) - E[j..k]),
/// where j is the origin (B = initial) or a consumption just before which the reservoir
/// was full (B = ceiling), and E[j..k] the consumptions from j to k. Taking the binding j
/// (the last time it was full), the floor holds iff
///   t_k - t_j >= ceil((E[j..k] - (B_j - floor)) / rate).
/// For a fixed order of the consumptions that constraint is necessary in every schedule
/// (the level at j is at most B_j), so posting it takes no schedule away that keeps the
/// order; ESTA levels a reservoir with it (CollectReservoir in esta.cc), and a repair keeps
/// the ones a schedule satisfies (MakeReservoirPrecedences).

#include <cstdint>
#include <span>
#include <vector>

#include "core/model.h"
#include "core/partial_order_schedule.h"

namespace roverloop::core {

/// One consumption of a reservoir: `amount` units at point `point`, at time `time`.
struct ReservoirEvent {
  Time time = 0;
  int64_t amount = 0;
  PointId point = kOrigin;
};

/// The consumptions of `r` (a reservoir of `model`) into `events`, replacing what it
/// held: the fixed consumptions in model order, then, when `r` pays the transitions of
/// a unary resource, the first transition (at the origin, time 0) and one at the end of
/// each visit but the last. `visits` is that resource's activities (indices into its
/// `activities`) in the order they are executed; `time_of(p)` gives point p's time.
template <typename TimeOf>
void MakeReservoirEvents(const Model& model, const Reservoir& r, std::span<const int> visits, TimeOf time_of,
                         std::vector<ReservoirEvent>& events) {
  events.clear();
  for (const ReservoirConsumption& c : r.consumptions) events.push_back({time_of(c.at), c.amount, c.at});
  if (r.transition_resource < 0) return;
  const UnaryResource& u = model.unary_resources[static_cast<size_t>(r.transition_resource)];
  auto cls = [&](int i) { return static_cast<size_t>(u.setup_class[static_cast<size_t>(i)]); };
  if (!visits.empty() && !r.initial_transition.empty()) {
    events.push_back({0, r.initial_transition[cls(visits[0])], kOrigin});
  }
  for (size_t k = 0; k + 1 < visits.size(); ++k) {
    const PointId departure = EndOf(u.activities[static_cast<size_t>(visits[k])]);
    events.push_back({time_of(departure), r.transition_energy[cls(visits[k])][cls(visits[k + 1])], departure});
  }
}

/// The level of one reservoir, walked along its consumptions in time order (ties in
/// any fixed order).
class ReservoirWalk {
 public:
  explicit ReservoirWalk(const Reservoir& r)
      : r_(&r), level_(r.initial), base_level_(r.initial) {}

  /// Takes consumption `e` (at or after the last one taken): production up to its time,
  /// then the consumption. Returns the level after it.
  int64_t Take(const ReservoirEvent& e) {
    const Time dt = e.time - now_;
    if (r_->production_per_unit > 0 && dt > 0 && level_ + r_->production_per_unit * dt >= r_->ceiling) {
      level_ = r_->ceiling;
      base_point_ = e.point;
      base_level_ = r_->ceiling;
      since_base_ = 0;
    } else if (r_->production_per_unit > 0 && dt > 0) {
      level_ += r_->production_per_unit * dt;
    }
    now_ = e.time;
    since_base_ += e.amount;
    level_ -= e.amount;
    return level_;
  }

  int64_t level() const { return level_; }
  bool below_floor() const { return level_ < r_->floor; }

  /// After Take(e): the constraint `t(e.point) - t(base) >= lag` above, from the last
  /// time the reservoir was full (or the origin) to e, into `*wait`. False when it
  /// bounds nothing (the consumptions since then fit in what was there, lag <= 0) or
  /// when no wait can help (no production, or e is the base itself).
  bool Wait(const ReservoirEvent& e, Precedence* wait) const {
    const int64_t deficit = since_base_ - (base_level_ - r_->floor);
    if (r_->production_per_unit <= 0 || deficit <= 0 || e.point == base_point_ || e.point == kOrigin) return false;
    *wait = {base_point_, e.point, (deficit + r_->production_per_unit - 1) / r_->production_per_unit};
    return true;
  }

 private:
  const Reservoir* r_;
  int64_t level_;
  Time now_ = 0;
  PointId base_point_ = kOrigin;
  int64_t base_level_;
  int64_t since_base_ = 0;
};

/// The recharge waits of `schedule` (one start per activity of `model`): for every
/// reservoir, its consumptions in the schedule's order (the transition resource's
/// visits by start, then end, then id; consumptions by time, ties in MakeReservoirEvents
/// order), and for each consumption k that the schedule keeps at or above the floor but
/// only thanks to recharging, ReservoirWalk::Wait's `t(k) - t(j) >= lag`. Each holds on
/// `schedule`, and every schedule that keeps its consumption order (with the same
/// consumptions between j and k) must satisfy it; a local repair keeps them with the
/// resource chains, so that ESTA need not level the battery again step by step.
std::vector<Precedence> MakeReservoirPrecedences(const Model& model, const Schedule& schedule);

}  // namespace roverloop::core
