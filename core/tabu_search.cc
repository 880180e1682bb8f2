#include "core/tabu_search.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <utility>
#include <vector>

#include "core/check.h"
#include "core/random.h"

namespace roverloop::core {
namespace {

using Clock = std::chrono::steady_clock;

// Moves in a row without a better makespan in the current phase before the search
// restarts from the best sequences, and the random moves that perturb them then.
// First choices, not tuned yet (the 62 job shops reach a 0.3% mean gap with them).
constexpr int64_t kRestartPeriod = 5000;
constexpr int kPerturbationMoves = 3;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The offset of point `p` from the start of its activity.
Time OffsetOf(const Model& model, PointId p) {
  return IsStart(p) ? 0 : model.activities[ActivityOf(p)].duration;
}

// The length of the activity arc of a lag between two activity points:
// t(to) >= t(from) + lo  <=>  start(b) >= start(a) + OffsetOf(from) + lo - OffsetOf(to).
Time ArcLength(const Model& model, const TemporalConstraint& c) {
  return OffsetOf(model, c.from) + c.lo - OffsetOf(model, c.to);
}

// An arc of the activity graph: start(head) >= start(tail) + length, seen from one end.
struct Arc {
  ActivityId other = 0;
  Time length = 0;
};

// Heads, tails and a topological order of one solution. head[a] is the earliest start
// of a; tail[a] the longest path from start(a) to the end of the schedule, a's own
// duration included, so that head[a] + tail[a] == makespan on a critical activity.
struct Evaluation {
  std::vector<Time> head;
  std::vector<Time> tail;
  std::vector<ActivityId> order;
  std::vector<int> rank;  // rank[a]: the position of a in `order`
  Time makespan = 0;
};

// A move of the critical-block neighbourhood: the activity at position `from` of the
// sequence of `resource` goes to position `to` (the activities between shift by one).
struct Move {
  int resource = 0;
  int from = 0;
  int to = 0;
  Time estimate = 0;
  uint64_t tie = 0;  // random tie-break among equal estimates
};

// The tabu search of RunTabuSearch over the sequences of one model.
class SequenceTabuSearch {
 public:
  SequenceTabuSearch(const Model& model, const TabuSearchOptions& options)
      : model_(model),
        options_(options),
        n_(static_cast<int>(model.activities.size())),
        prng_(Prng::DeriveSeed(options.seed, 2)) {
    BuildGraph();
  }

  // Reads the sequences from `initial` and evaluates them; false when their graph has
  // a cycle.
  bool Load(const Schedule& initial);

  // Runs the search from the loaded sequences.
  TabuSearchResult Run(Clock::time_point start_time);

 private:
  void BuildGraph();
  Time Setup(ActivityId x, ActivityId y) const {
    const int r = resource_of_[x];
    if (setup_[r].empty()) return 0;
    return setup_[r][static_cast<size_t>(class_of_[x] * num_classes_[r] + class_of_[y])];
  }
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
  // Longest paths of the current sequences into `out`; false on a cycle.
  bool Evaluate(Evaluation* out);
  // As Evaluate into trial_, after `move` was applied to the sequences whose
  // evaluation is current_, recomputing only what the move can change.
  bool EvaluateMove(const Move& move);
  // Restores a topological order after adding the arc from -> to (Pearce & Kelly
  // 2006); false when the arc closes a cycle.
  bool ReorderForArc(ActivityId from, ActivityId to, Evaluation* eval);
  // The earliest start of `a` from its lags alone, under the current heads.
  Time FixedHead(ActivityId a) const;
  // The tail of `a` from its lags alone, under the current tails.
  Time FixedTail(ActivityId a) const;
  // One critical path of the current evaluation cut into blocks; fills moves_.
  void CollectMoves();
  void AddMove(int r, int from, int to);
  // Balas & Vazacopoulos (1998) estimate of the makespan after `move`: the new heads
  // and tails of the activities between `from` and `to`, from the current heads of
  // their other predecessors and the current tails of their other successors.
  Time Estimate(const Move& move);
  bool IsTabu(const Move& move) const;
  // After `move` was applied: forbids putting the moved activity back on the other side
  // of those it passed until iteration `until`.
  void MakeTabu(const Move& move, int64_t until);
  void Apply(int r, int from, int to);
  Time& TabuEntry(ActivityId before, ActivityId after) {
    const int r = resource_of_[before];
    return tabu_[r][static_cast<size_t>(local_of_[before] * static_cast<int>(seq_[r].size()) +
                                        local_of_[after])];
  }
  Time TabuEntry(ActivityId before, ActivityId after) const {
    const int r = resource_of_[before];
    return tabu_[r][static_cast<size_t>(local_of_[before] * static_cast<int>(seq_[r].size()) +
                                        local_of_[after])];
  }
  void ClearTabu() {
    for (std::vector<Time>& t : tabu_) std::fill(t.begin(), t.end(), Time{0});
  }
  // Makes one tabu move from the current solution; false when no move is possible.
  bool Step(Time best_makespan);
  // Makes the best sequences current, with a fresh tabu list.
  void RestoreBest();
  // Applies `count` random feasible moves of the neighbourhood, tabu or not.
  void Perturb(int count);
  // Checks the schedule of the current sequences against every constraint.
  void CheckSchedule(const std::vector<Time>& start) const;

