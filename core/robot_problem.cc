#include "core/robot_problem.h"

#include <cmath>

namespace roverloop::core {

int64_t RoverSpec::floor() const {
  return static_cast<int64_t>(
      std::ceil(static_cast<double>(battery_capacity) * (1.0 - usage_threshold) - 1e-9));
}

}  // namespace roverloop::core
