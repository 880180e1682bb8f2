#include "core/tabu_search.h"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <utility>
#include <vector>

#include "core/check.h"
#include "core/random.h"
#include "core/sequence_graph.h"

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
      : options_(options),
        graph_(model),
        n_(graph_.num_activities()),
        prng_(Prng::DeriveSeed(options.seed, 2)) {
    // Tenure of Zhang et al. (2007): L = 10 + n/m, drawn in [L, 1.4 L].
    size_t largest = 0;
    int used = 0;
    for (const UnaryResource& resource : model.unary_resources) {
      largest = std::max(largest, resource.activities.size());
      if (!resource.activities.empty()) ++used;
    }
    if (used > 0) {
      tenure_min_ = 10 + static_cast<int>(largest) / used;
      tenure_max_ = tenure_min_ + (4 * tenure_min_) / 10;
    }
  }

  // Reads the sequences from `initial` and evaluates them; false when their graph has
  // a cycle.
  bool Load(const Schedule& initial);

  // Runs the search from the loaded sequences.
  TabuSearchResult Run(Clock::time_point start_time);

 private:
  // The sequence of resource r.
  const std::vector<ActivityId>& Sequence(int r) const { return graph_.sequences()[r]; }
  // Applies `move` to the sequences and evaluates it into trial_ from current_.
  bool ApplyAndEvaluate(const Move& move) {
    graph_.MoveInSequence(move.resource, move.from, move.to);
    return graph_.EvaluateMove(move.resource, move.from, move.to, current_, &trial_);
  }
  void Undo(const Move& move) { graph_.MoveInSequence(move.resource, move.to, move.from); }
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
  Time& TabuEntry(ActivityId before, ActivityId after) {
    const int r = graph_.resource_of(before);
    return tabu_[r][static_cast<size_t>(graph_.local_of(before) * static_cast<int>(Sequence(r).size()) +
                                        graph_.local_of(after))];
  }
  Time TabuEntry(ActivityId before, ActivityId after) const {
    const int r = graph_.resource_of(before);
    return tabu_[r][static_cast<size_t>(graph_.local_of(before) * static_cast<int>(Sequence(r).size()) +
                                        graph_.local_of(after))];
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

  const TabuSearchOptions& options_;
  SequenceGraph graph_;
  const int n_;
  Prng prng_;
  int tenure_min_ = 10;
  int tenure_max_ = 14;

  // The current solution: the graph's sequences and their evaluation.
  SequenceEvaluation current_;
  SequenceEvaluation trial_;
  // tabu_[r][before * k + after]: the iteration until which `before` may not be put
  // back in front of `after` on resource r.
  std::vector<std::vector<Time>> tabu_;
  int64_t iteration_ = 0;
  std::vector<std::vector<ActivityId>> best_seq_;

  // Scratch.
  std::vector<ActivityId> path_;
  std::vector<char> machine_link_;
  std::vector<Move> moves_;
  std::vector<ActivityId> segment_;
  std::vector<Time> segment_head_;
};

