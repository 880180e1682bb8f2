#include "core/temporal_network.h"

#include <algorithm>

#include "core/check.h"

namespace roverloop::core {

TemporalNetwork::TemporalNetwork(Time horizon) : horizon_(horizon) {
  ROVERLOOP_CHECK(horizon >= 0);
  lb_.push_back(0);
  ub_.push_back(0);
  out_.emplace_back();
  in_.emplace_back();
  in_queue_.push_back(0);
  recorded_stamp_.push_back(0);
}

PointId TemporalNetwork::AddPoint() {
  lb_.push_back(0);
  ub_.push_back(horizon_);
  out_.emplace_back();
  in_.emplace_back();
  in_queue_.push_back(0);
  recorded_stamp_.push_back(0);
  return static_cast<PointId>(lb_.size() - 1);
}

void TemporalNetwork::Record(PointId p) {
  if (recorded_stamp_[p] == stamp_) return;
  recorded_stamp_[p] = stamp_;
  trail_.push_back({p, lb_[p], ub_[p]});
}

void TemporalNetwork::LogChanges(bool on) {
  logging_ = on;
  changed_all_ = on;
  changed_.clear();
}

bool TemporalNetwork::TakeChanges(std::vector<PointId>& points) {
  points.clear();
  if (changed_all_) {
    changed_all_ = false;
    changed_.clear();
    return true;
  }
  points.swap(changed_);
  return false;
}

// The trail holds each point whose bounds the last propagation changed, once.
void TemporalNetwork::LogTrail() {
  if (!logging_ || changed_all_) return;
  for (const Change& c : trail_) changed_.push_back(c.point);
}

void TemporalNetwork::Rollback() {
  for (auto it = trail_.rbegin(); it != trail_.rend(); ++it) {
    lb_[it->point] = it->lb;
    ub_[it->point] = it->ub;
  }
  trail_.clear();
}

// Upper bounds flow forward along edges, ub(to) <= ub(from) + distance (kUpper), and
// lower bounds backward, lb(from) >= lb(to) - distance. A new edge whose propagation
// comes back to the point it starts from closes a negative cycle through it, and a
// point with ub < lb is a negative cycle through the origin (Cesta & Oddi 1996).
template <bool kUpper>
bool TemporalNetwork::Propagate(EdgeId e) {
  const Edge& edge = edges_[e];
  const PointId source = kUpper ? edge.from : edge.to;
  const PointId target = kUpper ? edge.to : edge.from;
  std::vector<Time>& bound = kUpper ? ub_ : lb_;
  const Time candidate = kUpper ? bound[source] + edge.distance : bound[source] - edge.distance;
  if (kUpper ? candidate >= bound[target] : candidate <= bound[target]) return true;
  queue_.clear();
  Record(target);
  bound[target] = candidate;
  ++work_;
  if (ub_[target] < lb_[target]) return false;
  queue_.push_back(target);
  in_queue_[target] = 1;
  return DrainQueue<kUpper>(source);
}

// The queue is a deque over ring_ served small label first (Bertsekas 1993): a point
// whose new bound comes before the front's in the order bounds settle (a later ub, an
// earlier lb) goes ahead of it, so that few points are relaxed twice (on the robot
// benchmark's passes, 20 bound updates a post where first-in first-out made 54, for
// 17 points changed). After 4 (points + 1) pops in all it serves first-in first-out,
// whose work is bounded on any graph.
template <bool kUpper>
bool TemporalNetwork::DrainQueue(PointId source) {
  const size_t slots = static_cast<size_t>(num_points()) + 1;
  if (ring_.size() < slots) ring_.resize(slots);
  size_t head = 0;
  size_t size = queue_.size();
  std::copy(queue_.begin(), queue_.end(), ring_.begin());
  queue_.clear();
  size_t pops_left = 4 * slots;
  std::vector<Time>& bound = kUpper ? ub_ : lb_;
  const std::vector<Time>& other = kUpper ? lb_ : ub_;
  bool ok = true;
  while (size > 0 && ok) {
    const PointId x = ring_[head];
    head = head + 1 == slots ? 0 : head + 1;
    --size;
    in_queue_[x] = 0;
    if (pops_left > 0) --pops_left;
    for (const Arc& arc : kUpper ? out_[x] : in_[x]) {
      // Along the arc: ub(end) <= ub(x) + distance, or lb(start) >= lb(x) - distance.
      const Time candidate = kUpper ? bound[x] + arc.distance : bound[x] - arc.distance;
      if (kUpper ? candidate >= bound[arc.point] : candidate <= bound[arc.point]) continue;
      if (arc.point == source || (kUpper ? candidate < other[arc.point] : candidate > other[arc.point])) {
        ok = false;
        break;
      }
      Record(arc.point);
      bound[arc.point] = candidate;
      ++work_;
      if (in_queue_[arc.point]) continue;
      in_queue_[arc.point] = 1;
      const bool ahead = size > 0 && pops_left > 0 &&
                         (kUpper ? candidate > bound[ring_[head]] : candidate < bound[ring_[head]]);
      if (ahead) {
        head = head == 0 ? slots - 1 : head - 1;
        ring_[head] = arc.point;
      } else {
        const size_t tail = head + size;
        ring_[tail < slots ? tail : tail - slots] = arc.point;
      }
      ++size;
    }
  }
  for (; size > 0; --size) {
    in_queue_[ring_[head]] = 0;
    head = head + 1 == slots ? 0 : head + 1;
  }
  return ok;
}

bool TemporalNetwork::TightenHorizon(Time horizon) {
  if (horizon >= horizon_) return true;
  const int n = num_points();
  for (PointId p = 1; p < n; ++p) {
    if (lb_[p] > horizon) return false;
  }
  ++stamp_;
  trail_.clear();
  queue_.clear();
  for (PointId p = 1; p < n; ++p) {
    if (ub_[p] <= horizon) continue;
    Record(p);
    ub_[p] = horizon;
    in_queue_[p] = 1;
    queue_.push_back(p);
  }
  // The horizon is an edge origin -> p of that length for every p: it only lowers ubs,
  // and a negative cycle through it shows as some ub below its lb.
  const bool ok = DrainQueue<true>(kOrigin);
  if (!ok) {
    Rollback();
    return false;
  }
  LogTrail();
  trail_.clear();
  horizon_ = horizon;
  return true;
}

void TemporalNetwork::Unlink(std::vector<Arc>& list, EdgeId e) {
  auto it = std::find_if(list.begin(), list.end(), [e](const Arc& a) { return a.edge == e; });
  ROVERLOOP_CHECK(it != list.end());
  *it = list.back();
  list.pop_back();
}

EdgeId TemporalNetwork::AddEdge(PointId from, PointId to, Time distance) {
  ROVERLOOP_CHECK(from >= 0 && from < num_points() && to >= 0 && to < num_points());
  ROVERLOOP_CHECK(from != to);  // PostInterval handles a point against itself
  EdgeId e;
  if (!free_edges_.empty()) {
    e = free_edges_.back();
    free_edges_.pop_back();
  } else {
    e = static_cast<EdgeId>(edges_.size());
    edges_.emplace_back();
  }
  edges_[e] = {from, to, distance, true};
  out_[from].push_back({to, e, distance});
  in_[to].push_back({from, e, distance});
  ++num_live_edges_;
  return e;
}

void TemporalNetwork::RemoveEdge(EdgeId e) {
  Unlink(out_[edges_[e].from], e);
  Unlink(in_[edges_[e].to], e);
  edges_[e].live = false;
  free_edges_.push_back(e);
  --num_live_edges_;
}

EdgeId TemporalNetwork::Post(PointId from, PointId to, Time distance) {
  const EdgeId e = AddEdge(from, to, distance);
  ++stamp_;
  trail_.clear();
  if (Propagate<true>(e) && Propagate<false>(e)) {
    LogTrail();
    trail_.clear();
    return e;
  }
  Rollback();
  RemoveEdge(e);
  return kNoEdge;
}

bool TemporalNetwork::PostAll(std::span<const Distance> distances, std::vector<EdgeId>& edges) {
  edges.clear();
  if (distances.empty()) return true;
  for (const Distance& d : distances) edges.push_back(AddEdge(d.from, d.to, d.distance));
  ++stamp_;
  trail_.clear();
  if (PropagateBatch(edges)) {
    LogTrail();
    trail_.clear();
    return true;
  }
  Rollback();
  // Freed in reverse, so that the free list is as before and the ids of later posts
  // are the ones they would have been.
  for (auto it = edges.rbegin(); it != edges.rend(); ++it) RemoveEdge(*it);
  edges.clear();
  return false;
}

bool TemporalNetwork::PropagateBatch(std::span<const EdgeId> edges) {
  const int n = num_points();
  settled_.assign(static_cast<size_t>(n), 0);
  std::vector<PointId>& initial = order_;
  initial.clear();
  // Upper bounds: from the source of every new edge, as the edges that leave it may
  // now lower the bound of their ends.
  for (EdgeId e : edges) {
    const PointId from = edges_[e].from;
    if (!in_queue_[from]) {
      in_queue_[from] = 1;
      initial.push_back(from);
    }
  }
  for (PointId p : initial) in_queue_[p] = 0;
  // As RecomputeAll: latest ub first, nearly a topological order of what they move.
  std::sort(initial.begin(), initial.end(),
            [&](PointId a, PointId b) { return ub_[a] != ub_[b] ? ub_[a] > ub_[b] : a < b; });
  bool ok = Drain(initial, [&](PointId x) {
    if (++settled_[x] > n) return false;
    for (const Arc& next : out_[x]) {
      const Time candidate = ub_[x] + next.distance;
      if (candidate >= ub_[next.point]) continue;
      if (candidate < lb_[next.point]) return false;
      Record(next.point);
      ub_[next.point] = candidate;
      ++work_;
      Enqueue(next.point);
    }
    return true;
  });
  if (!ok) return false;
  std::fill(settled_.begin(), settled_.end(), 0);
  initial.clear();
  for (EdgeId e : edges) {
    const PointId to = edges_[e].to;
    if (!in_queue_[to]) {
      in_queue_[to] = 1;
      initial.push_back(to);
    }
  }
  for (PointId p : initial) in_queue_[p] = 0;
  std::sort(initial.begin(), initial.end(),
            [&](PointId a, PointId b) { return lb_[a] != lb_[b] ? lb_[a] < lb_[b] : a < b; });
  ok = Drain(initial, [&](PointId x) {
    if (++settled_[x] > n) return false;
    for (const Arc& prev : in_[x]) {
      const Time candidate = lb_[x] - prev.distance;
      if (candidate <= lb_[prev.point]) continue;
      if (candidate > ub_[prev.point]) return false;
      Record(prev.point);
      lb_[prev.point] = candidate;
      ++work_;
      Enqueue(prev.point);
    }
    return true;
  });
  return ok;
}

bool TemporalNetwork::PostInterval(PointId from, PointId to, Time lo, Time hi,
                                   EdgeId edges[2]) {
  EdgeId posted[2] = {kNoEdge, kNoEdge};
  if (lo > hi) return false;
  if (from == to) {
    if (lo > 0 || hi < 0) return false;
  } else {
    if (hi < kNoBound) {
      posted[0] = Post(from, to, hi);
      if (posted[0] == kNoEdge) return false;
    }
    if (lo > -kNoBound) {
      posted[1] = Post(to, from, -lo);
      if (posted[1] == kNoEdge) {
        if (posted[0] != kNoEdge) Retract(std::span<const EdgeId>(posted, 1));
        return false;
      }
    }
  }
  if (edges != nullptr) {
    edges[0] = posted[0];
    edges[1] = posted[1];
  }
  return true;
}

void TemporalNetwork::Retract(std::span<const EdgeId> edges) {
  if (edges.empty()) return;
  for (EdgeId e : edges) {
    if (e == kNoEdge) continue;
    ROVERLOOP_CHECK(e >= 0 && e < static_cast<EdgeId>(edges_.size()) && edges_[e].live);
    RemoveEdge(e);
  }
  RecomputeAll();
  changed_all_ = logging_;
  changed_.clear();
}

// Label-correcting shortest paths from the origin (ub) and to it (lb), from the
// trivial bounds [0, horizon]. The network was consistent with more constraints, so
// this terminates. Points are queued in the order of their old bounds (earliest lb
// first, latest ub first), nearly a topological order of the supports, so that most
// points settle in one pass instead of many.
void TemporalNetwork::RecomputeAll() {
  const int n = num_points();
  order_.resize(static_cast<size_t>(n));
  for (PointId p = 0; p < n; ++p) order_[p] = p;
  std::sort(order_.begin(), order_.end(),
            [&](PointId a, PointId b) { return ub_[a] != ub_[b] ? ub_[a] > ub_[b] : a < b; });
  std::fill(ub_.begin(), ub_.end(), horizon_);
  ub_[kOrigin] = 0;
  Drain(order_, [&](PointId x) {
    for (const Arc& next : out_[x]) {
      if (ub_[x] + next.distance < ub_[next.point]) {
        ub_[next.point] = ub_[x] + next.distance;
        ++work_;
        Enqueue(next.point);
      }
    }
    return true;
  });
  for (PointId p = 0; p < n; ++p) order_[p] = p;
  std::sort(order_.begin(), order_.end(),
            [&](PointId a, PointId b) { return lb_[a] != lb_[b] ? lb_[a] < lb_[b] : a < b; });
  std::fill(lb_.begin(), lb_.end(), 0);
  Drain(order_, [&](PointId x) {
    for (const Arc& prev : in_[x]) {
      if (lb_[x] - prev.distance > lb_[prev.point]) {
        lb_[prev.point] = lb_[x] - prev.distance;
        ++work_;
        Enqueue(prev.point);
      }
    }
    return true;
  });
  ROVERLOOP_CHECK(lb_[kOrigin] == 0 && ub_[kOrigin] == 0);
}

template <typename Relax>
bool TemporalNetwork::Drain(const std::vector<PointId>& initial, Relax relax) {
  ring_.assign(initial.begin(), initial.end());
  ring_.resize(std::max<size_t>(static_cast<size_t>(num_points()) + 1, 16));
  ring_head_ = 0;
  ring_size_ = initial.size();
  for (PointId p : initial) in_queue_[p] = 1;
  while (ring_size_ > 0) {
    const PointId x = ring_[ring_head_];
    ring_head_ = (ring_head_ + 1) % ring_.size();
    --ring_size_;
    in_queue_[x] = 0;
    if (!relax(x)) {
      for (; ring_size_ > 0; --ring_size_) {
        in_queue_[ring_[ring_head_]] = 0;
        ring_head_ = (ring_head_ + 1) % ring_.size();
      }
      return false;
    }
  }
  return true;
}

void TemporalNetwork::Enqueue(PointId p) {
  if (in_queue_[p]) return;
  in_queue_[p] = 1;
  // Each point is queued at most once at a time, so num_points() + 1 slots suffice.
  ring_[(ring_head_ + ring_size_) % ring_.size()] = p;
  ++ring_size_;
}

TemporalNetwork MakeTemporalNetwork(const Model& model, bool* consistent,
                                    std::chrono::steady_clock::time_point deadline, bool* timed_out) {
  TemporalNetwork network(CalcHorizon(model));
  bool ok = true;
  bool late = false;
  size_t count = 0;
  auto in_time = [&] {
    if ((++count & 4095) == 0 && deadline != std::chrono::steady_clock::time_point::max() &&
        std::chrono::steady_clock::now() >= deadline) {
      late = true;
    }
    return !late;
  };
  for (size_t a = 0; a < model.activities.size() && !late; ++a) {
    const PointId s = network.AddPoint();
    const PointId e = network.AddPoint();
    ROVERLOOP_CHECK(s == StartOf(static_cast<ActivityId>(a)) && e == EndOf(static_cast<ActivityId>(a)));
    const Time d = model.activities[a].duration;
    ok = ok && in_time() && network.PostInterval(s, e, d, d);
  }
  for (const TemporalConstraint& c : model.constraints) {
    if (!ok || !in_time()) break;
    ok = network.PostInterval(c.from, c.to, c.lo, c.hi);
  }
  for (const UnaryResource& r : model.unary_resources) {
    if (!ok || late || r.initial_setup.empty() || !r.has_setups()) continue;
    for (size_t i = 0; i < r.activities.size() && ok && in_time(); ++i) {
      ok = network.PostInterval(kOrigin, StartOf(r.activities[i]),
                                r.initial_setup[static_cast<size_t>(r.setup_class[i])], kNoBound);
    }
  }
  if (consistent != nullptr) *consistent = ok && !late;
  if (timed_out != nullptr) *timed_out = late;
  return network;
}

}  // namespace roverloop::core
