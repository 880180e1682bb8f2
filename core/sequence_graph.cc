#include "core/sequence_graph.h"

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "core/check.h"

namespace roverloop::core {
namespace {

// The offset of point `p` from the start of its activity.
Time OffsetOf(const Model& model, PointId p) {
  return IsStart(p) ? 0 : model.activities[ActivityOf(p)].duration;
}

}  // namespace

Time CalcArcLength(const Model& model, const TemporalConstraint& c) {
  return OffsetOf(model, c.from) + c.lo - OffsetOf(model, c.to);
}

SequenceGraph::SequenceGraph(const Model& model)
    : model_(model), n_(static_cast<int>(model.activities.size())) {
  duration_.resize(static_cast<size_t>(n_));
  release_.assign(static_cast<size_t>(n_), 0);
  for (int a = 0; a < n_; ++a) duration_[a] = model_.activities[a].duration;
  resource_of_.assign(static_cast<size_t>(n_), -1);
  class_of_.assign(static_cast<size_t>(n_), 0);
  local_of_.assign(static_cast<size_t>(n_), 0);
  const int num_resources = static_cast<int>(model_.unary_resources.size());
  num_classes_.assign(static_cast<size_t>(num_resources), 0);
  setup_.assign(static_cast<size_t>(num_resources), {});
  for (int r = 0; r < num_resources; ++r) {
    const UnaryResource& resource = model_.unary_resources[r];
    const int k = static_cast<int>(resource.setup_matrix.size());
    if (resource.has_setups()) {
      num_classes_[r] = k;
      for (const std::vector<Time>& row : resource.setup_matrix) {
        setup_[r].insert(setup_[r].end(), row.begin(), row.end());
      }
    }
    for (size_t i = 0; i < resource.activities.size(); ++i) {
      const ActivityId a = resource.activities[i];
      resource_of_[a] = r;
      local_of_[a] = static_cast<int>(i);
      if (resource.has_setups()) {
        class_of_[a] = resource.setup_class[i];
        if (!resource.initial_setup.empty()) {
          release_[a] = std::max(release_[a], resource.initial_setup[class_of_[a]]);
        }
      }
    }
  }

  // Lags between activities become arcs; lags from the origin become releases.
  std::vector<int> out_count(static_cast<size_t>(n_ + 1), 0);
  std::vector<int> in_count(static_cast<size_t>(n_ + 1), 0);
  for (const TemporalConstraint& c : model_.constraints) {
    const ActivityId b = ActivityOf(c.to);
    if (c.from == kOrigin) {
      release_[b] = std::max(release_[b], c.lo - OffsetOf(model_, c.to));
      continue;
    }
    const ActivityId a = ActivityOf(c.from);
    if (a == b) continue;  // implied by the duration (IsSequencingModel)
    ++out_count[a + 1];
    ++in_count[b + 1];
  }
  for (int a = 0; a < n_; ++a) {
    out_count[a + 1] += out_count[a];
    in_count[a + 1] += in_count[a];
  }
  out_begin_ = out_count;
  in_begin_ = in_count;
  out_arcs_.resize(static_cast<size_t>(out_begin_[n_]));
  in_arcs_.resize(static_cast<size_t>(in_begin_[n_]));
  for (const TemporalConstraint& c : model_.constraints) {
    if (c.from == kOrigin) continue;
    const ActivityId a = ActivityOf(c.from);
    const ActivityId b = ActivityOf(c.to);
    if (a == b) continue;
    const Time length = CalcArcLength(model_, c);
    out_arcs_[static_cast<size_t>(out_count[a]++)] = {b, length};
    in_arcs_[static_cast<size_t>(in_count[b]++)] = {a, length};
  }

  indegree_.resize(static_cast<size_t>(n_));
  dirty_.assign(static_cast<size_t>(n_), 0);
  mark_.assign(static_cast<size_t>(n_), 0);
  pos_.assign(static_cast<size_t>(n_), 0);
}

void SequenceGraph::LoadSequences(const std::vector<Time>& start) {
  seq_.clear();
  for (const UnaryResource& resource : model_.unary_resources) {
    std::vector<ActivityId> order = resource.activities;
    // The validator's order of consecutive activities: start, then end, then id.
    std::sort(order.begin(), order.end(), [&](ActivityId x, ActivityId y) {
      const Time ex = start[x] + duration_[x];
      const Time ey = start[y] + duration_[y];
      if (start[x] != start[y]) return start[x] < start[y];
      if (ex != ey) return ex < ey;
      return x < y;
    });
    for (size_t i = 0; i < order.size(); ++i) pos_[order[i]] = static_cast<int>(i);
    seq_.push_back(std::move(order));
  }
}

void SequenceGraph::SetSequences(const std::vector<std::vector<ActivityId>>& sequences) {
  seq_ = sequences;
  for (const std::vector<ActivityId>& seq : seq_) {
    for (size_t i = 0; i < seq.size(); ++i) pos_[seq[i]] = static_cast<int>(i);
  }
}

void SequenceGraph::MoveInSequence(int r, int from, int to) {
  std::vector<ActivityId>& seq = seq_[r];
  if (from < to) {
    std::rotate(seq.begin() + from, seq.begin() + from + 1, seq.begin() + to + 1);
  } else {
    std::rotate(seq.begin() + to, seq.begin() + from, seq.begin() + from + 1);
  }
  for (int p = std::min(from, to); p <= std::max(from, to); ++p) pos_[seq[p]] = p;
}

bool SequenceGraph::Evaluate(SequenceEvaluation* out) {
  std::vector<Time>& head = out->head;
  std::vector<Time>& tail = out->tail;
  std::vector<ActivityId>& order = out->order;
  head.assign(release_.begin(), release_.end());
  tail.resize(static_cast<size_t>(n_));
  order.clear();
  stack_.clear();
  for (ActivityId a = 0; a < n_; ++a) {
    indegree_[a] = in_begin_[a + 1] - in_begin_[a] + (MachinePrev(a) >= 0 ? 1 : 0);
    if (indegree_[a] == 0) stack_.push_back(a);
  }
  // Kahn's topological order, relaxing heads on the way.
  while (!stack_.empty()) {
    const ActivityId a = stack_.back();
    stack_.pop_back();
    order.push_back(a);
    const Time ha = head[a];
    for (int i = out_begin_[a]; i < out_begin_[a + 1]; ++i) {
      const Arc& arc = out_arcs_[static_cast<size_t>(i)];
      head[arc.other] = std::max(head[arc.other], ha + arc.length);
      if (--indegree_[arc.other] == 0) stack_.push_back(arc.other);
    }
    const ActivityId next = MachineNext(a);
    if (next >= 0) {
      head[next] = std::max(head[next], ha + duration_[a] + Setup(a, next));
      if (--indegree_[next] == 0) stack_.push_back(next);
    }
  }
  if (static_cast<int>(order.size()) != n_) return false;
  out->rank.resize(static_cast<size_t>(n_));
  for (int i = 0; i < n_; ++i) out->rank[order[i]] = i;
  Time makespan = 0;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const ActivityId a = *it;
    Time t = duration_[a];
    for (int i = out_begin_[a]; i < out_begin_[a + 1]; ++i) {
      const Arc& arc = out_arcs_[static_cast<size_t>(i)];
      t = std::max(t, arc.length + tail[arc.other]);
    }
    const ActivityId next = MachineNext(a);
    if (next >= 0) t = std::max(t, duration_[a] + Setup(a, next) + tail[next]);
    tail[a] = t;
    makespan = std::max(makespan, head[a] + t);
  }
  out->makespan = makespan;
  return true;
}

