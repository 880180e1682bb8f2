#include "coordinator/reservation_table.h"

#include <algorithm>
#include <utility>

namespace roverloop::coordinator {

bool Collide(const proto::FacilityReservation& a, const proto::FacilityReservation& b) {
  return a.facility() == b.facility() && a.rover() != b.rover() && a.from() < a.to() && b.from() < b.to() &&
         a.from() < b.to() && b.from() < a.to();
}

bool CalcYielder(const proto::FacilityReservation& a, int64_t published_a, const proto::FacilityReservation& b,
                 int64_t published_b) {
  if (a.under_way() != b.under_way()) return !a.under_way();
  return published_a > published_b;
}

ReservationTable::ReservationTable(int rovers)
    : table_(static_cast<size_t>(rovers)),
      published_(static_cast<size_t>(rovers), -1),
      holds_(static_cast<size_t>(rovers), std::vector<bool>(static_cast<size_t>(rovers), false)) {}

std::vector<proto::ReservationCollision> ReservationTable::Publish(int rover,
                                                                   std::vector<proto::FacilityReservation> reservations,
                                                                   core::Time now, bool new_plan) {
  const size_t r = static_cast<size_t>(rover);
  table_[r] = std::move(reservations);
  published_[r] = publications_++;
  for (size_t q = 0; q < table_.size(); ++q) {
    if (!new_plan || q == r || published_[q] < 0) continue;
    holds_[r][q] = true;
    holds_[q][r] = false;
  }
  std::vector<proto::ReservationCollision> out;
  for (const proto::FacilityReservation& mine : table_[r]) {
    if (mine.to() <= now) continue;
    for (size_t q = 0; q < table_.size(); ++q) {
      if (q == r) continue;
      for (const proto::FacilityReservation& theirs : table_[q]) {
        if (!Collide(mine, theirs)) continue;
        proto::ReservationCollision& c = out.emplace_back();
        *c.mutable_published() = mine;
        *c.mutable_other() = theirs;
        const bool yields = CalcYielder(mine, published_[r], theirs, published_[q]);
        c.set_yielder(yields ? mine.rover() : theirs.rover());
        holds_[r][q] = yields;
        holds_[q][r] = !yields;
      }
    }
  }
  return out;
}

void ReservationTable::Withdraw(int rover) { table_[static_cast<size_t>(rover)].clear(); }

void ReservationTable::MarkUnderWay(const std::function<bool(const proto::FacilityReservation&)>& under_way) {
  for (std::vector<proto::FacilityReservation>& list : table_) {
    for (proto::FacilityReservation& res : list) res.set_under_way(under_way(res));
  }
}

std::vector<proto::FacilityReservation> ReservationTable::HeldBy(int rover, bool all) const {
  const size_t r = static_cast<size_t>(rover);
  std::vector<proto::FacilityReservation> out;
  for (size_t q = 0; q < table_.size(); ++q) {
    if (q == r) continue;
    for (const proto::FacilityReservation& theirs : table_[q]) {
      if (all || holds_[r][q]) {
        out.push_back(theirs);
        out.back().set_under_way(false);
      }
    }
  }
  return out;
}

}  // namespace roverloop::coordinator
