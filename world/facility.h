#pragma once
/// A facility's truth: it processes one item at a time, in arrival order, while it is
/// not broken down. Items queue when unloaded there and start once ready (after any
/// delay); a process ends when its work is done (duration changes add work).
/// Reservations of the coordinator's facility table will live here too.

#include <deque>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "core/model.h"
#include "world/world.h"

namespace roverloop::world {

/// (job index, ActivityRef::Kind, index): identifies one activity of the problem.
using ActivityKey = std::tuple<int, int, int>;

/// An item waiting at a facility; it may start once `ready` (after any delay).
struct QueuedItem {
  int job = 0;
  ActivityKey key;
  core::Time ready = 0;
};

/// One facility of the world (see the file comment).
class Facility {
 public:
  explicit Facility(FacilityInfo info) : info_(std::move(info)) {}

  const FacilityInfo& info() const { return info_; }
  /// The job whose item is in process (-1: none), the process's activity and the
  /// time units of work it has left.
  int processing_job() const { return processing_job_; }
  bool processing() const { return processing_job_ >= 0; }
  core::Time remaining() const { return remaining_; }
  /// The items waiting, in arrival order.
  const std::deque<QueuedItem>& queue() const { return queue_; }
  /// The known breakdowns, [from, to) each, in the order they became known.
  const std::vector<std::pair<core::Time, core::Time>>& breakdowns() const { return breakdowns_; }

  /// Not broken down at time `t`.
  bool Available(core::Time t) const;
  /// Something is in process or waits.
  bool Busy() const { return processing() || !queue_.empty(); }
  /// The earliest time after `now` at which the facility can change by itself (a
  /// breakdown starts or ends, the process ends, the first item becomes ready), or
  /// kNever.
  core::Time NextChange(core::Time now) const;

  /// An item arrives (at the back of the queue).
  void Enqueue(const QueuedItem& item) { queue_.push_back(item); }
  /// A breakdown over [from, to) becomes known.
  void AddBreakdown(core::Time from, core::Time to) { breakdowns_.emplace_back(from, to); }
  /// Delays the queued item of activity `key` by `amount`; false when none waits.
  bool DelayQueued(const ActivityKey& key, core::Time amount);
  /// Adds `extra` work to the process of activity `key`; false when it is not in
  /// process here.
  bool ExtendProcess(const ActivityKey& key, core::Time extra);
  /// Works during [now, now + k) when available at `now` (the caller makes sure no
  /// breakdown starts or ends inside, and that no process ends before its last unit).
  void Work(core::Time now, core::Time k);

  /// When the process has no work left: ends it and returns its job; else -1.
  int FinishIfDone();
  /// When idle and available at `now` with a ready item first in the queue: takes it
  /// from the queue and starts processing it with `work(item)` time units of work.
  /// Returns the item started, or nothing.
  template <typename WorkOf>
  std::optional<QueuedItem> StartNextIfReady(core::Time now, WorkOf work);

 private:
  FacilityInfo info_;
  std::deque<QueuedItem> queue_;
  int processing_job_ = -1;
  ActivityKey processing_key_;
  core::Time remaining_ = 0;
  std::vector<std::pair<core::Time, core::Time>> breakdowns_;
};

template <typename WorkOf>
std::optional<QueuedItem> Facility::StartNextIfReady(core::Time now, WorkOf work) {
  if (processing() || queue_.empty() || queue_.front().ready > now || !Available(now)) return std::nullopt;
  const QueuedItem next = queue_.front();
  queue_.pop_front();
  processing_job_ = next.job;
  processing_key_ = next.key;
  remaining_ = work(next);
  return next;
}

}  // namespace roverloop::world
