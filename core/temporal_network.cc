#include "core/temporal_network.h"

#include <algorithm>

#include "core/check.h"

namespace roverloop::core {
namespace {

// Relax's source when no point closes a cycle by being reached (no point has this id).
constexpr PointId kNoSource = kOrigin - 1;

}  // namespace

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

// Relaxes the arcs of x in one direction: ub(end) <= ub(x) + distance along its out
// arcs (kUpper), or lb(start) >= lb(x) - distance along its in arcs; kRecord: onto the
// trail. Calls moved(p) for each point p whose bound it changes; false on a bound past
// the other one, or on reaching `source` (a negative cycle through the edge that
// started the propagation; kNoSource: none).
template <bool kUpper, bool kRecord, typename Moved>
bool TemporalNetwork::Relax(PointId x, PointId source, Moved moved) {
  std::vector<Time>& bound = kUpper ? ub_ : lb_;
  const std::vector<Time>& other = kUpper ? lb_ : ub_;
  for (const Arc& arc : kUpper ? out_[x] : in_[x]) {
    const Time candidate = kUpper ? bound[x] + arc.distance : bound[x] - arc.distance;
    if (kUpper ? candidate >= bound[arc.point] : candidate <= bound[arc.point]) continue;
    if (arc.point == source || (kUpper ? candidate < other[arc.point] : candidate > other[arc.point])) return false;
    if constexpr (kRecord) Record(arc.point);
    bound[arc.point] = candidate;
    ++work_;
    moved(arc.point);
  }
  return true;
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
  const std::vector<Time>& bound = kUpper ? ub_ : lb_;
  bool ok = true;
  while (size > 0 && ok) {
    const PointId x = ring_[head];
    head = head + 1 == slots ? 0 : head + 1;
    --size;
    in_queue_[x] = 0;
    if (pops_left > 0) --pops_left;
    ok = Relax<kUpper, true>(x, source, [&](PointId p) {
      if (in_queue_[p]) return;
      in_queue_[p] = 1;
      const bool ahead = size > 0 && pops_left > 0 && (kUpper ? bound[p] > bound[ring_[head]] : bound[p] < bound[ring_[head]]);
      if (ahead) {
        head = head == 0 ? slots - 1 : head - 1;
        ring_[head] = p;
      } else {
        const size_t tail = head + size;
        ring_[tail < slots ? tail : tail - slots] = p;
      }
      ++size;
    });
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
  // Each point's arc lists grow once, to what the batch adds (AddEdge checks the ids).
  const size_t n = static_cast<size_t>(num_points());
  added_.assign(2 * n, 0);
  for (const Distance& d : distances) {
    if (d.from < 0 || static_cast<size_t>(d.from) >= n || d.to < 0 || static_cast<size_t>(d.to) >= n) continue;
    ++added_[2 * static_cast<size_t>(d.from)];
    ++added_[2 * static_cast<size_t>(d.to) + 1];
  }
  for (size_t p = 0; p < n; ++p) {
    if (added_[2 * p] > 0) out_[p].reserve(out_[p].size() + added_[2 * p]);
    if (added_[2 * p + 1] > 0) in_[p].reserve(in_[p].size() + added_[2 * p + 1]);
  }
  edges.reserve(distances.size());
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
  const size_t n = static_cast<size_t>(num_points());
  std::vector<PointId>& queued = order_;
  // Upper bounds: from the source of every new edge, as the edges that leave it may
  // now lower the bound of their ends; latest ub first, nearly a topological order of
  // what they move. First-in first-out until half as many points as there are were
  // dequeued twice, then by components (Settle): small batches settle before that.
  auto queue_once = [&](PointId p) {
    if (in_queue_[p]) return;
    in_queue_[p] = 1;
    queued.push_back(p);
  };
  queued.clear();
  for (EdgeId e : edges) queue_once(edges_[e].from);
  for (PointId p : queued) in_queue_[p] = 0;
  std::sort(queued.begin(), queued.end(),
            [&](PointId a, PointId b) { return ub_[a] != ub_[b] ? ub_[a] > ub_[b] : a < b; });
  if (!Settle<true, true>(queued, n / 2)) return false;
  // Lower bounds: from the end of every new edge, earliest lb first.
  queued.clear();
  for (EdgeId e : edges) queue_once(edges_[e].to);
  for (PointId p : queued) in_queue_[p] = 0;
  std::sort(queued.begin(), queued.end(),
            [&](PointId a, PointId b) { return lb_[a] != lb_[b] ? lb_[a] < lb_[b] : a < b; });
  return Settle<false, true>(queued, n / 2);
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

// Shortest paths from the origin (ub) and to it (lb), from the trivial bounds
// [0, horizon] (Settle): first-in first-out in the order of the old bounds (earliest lb
// first, latest ub first), nearly a topological order of the supports, until a point
// is dequeued a second time; what has not settled then goes by components. (By
// components at once, retracting from a chained 10,000-job schedule took 13% longer.)
// The network was consistent with more constraints, so no bound passes the other.
void TemporalNetwork::RecomputeAll() {
  const int n = num_points();
  order_.resize(static_cast<size_t>(n));
  for (PointId p = 0; p < n; ++p) order_[p] = p;
  std::sort(order_.begin(), order_.end(),
            [&](PointId a, PointId b) { return ub_[a] != ub_[b] ? ub_[a] > ub_[b] : a < b; });
  std::fill(ub_.begin(), ub_.end(), horizon_);
  ub_[kOrigin] = 0;
  bool ok = Settle<true, false>(order_, 0);
  order_.resize(static_cast<size_t>(n));
  for (PointId p = 0; p < n; ++p) order_[p] = p;
  std::sort(order_.begin(), order_.end(),
            [&](PointId a, PointId b) { return lb_[a] != lb_[b] ? lb_[a] < lb_[b] : a < b; });
  std::fill(lb_.begin(), lb_.end(), 0);
  ok = ok && Settle<false, false>(order_, 0);
  ROVERLOOP_CHECK(ok && lb_[kOrigin] == 0 && ub_[kOrigin] == 0);
}

// First-in first-out from `queued` until a point would be dequeued again once
// `repops` were: where the bounds settle in about one round, that is the least work
// (a point dequeued again is relaxed again). Past it, the points still queued go
// by the strongly connected components of what they reach, in topological order
// (Tarjan 1972): a component is relaxed once every component that reaches it has
// settled, so a point outside a cycle is relaxed once; within a cycle, first-in
// first-out, where a point dequeued more times than the cycle has points is on a
// negative cycle. (First-in first-out alone relaxed each point of a 41-job plan's
// batch about 300 times: a point reached early through a short path is relaxed again
// for each longer one.) `queued` is used up.
template <bool kUpper, bool kRecord>
bool TemporalNetwork::Settle(std::vector<PointId>& queued, size_t repops) {
  const size_t n = static_cast<size_t>(num_points());
  auto relax = [&](PointId x, auto mark) { return Relax<kUpper, kRecord>(x, kNoSource, mark); };
  const size_t slots = n + 1;
  if (ring_.size() < slots) ring_.resize(slots);
  size_t head = 0;
  size_t size = 0;
  for (PointId p : queued) {
    if (in_queue_[p]) continue;
    in_queue_[p] = 1;
    ring_[size++] = p;
  }
  if (popped_.size() < n) popped_.resize(n, 0);
  if (++pass_ == 0) {
    std::fill(popped_.begin(), popped_.end(), 0);
    pass_ = 1;
  }
  bool ok = true;
  while (size > 0 && ok) {
    const PointId x = ring_[head];
    if (popped_[x] == pass_) {
      if (repops == 0) break;
      --repops;
    }
    popped_[x] = pass_;
    head = head + 1 == slots ? 0 : head + 1;
    --size;
    in_queue_[x] = 0;
    ok = relax(x, [&](PointId p) {
      if (in_queue_[p]) return;
      in_queue_[p] = 1;
      const size_t tail = head + size;
      ring_[tail < slots ? tail : tail - slots] = p;
      ++size;
    });
  }
  queued.clear();
  for (; size > 0; --size) {
    queued.push_back(ring_[head]);
    head = head + 1 == slots ? 0 : head + 1;
  }
  if (!ok || queued.empty()) {
    for (PointId p : queued) in_queue_[p] = 0;
    return ok;
  }
  // The components of what the queued points reach, sinks first, flat in members_:
  // component c is members_[component_begin_[c] .. component_begin_[c + 1]).
  // component_[p] is -1 while p is on Tarjan's stack, and p is visited when visit_[p] >= 0.
  visit_.assign(n, -1);
  low_.resize(n);
  settled_.resize(n);
  component_.assign(n, -1);
  members_.clear();
  component_begin_.assign(1, 0);
  std::vector<PointId>& stack = queue_;
  stack.clear();
  dfs_.clear();
  int counter = 0;
  auto open = [&](PointId p) {
    visit_[p] = low_[p] = counter++;
    stack.push_back(p);
    dfs_.push_back({p, 0});
  };
  for (PointId root : queued) {
    if (visit_[root] >= 0) continue;
    open(root);
    while (!dfs_.empty()) {
      const PointId x = dfs_.back().first;
      const std::vector<Arc>& arcs = kUpper ? out_[x] : in_[x];
      if (dfs_.back().second < arcs.size()) {
        const PointId y = arcs[dfs_.back().second++].point;
        if (visit_[y] < 0) {
          open(y);
        } else if (component_[y] < 0) {
          low_[x] = std::min(low_[x], visit_[y]);
        }
        continue;
      }
      dfs_.pop_back();
      if (!dfs_.empty()) low_[dfs_.back().first] = std::min(low_[dfs_.back().first], low_[x]);
      if (low_[x] != visit_[x]) continue;
      const int c = static_cast<int>(component_begin_.size()) - 1;
      PointId y;
      do {
        y = stack.back();
        stack.pop_back();
        component_[y] = c;
        members_.push_back(y);
      } while (y != x);
      component_begin_.push_back(members_.size());
    }
  }
  // Sources first: every arc leads to the same component or a later one.
  for (size_t c = component_begin_.size() - 1; c-- > 0 && ok;) {
    const size_t first = component_begin_[c];
    const size_t last = component_begin_[c + 1];
    if (last - first == 1) {
      const PointId x = members_[first];
      if (!in_queue_[x]) continue;
      in_queue_[x] = 0;
      ok = relax(x, [&](PointId p) { in_queue_[p] = 1; });
      continue;
    }
    const size_t cycle_slots = last - first + 1;
    head = 0;
    size = 0;
    for (size_t k = first; k < last; ++k) {
      settled_[static_cast<size_t>(members_[k])] = 0;
      if (in_queue_[members_[k]]) ring_[size++] = members_[k];
    }
    while (size > 0 && ok) {
      const PointId x = ring_[head];
      head = head + 1 == cycle_slots ? 0 : head + 1;
      --size;
      in_queue_[x] = 0;
      if (++settled_[static_cast<size_t>(x)] > static_cast<int>(cycle_slots)) {
        ok = false;
        break;
      }
      ok = relax(x, [&](PointId p) {
        if (in_queue_[p]) return;
        in_queue_[p] = 1;
        if (component_[p] != static_cast<int>(c)) return;
        const size_t tail = head + size;
        ring_[tail < cycle_slots ? tail : tail - cycle_slots] = p;
        ++size;
      });
    }
  }
  if (!ok) {
    for (PointId p : members_) in_queue_[p] = 0;
  }
  return ok;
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
