#include "core/reservoir.h"

#include <algorithm>
#include <numeric>
#include <tuple>

namespace roverloop::core {

std::vector<Precedence> MakeReservoirPrecedences(const Model& model, const Schedule& schedule) {
  auto time_of = [&](PointId p) { return PointTime(model, schedule, p); };
  std::vector<Precedence> out;
  std::vector<int> visits;
  std::vector<ReservoirEvent> events;
  std::vector<int> by_time;
  for (const Reservoir& r : model.reservoirs) {
    if (r.production_per_unit <= 0) continue;  // no wait can help
    visits.clear();
    if (r.transition_resource >= 0) {
      const UnaryResource& u = model.unary_resources[static_cast<size_t>(r.transition_resource)];
      visits.resize(u.activities.size());
      std::iota(visits.begin(), visits.end(), 0);
      auto key = [&](int i) {
        const ActivityId a = u.activities[static_cast<size_t>(i)];
        return std::make_tuple(time_of(StartOf(a)), time_of(EndOf(a)), a);
      };
      std::sort(visits.begin(), visits.end(), [&](int x, int y) { return key(x) < key(y); });
    }
    MakeReservoirEvents(model, r, visits, time_of, events);
    by_time.resize(events.size());
    std::iota(by_time.begin(), by_time.end(), 0);
    std::stable_sort(by_time.begin(), by_time.end(), [&](int a, int b) {
      return events[static_cast<size_t>(a)].time < events[static_cast<size_t>(b)].time;
    });
    ReservoirWalk level(r);
    for (int i : by_time) {
      const ReservoirEvent& e = events[static_cast<size_t>(i)];
      level.Take(e);
      Precedence wait;
      // A consumption the schedule takes below the floor gets none: its wait would not
      // hold on the schedule.
      if (!level.below_floor() && level.Wait(e, &wait)) out.push_back(wait);
    }
  }
  return out;
}

}  // namespace roverloop::core