  const Model& model_;
  const TabuSearchOptions& options_;
  const int n_;
  Prng prng_;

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
  int tenure_min_ = 10;
  int tenure_max_ = 14;

  // The current solution.
  std::vector<std::vector<ActivityId>> seq_;
  std::vector<int> pos_;
  Evaluation current_;
  Evaluation trial_;
  // tabu_[r][before * k + after]: the iteration until which `before` may not be put
  // back in front of `after` on resource r.
  std::vector<std::vector<Time>> tabu_;
  int64_t iteration_ = 0;
  std::vector<std::vector<ActivityId>> best_seq_;

  // Scratch.
  std::vector<int> indegree_;
  std::vector<ActivityId> stack_;
  std::vector<ActivityId> path_;
  std::vector<char> machine_link_;
  std::vector<Move> moves_;
  std::vector<ActivityId> segment_;
  std::vector<Time> segment_head_;
  std::vector<char> dirty_;
  std::vector<int64_t> mark_;
  int64_t epoch_ = 0;
  std::vector<ActivityId> forward_;
  std::vector<ActivityId> backward_;
  std::vector<int> ranks_;
};

void SequenceTabuSearch::BuildGraph() {
  duration_.resize(static_cast<size_t>(n_));
  release_.assign(static_cast<size_t>(n_), 0);
  for (int a = 0; a < n_; ++a) duration_[a] = model_.activities[a].duration;
  resource_of_.assign(static_cast<size_t>(n_), -1);
  class_of_.assign(static_cast<size_t>(n_), 0);
  local_of_.assign(static_cast<size_t>(n_), 0);
  const int num_resources = static_cast<int>(model_.unary_resources.size());
  num_classes_.assign(static_cast<size_t>(num_resources), 0);
  setup_.assign(static_cast<size_t>(num_resources), {});
  size_t largest = 0;
  int used = 0;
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
    largest = std::max(largest, resource.activities.size());
    if (!resource.activities.empty()) ++used;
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
    const Time length = ArcLength(model_, c);
    out_arcs_[static_cast<size_t>(out_count[a]++)] = {b, length};
    in_arcs_[static_cast<size_t>(in_count[b]++)] = {a, length};
  }

  // Tenure of Zhang et al. (2007): L = 10 + n/m, drawn in [L, 1.4 L].
  if (used > 0) {
    tenure_min_ = 10 + static_cast<int>(largest) / used;
    tenure_max_ = tenure_min_ + (4 * tenure_min_) / 10;
  }
  indegree_.resize(static_cast<size_t>(n_));
  dirty_.assign(static_cast<size_t>(n_), 0);
  mark_.assign(static_cast<size_t>(n_), 0);
  pos_.assign(static_cast<size_t>(n_), 0);
}

bool SequenceTabuSearch::Load(const Schedule& initial) {
  const std::vector<Time>& start = initial.start;
  seq_.clear();
  tabu_.clear();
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
    tabu_.emplace_back(order.size() * order.size(), Time{0});
    seq_.push_back(std::move(order));
  }
  return Evaluate(&current_);
}

