// How fast the world simulates: one rover of lab-single shuttling between its two
// farthest sites, the clock advanced one time unit at a time with an observation per
// unit (what the SPA loop does while a rover drives), drive energy switched off. Prints simulated time units per
// wall second. Usage: roverloop_world_speed [simulated_time_units]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "proto/scenario_loader.h"
#include "world/world.h"

int main(int argc, char** argv) {
  using roverloop::proto::Command;
  const long long horizon = argc > 1 ? std::atoll(argv[1]) : 200000;
  auto scenario =
      roverloop::proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/lab-single.textproto");
  if (!scenario.ok()) {
    std::fprintf(stderr, "%s\n", scenario.status().message().c_str());
    return 1;
  }
  // Driving costs no energy here, so that the rover never stops to recharge: every
  // time unit measured is a driving one.
  scenario->mutable_rovers(0)->set_energy_per_metre(0);
  roverloop::world::World world(*scenario, scenario->seed());
  const char* ends[2] = {"archive", "dock"};
  int leg = 0;
  long long driving_units = 0;
  auto move = [&] {
    Command c;
    c.set_kind(Command::START_MOVING);
    c.set_rover("robot");
    c.set_location(ends[leg++ % 2]);
    (void)world.Apply(c);
  };
  move();
  const auto t0 = std::chrono::steady_clock::now();
  while (world.time() < horizon) {
    world.Advance(1);
    driving_units += world.driving(0);
    const roverloop::proto::Observation o = world.Observe(0);
    for (const auto& r : o.reports()) {
      if (r.kind() == roverloop::proto::ActionReport::ARRIVED) move();
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("simulated %lld time units (%lld driving) in %.3f s wall: %.0fx real time\n",
              static_cast<long long>(world.time()), driving_units, wall,
              static_cast<double>(world.time()) / wall);
  std::printf("state hash %016llx, battery %lld\n",
              static_cast<unsigned long long>(world.StateHash()),
              static_cast<long long>(world.battery_level(0)));
  return 0;
}
