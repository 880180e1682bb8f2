#include "core/esta.h"

#include <algorithm>
#include <limits>
#include <set>
#include <span>
#include <tuple>

#include "core/check.h"
#include "core/reservoir.h"

namespace roverloop::core {
namespace {

constexpr Time kForced = std::numeric_limits<Time>::min();

// The rank of a conflict (its resource and its options [first, last)); lower first.
// What ranking a conflict reads: the schedule, and whether the model's unary
// orderings anchor cumulative uses (RunEsta's lookahead).
struct RankContext {
  const PartialOrderSchedule* pos = nullptr;
  bool lookahead = false;
};
using ConflictRank = Time (*)(const RankContext& context, int resource, const Precedence* first,
                              const Precedence* last);

// The conflicts of one earliest-start schedule, flat: conflict c owns
// options[begin[c] .. begin[c + 1]). With a rank, only the first conflict of least rank
// is kept (as conflict 0) while all are counted: choosing one conflict needs no list of
// all of them, which grows with the square of a resource's activities when its
// activities pile up at the same earliest times.
struct ConflictSet {
  std::vector<Precedence> options;
  std::vector<int> begin{0};
  std::vector<int> resource;  // ResourceIndex: unary, then cumulative, then reservoirs
  ConflictRank rank = nullptr;  // none: keep every conflict
  const RankContext* context = nullptr;
  Time best_rank = std::numeric_limits<Time>::max();
  /// With a rank: no later conflict can rank below this (the search may stop there).
  Time least_rank = std::numeric_limits<Time>::min();
  int64_t count = 0;
  /// A wall-clock cap on the scan (EstaOptions::deadline); past it the scan stops
  /// and `timed_out` says so.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  bool timed_out = false;

  int64_t size() const { return count; }
  // Nothing more to look for: the kept conflict cannot be beaten any more, or the
  // time is up (read every 4096 conflicts).
  bool settled() {
    if (!timed_out && (count & 4095) == 4095 && deadline != std::chrono::steady_clock::time_point::max()) {
      timed_out = std::chrono::steady_clock::now() >= deadline;
    }
    return timed_out || (rank && count > 0 && best_rank <= least_rank);
  }
  // A conflict of two options, ranked (with a rank) before it is stored.
  void AddPair(int resource_index, const Precedence& a, const Precedence& b) {
    if (rank) {
      const Precedence pair[2] = {a, b};
      AddRankedPair(resource_index, rank(*context, resource_index, pair, pair + 2), a, b);
      return;
    }
    options.push_back(a);
    options.push_back(b);
    Close(resource_index);
  }
  // A conflict of two options whose rank `r` is known (with a rank).
  void AddRankedPair(int resource_index, Time r, const Precedence& a, const Precedence& b) {
    const Precedence pair[2] = {a, b};
    AddRanked(resource_index, r, pair, pair + 2);
  }
  // A conflict of options [first, last) whose rank `r` is known (with a rank).
  void AddRanked(int resource_index, Time r, const Precedence* first, const Precedence* last) {
    ++count;
    if (r >= best_rank) return;
    best_rank = r;
    options.assign(first, last);
    begin.assign({0, static_cast<int>(last - first)});
    resource.assign(1, resource_index);
  }
  // Reads the clock every 4096 calls; true once the deadline has passed.
  bool PastDeadline(int64_t& calls) {
    if ((++calls & 4095) != 0 || deadline == std::chrono::steady_clock::time_point::max()) return timed_out;
    timed_out = timed_out || std::chrono::steady_clock::now() >= deadline;
    return timed_out;
  }
  void Close(int resource_index) {
    ++count;
    if (!rank) {
      begin.push_back(static_cast<int>(options.size()));
      resource.push_back(resource_index);
      return;
    }
    const int kept = begin.size() > 1 ? begin[1] : 0;
    const Time r = rank(*context, resource_index, options.data() + kept, options.data() + options.size());
    if (r < best_rank) {
      best_rank = r;
      options.erase(options.begin(), options.begin() + kept);
      begin.assign({0, static_cast<int>(options.size())});
      resource.assign(1, resource_index);
    } else {
      options.resize(static_cast<size_t>(kept));
    }
  }
  void Clear() {
    options.clear();
    begin.assign(1, 0);
    resource.clear();
    best_rank = std::numeric_limits<Time>::max();
    count = 0;
    timed_out = false;
  }
};

// What the last ranked sweep of one cumulative resource found (CollectCumulative): the
// earliest times it swept, and the peaks it reached with checkpoints between them (a
// state below the capacity, without sets), in order, each with the sweep's state after
// it and the sets sampled there.
struct CumulativeSweep {
  struct Peak {
    Time time = 0;
    size_t next = 0;       // the next use to start, in the sweep's order
    size_t ended = 0;      // uses ended by then, in order of earliest end
    int64_t demand = 0;    // of the uses active then
    int members = 0;       // [members, next peak's members) in `members`
    int mcs = 0;           // its sets: [mcs, mcs_end) in mcs_begin
    int mcs_end = 0;
    int last_peak = -1;    // the last entry at or before it that is a peak, or -1
  };
  std::vector<Time> from;  // the uses' earliest starts and ends as swept (empty: never)
  std::vector<Time> to;
  std::vector<int> by_start;  // the uses by earliest start, and by earliest end
  std::vector<int> by_end;
  std::vector<int> order;     // those that hold the resource, by earliest start
  std::vector<Peak> peaks;
  std::vector<int> members;       // each peak's members by decreasing demand
  std::vector<int> mcs_members;   // the sets' members, flat
  std::vector<int> mcs_begin{0};  // set m is mcs_members[mcs_begin[m] .. mcs_begin[m + 1])
  bool complete = false;          // the sweep reached the last use

