#pragma once
// What the world tests share: a small flat map (sites a, b, c and lab with facility f;
// jobs j through f and k straight; rover r at a), commands for rover r, and a Driver
// that advances the world the way the SPA loop does and keeps rover 0's reports.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "proto/scenario_loader.h"
#include "world/world.h"

namespace roverloop::world::world_test {

using proto::ActionReport;
using proto::Command;

inline constexpr char kFlat[] = R"pb(
  name: "flat"
  seed: 7
  sites { name: "a" x: 0 y: 0 }
  sites { name: "b" x: 20 y: 0 }
  sites { name: "c" x: 0 y: 10 }
  sites { name: "lab" x: 10 y: 0 }
  facilities { name: "f" site: "lab" }
  jobs {
    name: "j"
    origin: "a"
    operations { facility: "f" processing_time: 30 }
    destination: "b"
  }
  jobs { name: "k" origin: "a" destination: "b" }
  rovers {
    name: "r"
    depot: "a"
    speed: 1
    load_duration: 5
    unload_duration: 4
    capacity: 1
    energy_per_load: 10
    energy_per_unload: 5
    energy_per_metre: 2
    battery_capacity: 1000
    charge_rate: 0
  }
)pb";

inline proto::Scenario Parse(const std::string& text) {
  auto s = proto::ParseScenarioText(text, "test");
  EXPECT_TRUE(s.ok()) << s.status().message();
  EXPECT_TRUE(proto::ValidateScenario(*s).ok()) << proto::ValidateScenario(*s).message();
  return *s;
}

inline proto::Scenario Flat() { return Parse(kFlat); }

inline Command MakeCommand(Command::Kind kind, const std::string& location, const std::string& job = "") {
  Command c;
  c.set_kind(kind);
  c.set_rover("r");
  c.set_location(location);
  c.set_job(job);
  return c;
}

// Runs a world the way the SPA loop does and keeps every report of rover 0.
class Driver {
 public:
  explicit Driver(World& world) : world_(world) {}

  void Do(const Command& c) { ASSERT_TRUE(world_.Apply(c).ok()); }

  // Advances until rover 0 reports `kind` (returned), or `limit` time units pass.
  ActionReport Until(ActionReport::Kind kind, core::Time limit = 10000) {
    const core::Time end = world_.time() + limit;
    for (;;) {
      const proto::Observation o = world_.Observe(0);
      last_ = o;
      for (const ActionReport& r : o.reports()) log_.push_back(r);
      for (size_t i = seen_; i < log_.size(); ++i) {
        if (log_[i].kind() == kind) {
          seen_ = i + 1;
          return log_[i];
        }
      }
      seen_ = log_.size();
      if (world_.time() >= end) {
        ADD_FAILURE() << "no " << ActionReport::Kind_Name(kind) << " by time " << end;
        return ActionReport();
      }
      const core::Time step =
          world_.driving(0) ? 1 : std::min(world_.NextChange(), end) - world_.time();
      world_.Advance(std::max<core::Time>(step, 1));
    }
  }

  const proto::Observation& last() const { return last_; }
  const std::vector<ActionReport>& log() const { return log_; }

 private:
  World& world_;
  std::vector<ActionReport> log_;
  size_t seen_ = 0;
  proto::Observation last_;
};

}  // namespace roverloop::world::world_test
