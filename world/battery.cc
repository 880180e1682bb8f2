#include "world/battery.h"

#include <algorithm>
#include <cmath>

namespace roverloop::world {

Battery::Battery(int64_t capacity, int64_t level, int64_t charge_rate, double energy_per_metre)
    : capacity_(capacity),
      level_(std::clamp<int64_t>(level, 0, capacity)),
      charge_rate_(charge_rate),
      energy_per_metre_(energy_per_metre) {}

void Battery::Charge(core::Time dt) {
  if (charge_rate_ <= 0 || dt <= 0 || level_ >= capacity_) return;
  // Saturate without forming charge_rate * dt, which may overflow for long jumps.
  const int64_t room = capacity_ - level_;
  if (dt >= (room + charge_rate_ - 1) / charge_rate_) {
    level_ = capacity_;
  } else {
    level_ += charge_rate_ * dt;
  }
}

bool Battery::TrySpend(int64_t amount) {
  if (amount > level_) return false;
  level_ -= amount;
  return true;
}

bool Battery::CanDrive(double metres) const {
  return std::floor(fraction_ + energy_per_metre_ * metres) <= static_cast<double>(level_);
}

void Battery::Drive(double metres) {
  const double total = fraction_ + energy_per_metre_ * metres;
  const double whole = std::floor(total);
  if (whole > static_cast<double>(level_)) {
    level_ = 0;
    fraction_ = 0.0;
    return;
  }
  level_ -= static_cast<int64_t>(whole);
  fraction_ = total - whole;
}

void Battery::Lose(int64_t amount) { level_ = std::max<int64_t>(0, level_ - amount); }

}  // namespace roverloop::world
