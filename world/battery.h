#pragma once
/// A rover's true battery: an integer level in energy units, drained by the arm at the
/// start of each load or unload, by the drive per metre actually driven, by exogenous
/// energy losses, and charged by the sun at a constant rate up to its capacity.

#include <cstdint>

#include "core/model.h"

namespace roverloop::world {

/// Integer energy with a continuous drive drain: fractional energy of the metres
/// driven accumulates and only whole units leave the level, so the total drained is
/// floor(energy_per_metre * metres) however the metres are sliced. The level never
/// exceeds the capacity and never goes below 0 (the floor of the usage threshold is a
/// planning rule, not a physical one).
class Battery {
 public:
  Battery() = default;
  /// A battery of `capacity` energy units holding `level` (0 <= level <= capacity),
  /// gaining `charge_rate` units per time unit and spending `energy_per_metre` units
  /// per metre driven.
  Battery(int64_t capacity, int64_t level, int64_t charge_rate, double energy_per_metre);

  /// Charges for `dt` time units (dt >= 0), up to the capacity; the excess is lost.
  void Charge(core::Time dt);

  /// Spends `amount` (>= 0) units at once if the level holds them. Returns false, and
  /// changes nothing, when it does not.
  bool TrySpend(int64_t amount);

  /// True when the level holds what driving `metres` (>= 0) more would drain.
  bool CanDrive(double metres) const;

  /// Drains what driving `metres` (>= 0) costs, stopping at 0 (check CanDrive first).
  void Drive(double metres);

  /// Drops the level by `amount` (>= 0) at once, stopping at 0 (an exogenous loss).
  void Lose(int64_t amount);

  /// Energy units held now.
  int64_t level() const { return level_; }
  /// Energy units at most.
  int64_t capacity() const { return capacity_; }
  /// Drive energy accumulated but not yet drained, in [0, 1) energy units.
  double pending_fraction() const { return fraction_; }

 private:
  int64_t capacity_ = 0;
  int64_t level_ = 0;
  int64_t charge_rate_ = 0;
  double energy_per_metre_ = 0.0;
  double fraction_ = 0.0;
};

}  // namespace roverloop::world
