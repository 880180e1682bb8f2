#pragma once
/// The coordinator's table of facility reservations (DESIGN.md, "Many rovers",
/// "Shared facilities"): what each rover's plan publishes, what each rover is told to
/// hold as fixed activities on its copy of the facilities, and the rule that says who
/// yields when two reservations collide.
///
/// Who holds whose, for each pair of rovers one way only: a rover whose plan is made
/// holds the reservations of every rover that has published (its plan is made later,
/// around them: at the start of a run rover r holds those of the rovers before it, a
/// rover that replans mid-run those of all), and the others stop holding its. A rover
/// keeps holding another's reservations as they are published again. When a
/// published reservation collides with another rover's (their intervals overlap on one
/// facility), CalcYielder says which of the two rovers yields: from then on it holds the
/// other's reservations (and repairs around them), and the other does not hold its.
/// One way only, so that two rovers never push each other later in turn.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/model.h"
#include "proto/spa.pb.h"

namespace roverloop::coordinator {

/// Two reservations of one facility collide: intervals that overlap (both non-empty).
bool Collide(const proto::FacilityReservation& a, const proto::FacilityReservation& b);

/// The collision rule, deterministic: of two colliding reservations, one under way
/// (its item is being unloaded at the facility or is there) never yields to one that
/// is not; otherwise the reservation published later yields (`published_a`,
/// `published_b`: the publication order of their rovers' current plans; at the start
/// the rovers publish in rover order). Returns true when `a` yields.
bool CalcYielder(const proto::FacilityReservation& a, int64_t published_a, const proto::FacilityReservation& b,
                 int64_t published_b);

class ReservationTable {
 public:
  /// A table for `rovers` rovers, nothing published.
  explicit ReservationTable(int rovers);

  /// Rover `rover` publishes `reservations` (its whole set) at `now`: a plan just made
  /// (`new_plan`: it holds from now on every rover that has published, and they stop
  /// holding its), or its plan changed (published again). Returns the collisions of
  /// its reservations not over by `now` with the others', each as (its, the other's),
  /// with the yielder by CalcYielder; each yielder holds the other from now on.
  std::vector<proto::ReservationCollision> Publish(int rover, std::vector<proto::FacilityReservation> reservations,
                                                   core::Time now, bool new_plan);
  /// Rover `rover` publishes no more (its agent lost, the rover disabled): its
  /// reservations are withdrawn.
  void Withdraw(int rover);

  /// What rover `rover` must hold: the reservations of the rovers it holds, in rover
  /// order, then in each rover's order.
  /// With `all`, every other rover's reservations (what a plan made now, later than
  /// all of them, must hold). under_way is cleared in what is returned.
  std::vector<proto::FacilityReservation> HeldBy(int rover, bool all = false) const;

  /// Sets under_way on every reservation of the table by `under_way`.
  void MarkUnderWay(const std::function<bool(const proto::FacilityReservation&)>& under_way);

  /// Rover `rover`'s reservations as last published.
  const std::vector<proto::FacilityReservation>& of(int rover) const { return table_[static_cast<size_t>(rover)]; }

 private:
  std::vector<std::vector<proto::FacilityReservation>> table_;
  /// Publication order of each rover's current plan (-1: never published).
  std::vector<int64_t> published_;
  int64_t publications_ = 0;
  /// holds_[r][q]: rover r holds rover q's reservations.
  std::vector<std::vector<bool>> holds_;
};

}  // namespace roverloop::coordinator