  // Keeps the peaks before `time` only.
  void Truncate(Time time) {
    complete = false;
    size_t keep = 0;
    while (keep < peaks.size() && peaks[keep].time < time) ++keep;
    if (keep == peaks.size()) return;
    members.resize(static_cast<size_t>(peaks[keep].members));
    mcs_begin.resize(static_cast<size_t>(peaks[keep].mcs) + 1);
    mcs_members.resize(static_cast<size_t>(mcs_begin.back()));
    peaks.resize(keep);
  }
  // A peak, or (checkpoint) a state of the sweep below the capacity, kept so that a
  // later sweep need not start again before it; `peak`: the uses active then.
  void Open(Time time, size_t next, size_t ended, int64_t demand, const std::vector<int>& peak,
            bool checkpoint = false) {
    const int set = static_cast<int>(mcs_begin.size()) - 1;
    const int last_peak = checkpoint ? (peaks.empty() ? -1 : peaks.back().last_peak) : static_cast<int>(peaks.size());
    peaks.push_back({time, next, ended, demand, static_cast<int>(members.size()), set, set, last_peak});
    members.insert(members.end(), peak.begin(), peak.end());
  }
  // The members of entry k.
  std::span<const int> Members(size_t k) const {
    const size_t first = static_cast<size_t>(peaks[k].members);
    const size_t last = k + 1 < peaks.size() ? static_cast<size_t>(peaks[k + 1].members) : members.size();
    return std::span<const int>(members).subspan(first, last - first);
  }
  std::span<const int> Set(int m) const {
    const size_t first = static_cast<size_t>(mcs_begin[static_cast<size_t>(m)]);
    return std::span<const int>(mcs_members).subspan(first, static_cast<size_t>(mcs_begin[static_cast<size_t>(m) + 1]) - first);
  }
  void AddSet(const std::vector<int>& mcs) {
    mcs_members.insert(mcs_members.end(), mcs.begin(), mcs.end());
    mcs_begin.push_back(static_cast<int>(mcs_members.size()));
    ++peaks.back().mcs_end;
  }
};

// Scratch reused across the steps of a pass.
struct Scratch {
  std::vector<int> order;
  // Per resource (in the shared numbering), its items in the order of the last step:
  // one step moves few of them, so the next sort starts nearly sorted.
  std::vector<std::vector<int>> sorted;
  std::vector<std::vector<int>> sorted_end;  // cumulative uses by earliest end
  std::vector<std::vector<int>> latest_first;  // cumulative uses by latest start
  std::vector<std::vector<int>> reservoir_events;  // per reservoir, its events by time
  std::vector<Time> key_start;
  std::vector<Time> key_end;
  std::vector<int> active;
  std::vector<int> peak;
  std::vector<int> merged;
  std::vector<int> last_position;
  std::vector<uint8_t> gap;
  std::vector<uint8_t> may_cross;  // per cumulative resource (CumulativeDeadEnd)
  std::vector<bool> may_bind;  // per cumulative resource (CalcCapacityMayBind); empty: all may
  std::set<std::vector<int>> seen_mcs;
  std::vector<int> mcs;
  std::vector<Precedence> options;  // CollectCumulative: one set's options
  std::vector<ReservoirEvent> events;  // CollectReservoir: one reservoir's consumptions
  std::vector<CumulativeSweep> sweeps;  // per cumulative resource
  bool reuse_sweeps = false;            // EstaOptions::reuse_sweeps
  bool skip_rows = false;  // EstaOptions::skip_unforced_rows, where capacity conflicts come first
  std::vector<int> peak_sets;           // CollectCumulative: one peak's sets, flat
  std::vector<int> peak_set_begin;
};

// Resources are numbered in one space: unary ones, then cumulative ones, then reservoirs.
int CumulativeIndex(const Model& model, size_t r) {
  return static_cast<int>(model.unary_resources.size() + r);
}
int ReservoirIndex(const Model& model, size_t r) {
  return static_cast<int>(model.unary_resources.size() + model.cumulative_resources.size() + r);
}
bool IsUnary(const Model& model, int resource) {
  return static_cast<size_t>(resource) < model.unary_resources.size();
}
// The capacity of a cumulative resource in the shared numbering (0 for the others).
int64_t CumulativeCapacity(const Model& model, int resource) {
  const size_t r = static_cast<size_t>(resource) - model.unary_resources.size();
  return r < model.cumulative_resources.size() ? model.cumulative_resources[r].capacity : 0;
}

// Whether cumulative resource `r` can be over its capacity in some schedule (Scratch::may_bind).
bool MayBind(const Scratch& scratch, size_t r) {
  return r >= scratch.may_bind.size() || scratch.may_bind[r];
}

// Sorts `order` (a permutation of 0 .. n-1, or empty the first time) by `less`, a
// strict total order: the result does not depend on where it starts. From the order
// of the previous step an insertion sort costs the items that moved.
// Returns the positions [first, last) that changed (all of them after a full sort).
// With `from`, the items before it are in place and precede all the others.
struct Span {
  size_t first = 0;
  size_t last = 0;
};
template <typename Less>
Span SortFromLast(std::vector<int>& order, size_t n, Less less, size_t from = 0) {
  if (order.size() != n) {
    order.resize(n);
    for (size_t i = 0; i < n; ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(), less);
    return {0, n};
  }
  Span changed{n, 0};
  for (size_t i = std::max<size_t>(from, 1); i < n; ++i) {
    const int item = order[i];
    if (!less(item, order[i - 1])) continue;
    size_t j = i;
    for (; j > 0 && less(item, order[j - 1]); --j) order[j] = order[j - 1];
    order[j] = item;
    changed.first = std::min(changed.first, j);
    changed.last = i + 1;
  }
  if (changed.first > changed.last) changed.first = changed.last;
  return changed;
}

std::vector<int>& SortedOf(Scratch& scratch, int resource) {
  if (scratch.sorted.size() <= static_cast<size_t>(resource)) scratch.sorted.resize(static_cast<size_t>(resource) + 1);
  return scratch.sorted[static_cast<size_t>(resource)];
}

Time Setup(const UnaryResource& r, size_t i, size_t j) {
  if (!r.has_setups()) return 0;
  return r.setup_matrix[static_cast<size_t>(r.setup_class[i])][static_cast<size_t>(r.setup_class[j])];
}

// Two activities i and j of a unary resource conflict when, in the earliest-start
// schedule, neither `i then j` nor `j then i` holds with its setup time (SP-PCP, Oddi
// et al. 2009). The two precedences that resolve it go in `options`.
bool UnaryPairConflicts(const UnaryResource& r, size_t i, size_t j, Time start_i, Time end_i,
                        Time start_j, Time end_j, Precedence options[2]) {
  const Time ij = Setup(r, i, j);
  const Time ji = Setup(r, j, i);
  if (end_i + ij <= start_j || end_j + ji <= start_i) return false;
  const ActivityId x = r.activities[i];
  const ActivityId y = r.activities[j];
  options[0] = {EndOf(x), StartOf(y), ij};
  options[1] = {EndOf(y), StartOf(x), ji};
  return true;
}

Time Slack(const PartialOrderSchedule& pos, const Precedence& p) {
  return pos.ub(p.to) - pos.lb(p.from) - p.lag;
}

// 0 when no option of the conflict is feasible, else 1.
Time RankFeasible(const RankContext& context, int, const Precedence* first, const Precedence* last) {
  for (const Precedence* p = first; p != last; ++p) {
    if (Slack(*context.pos, *p) >= 0) return 1;
  }
  return 0;
}

// Most constrained conflict: the one whose best ordering keeps the least slack; one
// with a single feasible ordering comes first (Cesta et al. 2002, sec. 4). `best` is
// the largest slack of the conflict's orderings, `feasible` how many keep one >= 0.
Time UrgencyOf(const RankContext& context, int resource, Time best, int feasible) {
  if (feasible == 1) return kForced;
  // Where unary orderings anchor cumulative uses (the arm and the carried legs),
  // conflicts of a capacity above one go first: levelled by use orderings, they
  // keep the arm from committing to orders that cross more legs than the capacity
  // holds, a dead end the lookahead below cannot always see (measured: 11 of 50
  // generated robot scenarios solved without this, 50 of 50 with it). Capacity one
  // needs no such priority: PostImpliedUseOrders settles it with each arm order.
  const Model& model = context.pos->model();
  if (context.lookahead && !IsUnary(model, resource) && CumulativeCapacity(model, resource) > 1) {
    return kForced + 1;
  }
  return best;
}

Time RankUrgency(const RankContext& context, int resource, const Precedence* first, const Precedence* last) {
  Time best = std::numeric_limits<Time>::min();
  int feasible = 0;
  for (const Precedence* p = first; p != last; ++p) {
    const Time slack = Slack(*context.pos, *p);
    if (slack >= 0) ++feasible;
    best = std::max(best, slack);
  }
  return UrgencyOf(context, resource, best, feasible);
}

// Every conflicting pair of a unary resource, in collection order. Scanning in order
// of earliest start, a later activity that starts after i's end plus i's largest setup
// cannot conflict with i, nor can any after it.
void CollectUnary(const PartialOrderSchedule& pos, const UnaryResource& r, int index,
                  const std::vector<Time>& largest_setup, Scratch& scratch, ConflictSet& out) {
  const size_t n = r.activities.size();
  auto& start = scratch.key_start;
  auto& end = scratch.key_end;
  start.resize(n);
  end.resize(n);
  for (size_t i = 0; i < n; ++i) {
    start[i] = pos.lb(StartOf(r.activities[i]));
    end[i] = pos.lb(EndOf(r.activities[i]));
  }
  std::vector<int>& order = SortedOf(scratch, index);
  SortFromLast(order, n, [&](int a, int b) { return start[a] != start[b] ? start[a] < start[b] : a < b; });
  Precedence options[2];
  for (size_t oi = 0; oi < n; ++oi) {
    const size_t i = static_cast<size_t>(order[oi]);
    const Time reach = end[i] + (largest_setup.empty() ? 0 : largest_setup[i]);
    for (size_t oj = oi + 1; oj < n; ++oj) {
      const size_t j = static_cast<size_t>(order[oj]);
      if (start[j] >= reach) break;
      if (!UnaryPairConflicts(r, i, j, start[i], end[i], start[j], end[j], options)) continue;
      out.AddPair(index, options[0], options[1]);
      if (out.settled()) return;
    }
  }
}

// The most urgent conflict of one unary resource, kept up to date from step to step of
// a pass. In the earliest-start order, the row of activity i holds its pairs with the
// activities after it that start before i's end plus its largest setup (the only ones
// that can conflict with it), and the row keeps its first pair of least rank. A step
// moves the bounds of a few activities (the network's change log says which); a row
// is ranked again only when its own activity moved or one that moved starts, before
// or after, inside its window, and only when the scan reaches it. The chosen conflict
// is that of a full scan: the first pair of least rank in collection order.
class UnaryConflicts {
 public:
  UnaryConflicts(const UnaryResource& r, int index, const std::vector<Time>& largest_setup)
      : r_(&r), index_(index), largest_setup_(&largest_setup) {
    for (Time setup : largest_setup) max_setup_ = std::max(max_setup_, setup);
    // The setups flat, by class, for the pair scan.
    if (r.has_setups()) {
      classes_ = r.setup_matrix.size();
      setup_.resize(classes_ * classes_);
      for (size_t a = 0; a < classes_; ++a) {
        for (size_t b = 0; b < classes_; ++b) setup_[a * classes_ + b] = r.setup_matrix[a][b];
      }
    }
  }

  // Every activity as moved (the first step, and after a retraction).
  void MoveAll() {
    fresh_ = true;
    extremes_known_ = false;
  }

  // False when no pair of the resource can have a single feasible ordering: the least
  // latest start comes at least the largest setup after the largest earliest end, so
  // every ordering keeps a slack >= 0. Between two MoveAll() the bounds only tighten
  // (posting moves earliest times later and latest times earlier), so the two extremes
  // are kept from the moves alone (Moved).
  bool MayForce(const PartialOrderSchedule& pos) {
    if (!extremes_known_) {
      least_latest_start_ = std::numeric_limits<Time>::max();
      largest_earliest_end_ = std::numeric_limits<Time>::min();
      for (size_t i = 0; i < r_->activities.size(); ++i) {
        const Bounds b = Read(pos, i);
        least_latest_start_ = std::min(least_latest_start_, b.latest_start);
        largest_earliest_end_ = std::max(largest_earliest_end_, b.end);
      }
      extremes_known_ = true;
    }
    return r_->activities.size() > 1 && least_latest_start_ - largest_earliest_end_ - max_setup_ < 0;
  }