bool SequenceGraph::ReorderForArc(ActivityId from, ActivityId to, SequenceEvaluation* eval) {
  std::vector<int>& rank = eval->rank;
  const int lower = rank[to];
  const int upper = rank[from];
  if (lower > upper) return true;  // the order already agrees
  // Forward from `to` through what ranks at most `upper`; reaching `from` is a cycle.
  ++epoch_;
  forward_.clear();
  forward_.push_back(to);
  mark_[to] = epoch_;
  for (size_t i = 0; i < forward_.size(); ++i) {
    const ActivityId x = forward_[i];
    auto visit = [&](ActivityId y) {
      if (rank[y] > upper || mark_[y] == epoch_) return true;
      if (y == from) return false;
      mark_[y] = epoch_;
      forward_.push_back(y);
      return true;
    };
    for (int k = out_begin_[x]; k < out_begin_[x + 1]; ++k) {
      if (!visit(out_arcs_[static_cast<size_t>(k)].other)) return false;
    }
    const ActivityId next = MachineNext(x);
    if (next >= 0 && !visit(next)) return false;
  }
  // Backward from `from` through what ranks at least `lower`.
  backward_.clear();
  backward_.push_back(from);
  mark_[from] = epoch_;
  for (size_t i = 0; i < backward_.size(); ++i) {
    const ActivityId x = backward_[i];
    auto visit = [&](ActivityId y) {
      if (rank[y] < lower || mark_[y] == epoch_) return;
      mark_[y] = epoch_;
      backward_.push_back(y);
    };
    for (int k = in_begin_[x]; k < in_begin_[x + 1]; ++k) {
      visit(in_arcs_[static_cast<size_t>(k)].other);
    }
    const ActivityId prev = MachinePrev(x);
    if (prev >= 0) visit(prev);
  }
  // The ancestors of `from` take the first of the freed ranks, then the descendants
  // of `to`, each group in its old order.
  auto by_rank = [&](ActivityId x, ActivityId y) { return rank[x] < rank[y]; };
  std::sort(forward_.begin(), forward_.end(), by_rank);
  std::sort(backward_.begin(), backward_.end(), by_rank);
  ranks_.clear();
  for (ActivityId x : backward_) ranks_.push_back(rank[x]);
  for (ActivityId x : forward_) ranks_.push_back(rank[x]);
  std::sort(ranks_.begin(), ranks_.end());
  size_t next_rank = 0;
  for (ActivityId x : backward_) {
    rank[x] = ranks_[next_rank++];
    eval->order[static_cast<size_t>(rank[x])] = x;
  }
  for (ActivityId x : forward_) {
    rank[x] = ranks_[next_rank++];
    eval->order[static_cast<size_t>(rank[x])] = x;
  }
  return true;
}

