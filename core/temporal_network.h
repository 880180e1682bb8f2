#pragma once
/// The Simple Temporal Network (Dechter, Meiri & Pearl 1991) with incremental bound
/// propagation (Cesta & Oddi 1996): time points, distance constraints
/// `t(to) - t(from) <= distance`, and for every point its earliest time lb (the
/// distance from the point to the origin, negated) and its latest time ub (the
/// distance from the origin), kept up to date as constraints are posted.

#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

#include "core/model.h"

namespace roverloop::core {

/// Identifies a posted distance constraint, for Retract().
using EdgeId = int32_t;
inline constexpr EdgeId kNoEdge = -1;

class TemporalNetwork {
 public:
  /// A network with only the origin (point 0, fixed at time 0); every point added
  /// later lies in [0, horizon].
  explicit TemporalNetwork(Time horizon);

  /// Adds a point with bounds [0, horizon] and returns its id (1, 2, ...).
  PointId AddPoint();

  /// Posts `t(to) - t(from) <= distance` and propagates. Cost is proportional to the
  /// bounds that change. Returns kNoEdge when the constraint makes the network
  /// inconsistent (a negative cycle); the network is then exactly as before the call.
  EdgeId Post(PointId from, PointId to, Time distance);

  /// A distance constraint `t(to) - t(from) <= distance`, for PostAll.
  struct Distance {
    PointId from = kOrigin;
    PointId to = kOrigin;
    Time distance = 0;
  };
  /// Posts all of `distances` and propagates once (each bound settles once instead of
  /// once per constraint). All or nothing: returns false, leaving the network as it
  /// was, when they make it inconsistent together. On success `edges` receives their
  /// ids, the ones that posting them one by one, in order, would give; the bounds are
  /// the same too, only propagation_work() differs.
  bool PostAll(std::span<const Distance> distances, std::vector<EdgeId>& edges);

  /// Posts `lo <= t(to) - t(from) <= hi` as two distances (either may be kNoBound).
  /// All or nothing: on inconsistency returns false and leaves the network as it was.
  /// `edges`, when given, receives the ids posted (kNoEdge for a missing side).
  bool PostInterval(PointId from, PointId to, Time lo, Time hi, EdgeId edges[2] = nullptr);

  /// Removes posted constraints, then recomputes every bound from scratch. Retracting
  /// never makes the network inconsistent.
  void Retract(std::span<const EdgeId> edges);

  /// Lowers the horizon to `horizon` (every point at or before it) and propagates.
  /// Returns false, leaving the network as it was, when some point cannot meet it.
  /// A horizon above the current one is ignored.
  bool TightenHorizon(Time horizon);

  /// Turns the change log on (cleared, and every point counts as changed) or off.
  /// While on, the points whose bounds a Post or TightenHorizon changes are logged,
  /// and a Retract counts as a change of every point.
  void LogChanges(bool on);
  /// Moves the points logged since the last call into `points` (replacing what it
  /// held); returns true instead when every point may have changed.
  bool TakeChanges(std::vector<PointId>& points);

  /// Earliest time of `p`: the earliest-start schedule is all the lbs.
  Time lb(PointId p) const { return lb_[p]; }
  /// Latest time of `p`.
  Time ub(PointId p) const { return ub_[p]; }
  Time horizon() const { return horizon_; }
  int num_points() const { return static_cast<int>(lb_.size()); }
  /// Number of live (posted, not retracted) distance constraints.
  int num_edges() const { return num_live_edges_; }
  /// Bound updates made by propagation since construction (a work measure).
  int64_t propagation_work() const { return work_; }

  /// The posted distance of a live edge.
  struct Edge {
    PointId from = kOrigin;
    PointId to = kOrigin;
    Time distance = 0;
    bool live = false;
  };
  const Edge& edge(EdgeId e) const { return edges_[e]; }
  /// A live edge as its end point's list holds it: the point at the other end, the
  /// edge, its distance (inline, so that propagation reads the list in sequence).
  struct Arc {
    PointId point = kOrigin;
    EdgeId edge = kNoEdge;
    Time distance = 0;
  };
  /// Live edges leaving `p` (Arc::point is their end); an edge p -> q with lb(p) ==
  /// lb(q) - distance is what holds p's earliest time up (its support, for critical
  /// paths).
  const std::vector<Arc>& out_arcs(PointId p) const { return out_[p]; }

