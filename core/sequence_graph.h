#pragma once
/// The graph of a sequencing model (IsSequencingModel) under one sequence per unary
/// resource, with its longest paths kept incrementally as sequences change: the
/// evaluation under RunTabuSearch's moves (core/tabu_search.h).
///
/// Nodes are the activities; arcs are the model's minimum lags (lags from the origin
/// become releases) plus, between consecutive activities x then y of a sequence,
/// `start(y) >= start(x) + duration(x) + setup(x, y)` (and `start(y) >=
/// initial_setup[class]`). After a move of one activity inside one sequence, the
/// topological order is repaired around the one reversed arc (Pearce & Kelly 2006) and
/// only the heads and tails that can change are recomputed.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/model.h"

namespace roverloop::core {

/// Heads, tails and a topological order of one solution. head[a] is the earliest start
/// of a; tail[a] the longest path from start(a) to the end of the schedule, a's own
/// duration included, so that head[a] + tail[a] == makespan on a critical activity.
struct SequenceEvaluation {
  std::vector<Time> head;
  std::vector<Time> tail;
  std::vector<ActivityId> order;
  std::vector<int> rank;  // rank[a]: the position of a in `order`
  Time makespan = 0;
};

/// The length of the activity arc of a minimum lag between two activity points:
/// t(to) >= t(from) + lo  <=>  start(b) >= start(a) + offset(from) + lo - offset(to),
/// where a point's offset is 0 for a start and the duration for an end.
Time CalcArcLength(const Model& model, const TemporalConstraint& c);

/// The sequence graph of one model (see the file comment). The model must outlive it.
class SequenceGraph {
 public:
  /// An arc of the activity graph: start(head) >= start(tail) + length, seen from one end.
  struct Arc {
    ActivityId other = 0;
    Time length = 0;
  };

  /// Builds the fixed part of the graph (lags, releases, setups) of `model`, which
  /// satisfies IsSequencingModel. The sequences are empty until LoadSequences.
  explicit SequenceGraph(const Model& model);

  int num_activities() const { return n_; }
  Time duration(ActivityId a) const { return duration_[a]; }
  Time release(ActivityId a) const { return release_[a]; }
  /// The unary resource of `a` (-1: none) and a's index in its activity list.
  int resource_of(ActivityId a) const { return resource_of_[a]; }
  int local_of(ActivityId a) const { return local_of_[a]; }
  /// The lag arcs out of and into `a`.
  std::span<const Arc> out_arcs(ActivityId a) const {
    return {out_arcs_.data() + out_begin_[a], static_cast<size_t>(out_begin_[a + 1] - out_begin_[a])};
  }
  std::span<const Arc> in_arcs(ActivityId a) const {
    return {in_arcs_.data() + in_begin_[a], static_cast<size_t>(in_begin_[a + 1] - in_begin_[a])};
  }
  /// The setup from x to y, both on x's resource.
  Time Setup(ActivityId x, ActivityId y) const {
    const int r = resource_of_[x];
    if (setup_[r].empty()) return 0;
    return setup_[r][static_cast<size_t>(class_of_[x] * num_classes_[r] + class_of_[y])];
  }

  /// The current sequence of every unary resource, and a's position in its own.
  const std::vector<std::vector<ActivityId>>& sequences() const { return seq_; }
  int position(ActivityId a) const { return pos_[a]; }
  /// a's neighbours in its sequence (-1: none).
  ActivityId MachinePrev(ActivityId a) const {
    const int r = resource_of_[a];
    return r < 0 || pos_[a] == 0 ? -1 : seq_[r][static_cast<size_t>(pos_[a] - 1)];
  }
  ActivityId MachineNext(ActivityId a) const {
    const int r = resource_of_[a];
    if (r < 0) return -1;
    const size_t next = static_cast<size_t>(pos_[a] + 1);
    return next < seq_[r].size() ? seq_[r][next] : -1;
  }

  /// Reads the sequences from a schedule: each resource's activities in the
  /// validator's order of consecutive activities (start, then end, then id).
  void LoadSequences(const std::vector<Time>& start);
  /// Makes `sequences` (one permutation of each resource's activities) current.
  void SetSequences(const std::vector<std::vector<ActivityId>>& sequences);
  /// Moves the activity at position `from` of resource r's sequence to position `to`
  /// (the activities between shift by one); MoveInSequence(r, to, from) undoes it.
  void MoveInSequence(int r, int from, int to);

  /// Longest paths of the current sequences into `out`; false on a cycle.
  bool Evaluate(SequenceEvaluation* out);
  /// As Evaluate into `trial`, after MoveInSequence(r, from, to) was applied to the
  /// sequences whose evaluation is `current`, recomputing only what the move can
  /// change; false when the move closed a cycle.
  bool EvaluateMove(int r, int from, int to, const SequenceEvaluation& current,
                    SequenceEvaluation* trial);
  /// The earliest start of `a` from its release and lags alone, under `eval`'s heads.
  Time FixedHead(ActivityId a, const SequenceEvaluation& eval) const;
  /// The tail of `a` from its duration and lags alone, under `eval`'s tails.
  Time FixedTail(ActivityId a, const SequenceEvaluation& eval) const;
  /// Checks (ROVERLOOP_CHECK) `start` against every constraint of the model and every
  /// sequence arc with its setup.
  void CheckSchedule(const std::vector<Time>& start) const;

 private:
  // Restores a topological order after adding the arc from -> to (Pearce & Kelly
  // 2006); false when the arc closes a cycle.
  bool ReorderForArc(ActivityId from, ActivityId to, SequenceEvaluation* eval);

  const Model& model_;
  const int n_;

  // The fixed graph: lag arcs in CSR form, releases, durations.
  std::vector<Time> duration_;
  std::vector<Time> release_;
  std::vector<int> out_begin_;
  std::vector<Arc> out_arcs_;
  std::vector<int> in_begin_;
  std::vector<Arc> in_arcs_;
  // Resources: each activity's resource (-1: none), setup class and index in the
  // resource's activity list; per resource the flat setup matrix (empty: none).
  std::vector<int> resource_of_;
  std::vector<int> class_of_;
  std::vector<int> local_of_;
  std::vector<int> num_classes_;
  std::vector<std::vector<Time>> setup_;

  // The current sequences.
  std::vector<std::vector<ActivityId>> seq_;
  std::vector<int> pos_;

  // Scratch.
  std::vector<int> indegree_;
  std::vector<ActivityId> stack_;
  std::vector<char> dirty_;
  std::vector<int64_t> mark_;
  int64_t epoch_ = 0;
  std::vector<ActivityId> forward_;
  std::vector<ActivityId> backward_;
  std::vector<int> ranks_;
};

}  // namespace roverloop::core
