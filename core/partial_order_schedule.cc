#include "core/partial_order_schedule.h"

#include <algorithm>

#include "core/check.h"

namespace roverloop::core {

StatusOr<PartialOrderSchedule> PartialOrderSchedule::Make(const Model& model,
                                                          std::chrono::steady_clock::time_point deadline) {
  for (const CumulativeResource& r : model.cumulative_resources) {
    for (const ResourceUse& use : r.uses) {
      if (use.amount > r.capacity) {
        return Status::Error("cumulative '" + r.name + "': a use needs " +
                             std::to_string(use.amount) + " units but the capacity is " +
                             std::to_string(r.capacity) + ": no schedule can hold it");
      }
    }
  }
  bool consistent = false;
  bool timed_out = false;
  TemporalNetwork network = MakeTemporalNetwork(model, &consistent, deadline, &timed_out);
  if (timed_out) return Status::Error("the time limit passed while the temporal network of '" + model.name + "' was built");
  if (!consistent) {
    return Status::Error("the temporal constraints of '" + model.name +
                         "' are inconsistent within the horizon " +
                         std::to_string(network.horizon()) +
                         ": no schedule satisfies them");
  }
  return PartialOrderSchedule(&model, std::move(network));
}

bool PartialOrderSchedule::Post(const Precedence& precedence, int with) {
  ROVERLOOP_CHECK(precedence.from != precedence.to);
  ROVERLOOP_CHECK(with < num_posted());
  const EdgeId edge = network_.Post(precedence.to, precedence.from, -precedence.lag);
  if (edge == kNoEdge) return false;
  Remember(precedence, edge, with);
  return true;
}

bool PartialOrderSchedule::PostAll(std::span<const Precedence> precedences) {
  std::vector<TemporalNetwork::Distance> distances;
  distances.reserve(precedences.size());
  for (const Precedence& p : precedences) {
    ROVERLOOP_CHECK(p.from != p.to);
    distances.push_back({p.to, p.from, -p.lag});
  }
  std::vector<EdgeId> edges;
  if (!network_.PostAll(distances, edges)) return false;
  for (size_t i = 0; i < precedences.size(); ++i) Remember(precedences[i], edges[i], -1);
  return true;
}

int PartialOrderSchedule::PostKept(std::span<const Precedence> precedences) {
  const PointId points = model_->num_points();
  std::vector<Precedence> valid;
  valid.reserve(precedences.size());
  for (const Precedence& p : precedences) {
    if (p.from != p.to && p.from < points && p.to < points) valid.push_back(p);
  }
  int dropped = static_cast<int>(precedences.size() - valid.size());
  if (PostAll(valid)) return dropped;
  for (const Precedence& p : valid) {
    if (!Post(p)) ++dropped;
  }
  return dropped;
}

void PartialOrderSchedule::Remember(const Precedence& precedence, EdgeId edge, int with) {
  if (static_cast<size_t>(edge) >= posted_of_edge_.size()) {
    posted_of_edge_.resize(static_cast<size_t>(edge) + 1, -1);
  }
  posted_of_edge_[edge] = static_cast<int>(posted_.size());
  posted_.push_back({precedence, edge, with >= 0 ? posted_[static_cast<size_t>(with)].group : next_group_++});
}

void PartialOrderSchedule::Retract(std::span<const int> indices) {
  if (indices.empty()) return;
  std::vector<EdgeId> edges;
  std::vector<uint8_t> gone(posted_.size(), 0);
  std::vector<int64_t> groups;
  for (int i : indices) {
    ROVERLOOP_CHECK(i >= 0 && i < num_posted() && !gone[i]);
    gone[i] = 1;
    groups.push_back(posted_[i].group);
  }
  std::sort(groups.begin(), groups.end());
  for (size_t i = 0; i < posted_.size(); ++i) {
    if (std::binary_search(groups.begin(), groups.end(), posted_[i].group)) gone[i] = 1;
  }
  for (size_t i = 0; i < posted_.size(); ++i) {
    if (!gone[i]) continue;
    edges.push_back(posted_[i].edge);
    posted_of_edge_[posted_[i].edge] = -1;
  }
  network_.Retract(edges);
  size_t kept = 0;
  for (size_t i = 0; i < posted_.size(); ++i) {
    if (gone[i]) continue;
    posted_[kept] = posted_[i];
    posted_of_edge_[posted_[kept].edge] = static_cast<int>(kept);
    ++kept;
  }
  posted_.resize(kept);
}

std::vector<Precedence> PartialOrderSchedule::AllPosted() const {
  std::vector<Precedence> out;
  out.reserve(posted_.size());
  for (const auto& p : posted_) out.push_back(p.precedence);
  return out;
}

Time PartialOrderSchedule::CalcMakespan() const {
  Time makespan = 0;
  for (ActivityId a = 0; a < static_cast<ActivityId>(model_->activities.size()); ++a) {
    makespan = std::max(makespan, network_.lb(EndOf(a)));
  }
  return makespan;
}

Schedule PartialOrderSchedule::EarliestSchedule() const {
  Schedule schedule;
  schedule.start.resize(model_->activities.size());
  for (ActivityId a = 0; a < static_cast<ActivityId>(model_->activities.size()); ++a) {
    schedule.start[a] = network_.lb(StartOf(a));
  }
  schedule.makespan = CalcMakespan();
  return schedule;
}

std::vector<int> PartialOrderSchedule::CriticalPosted(Prng& prng) const {
  std::vector<int> critical;
  const ActivityId n = static_cast<ActivityId>(model_->activities.size());
  if (n == 0) return critical;
  PointId point = kOrigin;
  Time latest = -1;
  for (ActivityId a = 0; a < n; ++a) {
    if (network_.lb(EndOf(a)) > latest) {
      latest = network_.lb(EndOf(a));
      point = EndOf(a);
    }
  }
  std::vector<uint8_t> visited(static_cast<size_t>(network_.num_points()), 0);
  std::vector<EdgeId> supports;
  while (point != kOrigin && network_.lb(point) > 0 && !visited[point]) {
    visited[point] = 1;
    supports.clear();
    for (const TemporalNetwork::Arc& arc : network_.out_arcs(point)) {
      if (!visited[arc.point] && network_.lb(arc.point) - arc.distance == network_.lb(point)) {
        supports.push_back(arc.edge);
      }
    }
    if (supports.empty()) break;  // held up only by the origin (a release time)
    const EdgeId chosen =
        supports.size() == 1
            ? supports[0]
            : supports[static_cast<size_t>(prng.UniformInt(0, static_cast<int64_t>(supports.size()) - 1))];
    if (static_cast<size_t>(chosen) < posted_of_edge_.size() && posted_of_edge_[chosen] >= 0) {
      critical.push_back(posted_of_edge_[chosen]);
    }
    point = network_.edge(chosen).to;
  }
  return critical;
}

}  // namespace roverloop::core