bool SequenceGraph::EvaluateMove(int r, int from, int to, const SequenceEvaluation& current,
                                 SequenceEvaluation* trial) {
  trial->head = current.head;
  trial->tail = current.tail;
  trial->order = current.order;
  trial->rank = current.rank;
  const std::vector<ActivityId>& seq = seq_[r];
  const int lo = std::min(from, to);
  const int hi = std::max(from, to);
  // The one new sequence arc against the old order: behind the activities it passed
  // (forward) or in front of them (backward), the moved activity is out of order.
  const bool ok = from < to ? ReorderForArc(seq[hi - 1], seq[hi], trial)
                                      : ReorderForArc(seq[lo], seq[lo + 1], trial);
  if (!ok) return false;
  std::vector<Time>& head = trial->head;
  std::vector<Time>& tail = trial->tail;
  const std::vector<ActivityId>& order = trial->order;
  const std::vector<int>& rank = trial->rank;

  // Heads: what lost or gained a predecessor, then whatever a changed head reaches,
  // in topological order. (A scan of the ranks is cheaper than a heap here: a move
  // usually changes the heads of a good part of the schedule.)
  int first = n_;
  auto mark = [&](ActivityId x) {
    dirty_[x] = 1;
    return rank[x];
  };
  for (int p = lo; p <= hi; ++p) first = std::min(first, mark(seq[p]));
  if (static_cast<size_t>(hi + 1) < seq.size()) first = std::min(first, mark(seq[hi + 1]));
  for (int i = first; i < n_; ++i) {
    const ActivityId x = order[static_cast<size_t>(i)];
    if (!dirty_[x]) continue;
    dirty_[x] = 0;
    Time h = release_[x];
    for (int k = in_begin_[x]; k < in_begin_[x + 1]; ++k) {
      const Arc& arc = in_arcs_[static_cast<size_t>(k)];
      h = std::max(h, head[arc.other] + arc.length);
    }
    const ActivityId prev = MachinePrev(x);
    if (prev >= 0) h = std::max(h, head[prev] + duration_[prev] + Setup(prev, x));
    if (h == head[x]) continue;
    head[x] = h;
    for (int k = out_begin_[x]; k < out_begin_[x + 1]; ++k) {
      dirty_[out_arcs_[static_cast<size_t>(k)].other] = 1;
    }
    const ActivityId next = MachineNext(x);
    if (next >= 0) dirty_[next] = 1;
  }

  // Tails: the same backwards, from what lost or gained a successor.
  int last = -1;
  for (int p = lo; p <= hi; ++p) last = std::max(last, mark(seq[p]));
  if (lo > 0) last = std::max(last, mark(seq[lo - 1]));
  for (int i = last; i >= 0; --i) {
    const ActivityId x = order[static_cast<size_t>(i)];
    if (!dirty_[x]) continue;
    dirty_[x] = 0;
    Time t = duration_[x];
    for (int k = out_begin_[x]; k < out_begin_[x + 1]; ++k) {
      const Arc& arc = out_arcs_[static_cast<size_t>(k)];
      t = std::max(t, arc.length + tail[arc.other]);
    }
    const ActivityId next = MachineNext(x);
    if (next >= 0) t = std::max(t, duration_[x] + Setup(x, next) + tail[next]);
    if (t == tail[x]) continue;
    tail[x] = t;
    for (int k = in_begin_[x]; k < in_begin_[x + 1]; ++k) {
      dirty_[in_arcs_[static_cast<size_t>(k)].other] = 1;
    }
    const ActivityId prev = MachinePrev(x);
    if (prev >= 0) dirty_[prev] = 1;
  }
  Time makespan = 0;
  for (int a = 0; a < n_; ++a) makespan = std::max(makespan, head[a] + duration_[a]);
  trial->makespan = makespan;
#ifdef ROVERLOOP_TABU_CHECK_INCREMENTAL
  // A debugging aid: compare with the full recomputation and check the order.
  SequenceEvaluation full;
  ROVERLOOP_CHECK(Evaluate(&full));
  ROVERLOOP_CHECK(full.head == head && full.tail == tail && full.makespan == makespan);
  for (int a = 0; a < n_; ++a) {
    for (int k = out_begin_[a]; k < out_begin_[a + 1]; ++k) {
      ROVERLOOP_CHECK(rank[a] < rank[out_arcs_[static_cast<size_t>(k)].other]);
    }
    if (MachineNext(a) >= 0) ROVERLOOP_CHECK(rank[a] < rank[MachineNext(a)]);
  }
#endif
  return true;
}