  // Activity `i` (an index into the resource's activities) may have moved: the bounds
  // of `p`, its start or its end, changed.
  void Moved(const PartialOrderSchedule& pos, int i, PointId p) {
    if (extremes_known_) {
      if (IsStart(p)) {
        least_latest_start_ = std::min(least_latest_start_, pos.ub(p));
      } else {
        largest_earliest_end_ = std::max(largest_earliest_end_, pos.lb(p));
      }
    }
    if (fresh_ || moved_flag_[static_cast<size_t>(i)]) return;
    moved_flag_[static_cast<size_t>(i)] = 1;
    moved_.push_back(i);
  }

  // Offers the rows' best pairs to `out` (ranked) in collection order, ranking the rows
  // that need it, until `out` is settled.
  void Collect(const PartialOrderSchedule& pos, ConflictSet& out) {
    ROVERLOOP_CHECK(out.rank == RankUrgency);  // the rows rank their pairs with it
    if (fresh_) {
      Rebuild(pos);
    } else if (!moved_.empty()) {
      Update(pos);
    }
    // No row changed since the last full scan: its first row of least rank stands.
    if (!touched_) {
      if (best_ >= 0) Offer(static_cast<size_t>(best_), out);
      return;
    }
    // The first row of least rank, then offered alone: what offering every row in turn
    // would keep. The scan stops at a row ranked at or below out.least_rank (kForced):
    // offered, it would settle `out`, and no later row of the resource ranks below it.
    // When no ordering can be forced, a row's pairs rank above LeastRank: a dirty row
    // whose bound is at least the best rank so far cannot be first, and is left
    // dirty for a later scan.
    const bool bounded = !MayForce(pos);
    best_ = -1;
    Time best_rank = std::numeric_limits<Time>::max();
    int64_t rows = 0;  // rows with a pair: each counts as a conflict offered
    bool timed_out = false;
    for (size_t p = 0; p < key_.size(); ++p) {
      // A clean row that cannot be first, or a row without a pair, read in sequence.
      if (key_[p] >= best_rank) {
        rows += key_[p] != kNoPairKey;
        continue;
      }
      const size_t i = static_cast<size_t>(order_[p]);
      if (dirty_[i] && bounded && best_ >= 0 && LeastRank(p) >= best_rank) continue;
      if (dirty_[i] && !RankRow(p, out)) {
        timed_out = true;
        break;
      }
      if (partner_[i] < 0) continue;
      ++rows;
      if (rank_[i] >= best_rank) continue;
      best_ = static_cast<int>(i);
      best_rank = rank_[i];
      if (best_rank <= out.least_rank) break;
    }
    if (best_ >= 0) {
      out.count += rows - 1;
      Offer(static_cast<size_t>(best_), out);
    }
    touched_ = timed_out || out.timed_out;
  }

 private:
  // Offers row i's pair (it has one) to `out`, building its options only when they
  // would be kept.
  void Offer(size_t i, ConflictSet& out) const {
    if (rank_[i] >= out.best_rank) {
      ++out.count;
      return;
    }
    const size_t j = static_cast<size_t>(partner_[i]);
    Precedence options[2];
    UnaryPairConflicts(*r_, i, j, now_[i].start, now_[i].end, now_[j].start, now_[j].end, options);
    out.AddRankedPair(index_, rank_[i], options[0], options[1]);
  }

 private:
  struct Bounds {
    Time start = 0;         // lb of the start
    Time end = 0;           // lb of the end
    Time latest_start = 0;  // ub of the start
    bool operator==(const Bounds&) const = default;
  };

  Time LargestSetup(size_t i) const { return largest_setup_->empty() ? 0 : (*largest_setup_)[i]; }
  // Below every rank of the row at position p when no ordering is forced: a partner j
  // starts before the row's reach, so the slack of j then the row's activity i,
  // ub(start i) - end j - setup(j, i), is above ub(start i) - reach - longest - largest setup.
  Time LeastRank(size_t p) const { return row_[p].bounds.latest_start - row_[p].reach - longest_ - max_setup_; }
  Time Reach(size_t i) const { return now_[i].end + LargestSetup(i); }
  Bounds Read(const PartialOrderSchedule& pos, size_t i) const {
    const ActivityId a = r_->activities[i];
    return {pos.lb(StartOf(a)), pos.lb(EndOf(a)), pos.ub(StartOf(a))};
  }
  // With `from`, the rows before it kept their starts and precede the others.
  Span Sort(size_t from = 0) {
    return SortFromLast(order_, now_.size(), [&](int a, int b) {
      return now_[a].start != now_[b].start ? now_[a].start < now_[b].start : a < b;
    }, from);
  }
  // The bounds in the order at positions [span.first, span.last), for the pair scans to
  // read in sequence.
  void Lay(Span span) {
    row_.resize(order_.size());
    position_.resize(order_.size());
    key_.resize(order_.size());
    for (size_t p = span.first; p < span.last; ++p) {
      const size_t i = static_cast<size_t>(order_[p]);
      position_[i] = static_cast<int>(p);
      row_[p] = {now_[i], Reach(i), classes_ > 0 ? static_cast<size_t>(r_->setup_class[i]) : 0};
      key_[p] = KeyOf(i);
    }
  }
  // What the scan reads for row i: kDirtyKey when it must be ranked, kNoPairKey when it
  // has no pair, else its rank (kept below kNoPairKey).
  static constexpr Time kDirtyKey = std::numeric_limits<Time>::min();
  static constexpr Time kNoPairKey = std::numeric_limits<Time>::max();
  Time KeyOf(size_t i) const {
    if (dirty_[i] != kClean) return kDirtyKey;
    return partner_[i] < 0 ? kNoPairKey : std::min(rank_[i], kNoPairKey - 1);
  }
  void Rekey(size_t i) { key_[static_cast<size_t>(position_[i])] = KeyOf(i); }

  void Rebuild(const PartialOrderSchedule& pos) {
    const size_t n = r_->activities.size();
    fresh_ = false;
    touched_ = true;
    now_.resize(n);
    dirty_.assign(n, kRankAll);
    ranked_at_.assign(n, 0);
    moved_at_.assign(n, 0);
    log_.clear();
    log_floor_ = ++stamp_;
    rank_.assign(n, 0);
    partner_.assign(n, -1);
    moved_flag_.assign(n, 0);
    moved_.clear();
    span_ = 0;
    longest_ = 0;
    for (size_t i = 0; i < n; ++i) {
      now_[i] = Read(pos, i);
      span_ = std::max(span_, Reach(i) - now_[i].start);
      longest_ = std::max(longest_, now_[i].end - now_[i].start);  // durations are fixed
    }
    Sort();
    Lay({0, order_.size()});
  }

  // Re-reads the moved activities, re-sorts, and marks the rows they can affect.
  void Update(const PartialOrderSchedule& pos) {
    changes_.clear();
    changed_rows_.clear();
    bool resort = false;
    // Earliest starts only move later between two MoveAll(): the rows before the first
    // that moved keep their places.
    size_t first_moved = order_.size();
    ++stamp_;
    // The log of moves serves rows ranked since log_floor_; kept to a few per activity.
    if (log_.size() > 8 * now_.size() + 1024) {
      log_.clear();
      log_floor_ = stamp_;
    }
    for (int m : moved_) {
      const size_t i = static_cast<size_t>(m);
      moved_flag_[i] = 0;
      const Bounds b = Read(pos, i);
      if (b == now_[i]) continue;
      changes_.push_back({now_[i].start, b.start});
      changed_rows_.push_back(static_cast<int>(i));
      touched_ = true;
      if (b.start != now_[i].start) {
        resort = true;
        first_moved = b.start > now_[i].start ? std::min(first_moved, static_cast<size_t>(position_[i])) : 0;
      }
      now_[i] = b;
      span_ = std::max(span_, Reach(i) - b.start);
      dirty_[i] = kRankAll;
      moved_at_[i] = stamp_;
      log_.push_back({stamp_, static_cast<int>(i)});
    }
    moved_.clear();
    // Only the positions the sort changed are laid again, and the rows whose bounds did.
    if (resort) Lay(Sort(first_moved));
    for (int m : changed_rows_) {
      const size_t p = static_cast<size_t>(position_[static_cast<size_t>(m)]);
      row_[p].bounds = now_[static_cast<size_t>(m)];
      row_[p].reach = Reach(static_cast<size_t>(m));
      key_[p] = kDirtyKey;
    }
    // When marking would visit more rows than there are, every row is marked: the
    // rows are ranked lazily anyway, as far as the scan goes.
    int64_t budget = static_cast<int64_t>(order_.size());
    // A row [start_i, reach_i) that held, or now holds, a moved start x.
    auto mark_around = [&](Time x) {
      auto it = std::lower_bound(row_.begin(), row_.end(), x - span_,
                                 [&](const Laid& row, Time t) { return row.bounds.start < t; });
      for (; it != row_.end() && it->bounds.start <= x && --budget > 0; ++it) {
        if (it->reach > x) Mark(static_cast<size_t>(order_[static_cast<size_t>(it - row_.begin())]));
      }
    };
    for (const auto& [old_start, new_start] : changes_) {
      mark_around(old_start);
      if (new_start != old_start) mark_around(new_start);
      if (budget <= 0) {
        for (size_t i = 0; i < dirty_.size(); ++i) Mark(i);
        return;
      }
    }
  }

