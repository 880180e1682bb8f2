// How fast the world simulates: one rover of lab-single shuttling between its two
// farthest sites (archive and dock), the clock advanced one time unit at a time with an
// observation per unit (what the SPA loop does while a rover drives). Driving costs no
// energy here, so the rover never stops to recharge: every time unit measured is a
// driving one. The counter `units_per_s` is simulated time units per CPU second.

#include <benchmark/benchmark.h>

#include <string>

#include "proto/scenario_loader.h"
#include "world/world.h"

namespace roverloop {
namespace {

void BM_WorldShuttle(benchmark::State& state) {
  core::StatusOr<proto::Scenario> scenario =
      proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/lab-single.textproto");
  if (!scenario.ok()) {
    state.SkipWithError(scenario.status().message().c_str());
    return;
  }
  scenario->mutable_rovers(0)->set_energy_per_metre(0);
  if (const core::Status valid = proto::ValidateScenario(*scenario); !valid.ok()) {
    state.SkipWithError(valid.message().c_str());
    return;
  }
  const core::Time horizon = state.range(0);
  int64_t units = 0;
  int64_t driving = 0;
  for (auto _ : state) {
    world::World world(*scenario, scenario->seed());
    const char* ends[2] = {"archive", "dock"};
    int leg = 0;
    auto move = [&] {
      proto::Command c;
      c.set_kind(proto::Command::START_MOVING);
      c.set_rover("robot");
      c.set_location(ends[leg++ % 2]);
      if (const core::Status applied = world.Apply(c); !applied.ok()) {
        state.SkipWithError(applied.message().c_str());
      }
    };
    move();
    while (world.time() < horizon) {
      world.Advance(1);
      driving += world.driving(0) ? 1 : 0;
      const proto::Observation o = world.Observe(0);
      for (const proto::ActionReport& r : o.reports()) {
        if (r.kind() == proto::ActionReport::ARRIVED) move();
      }
    }
    units += world.time();
    benchmark::DoNotOptimize(world.StateHash());
  }
  state.counters["units_per_s"] = benchmark::Counter(static_cast<double>(units), benchmark::Counter::kIsRate);
  state.counters["driving_share"] =
      benchmark::Counter(units > 0 ? static_cast<double>(driving) / static_cast<double>(units) : 0.0);
}
BENCHMARK(BM_WorldShuttle)->ArgName("time_units")->Arg(20000)->Arg(200000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace roverloop

BENCHMARK_MAIN();