 private:
  struct Change {
    PointId point;
    Time lb;
    Time ub;
  };
  /// Propagates new edge `e`: its ub side (kUpper), or its lb side; false on a
  /// negative cycle.
  template <bool kUpper>
  bool Propagate(EdgeId e);
  /// Drains the points in queue_ (queued: in_queue_ set) along out arcs lowering ubs
  /// (kUpper), or along in arcs raising lbs; fails on a bound past the other one or
  /// on reaching `source` (a negative cycle through the new edge).
  template <bool kUpper>
  bool DrainQueue(PointId source);
  /// One point's relaxation, for DrainQueue and Settle (see there).
  template <bool kUpper, bool kRecord, typename Moved>
  bool Relax(PointId x, PointId source, Moved moved);
  /// Relaxes the ubs forward, then the lbs backward, from the ends of the new `edges`
  /// (Settle); false on a ub below its lb or a negative cycle that misses the origin.
  bool PropagateBatch(std::span<const EdgeId> edges);
  EdgeId AddEdge(PointId from, PointId to, Time distance);
  void RemoveEdge(EdgeId e);
  void Record(PointId p);
  void Rollback();
  void Unlink(std::vector<Arc>& list, EdgeId e);
  void RecomputeAll();
  /// Label correction of the ubs along out arcs (kUpper) or the lbs along in arcs from
  /// the points `queued` (used up), first-in first-out while at most `repops` points
  /// are dequeued a second time, then by components; kRecord: onto the trail. False on
  /// a bound past the other one or a negative cycle, with nothing left queued.
  template <bool kUpper, bool kRecord>
  bool Settle(std::vector<PointId>& queued, size_t repops);

  Time horizon_;
  std::vector<Time> lb_;
  std::vector<Time> ub_;
  std::vector<Edge> edges_;
  std::vector<EdgeId> free_edges_;
  std::vector<std::vector<Arc>> out_;  // edges leaving each point (Arc::point: the end)
  std::vector<std::vector<Arc>> in_;   // edges entering each point (Arc::point: the start)
  int num_live_edges_ = 0;
  int64_t work_ = 0;

  // Scratch for one propagation: the queue, membership, and the undo trail.
  std::vector<PointId> queue_;
  std::vector<uint8_t> in_queue_;
  std::vector<Change> trail_;
  std::vector<PointId> order_;
  std::vector<PointId> ring_;
  std::vector<uint32_t> recorded_stamp_;
  // Settle: times a point of a cycle was dequeued; Tarjan's visit order, low links,
  // components and depth-first stack (point, next arc).
  std::vector<int> settled_;
  std::vector<int> visit_;
  std::vector<int> low_;
  std::vector<int> component_;
  std::vector<PointId> members_;
  std::vector<size_t> component_begin_;
  std::vector<std::pair<PointId, size_t>> dfs_;
  std::vector<size_t> added_;  // PostAll: the arcs it adds, out and in, by point
  std::vector<uint32_t> popped_;  // Settle: the pass_ that last dequeued each point
  uint32_t pass_ = 0;
  uint32_t stamp_ = 1;

  // The change log (LogChanges).
  void LogTrail();
  bool logging_ = false;
  bool changed_all_ = false;
  std::vector<PointId> changed_;
};

/// Builds the network of `model`: the origin, the two points of every activity in
/// order (see StartOf/EndOf), each duration, and every temporal constraint. Returns
/// false in `*consistent` when the model's own constraints are inconsistent. Past
/// `deadline` (checked every 4096 activities and constraints) it stops early, with
/// `*consistent` false and `*timed_out` (when given) true.
TemporalNetwork MakeTemporalNetwork(const Model& model, bool* consistent,
                                    std::chrono::steady_clock::time_point deadline =
                                        std::chrono::steady_clock::time_point::max(),
                                    bool* timed_out = nullptr);

}  // namespace roverloop::core