  // Row i may have changed through its partners only.
  void Mark(size_t i) {
    if (dirty_[i] != kClean) return;
    dirty_[i] = kRankMoved;
    key_[static_cast<size_t>(position_[i])] = kDirtyKey;
  }

  // The rank of the pair at positions p < q, or kNoPair when they do not conflict; the
  // test is UnaryPairConflicts' and the rank RankUrgency's, from the bounds at hand.
  static constexpr Time kNoPair = std::numeric_limits<Time>::max();
  Time PairRank(size_t p, size_t q) const {
    const Bounds& x = row_[p].bounds;
    const Bounds& y = row_[q].bounds;
    Time setup_xy = 0;
    Time setup_yx = 0;
    if (classes_ > 0) {
      setup_xy = setup_[row_[p].setup_class * classes_ + row_[q].setup_class];
      setup_yx = setup_[row_[q].setup_class * classes_ + row_[p].setup_class];
    }
    if (x.end + setup_xy <= y.start || y.end + setup_yx <= x.start) return kNoPair;
    const Time ij = y.latest_start - x.end - setup_xy;
    const Time ji = x.latest_start - y.end - setup_yx;
    return (ij >= 0) + (ji >= 0) == 1 ? kForced : std::max(ij, ji);
  }

  // Ranks row p again when its own activity kept its bounds: its pairs with activities
  // that did not move since it was ranked keep their ranks and their relative order,
  // so its first pair of least rank is the old one (unless that partner moved) or a
  // pair with one that moved. False when that would not be cheaper than a full scan.
  bool RankMoved(size_t p) {
    const size_t i = static_cast<size_t>(order_[p]);
    const uint64_t since = ranked_at_[i];
    if (since < log_floor_) return false;
    if (partner_[i] >= 0 && moved_at_[static_cast<size_t>(partner_[i])] > since) return false;
    const Time reach = row_[p].reach;
    int best = partner_[i];
    Time best_rank = rank_[i];
    // The log is in Update order: the moves since the row was ranked are its tail.
    const auto tail = std::upper_bound(log_.begin(), log_.end(), since,
                                       [](uint64_t t, const std::pair<uint64_t, int>& e) { return t < e.first; });
    if (log_.end() - tail > 32) return false;
    for (auto it = tail; it != log_.end(); ++it) {
      const size_t j = static_cast<size_t>(it->second);
      const size_t q = static_cast<size_t>(position_[j]);
      if (q <= p || row_[q].bounds.start >= reach) continue;
      const Time rank = PairRank(p, q);
      if (rank == kNoPair) continue;
      if (best < 0 || rank < best_rank ||
          (rank == best_rank && q < static_cast<size_t>(position_[static_cast<size_t>(best)]))) {
        best = static_cast<int>(j);
        best_rank = rank;
      }
    }
    partner_[i] = best;
    rank_[i] = best_rank;
    ranked_at_[i] = stamp_;
    dirty_[i] = kClean;
    Rekey(i);
    return true;
  }

  // Ranks the row at position p of the order; false when the deadline passed. The
  // test is UnaryPairConflicts' and the rank RankUrgency's, from the bounds at hand.
  bool RankRow(size_t p, ConflictSet& out) {
    const size_t i = static_cast<size_t>(order_[p]);
    if (dirty_[i] == kRankMoved && RankMoved(p)) return true;
    ranked_at_[i] = stamp_;
    const Time reach = row_[p].reach;
    partner_[i] = -1;
    for (size_t q = p + 1; q < row_.size(); ++q) {
      if (row_[q].bounds.start >= reach) break;
      if (out.PastDeadline(pairs_)) return false;
      const Time rank = PairRank(p, q);
      if (rank == kNoPair) continue;
      if (partner_[i] < 0 || rank < rank_[i]) {
        partner_[i] = order_[q];
        rank_[i] = rank;
        if (rank == kForced) break;  // no later pair ranks below it
      }
    }
    dirty_[i] = kClean;
    Rekey(i);
    return true;
  }

  const UnaryResource* r_;
  int index_;
  const std::vector<Time>* largest_setup_;
  Time max_setup_ = 0;           // the largest of them
  bool extremes_known_ = false;  // MayForce: the two below hold
  Time least_latest_start_ = 0;
  Time largest_earliest_end_ = 0;
  bool fresh_ = true;
  bool touched_ = true;          // some row may have changed since the last full scan
  int best_ = -1;                // then: the first row of least rank, or -1: none
  Time span_ = 0;                // no row reaches further than this past its start
  Time longest_ = 0;             // the longest activity
  std::vector<Bounds> now_;      // by activity index, as last read
  std::vector<int> order_;       // by (earliest start, index)
  struct Laid {
    Bounds bounds;
    Time reach = 0;  // Reach of the activity
    size_t setup_class = 0;
  };
  std::vector<Laid> row_;        // now_, the reach and the setup class of order_[p], at p
  std::vector<Time> key_;        // KeyOf(order_[p]), at p
  // A row is clean, or must be ranked again because its partners may have moved, or
  // because its own activity did.
  static constexpr uint8_t kClean = 0, kRankMoved = 1, kRankAll = 2;
  std::vector<uint8_t> dirty_;
  std::vector<int> position_;    // by activity index: its position in order_
  uint64_t stamp_ = 0;           // counts Updates
  std::vector<uint64_t> moved_at_;   // by activity: the Update that last changed it
  std::vector<uint64_t> ranked_at_;  // by activity: the Update its row was ranked after
  std::vector<std::pair<uint64_t, int>> log_;  // (Update, activity) of each change
  uint64_t log_floor_ = 0;       // log_ holds every change after this Update
  std::vector<Time> rank_;       // the row's least rank
  std::vector<int> partner_;     // the row's first pair of that rank, or -1: no conflict
  std::vector<uint8_t> moved_flag_;
  std::vector<int> moved_;
  std::vector<std::pair<Time, Time>> changes_;  // (earliest start before, after)
  std::vector<int> changed_rows_;                // the activities of changes_
  int64_t pairs_ = 0;
  size_t classes_ = 0;           // setup classes (0: no setups)
  std::vector<Time> setup_;      // [class * classes_ + class]
};

// The unary trackers of a pass, fed from the schedule's change log.
class UnaryTrackers {
 public:
  UnaryTrackers(const Model& model, const std::vector<std::vector<Time>>& largest_setups) {
    resources_.reserve(model.unary_resources.size());
    members_.resize(model.activities.size());
    for (size_t r = 0; r < model.unary_resources.size(); ++r) {
      resources_.emplace_back(model.unary_resources[r], static_cast<int>(r), largest_setups[r]);
      const auto& activities = model.unary_resources[r].activities;
      for (size_t i = 0; i < activities.size(); ++i) {
        members_[static_cast<size_t>(activities[i])].push_back({static_cast<int>(r), static_cast<int>(i)});
      }
    }
  }
  // Reads the change log of `pos` (which must be on) into the trackers.
  void Sync(PartialOrderSchedule& pos) {
    if (pos.TakeChanges(changed_)) {
      for (UnaryConflicts& r : resources_) r.MoveAll();
      return;
    }
    for (PointId p : changed_) {
      if (p == kOrigin) continue;
      for (const auto& [r, i] : members_[static_cast<size_t>(ActivityOf(p))]) {
        resources_[static_cast<size_t>(r)].Moved(pos, i, p);
      }
    }
  }
  std::vector<UnaryConflicts>& resources() { return resources_; }

