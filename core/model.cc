#include "core/model.h"

#include <algorithm>

namespace roverloop::core {

Time PointTime(const Model& model, const Schedule& schedule, PointId p) {
  if (p == kOrigin) return 0;
  const ActivityId a = ActivityOf(p);
  const Time start = schedule.start[static_cast<size_t>(a)];
  return IsStart(p) ? start : start + model.activities[static_cast<size_t>(a)].duration;
}

Time CalcHorizon(const Model& model) {
  if (model.horizon > 0) return model.horizon;
  Time horizon = 0;
  for (const Activity& a : model.activities) horizon += a.duration;
  for (const TemporalConstraint& c : model.constraints) {
    if (c.lo > 0 && c.lo < kNoBound) horizon += c.lo;
  }
  for (const UnaryResource& r : model.unary_resources) {
    Time largest = 0;
    for (const auto& row : r.setup_matrix) {
      for (Time s : row) largest = std::max(largest, s);
    }
    for (Time s : r.initial_setup) largest = std::max(largest, s);
    horizon += largest * static_cast<Time>(r.activities.size());
  }
  return std::max<Time>(horizon, 1);
}

Time CalcMakespan(const Model& model, const std::vector<Time>& start) {
  Time makespan = 0;
  for (size_t a = 0; a < model.activities.size() && a < start.size(); ++a) {
    makespan = std::max(makespan, start[a] + model.activities[a].duration);
  }
  return makespan;
}

}  // namespace roverloop::core
