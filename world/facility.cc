#include "world/facility.h"

namespace roverloop::world {

bool Facility::Available(core::Time t) const {
  for (const auto& [from, to] : breakdowns_) {
    if (from <= t && t < to) return false;
  }
  return true;
}

core::Time Facility::NextChange(core::Time now) const {
  core::Time next = kNever;
  auto consider = [&](core::Time t) {
    if (t > now && t < next) next = t;
  };
  for (const auto& [from, to] : breakdowns_) {
    consider(from);
    consider(to);
  }
  if (processing() && Available(now)) consider(now + remaining_);
  if (!processing() && !queue_.empty()) consider(queue_.front().ready);
  return next;
}

bool Facility::DelayQueued(const ActivityKey& key, core::Time amount) {
  for (QueuedItem& q : queue_) {
    if (q.key == key) {
      q.ready += amount;
      return true;
    }
  }
  return false;
}

bool Facility::ExtendProcess(const ActivityKey& key, core::Time extra) {
  if (!processing() || processing_key_ != key) return false;
  remaining_ += extra;
  return true;
}

void Facility::Work(core::Time now, core::Time k) {
  if (processing() && Available(now)) remaining_ -= k;
}

int Facility::FinishIfDone() {
  if (!processing() || remaining_ > 0) return -1;
  const int job = processing_job_;
  processing_job_ = -1;
  return job;
}

}  // namespace roverloop::world