 private:
  std::vector<UnaryConflicts> resources_;
  std::vector<std::vector<std::pair<int, int>>> members_;  // by activity: (resource, index)
  std::vector<PointId> changed_;
};

// The most urgent Minimal Critical Set of one cumulative resource (RankUrgency), found
// while a scan ranks them otherwise: CumulativeDeadEnd's probe sweeps the schedule the
// next step's CollectAll would sweep again, so the probe keeps this for it.
struct CumulativeBest {
  bool any = false;  // the resource has a conflict
  Time rank = 0;
  std::vector<Precedence> options;
};

// Contention peaks of the earliest-start profile and Minimal Critical Sets sampled
// from them (Cesta, Oddi & Smith 2002, sec. 3). Peak members sorted by decreasing
// demand make the first over-committing prefix from any index minimal: dropping any
// member removes at least the demand of the last one added. With `urgent`, the first
// set of least RankUrgency is kept there as well.
//
// Ranked (by RankUrgency or RankFeasible), the sweep is incremental: which sets it
// samples depends on the uses' earliest times only, not on their latest ones, so the
// peaks of the last sweep (CumulativeSweep) that come before the earliest time any use
// moved from or to are the ones a new sweep would find there. Their sets are ranked
// again from the current bounds, and the sweep resumes from the last of them.
void CollectCumulative(const PartialOrderSchedule& pos, const CumulativeResource& r, int index,
                       McsSampling sampling, Scratch& scratch, ConflictSet& out,
                       CumulativeBest* urgent = nullptr) {
  if (urgent != nullptr) urgent->any = false;
  const size_t n = r.uses.size();
  // Ranked by RankUrgency or RankFeasible, a set's rank comes from its members' bounds
  // (the slack of a before b is ub(b's start) - lb(a's end)), and its options are laid
  // out only when it is kept.
  const bool by_urgency = out.rank == RankUrgency;
  const bool by_feasibility = out.rank == RankFeasible;
  CumulativeSweep* sweep = nullptr;
  if ((by_urgency || by_feasibility) && scratch.reuse_sweeps) {
    const size_t slot = static_cast<size_t>(index) - pos.model().unary_resources.size();
    if (scratch.sweeps.size() <= slot) scratch.sweeps.resize(slot + 1);
    sweep = &scratch.sweeps[slot];
  }
  // The uses' earliest starts and ends; with a sweep, those it swept are updated in
  // place, and `moved` is the earliest time a use moved from or to: peaks before it
  // stand, and when none moved, so do the orders.
  std::vector<Time>& from = sweep != nullptr ? sweep->from : scratch.key_start;
  std::vector<Time>& to = sweep != nullptr ? sweep->to : scratch.key_end;
  Time moved = std::numeric_limits<Time>::min();
  if (sweep != nullptr && from.size() == n) {
    moved = std::numeric_limits<Time>::max();
    for (size_t u = 0; u < n; ++u) {
      const Time f = pos.lb(r.uses[u].from);
      const Time t = pos.lb(r.uses[u].to);
      if (f == from[u] && t == to[u]) continue;
      moved = std::min({moved, f, t, from[u], to[u]});
      from[u] = f;
      to[u] = t;
    }
  } else {
    from.resize(n);
    to.resize(n);
    for (size_t u = 0; u < n; ++u) {
      from[u] = pos.lb(r.uses[u].from);
      to[u] = pos.lb(r.uses[u].to);
    }
  }
  // The uses that hold the resource by earliest start, and all of them by earliest
  // end, to keep the demand of those active at each time.
  std::vector<int>& sorted = sweep != nullptr ? sweep->by_start : SortedOf(scratch, index);
  if (scratch.sorted_end.size() <= static_cast<size_t>(index)) scratch.sorted_end.resize(static_cast<size_t>(index) + 1);
  std::vector<int>& by_end = sweep != nullptr ? sweep->by_end : scratch.sorted_end[static_cast<size_t>(index)];
  std::vector<int>& order = sweep != nullptr ? sweep->order : scratch.order;
  if (moved != std::numeric_limits<Time>::max()) {
    // The uses that start (end) before `moved` kept their times and precede the
    // others, in the order they had: only the rest is sorted again.
    const bool sorted_before = moved != std::numeric_limits<Time>::min() && sorted.size() == n && by_end.size() == n;
    auto before = [&](const std::vector<int>& list, const std::vector<Time>& key) {
      if (!sorted_before) return size_t{0};
      return static_cast<size_t>(std::partition_point(list.begin(), list.end(), [&](int u) { return key[u] < moved; }) -
                                 list.begin());
    };
    const size_t kept = before(sorted, from);
    SortFromLast(sorted, n, [&](int a, int b) { return from[a] != from[b] ? from[a] < from[b] : a < b; }, kept);
    order.resize(before(order, from));
    for (size_t k = kept; k < n; ++k) {
      const int u = sorted[k];
      if (r.uses[u].amount > 0 && to[u] > from[u]) order.push_back(u);
    }
    SortFromLast(by_end, n, [&](int a, int b) { return to[a] != to[b] ? to[a] < to[b] : a < b; }, before(by_end, to));
  }
  if (!out.rank) scratch.seen_mcs.clear();
  auto by_demand = [&](int a, int b) {
    return r.uses[a].amount != r.uses[b].amount ? r.uses[a].amount > r.uses[b].amount : a < b;
  };
  // The options of set `mcs`, every ordering of two members (a's end before b's start).
  auto& options = scratch.options;
  auto lay_options = [&](std::span<const int> mcs) {
    options.clear();
    for (int a : mcs) {
      for (int b : mcs) {
        if (a != b) options.push_back({r.uses[a].to, r.uses[b].from, 0});
      }
    }
  };
  auto emit = [&](std::span<const int> mcs) {
    if (!by_urgency && !by_feasibility) {
      // A repeated set ranks as its first copy and so is never kept over it: only a
      // full list needs them removed.
      if (!out.rank) {
        std::vector<int> key(mcs.begin(), mcs.end());
        std::sort(key.begin(), key.end());
        if (!scratch.seen_mcs.insert(key).second) return;
      }
      lay_options(mcs);
      out.options.insert(out.options.end(), options.begin(), options.end());
      out.Close(index);
      return;
    }
    Time best = std::numeric_limits<Time>::min();
    int feasible = 0;
    for (int b : mcs) {
      const Time latest_b = pos.ub(r.uses[b].from);
      for (int a : mcs) {
        if (a == b) continue;
        const Time slack = latest_b - to[a];
        if (slack >= 0) ++feasible;
        best = std::max(best, slack);
      }
    }
    const Time urgency = UrgencyOf(*out.context, index, best, feasible);
    const Time rank = by_urgency ? urgency : (feasible > 0 ? 1 : 0);
    const bool keep = rank < out.best_rank;
    const bool keep_urgent = urgent != nullptr && (!urgent->any || urgency < urgent->rank);
    if (keep || keep_urgent) lay_options(mcs);
    if (keep_urgent) {
      urgent->any = true;
      urgent->rank = urgency;
      urgent->options = options;
    }
    if (keep) {
      out.AddRanked(index, rank, options.data(), options.data() + options.size());
    } else {
      ++out.count;
    }
  };
  // The sweep's state: the next use to start, how many have ended, the demand of those
  // active, and the uses active at the last peak or checkpoint by decreasing demand
  // (`gather` brings them up to date).
  size_t next = 0;
  size_t ended = 0;
  int64_t demand = 0;
  auto& peak = scratch.peak;
  auto& started = scratch.active;
  auto& merged = scratch.merged;
  peak.clear();
  started.clear();
  // A use's position in the last peak (-1: not in it), and whether a peak member is
  // new or did not follow the one before it in the last peak: a linear sample whose
  // members all followed each other there is the same set as one emitted from the
  // last peak, which ranks as it, so it is skipped.
  auto& last_position = scratch.last_position;
  auto& gap = scratch.gap;
  if (sweep != nullptr) {
    if (moved != std::numeric_limits<Time>::max()) sweep->Truncate(moved);
    for (const CumulativeSweep::Peak& p : sweep->peaks) {
      for (int m = p.mcs; m < p.mcs_end; ++m) {
        emit(sweep->Set(m));
        if (out.settled()) return;
      }
    }
    if (sweep->complete) return;
  }
  // The sweep resumes from the state after the last peak or checkpoint kept, with the
  // positions of the last peak (needed only from here on).
  last_position.assign(n, -1);
  if (sweep != nullptr && !sweep->peaks.empty()) {
    const CumulativeSweep::Peak& p = sweep->peaks.back();
    next = p.next;
    ended = p.ended;
    demand = p.demand;
    peak.assign(sweep->members.begin() + p.members, sweep->members.end());
    if (p.last_peak >= 0) {
      const std::span<const int> last = sweep->Members(static_cast<size_t>(p.last_peak));
      for (size_t x = 0; x < last.size(); ++x) last_position[static_cast<size_t>(last[x])] = static_cast<int>(x);
    }
  }
  // The uses active at t, by decreasing demand, into `peak`: those that started since
  // the last gathering sorted and merged in, those that ended dropped (the order of
  // what is left does not depend on when it was gathered).
  auto gather = [&](Time t) {
    auto gone = [&](int u) { return to[u] <= t; };
    peak.erase(std::remove_if(peak.begin(), peak.end(), gone), peak.end());
    started.erase(std::remove_if(started.begin(), started.end(), gone), started.end());
    std::sort(started.begin(), started.end(), by_demand);
    merged.resize(peak.size() + started.size());
    std::merge(peak.begin(), peak.end(), started.begin(), started.end(), merged.begin(), by_demand);
    peak.swap(merged);
    started.clear();
  };
  // A checkpoint every few uses below the capacity: a step moves uses near the
  // frontier of the schedule, and the sweep before it need not be made again.
  constexpr size_t kCheckpointEvery = 8;
  size_t checkpoint = next;
  auto& mcs = scratch.mcs;
  for (size_t k = next; k < order.size(); ++k) {
    const Time t = from[order[k]];
    // Every use that ends by t started before it, so it was added already.
    for (; ended < n && to[by_end[ended]] <= t; ++ended) {
      const int u = by_end[ended];
      if (r.uses[u].amount > 0 && to[u] > from[u]) demand -= r.uses[u].amount;
    }
    started.push_back(order[k]);
    demand += r.uses[order[k]].amount;
    // Only the last use starting at t opens a peak, with all uses active at t.
    if (k + 1 < order.size() && from[order[k + 1]] == t) continue;
    if (demand <= r.capacity) {
      if (sweep != nullptr && k + 1 >= checkpoint + kCheckpointEvery) {
        gather(t);
        sweep->Open(t, k + 1, ended, demand, peak, /*checkpoint=*/true);
        checkpoint = k + 1;
      }
      continue;
    }
    gather(t);
    gap.resize(peak.size());
    for (size_t x = 0; x < peak.size(); ++x) {
      const int was = last_position[static_cast<size_t>(peak[x])];
      gap[x] = was < 0 || (x > 0 && last_position[static_cast<size_t>(peak[x - 1])] + 1 != was);
    }
    for (size_t x = 0; x < peak.size(); ++x) last_position[static_cast<size_t>(peak[x])] = static_cast<int>(x);
    // The peak's sets, all sampled before any is ranked, so that the sweep can keep them.
    if (sweep != nullptr) sweep->Open(t, k + 1, ended, demand, peak);
    auto& sets = scratch.peak_sets;  // without a sweep to keep them
    auto& set_begin = scratch.peak_set_begin;
    sets.clear();
    set_begin.assign(1, 0);
    for (size_t i = 0; i < peak.size(); ++i) {
      const size_t j_end = sampling == McsSampling::kQuadratic ? peak.size() : i + 2;
      bool any = false;
      for (size_t j = i + 1; j < j_end && j <= peak.size(); ++j) {
        mcs.assign(1, peak[i]);
        int64_t sum = r.uses[peak[i]].amount;
        if (sum > r.capacity) break;  // one use alone over capacity: no precedence helps
        bool repeated = sampling == McsSampling::kLinear && !gap[i];
        for (size_t m = j; m < peak.size(); ++m) {
          mcs.push_back(peak[m]);
          repeated = repeated && !gap[m];
          sum += r.uses[peak[m]].amount;
          if (sum > r.capacity) break;
        }
        if (sum <= r.capacity) break;
        any = true;
        if (repeated) continue;
        if (sweep != nullptr) {
          sweep->AddSet(mcs);
        } else {
          sets.insert(sets.end(), mcs.begin(), mcs.end());
          set_begin.push_back(static_cast<int>(sets.size()));
        }
      }
      if (!any) break;
    }
    if (sweep != nullptr) {
      const CumulativeSweep::Peak& p = sweep->peaks.back();
      for (int m = p.mcs; m < p.mcs_end; ++m) {
        emit(sweep->Set(m));
        if (out.settled()) return;
      }
      continue;
    }
    for (size_t m = 0; m + 1 < set_begin.size(); ++m) {
      emit(std::span<const int>(sets).subspan(static_cast<size_t>(set_begin[m]),
                                              static_cast<size_t>(set_begin[m + 1] - set_begin[m])));
      if (out.settled()) return;
    }
  }
  if (sweep != nullptr) sweep->complete = true;
}

// The first time the reservoir drops below its floor in the earliest-start schedule,
// with the one precedence that lets it recharge in time (ReservoirWalk::Wait, the
// producer/consumer reduction made exact under saturation; core/reservoir.h). It is
// sound for the order of consumptions in the current schedule, which later steps may
// change, so each pass re-simulates until no conflict is left.
void CollectReservoir(const PartialOrderSchedule& pos, const Reservoir& r, int index,
                      Scratch& scratch, ConflictSet& out) {
  const Model& model = pos.model();
  std::vector<int>& seq = SortedOf(scratch, index);
  if (r.transition_resource >= 0) {
    const UnaryResource& u = model.unary_resources[static_cast<size_t>(r.transition_resource)];
    // The visit order, from the one of the last call (SortFromLast): one step moves few.
    SortFromLast(seq, u.activities.size(), [&](int a, int b) {
      const ActivityId x = u.activities[static_cast<size_t>(a)], y = u.activities[static_cast<size_t>(b)];
      return std::make_tuple(pos.lb(StartOf(x)), pos.lb(EndOf(x)), x) <
             std::make_tuple(pos.lb(StartOf(y)), pos.lb(EndOf(y)), y);
    });
  }
  std::vector<ReservoirEvent>& events = scratch.events;
  MakeReservoirEvents(model, r, seq, [&](PointId p) { return pos.lb(p); }, events);
  // By time, ties in the order made (a stable sort), from the order of the last call.
  const size_t slot = static_cast<size_t>(index) - model.unary_resources.size() - model.cumulative_resources.size();
  if (scratch.reservoir_events.size() <= slot) scratch.reservoir_events.resize(slot + 1);
  std::vector<int>& by_time = scratch.reservoir_events[slot];
  SortFromLast(by_time, events.size(), [&](int a, int b) {
    const Time ta = events[static_cast<size_t>(a)].time, tb = events[static_cast<size_t>(b)].time;
    return ta != tb ? ta < tb : a < b;
  });
  ReservoirWalk level(r);
  for (int i : by_time) {
    const ReservoirEvent& e = events[static_cast<size_t>(i)];
    level.Take(e);
    if (!level.below_floor()) continue;
    // No option when nothing can recharge it in time: the conflict is a dead end.
    Precedence wait;
    if (level.Wait(e, &wait)) out.options.push_back(wait);
    out.Close(index);
    return;
  }
}

// False when no Minimal Critical Set of `r` can have a single feasible ordering (nor
// none): every latest start of a use comes after every earliest end, so every ordering
// of two uses keeps a slack >= 0.
bool MayForce(const PartialOrderSchedule& pos, const CumulativeResource& r) {
  Time latest_from = std::numeric_limits<Time>::max();
  Time earliest_to = std::numeric_limits<Time>::min();
  for (const ResourceUse& use : r.uses) {
    latest_from = std::min(latest_from, pos.ub(use.from));
    earliest_to = std::max(earliest_to, pos.lb(use.to));
  }
  return r.uses.size() > 1 && latest_from - earliest_to < 0;
}

// Every conflict into `out`; with `unary` (one per unary resource, for a ranked `out`),
// the unary conflicts come from those trackers, and with `cumulative` (one per
// cumulative resource, found by CumulativeDeadEnd on this very schedule, for an `out`
// ranked by RankUrgency) the cumulative ones from there.
void CollectAll(const PartialOrderSchedule& pos, McsSampling sampling,
                const std::vector<std::vector<Time>>& largest_setups, Scratch& scratch,
                ConflictSet& out, std::vector<UnaryConflicts>* unary = nullptr,
                const std::vector<CumulativeBest>* cumulative = nullptr) {
  out.Clear();
  const Model& model = pos.model();
  auto collect_cumulative = [&] {
    for (size_t r = 0; r < model.cumulative_resources.size() && !out.settled(); ++r) {
      if (!MayBind(scratch, r)) continue;
      if (cumulative != nullptr) {
        const CumulativeBest& best = (*cumulative)[r];
        if (best.any) {
          out.AddRanked(CumulativeIndex(model, r), best.rank, best.options.data(),
                        best.options.data() + best.options.size());
        }
        continue;
      }
      CollectCumulative(pos, model.cumulative_resources[r], CumulativeIndex(model, r), sampling,
                        scratch, out);
    }
  };
  // Where capacity conflicts rank just after forced ones (UrgencyOf's lookahead), a
  // unary conflict comes before such a conflict only when it is forced. When none can
  // be, the cumulative conflicts alone give the choice: the rows are not ranked (the
  // moves they miss are ranked at the next step that scans them), and the sweep stops
  // at the first conflict of that rank; only then is it checked that no capacity
  // conflict could be forced, and if one could, the sweep runs again in full.
  // Otherwise the scan starts again in collection order, which decides ties.
  bool cumulative_clear = false;
  if (unary != nullptr && out.rank == RankUrgency && scratch.skip_rows &&
      std::none_of(unary->begin(), unary->end(), [&](UnaryConflicts& u) { return u.MayForce(pos); })) {
    const Time least_rank = out.least_rank;
    out.least_rank = std::max(least_rank, kForced + 1);
    collect_cumulative();
    out.least_rank = least_rank;
    bool may_force = false;
    for (size_t r = 0; r < model.cumulative_resources.size() && !may_force; ++r) {
      may_force = MayBind(scratch, r) && MayForce(pos, model.cumulative_resources[r]);
    }
    if (out.size() > 0 && out.best_rank == kForced + 1 && may_force) {
      out.Clear();
      collect_cumulative();
    }
    if (out.size() > 0 && out.best_rank <= kForced + 1) return;
    // No capacity conflict at all: the scan below need not look for one again.
    cumulative_clear = out.size() == 0;
    out.Clear();
  }
  for (size_t r = 0; r < model.unary_resources.size() && !out.settled(); ++r) {
    if (unary != nullptr) {
      (*unary)[r].Collect(pos, out);
    } else {
      CollectUnary(pos, model.unary_resources[r], static_cast<int>(r), largest_setups[r], scratch, out);
    }
  }
  if (!cumulative_clear) collect_cumulative();
  // Reservoirs last, on a schedule whose resource orderings are settled, so that the
  // consumption order they simulate is the one that will be executed.
  if (out.size() > 0) return;
  for (size_t r = 0; r < model.reservoirs.size(); ++r) {
    CollectReservoir(pos, model.reservoirs[r], ReservoirIndex(model, r), scratch, out);
    if (out.size() > 0) return;
  }
}

// Whether some Minimal Critical Set of a cumulative resource has no feasible ordering
// left: posting an arm ordering that crosses two carried legs past the capacity walks
// into such a dead end (the crossed-ordering check of the seed paper, Fig. 5). When it
// returns false, `urgent` holds each resource's most urgent conflict (CollectAll's).
bool CumulativeDeadEnd(const PartialOrderSchedule& pos, McsSampling sampling, Scratch& scratch,
                       ConflictSet& probe, std::vector<CumulativeBest>& urgent) {
  const Model& model = pos.model();
  // Ranked 0 when no ordering is feasible: the first such conflict settles it.
  probe.rank = RankFeasible;
  probe.least_rank = 0;
  probe.Clear();
  urgent.resize(model.cumulative_resources.size());
  if (scratch.may_cross.empty()) {
    // A pair or a triangle over the capacity needs three largest amounts over it; the
    // amounts do not change within a pass.
    for (const CumulativeResource& r : model.cumulative_resources) {
      int64_t largest[3] = {0, 0, 0};
      for (const ResourceUse& use : r.uses) {
        if (use.amount > largest[2]) {
          largest[2] = use.amount;
          if (largest[2] > largest[1]) std::swap(largest[1], largest[2]);
          if (largest[1] > largest[0]) std::swap(largest[0], largest[1]);
        }
      }
      scratch.may_cross.push_back(largest[0] + largest[1] + largest[2] > r.capacity);
    }
  }
  for (size_t r = 0; r < model.cumulative_resources.size() && !probe.settled(); ++r) {
    urgent[r].any = false;
    if (!MayBind(scratch, r)) continue;
    CollectCumulative(pos, model.cumulative_resources[r], CumulativeIndex(model, r), sampling,
                      scratch, probe, &urgent[r]);
  }
  if (probe.settled()) return true;
  // Uses that must overlap in every schedule (neither can end before the other
  // starts) before they do in the earliest-start one: intervals that pairwise overlap
  // share a point (Helly), so a pair or a triangle of them over the capacity is a dead
  // end already.
  // Only uses whose latest start comes before some use's earliest end can be in such a
  // pair: sorted by latest start, each use's partners are a prefix of them.
  if (scratch.latest_first.size() < model.cumulative_resources.size()) {
    scratch.latest_first.resize(model.cumulative_resources.size());
  }
  for (size_t ri = 0; ri < model.cumulative_resources.size(); ++ri) {
    const CumulativeResource& r = model.cumulative_resources[ri];
    const size_t n = r.uses.size();
    if (!scratch.may_cross[ri] || !MayBind(scratch, ri)) continue;
    std::vector<int>& latest_first = scratch.latest_first[ri];
    auto must_overlap = [&](size_t a, size_t b) {
      const ResourceUse& x = r.uses[a];
      const ResourceUse& y = r.uses[b];
      return pos.ub(y.from) - pos.lb(x.to) < 0 && pos.ub(x.from) - pos.lb(y.to) < 0;
    };
    // From the order of the last call: few latest starts move between two.
    SortFromLast(latest_first, n, [&](int a, int b) {
      return pos.ub(r.uses[a].from) != pos.ub(r.uses[b].from) ? pos.ub(r.uses[a].from) < pos.ub(r.uses[b].from) : a < b;
    });
    for (size_t a = 0; a < n; ++a) {
      const Time end_a = pos.lb(r.uses[a].to);
      for (size_t kb = 0; kb < n && pos.ub(r.uses[latest_first[kb]].from) < end_a; ++kb) {
        const size_t b = static_cast<size_t>(latest_first[kb]);
        if (b == a || r.uses[a].amount + r.uses[b].amount <= 0 || !must_overlap(a, b)) continue;
        const int64_t pair = r.uses[a].amount + r.uses[b].amount;
        if (pair > r.capacity) return true;
        // The third use must start before both ends too.
        const Time end_ab = std::min(end_a, pos.lb(r.uses[b].to));
        for (size_t kc = 0; kc < n && pos.ub(r.uses[latest_first[kc]].from) < end_ab; ++kc) {
          const size_t c = static_cast<size_t>(latest_first[kc]);
          if (c == a || c == b) continue;
          if (pair + r.uses[c].amount > r.capacity && must_overlap(a, c) && must_overlap(b, c)) {
            return true;
          }
        }
      }
    }
  }
  return false;
}

// Per unary resource with setups, each activity's largest setup to any activity of the
// resource: the largest over the classes present, O(activities + classes^2).
std::vector<std::vector<Time>> CalcLargestSetups(const Model& model) {
  std::vector<std::vector<Time>> largest(model.unary_resources.size());
  for (size_t r = 0; r < model.unary_resources.size(); ++r) {
    const UnaryResource& res = model.unary_resources[r];
    if (!res.has_setups()) continue;
    const size_t classes = res.setup_matrix.size();
    std::vector<uint8_t> present(classes, 0);
    for (int c : res.setup_class) present[static_cast<size_t>(c)] = 1;
    std::vector<Time> of_class(classes, 0);
    for (size_t a = 0; a < classes; ++a) {
      for (size_t b = 0; b < classes; ++b) {
        if (present[b]) of_class[a] = std::max(of_class[a], res.setup_matrix[a][b]);
      }
    }
    largest[r].resize(res.activities.size(), 0);
    for (size_t i = 0; i < res.activities.size(); ++i) largest[r][i] = of_class[static_cast<size_t>(res.setup_class[i])];
  }
  return largest;
}

// For each time point, the uses of cumulative resources that begin or end at it.
struct AnchoredUse {
  const CumulativeResource* resource;
  const ResourceUse* use;
};
std::vector<std::vector<AnchoredUse>> CalcAnchoredUses(const Model& model) {
  std::vector<std::vector<AnchoredUse>> anchored(static_cast<size_t>(model.num_points()));
  for (const CumulativeResource& r : model.cumulative_resources) {
    for (const ResourceUse& use : r.uses) {
      anchored[static_cast<size_t>(use.from)].push_back({&r, &use});
      if (use.to != use.from) anchored[static_cast<size_t>(use.to)].push_back({&r, &use});
    }
  }
  return anchored;
}

// Ordering x before y on a unary resource also orders two uses that x and y anchor
// and that cannot overlap (their amounts exceed the capacity): the use at y cannot end
// before the one at x starts without x and y overlapping (but for zero durations).
// Posting that use precedence at once keeps the arm from crossing carried legs
// (the seed paper's crossed orderings, Fig. 5). `posted` holds the index of the order
// itself; the use precedences join its group (IFLAT retracts them with it) and are
// appended. False when one cannot be posted.
bool PostImpliedUseOrders(PartialOrderSchedule& pos, const Precedence& order,
                          const std::vector<std::vector<AnchoredUse>>& anchored,
                          std::vector<int>& posted) {
  const ActivityId x = ActivityOf(order.from);
  const ActivityId y = ActivityOf(order.to);
  for (PointId px : {StartOf(x), EndOf(x)}) {
    for (const AnchoredUse& a : anchored[static_cast<size_t>(px)]) {
      for (PointId py : {StartOf(y), EndOf(y)}) {
        for (const AnchoredUse& b : anchored[static_cast<size_t>(py)]) {
          if (a.resource != b.resource || a.use == b.use ||
              a.use->amount + b.use->amount <= a.resource->capacity) {
            continue;
          }
          // Already entailed: nothing to post.
          if (pos.lb(b.use->from) >= pos.ub(a.use->to)) continue;
          if (!pos.Post({a.use->to, b.use->from, 0}, posted.front())) return false;
          posted.push_back(pos.num_posted() - 1);
        }
      }
    }
  }
  return true;
}

const std::string& ResourceName(const Model& model, int resource) {
  size_t r = static_cast<size_t>(resource);
  if (r < model.unary_resources.size()) return model.unary_resources[r].name;
  r -= model.unary_resources.size();
  if (r < model.cumulative_resources.size()) return model.cumulative_resources[r].name;
  return model.reservoirs[r - model.cumulative_resources.size()].name;
}

}  // namespace

// A search from each use's end along the model's constraints that keep their order
// (minimum lags >= 0, durations) links it to the first unlinked use it reaches; at
// most kSearch points each, since a missed link only weakens the proof.
std::vector<bool> CalcCapacityMayBind(const Model& model) {
  constexpr size_t kSearch = 32;
  const size_t points = static_cast<size_t>(model.num_points());
  // t(q) >= t(p) for q in after[after_begin[p] .. after_begin[p + 1]).
  std::vector<int> after_begin(points + 1, 0);
  auto each_order = [&](auto add) {
    for (const TemporalConstraint& c : model.constraints) {
      if (c.lo >= 0 && c.lo < kNoBound) add(c.from, c.to);
      if (c.hi <= 0 && c.hi > -kNoBound) add(c.to, c.from);
    }
    for (ActivityId a = 0; a < static_cast<ActivityId>(model.activities.size()); ++a) add(StartOf(a), EndOf(a));
  };
  each_order([&](PointId p, PointId) { ++after_begin[static_cast<size_t>(p) + 1]; });
  for (size_t p = 0; p < points; ++p) after_begin[p + 1] += after_begin[p];
  std::vector<PointId> after(static_cast<size_t>(after_begin.back()));
  std::vector<int> fill(after_begin.begin(), after_begin.end() - 1);
  each_order([&](PointId p, PointId q) { after[static_cast<size_t>(fill[static_cast<size_t>(p)]++)] = q; });
  std::vector<int> seen(points, -1);
  int search = 0;
  std::vector<PointId> queue;
  // Visits the points at or after `from` (up to kSearch) until `stop` returns true.
  auto search_from = [&](PointId from, auto stop) {
    ++search;
    queue.assign(1, from);
    seen[static_cast<size_t>(from)] = search;
    for (size_t head = 0; head < queue.size() && queue.size() <= kSearch; ++head) {
      const PointId p = queue[head];
      if (stop(p)) return true;
      for (int k = after_begin[static_cast<size_t>(p)]; k < after_begin[static_cast<size_t>(p) + 1]; ++k) {
        const PointId q = after[static_cast<size_t>(k)];
        if (seen[static_cast<size_t>(q)] == search) continue;
        seen[static_cast<size_t>(q)] = search;
        queue.push_back(q);
      }
    }
    return false;
  };
  std::vector<bool> may_bind;
  std::vector<int> first_starting(points, -1);  // the uses by start point, as lists
  std::vector<int> next_starting;
  std::vector<uint8_t> ordered;  // from <= to in every schedule: a chain member
  std::vector<int> next, previous;
  for (const CumulativeResource& r : model.cumulative_resources) {
    const size_t n = r.uses.size();
    ordered.assign(n, 0);
    next_starting.assign(n, -1);
    for (size_t u = 0; u < n; ++u) {
      const ResourceUse& use = r.uses[u];
      ordered[u] = search_from(use.from, [&](PointId p) { return p == use.to; });
      if (!ordered[u]) continue;
      next_starting[u] = first_starting[static_cast<size_t>(use.from)];
      first_starting[static_cast<size_t>(use.from)] = static_cast<int>(u);
    }
    next.assign(n, -1);
    previous.assign(n, -1);
    for (size_t u = 0; u < n; ++u) {
      if (!ordered[u]) continue;
      search_from(r.uses[u].to, [&](PointId p) {
        for (int v = first_starting[static_cast<size_t>(p)]; v >= 0; v = next_starting[static_cast<size_t>(v)]) {
          if (static_cast<size_t>(v) == u || previous[static_cast<size_t>(v)] >= 0) continue;
          next[u] = v;
          previous[static_cast<size_t>(v)] = static_cast<int>(u);
          return true;
        }
        return false;
      });
    }
    for (const ResourceUse& use : r.uses) first_starting[static_cast<size_t>(use.from)] = -1;
    // A cycle of links would be uses that all start and end together (zero length):
    // they hold nothing, and are left out with the chains' heads below.
    int64_t bound = 0;
    for (size_t u = 0; u < n; ++u) {
      if (previous[u] >= 0) continue;
      int64_t largest = 0;
      for (int v = static_cast<int>(u); v >= 0; v = next[static_cast<size_t>(v)]) {
        largest = std::max(largest, r.uses[static_cast<size_t>(v)].amount);
      }
      bound += largest;
    }
    may_bind.push_back(bound > r.capacity);
  }
  return may_bind;
}

std::vector<ResourceConflict> CalcResourceConflicts(const PartialOrderSchedule& schedule,
                                                    McsSampling sampling) {
  Scratch scratch;
  ConflictSet set;
  CollectAll(schedule, sampling, CalcLargestSetups(schedule.model()), scratch, set);
  std::vector<ResourceConflict> conflicts(static_cast<size_t>(set.size()));
  for (size_t c = 0; c < conflicts.size(); ++c) {
    conflicts[c].options.assign(set.options.begin() + set.begin[c], set.options.begin() + set.begin[c + 1]);
    conflicts[c].resource = ResourceName(schedule.model(), set.resource[c]);
  }
  return conflicts;
}

EstaResult RunEsta(PartialOrderSchedule& schedule, const EstaOptions& options, Prng* prng) {
  ROVERLOOP_CHECK(options.randomization <= 0.0 || prng != nullptr);
  const Model& model = schedule.model();
  const bool lookahead = !model.cumulative_resources.empty() && !model.unary_resources.empty();
  const std::vector<std::vector<AnchoredUse>> anchored =
      lookahead ? CalcAnchoredUses(model) : std::vector<std::vector<AnchoredUse>>();
  std::vector<int> implied;
  const std::vector<std::vector<Time>> largest_setups = CalcLargestSetups(model);
  UnaryTrackers unary(model, largest_setups);
  // The trackers follow what each step moves through the network's change log.
  struct LogScope {
    PartialOrderSchedule& pos;
    explicit LogScope(PartialOrderSchedule& p) : pos(p) { pos.LogChanges(true); }
    ~LogScope() { pos.LogChanges(false); }
  } log_scope(schedule);
  Scratch scratch;
  scratch.reuse_sweeps = options.reuse_sweeps;
  if (options.skip_unbinding_resources) scratch.may_bind = CalcCapacityMayBind(model);
  // Only capacity conflicts of a capacity above one come first (UrgencyOf).
  scratch.skip_rows = options.skip_unforced_rows && lookahead &&
                      std::any_of(model.cumulative_resources.begin(), model.cumulative_resources.end(),
                                  [](const CumulativeResource& r) { return r.capacity > 1; });
  ConflictSet conflicts;
  ConflictSet probe;
  std::vector<std::pair<Time, int>> ranked;  // (slack, option) of the chosen conflict
  EstaResult result;
  // The most urgent conflict (RankUrgency); ties go to the first in collection order.
  const RankContext context{&schedule, lookahead};
  conflicts.rank = RankUrgency;
  conflicts.context = &context;
  probe.context = &context;
  // A random step picks among all conflicts, so it needs the count of all of them.
  conflicts.least_rank = options.randomization > 0.0 ? std::numeric_limits<Time>::min() : kForced;
  ConflictSet all;
  // The probe's most urgent cumulative conflicts, while the schedule is the one it swept.
  std::vector<CumulativeBest> probed;
  bool probed_fresh = false;
  conflicts.deadline = options.deadline;
  all.deadline = options.deadline;
  auto out_of_time = [&] {
    result.hit_time_limit = true;
    result.dead_end = "the time limit was reached before the pass levelled every conflict";
    return result;
  };
  while (result.steps < options.max_steps) {
    if (options.deadline != std::chrono::steady_clock::time_point::max() &&
        std::chrono::steady_clock::now() >= options.deadline) {
      return out_of_time();
    }
    unary.Sync(schedule);
    CollectAll(schedule, options.sampling, largest_setups, scratch, conflicts, &unary.resources(),
               probed_fresh ? &probed : nullptr);
    probed_fresh = false;
    if (conflicts.timed_out) return out_of_time();
    if (conflicts.size() == 0) {
      result.solved = true;
      return result;
    }
    int chosen = 0;
    const Time chosen_key = conflicts.best_rank;
    ConflictSet* from = &conflicts;
    const bool random_step = options.randomization > 0.0 && chosen_key != kForced &&
                             prng->Bernoulli(options.randomization);
    if (random_step) {
      CollectAll(schedule, options.sampling, largest_setups, scratch, all);
      if (all.timed_out) return out_of_time();
      chosen = static_cast<int>(prng->UniformInt(0, all.size() - 1));
      from = &all;
    }
    const ConflictSet& pick = *from;
    // Least constraining ordering: the one that keeps the most slack first.
    ranked.clear();
    for (int o = pick.begin[chosen]; o < pick.begin[chosen + 1]; ++o) {
      const Time slack = Slack(schedule, pick.options[o]);
      if (slack >= 0) ranked.push_back({-slack, o});
    }
    std::sort(ranked.begin(), ranked.end());
    if (random_step && ranked.size() > 1) {
      std::swap(ranked[0], ranked[static_cast<size_t>(prng->UniformInt(0, static_cast<int64_t>(ranked.size()) - 1))]);
    }
    // An ordering on a unary resource that leaves a capacity conflict without any
    // feasible ordering is taken back, and the next one tried.
    const bool check_capacity = lookahead && IsUnary(model, pick.resource[chosen]);
    bool posted = false;
    bool capacity_dead_end = false;
    for (const auto& [negative_slack, o] : ranked) {
      if (!schedule.Post(pick.options[o])) continue;
      if (check_capacity) {
        implied.assign(1, schedule.num_posted() - 1);
        if (!PostImpliedUseOrders(schedule, pick.options[o], anchored, implied) ||
            CumulativeDeadEnd(schedule, options.sampling, scratch, probe, probed)) {
          schedule.Retract(implied);
          capacity_dead_end = true;
          continue;
        }
        probed_fresh = true;
      }
      posted = true;
      break;
    }
    if (!posted) {
      result.dead_end = "every precedence that would resolve a conflict on '" +
                        ResourceName(model, pick.resource[chosen]) +
                        (capacity_dead_end
                             ? "' makes the temporal network inconsistent or leaves a capacity "
                               "conflict that no ordering resolves"
                             : "' makes the temporal network inconsistent");
      return result;
    }
    ++result.steps;
  }
  result.dead_end = "the step limit of one pass was reached";
  return result;
}

}  // namespace roverloop::core