Time SequenceGraph::FixedHead(ActivityId a, const SequenceEvaluation& eval) const {
  Time h = release_[a];
  for (int i = in_begin_[a]; i < in_begin_[a + 1]; ++i) {
    const Arc& arc = in_arcs_[static_cast<size_t>(i)];
    h = std::max(h, eval.head[arc.other] + arc.length);
  }
  return h;
}

Time SequenceGraph::FixedTail(ActivityId a, const SequenceEvaluation& eval) const {
  Time t = duration_[a];
  for (int i = out_begin_[a]; i < out_begin_[a + 1]; ++i) {
    const Arc& arc = out_arcs_[static_cast<size_t>(i)];
    t = std::max(t, arc.length + eval.tail[arc.other]);
  }
  return t;
}

void SequenceGraph::CheckSchedule(const std::vector<Time>& start) const {
  auto time_of = [&](PointId p) {
    return p == kOrigin ? Time{0} : start[ActivityOf(p)] + OffsetOf(model_, p);
  };
  for (ActivityId a = 0; a < n_; ++a) ROVERLOOP_CHECK(start[a] >= release_[a] && start[a] >= 0);
  for (const TemporalConstraint& c : model_.constraints) {
    ROVERLOOP_CHECK(time_of(c.to) - time_of(c.from) >= c.lo);
  }
  for (const std::vector<ActivityId>& seq : seq_) {
    for (size_t i = 1; i < seq.size(); ++i) {
      const ActivityId x = seq[i - 1];
      const ActivityId y = seq[i];
      ROVERLOOP_CHECK(start[x] + duration_[x] + Setup(x, y) <= start[y]);
    }
  }
}

}  // namespace roverloop::core