bool SequenceTabuSearch::Evaluate(Evaluation* out) {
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

bool SequenceTabuSearch::ReorderForArc(ActivityId from, ActivityId to, Evaluation* eval) {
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

bool SequenceTabuSearch::EvaluateMove(const Move& move) {
  trial_.head = current_.head;
  trial_.tail = current_.tail;
  trial_.order = current_.order;
  trial_.rank = current_.rank;
  const std::vector<ActivityId>& seq = seq_[move.resource];
  const int lo = std::min(move.from, move.to);
  const int hi = std::max(move.from, move.to);
  // The one new sequence arc against the old order: behind the activities it passed
  // (forward) or in front of them (backward), the moved activity is out of order.
  const bool ok = move.from < move.to ? ReorderForArc(seq[hi - 1], seq[hi], &trial_)
                                      : ReorderForArc(seq[lo], seq[lo + 1], &trial_);
  if (!ok) return false;
  std::vector<Time>& head = trial_.head;
  std::vector<Time>& tail = trial_.tail;
  const std::vector<ActivityId>& order = trial_.order;
  const std::vector<int>& rank = trial_.rank;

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
  trial_.makespan = makespan;
#ifdef ROVERLOOP_TABU_CHECK_INCREMENTAL
  // A debugging aid: compare with the full recomputation and check the order.
  Evaluation full;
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

Time SequenceTabuSearch::FixedHead(ActivityId a) const {
  Time h = release_[a];
  for (int i = in_begin_[a]; i < in_begin_[a + 1]; ++i) {
    const Arc& arc = in_arcs_[static_cast<size_t>(i)];
    h = std::max(h, current_.head[arc.other] + arc.length);
  }
  return h;
}

Time SequenceTabuSearch::FixedTail(ActivityId a) const {
  Time t = duration_[a];
  for (int i = out_begin_[a]; i < out_begin_[a + 1]; ++i) {
    const Arc& arc = out_arcs_[static_cast<size_t>(i)];
    t = std::max(t, arc.length + current_.tail[arc.other]);
  }
  return t;
}

void SequenceTabuSearch::AddMove(int r, int from, int to) {
  Move move;
  move.resource = r;
  move.from = from;
  move.to = to;
  move.estimate = Estimate(move);
  move.tie = prng_.Next();
  moves_.push_back(move);
}

void SequenceTabuSearch::CollectMoves() {
  const std::vector<Time>& head = current_.head;
  const std::vector<Time>& tail = current_.tail;
  const Time makespan = current_.makespan;
  path_.clear();
  machine_link_.clear();
  moves_.clear();
  // The first critical activity in topological order has no critical predecessor.
  ActivityId a = -1;
  for (ActivityId x : current_.order) {
    if (head[x] + tail[x] == makespan) {
      a = x;
      break;
    }
  }
  ROVERLOOP_CHECK(a >= 0);
  // Walk one critical path, preferring sequence arcs (they make the blocks).
  while (true) {
    path_.push_back(a);
    const ActivityId next = MachineNext(a);
    if (next >= 0) {
      const Time length = duration_[a] + Setup(a, next);
      if (head[a] + length == head[next] && tail[a] == length + tail[next]) {
        machine_link_.push_back(1);
        a = next;
        continue;
      }
    }
    ActivityId lag_next = -1;
    for (int i = out_begin_[a]; i < out_begin_[a + 1]; ++i) {
      const Arc& arc = out_arcs_[static_cast<size_t>(i)];
      if (head[a] + arc.length == head[arc.other] && tail[a] == arc.length + tail[arc.other]) {
        lag_next = arc.other;
        break;
      }
    }
    if (lag_next < 0) break;
    machine_link_.push_back(0);
    a = lag_next;
  }
  machine_link_.push_back(0);

  // Neighbourhood N7 (Zhang et al. 2007) on every block of two or more activities.
  size_t begin = 0;
  while (begin < path_.size()) {
    size_t end = begin;
    while (machine_link_[end]) ++end;
    if (end > begin) {
      const int r = resource_of_[path_[begin]];
      const int lo = pos_[path_[begin]];
      const int hi = pos_[path_[end]];
      ROVERLOOP_CHECK(hi - lo == static_cast<int>(end - begin));
      // An inner activity to the front or the back of the block.
      for (int p = lo + 1; p < hi; ++p) {
        AddMove(r, p, lo);
        AddMove(r, p, hi);
      }
      // The first activity behind any other (the swap with the second is already there
      // when the second is inner), the last in front of any other but its neighbour.
      for (int q = (hi - lo >= 2 ? lo + 2 : lo + 1); q <= hi; ++q) AddMove(r, lo, q);
      for (int q = lo; q <= hi - 2; ++q) AddMove(r, hi, q);
    }
    begin = end + 1;
  }
}

Time SequenceTabuSearch::Estimate(const Move& move) {
  const std::vector<ActivityId>& seq = seq_[move.resource];
  const int lo = std::min(move.from, move.to);
  const int hi = std::max(move.from, move.to);
  segment_.clear();
  if (move.from < move.to) {
    for (int p = lo + 1; p <= hi; ++p) segment_.push_back(seq[p]);
    segment_.push_back(seq[move.from]);
  } else {
    segment_.push_back(seq[move.from]);
    for (int p = lo; p < hi; ++p) segment_.push_back(seq[p]);
  }
  const ActivityId prev = lo > 0 ? seq[lo - 1] : -1;
  const ActivityId next = static_cast<size_t>(hi + 1) < seq.size() ? seq[hi + 1] : -1;
  const size_t k = segment_.size();
  segment_head_.resize(k);
  ActivityId before = prev;
  Time before_head = prev >= 0 ? current_.head[prev] : 0;
  for (size_t i = 0; i < k; ++i) {
    const ActivityId x = segment_[i];
    Time h = FixedHead(x);
    if (before >= 0) h = std::max(h, before_head + duration_[before] + Setup(before, x));
    segment_head_[i] = h;
    before = x;
    before_head = h;
  }
  Time estimate = 0;
  ActivityId after = next;
  Time after_tail = next >= 0 ? current_.tail[next] : 0;
  for (size_t i = k; i-- > 0;) {
    const ActivityId x = segment_[i];
    Time t = FixedTail(x);
    if (after >= 0) t = std::max(t, duration_[x] + Setup(x, after) + after_tail);
    estimate = std::max(estimate, segment_head_[i] + t);
    after = x;
    after_tail = t;
  }
  return estimate;
}

// A move re-creates the arcs between the moved activity u and those it passes:
// forward, x before u for every x passed; backward, u before every x passed.
bool SequenceTabuSearch::IsTabu(const Move& move) const {
  const std::vector<ActivityId>& seq = seq_[move.resource];
  const ActivityId u = seq[move.from];
  const int64_t now = iteration_;
  if (move.from < move.to) {
    for (int p = move.from + 1; p <= move.to; ++p) {
      if (TabuEntry(seq[p], u) > now) return true;
    }
  } else {
    for (int p = move.to; p < move.from; ++p) {
      if (TabuEntry(u, seq[p]) > now) return true;
    }
  }
  return false;
}

void SequenceTabuSearch::MakeTabu(const Move& move, int64_t until) {
  const std::vector<ActivityId>& seq = seq_[move.resource];
  const ActivityId u = seq[move.to];
  if (move.from < move.to) {
    for (int p = move.from; p < move.to; ++p) TabuEntry(u, seq[p]) = until;
  } else {
    for (int p = move.to + 1; p <= move.from; ++p) TabuEntry(seq[p], u) = until;
  }
}

void SequenceTabuSearch::Apply(int r, int from, int to) {
  std::vector<ActivityId>& seq = seq_[r];
  if (from < to) {
    std::rotate(seq.begin() + from, seq.begin() + from + 1, seq.begin() + to + 1);
  } else {
    std::rotate(seq.begin() + to, seq.begin() + from, seq.begin() + from + 1);
  }
  for (int p = std::min(from, to); p <= std::max(from, to); ++p) pos_[seq[p]] = p;
}

bool SequenceTabuSearch::Step(Time best_makespan) {
  CollectMoves();
  if (moves_.empty()) return false;
  std::sort(moves_.begin(), moves_.end(), [](const Move& x, const Move& y) {
    return x.estimate != y.estimate ? x.estimate < y.estimate : x.tie < y.tie;
  });
  const int64_t until = iteration_ + 1 + prng_.UniformInt(tenure_min_, tenure_max_);
  auto accept = [&](const Move& move) {
    std::swap(current_, trial_);
    MakeTabu(move, until);
    ++iteration_;
  };
  // The best move by estimate that is not tabu, or tabu but better than the best
  // (aspiration, checked exactly); moves that close a cycle are skipped.
  for (const Move& move : moves_) {
    const bool tabu = IsTabu(move);
    if (tabu && move.estimate >= best_makespan) continue;
    Apply(move.resource, move.from, move.to);
    if (EvaluateMove(move) && (!tabu || trial_.makespan < best_makespan)) {
      accept(move);
      return true;
    }
    Apply(move.resource, move.to, move.from);
  }
  // Every move is tabu: make a random one (TSAB makes the oldest; either breaks the
  // deadlock).
  const size_t first = static_cast<size_t>(
      prng_.UniformInt(0, static_cast<int64_t>(moves_.size()) - 1));
  for (size_t i = 0; i < moves_.size(); ++i) {
    const Move& move = moves_[(first + i) % moves_.size()];
    Apply(move.resource, move.from, move.to);
    if (EvaluateMove(move)) {
      accept(move);
      return true;
    }
    Apply(move.resource, move.to, move.from);
  }
  return false;
}

void SequenceTabuSearch::Perturb(int count) {
  for (int i = 0; i < count; ++i) {
    CollectMoves();
    if (moves_.empty()) return;
    const Move& move = moves_[static_cast<size_t>(
        prng_.UniformInt(0, static_cast<int64_t>(moves_.size()) - 1))];
    Apply(move.resource, move.from, move.to);
    if (EvaluateMove(move)) {
      std::swap(current_, trial_);
    } else {
      Apply(move.resource, move.to, move.from);
    }
  }
}

void SequenceTabuSearch::RestoreBest() {
  seq_ = best_seq_;
  for (const std::vector<ActivityId>& seq : seq_) {
    for (size_t i = 0; i < seq.size(); ++i) pos_[seq[i]] = static_cast<int>(i);
  }
  ROVERLOOP_CHECK(Evaluate(&current_));
  ClearTabu();
}

void SequenceTabuSearch::CheckSchedule(const std::vector<Time>& start) const {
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

TabuSearchResult SequenceTabuSearch::Run(Clock::time_point start_time) {
  TabuSearchResult result;
  best_seq_ = seq_;
  Time best_makespan = current_.makespan;
  result.seconds_to_best = SecondsSince(start_time);
  int64_t since_best = 0;
  int64_t since_phase_best = 0;
  Time phase_best = best_makespan;
  int failures = 0;
  while (n_ > 0 && iteration_ < options_.max_iterations && since_best < options_.max_stall) {
    if (options_.target_makespan > 0 && best_makespan <= options_.target_makespan) break;
    if (options_.time_limit_s > 0.0 && (iteration_ & 127) == 0 &&
        SecondsSince(start_time) >= options_.time_limit_s) {
      break;
    }
    if (!Step(best_makespan)) {
      // No block on the critical path: it is made of lags alone, so the makespan is
      // optimal. Otherwise every move closed a cycle: start again from the best.
      if (moves_.empty() || ++failures > 100) break;
      RestoreBest();
      Perturb(kPerturbationMoves);
      continue;
    }
    if (current_.makespan < best_makespan) {
      best_makespan = current_.makespan;
      best_seq_ = seq_;
      since_best = 0;
      result.iteration_of_best = iteration_;
      result.seconds_to_best = SecondsSince(start_time);
    } else {
      ++since_best;
    }
    if (current_.makespan < phase_best) {
      phase_best = current_.makespan;
      since_phase_best = 0;
    } else if (++since_phase_best >= kRestartPeriod) {
      // A stall: restart from the best with a small random perturbation (in place of
      // TSAB's back-jump list).
      RestoreBest();
      Perturb(kPerturbationMoves);
      phase_best = current_.makespan;
      since_phase_best = 0;
    }
  }
  result.iterations = iteration_;
  RestoreBest();
  ROVERLOOP_CHECK(current_.makespan == best_makespan);
  CheckSchedule(current_.head);
  result.schedule.start = current_.head;
  result.schedule.makespan = current_.makespan;
  return result;
}

}  // namespace

bool IsSequencingModel(const Model& model) {
  if (!model.cumulative_resources.empty() || !model.reservoirs.empty()) return false;
  const int n = static_cast<int>(model.activities.size());
  for (const Activity& activity : model.activities) {
    if (activity.duration < 0) return false;
  }
  std::vector<char> on_resource(static_cast<size_t>(n), 0);
  for (const UnaryResource& resource : model.unary_resources) {
    const bool setups = resource.has_setups();
    const size_t k = resource.setup_matrix.size();
    if (setups) {
      if (resource.setup_class.size() != resource.activities.size()) return false;
      for (const std::vector<Time>& row : resource.setup_matrix) {
        if (row.size() != k) return false;
        for (Time s : row) {
          if (s < 0) return false;
        }
      }
      if (!resource.initial_setup.empty() && resource.initial_setup.size() != k) return false;
      for (int c : resource.setup_class) {
        if (c < 0 || static_cast<size_t>(c) >= k) return false;
      }
    }
    for (ActivityId a : resource.activities) {
      if (a < 0 || a >= n || on_resource[a]) return false;
      on_resource[a] = 1;
    }
  }
  // Lags: minimum lags between existing points, not into the origin, and acyclic
  // between distinct activities (Kahn's algorithm).
  std::vector<std::vector<ActivityId>> out(static_cast<size_t>(n));
  std::vector<int> indegree(static_cast<size_t>(n), 0);
  const PointId num_points = model.num_points();
  for (const TemporalConstraint& c : model.constraints) {
    if (c.hi != kNoBound || c.lo < 0) return false;
    if (c.from < 0 || c.from >= num_points || c.to <= kOrigin || c.to >= num_points) return false;
    if (c.from == kOrigin) continue;
    const ActivityId a = ActivityOf(c.from);
    const ActivityId b = ActivityOf(c.to);
    if (a == b) {
      if (ArcLength(model, c) > 0) return false;
      continue;
    }
    out[a].push_back(b);
    ++indegree[b];
  }
  std::vector<ActivityId> stack;
  for (ActivityId a = 0; a < n; ++a) {
    if (indegree[a] == 0) stack.push_back(a);
  }
  int visited = 0;
  while (!stack.empty()) {
    const ActivityId a = stack.back();
    stack.pop_back();
    ++visited;
    for (ActivityId b : out[a]) {
      if (--indegree[b] == 0) stack.push_back(b);
    }
  }
  return visited == n;
}

TabuSearchResult RunTabuSearch(const Model& model, const Schedule& initial,
                               const TabuSearchOptions& options) {
  const Clock::time_point start_time = Clock::now();
  ROVERLOOP_CHECK(IsSequencingModel(model));
  ROVERLOOP_CHECK(initial.start.size() == model.activities.size());
  SequenceTabuSearch search(model, options);
  if (!search.Load(initial)) {
    TabuSearchResult result;
    result.schedule = initial;
    return result;
  }
  TabuSearchResult result = search.Run(start_time);
  ROVERLOOP_CHECK(result.schedule.makespan <= CalcMakespan(model, initial.start));
  return result;
}

}  // namespace roverloop::core