bool SequenceTabuSearch::Load(const Schedule& initial) {
  graph_.LoadSequences(initial.start);
  tabu_.clear();
  for (const std::vector<ActivityId>& seq : graph_.sequences()) {
    tabu_.emplace_back(seq.size() * seq.size(), Time{0});
  }
  return graph_.Evaluate(&current_);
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
    const ActivityId next = graph_.MachineNext(a);
    if (next >= 0) {
      const Time length = graph_.duration(a) + graph_.Setup(a, next);
      if (head[a] + length == head[next] && tail[a] == length + tail[next]) {
        machine_link_.push_back(1);
        a = next;
        continue;
      }
    }
    ActivityId lag_next = -1;
    for (const SequenceGraph::Arc& arc : graph_.out_arcs(a)) {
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
      const int r = graph_.resource_of(path_[begin]);
      const int lo = graph_.position(path_[begin]);
      const int hi = graph_.position(path_[end]);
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
  const std::vector<ActivityId>& seq = Sequence(move.resource);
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
    Time h = graph_.FixedHead(x, current_);
    if (before >= 0) h = std::max(h, before_head + graph_.duration(before) + graph_.Setup(before, x));
    segment_head_[i] = h;
    before = x;
    before_head = h;
  }
  Time estimate = 0;
  ActivityId after = next;
  Time after_tail = next >= 0 ? current_.tail[next] : 0;
  for (size_t i = k; i-- > 0;) {
    const ActivityId x = segment_[i];
    Time t = graph_.FixedTail(x, current_);
    if (after >= 0) t = std::max(t, graph_.duration(x) + graph_.Setup(x, after) + after_tail);
    estimate = std::max(estimate, segment_head_[i] + t);
    after = x;
    after_tail = t;
  }
  return estimate;
}

// A move re-creates the arcs between the moved activity u and those it passes:
// forward, x before u for every x passed; backward, u before every x passed.
bool SequenceTabuSearch::IsTabu(const Move& move) const {
  const std::vector<ActivityId>& seq = Sequence(move.resource);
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
  const std::vector<ActivityId>& seq = Sequence(move.resource);
  const ActivityId u = seq[move.to];
  if (move.from < move.to) {
    for (int p = move.from; p < move.to; ++p) TabuEntry(u, seq[p]) = until;
  } else {
    for (int p = move.to + 1; p <= move.from; ++p) TabuEntry(seq[p], u) = until;
  }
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
    if (ApplyAndEvaluate(move) && (!tabu || trial_.makespan < best_makespan)) {
      accept(move);
      return true;
    }
    Undo(move);
  }
  // Every move is tabu: make a random one (TSAB makes the oldest; either breaks the
  // deadlock).
  const size_t first = static_cast<size_t>(
      prng_.UniformInt(0, static_cast<int64_t>(moves_.size()) - 1));
  for (size_t i = 0; i < moves_.size(); ++i) {
    const Move& move = moves_[(first + i) % moves_.size()];
    if (ApplyAndEvaluate(move)) {
      accept(move);
      return true;
    }
    Undo(move);
  }
  return false;
}

void SequenceTabuSearch::Perturb(int count) {
  for (int i = 0; i < count; ++i) {
    CollectMoves();
    if (moves_.empty()) return;
    const Move& move = moves_[static_cast<size_t>(
        prng_.UniformInt(0, static_cast<int64_t>(moves_.size()) - 1))];
    if (ApplyAndEvaluate(move)) {
      std::swap(current_, trial_);
    } else {
      Undo(move);
    }
  }
}

void SequenceTabuSearch::RestoreBest() {
  graph_.SetSequences(best_seq_);
  ROVERLOOP_CHECK(graph_.Evaluate(&current_));
  ClearTabu();
}

TabuSearchResult SequenceTabuSearch::Run(Clock::time_point start_time) {
  TabuSearchResult result;
  best_seq_ = graph_.sequences();
  Time best_makespan = current_.makespan;
  result.seconds_to_best = SecondsSince(start_time);
  int64_t since_best = 0;
  int64_t since_phase_best = 0;
  Time phase_best = best_makespan;
  int failures = 0;
  while (n_ > 0 && iteration_ < options_.max_iterations && since_best < options_.max_stall) {
    if (options_.target_makespan > 0 && best_makespan <= options_.target_makespan) break;
    // Checked every move: on a 200 x 50 job shop one move takes milliseconds, and a
    // check every 128 moves overran a 10 s limit by 1.6 s.
    if (options_.time_limit_s > 0.0 && SecondsSince(start_time) >= options_.time_limit_s) {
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
      best_seq_ = graph_.sequences();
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
  graph_.CheckSchedule(current_.head);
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
      if (CalcArcLength(model, c) > 0) return false;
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
