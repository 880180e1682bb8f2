// Faults on a shared facility: a breakdown that lands on another rover's reservation, as
// each agent holds it on its own copy of the facility, must leave every rover a repair
// (two fixed intervals that overlap on one facility could never be ordered).

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "coordinator/in_process_agents.h"
#include "coordinator/simulation.h"
#include "proto/scenario_generator.h"

namespace roverloop::coordinator {
namespace {

// Two rovers, one laboratory, four jobs: every job needs the one laboratory, so each
// rover plans around the other's reservations of it.
proto::Scenario OneLaboratory() {
  proto::GeneratorOptions options;
  options.family = proto::ScenarioFamily::kShared;
  options.rovers = 2;
  options.jobs = 4;
  options.facilities = 1;
  options.min_operations = 1;
  options.max_operations = 1;
  options.seed = 2;
  return proto::MakeGeneratedScenario(options);
}

struct Outcome {
  RunResult result;
  std::vector<proto::FacilityReservation> reservations;
};

Outcome RunWith(const proto::Scenario& scenario, std::vector<proto::Event> events) {
  RunOptions options;
  options.seed = 2;
  options.events = std::move(events);
  core::StatusOr<std::unique_ptr<Simulation>> sim = Simulation::Create(scenario, std::move(options));
  EXPECT_TRUE(sim.ok()) << sim.status().message();
  Outcome outcome;
  if (!sim.ok()) return outcome;
  InProcessAgents agents(0);
  outcome.result = (*sim)->Run(
      [&outcome](const proto::TraceRecord& record) {
        if (record.has_plan()) {
          outcome.reservations.insert(outcome.reservations.end(), record.plan().reservations().begin(),
                                      record.plan().reservations().end());
        }
        return true;
      },
      agents);
  return outcome;
}

proto::Event Breakdown(const std::string& facility, int64_t from, int64_t to) {
  proto::Event e;
  e.set_time(from);
  proto::FacilityBreakdown& b = *e.mutable_facility_breakdown();
  b.set_facility(facility);
  b.set_from(from);
  b.set_to(to);
  return e;
}

// The reservations of the fault-free plans, in order of start.
std::vector<proto::FacilityReservation> Reservations(const proto::Scenario& scenario) {
  Outcome plain = RunWith(scenario, {});
  EXPECT_TRUE(plain.result.completed) << plain.result.failure;
  std::sort(plain.reservations.begin(), plain.reservations.end(),
            [](const auto& a, const auto& b) { return a.from() < b.from(); });
  return plain.reservations;
}

// A breakdown from the middle of the first reservation to past the start of the second:
// the rover that does not own the first holds it paused over the breakdown, and the
// second pushed after it; every job is still delivered.
TEST(SharedFacilityFaults, ABreakdownOverAnotherRoversReservationIsRepaired) {
  const proto::Scenario scenario = OneLaboratory();
  const std::vector<proto::FacilityReservation> held = Reservations(scenario);
  ASSERT_GE(held.size(), 2u);
  ASSERT_NE(held[0].rover(), held[1].rover()) << "the scenario must interleave the rovers on the laboratory";
  const int64_t from = (held[0].from() + held[0].to()) / 2;
  const int64_t to = held[1].from() + 1;
  const Outcome faulty = RunWith(scenario, {Breakdown(held[0].facility(), from, to)});
  EXPECT_TRUE(faulty.result.completed) << faulty.result.failure;
  EXPECT_EQ(faulty.result.completed_jobs, faulty.result.total_jobs);
}

// A breakdown that covers a reservation whole: the reservation is held after it.
TEST(SharedFacilityFaults, ABreakdownCoveringAReservationIsRepaired) {
  const proto::Scenario scenario = OneLaboratory();
  const std::vector<proto::FacilityReservation> held = Reservations(scenario);
  ASSERT_FALSE(held.empty());
  const Outcome faulty = RunWith(scenario, {Breakdown(held[0].facility(), std::max<int64_t>(1, held[0].from() - 10),
                                                      held[0].to() + 10)});
  EXPECT_TRUE(faulty.result.completed) << faulty.result.failure;
  EXPECT_EQ(faulty.result.completed_jobs, faulty.result.total_jobs);
}

}  // namespace
}  // namespace roverloop::coordinator
