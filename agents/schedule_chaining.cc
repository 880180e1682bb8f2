#include "agents/schedule_chaining.h"

#include <algorithm>
#include <tuple>

namespace roverloop::agents {
namespace {

using core::ActivityId;
using core::PointId;
using core::Time;

Time PointTime(const core::Model& model, const core::Schedule& schedule, PointId p) {
  if (p == core::kOrigin) return 0;
  const ActivityId a = core::ActivityOf(p);
  const Time start = schedule.start[static_cast<size_t>(a)];
  return core::IsStart(p) ? start : start + model.activities[static_cast<size_t>(a)].duration;
}

}  // namespace

std::vector<core::Precedence> MakeChainPrecedences(const core::Model& model,
                                                   const core::Schedule& schedule) {
  std::vector<core::Precedence> out;
  for (const core::UnaryResource& r : model.unary_resources) {
    std::vector<size_t> order(r.activities.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto key = [&](size_t i) {
      const ActivityId a = r.activities[i];
      const Time start = schedule.start[static_cast<size_t>(a)];
      return std::make_tuple(start, start + model.activities[static_cast<size_t>(a)].duration, a);
    };
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return key(x) < key(y); });
    for (size_t k = 0; k + 1 < order.size(); ++k) {
      const size_t x = order[k], y = order[k + 1];
      const Time setup =
          r.has_setups() ? r.setup_matrix[static_cast<size_t>(r.setup_class[x])]
                                         [static_cast<size_t>(r.setup_class[y])]
                         : 0;
      out.push_back({core::EndOf(r.activities[x]), core::StartOf(r.activities[y]), setup});
    }
  }
  for (const core::CumulativeResource& r : model.cumulative_resources) {
    std::vector<size_t> order;
    for (size_t u = 0; u < r.uses.size(); ++u) {
      if (r.uses[u].amount > 0) order.push_back(u);
    }
    auto from = [&](size_t u) { return PointTime(model, schedule, r.uses[u].from); };
    auto to = [&](size_t u) { return PointTime(model, schedule, r.uses[u].to); };
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) {
      return std::make_tuple(from(x), to(x), x) < std::make_tuple(from(y), to(y), y);
    });
    // Chain c's last use, or -1 while it is empty (free from time 0).
    std::vector<int> last(static_cast<size_t>(std::max<int64_t>(r.capacity, 0)), -1);
    for (size_t u : order) {
      for (int64_t taken = 0; taken < r.uses[u].amount; ++taken) {
        // The chain whose last use ended latest, but no later than this start.
        int best = -1;
        Time best_end = -1;
        for (size_t c = 0; c < last.size(); ++c) {
          const Time end = last[c] < 0 ? 0 : to(static_cast<size_t>(last[c]));
          if (end > from(u)) continue;
          if (best < 0 || end > best_end) {
            best = static_cast<int>(c);
            best_end = end;
          }
        }
        if (best < 0) break;  // over capacity here: the schedule is not feasible
        const int previous = last[static_cast<size_t>(best)];
        if (previous >= 0) {
          out.push_back({r.uses[static_cast<size_t>(previous)].to, r.uses[u].from, 0});
        }
        // A use taking several chains must not take the same one twice.
        last[static_cast<size_t>(best)] = static_cast<int>(u);
      }
    }
  }
  return out;
}

}  // namespace roverloop::agents
