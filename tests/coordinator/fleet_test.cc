// Many rovers planning together (DESIGN.md, "Many rovers"): goals by auction, checked
// against what the agents commit and against brute force on tiny fleets; shared
// facilities checked by the independent validator over the fleet's joint plan; jobs
// of a disabled rover auctioned again.

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "agents/auction_plan.h"
#include "coordinator/event_campaign.h"
#include "coordinator/in_process_agents.h"
#include "coordinator/simulation.h"
#include "core/robot_model.h"
#include "core/validator.h"
#include "proto/scenario_generator.h"
#include "proto/scenario_loader.h"
#include "tests/coordinator/test_scenarios.h"

namespace roverloop::coordinator {
namespace {

// A generated fleet; a loose battery, so that every rule finds plans (a tight one
// can leave a job that no rover can plan alone).
proto::Scenario Generated(int rovers, int jobs, uint64_t seed, int facilities = 4) {
  proto::GeneratorOptions options;
  options.battery = proto::BatteryRegime::kLoose;
  options.rovers = rovers;
  options.jobs = jobs;
  options.facilities = facilities;
  options.seed = seed;
  options.min_operations = 1;
  options.max_operations = std::min(3, facilities);
  return proto::MakeGeneratedScenario(options);
}

struct FleetRun {
  RunResult result;
  std::vector<proto::TraceRecord> records;
  core::RobotProblem problem;
};

FleetRun RunFleet(const proto::Scenario& scenario, RunOptions options, int threads = 0) {
  FleetRun run;
  core::StatusOr<std::unique_ptr<Simulation>> sim = Simulation::Create(scenario, std::move(options));
  EXPECT_TRUE(sim.ok()) << sim.status().message();
  if (!sim.ok()) return run;
  run.problem = (*sim)->problem();
  InProcessAgents agents(threads);
  run.result = (*sim)->Run(
      [&run](const proto::TraceRecord& record) {
        run.records.push_back(record);
        return true;
      },
      agents);
  return run;
}

int JobIndex(const core::RobotProblem& problem, const std::string& name) {
  for (size_t j = 0; j < problem.jobs.size(); ++j) {
    if (problem.jobs[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

// Every round's winner holds the lowest standing bid (a bid stands until its rover
// bids again), and the plan it commits costs exactly what it bid.
TEST(Auction, TheWinnerHoldsTheLowestBidAndCommitsExactlyIt) {
  int rounds = 0;
  for (uint64_t seed : {1, 2, 3, 4}) {
    const FleetRun run = RunFleet(Generated(2 + static_cast<int>(seed % 3), 7, seed), RunOptions{});
    ASSERT_TRUE(run.result.completed) << run.result.failure;
    std::map<std::pair<std::string, std::string>, proto::Bid> standing;
    std::vector<std::string> awarded;
    for (const proto::TraceRecord& record : run.records) {
      if (!record.has_auction()) continue;
      const proto::AuctionRecord& round = record.auction();
      ++rounds;
      for (const proto::Bid& bid : round.bids()) standing[{bid.rover(), bid.job()}] = bid;
      const proto::Bid& won = standing.at({round.winner(), round.job()});
      ASSERT_TRUE(won.ok()) << won.error();
      EXPECT_EQ(round.committed_makespan(), won.makespan()) << "seed " << seed << " round " << round.round();
      EXPECT_EQ(round.committed_total_completion(), won.total_completion()) << "seed " << seed;
      for (const auto& [key, bid] : standing) {
        if (!bid.ok() || std::find(awarded.begin(), awarded.end(), key.second) != awarded.end()) continue;
        EXPECT_LE(won.makespan(), bid.makespan()) << "seed " << seed << ": " << key.first << " bid less for " << key.second;
      }
      awarded.push_back(round.job());
    }
    EXPECT_EQ(awarded.size(), run.problem.jobs.size()) << "seed " << seed;
  }
  EXPECT_GT(rounds, 0);
}

// After the first round only the previous winner bids again: a round brings at most
// one rover's bids.
TEST(Auction, OnlyThePreviousWinnerBidsAgain) {
  const FleetRun run = RunFleet(Generated(4, 8, 7), RunOptions{});
  ASSERT_TRUE(run.result.completed) << run.result.failure;
  for (const proto::TraceRecord& record : run.records) {
    if (!record.has_auction() || record.auction().round() == 1) continue;
    std::vector<std::string> bidders;
    for (const proto::Bid& bid : record.auction().bids()) bidders.push_back(bid.rover());
    bidders.erase(std::unique(bidders.begin(), bidders.end()), bidders.end());
    EXPECT_LE(bidders.size(), 1u) << "round " << record.auction().round();
  }
  // 8 jobs by 4 rovers in the first round, then 7, 6, ..., 1 by one rover each.
  EXPECT_EQ(run.result.bids, 4 * 8 + 7 * 8 / 2);
}

// Fleet cost of a deal: the largest makespan of the rovers' plans, planned each with
// the auction's own ESTA from scratch in job order.
core::Time FleetMakespan(const core::RobotProblem& problem, const std::vector<std::vector<int>>& deal) {
  core::Time worst = 0;
  for (size_t r = 0; r < deal.size(); ++r) {
    std::vector<int> jobs = deal[r];
    std::sort(jobs.begin(), jobs.end());
    if (jobs.empty()) continue;
    core::StatusOr<agents::Insertion> planned = agents::PlanJobs(problem, static_cast<int>(r), jobs, {}, 1);
    if (!planned.ok()) return std::numeric_limits<core::Time>::max();
    worst = std::max(worst, planned->cost.makespan);
  }
  return worst;
}

// Tiny fleets, every assignment enumerated: the auction's deal is the one a greedy
// recomputation of every insertion each round (no cached bid) gives, and its makespan
// is within 25% of the best assignment's.
TEST(Auction, AgainstBruteForceOnTinyFleets) {
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const int rovers = 2 + static_cast<int>(seed % 2);
    const int jobs = 4;
    const proto::Scenario scenario = Generated(rovers, jobs, 100 + seed, 3);
    const FleetRun run = RunFleet(scenario, RunOptions{});
    ASSERT_TRUE(run.result.completed) << run.result.failure;
    // The greedy recomputed by hand, with the agents' own AuctionPlan.
    std::vector<agents::AuctionPlan> plans;
    for (int r = 0; r < rovers; ++r) plans.emplace_back(run.problem, r, scenario.seed());
    std::vector<int> open(jobs);
    for (int j = 0; j < jobs; ++j) open[static_cast<size_t>(j)] = j;
    std::vector<std::vector<int>> greedy(static_cast<size_t>(rovers));
    while (!open.empty()) {
      int best_rover = -1;
      size_t best_k = 0;
      agents::Insertion best;
      for (int r = 0; r < rovers; ++r) {
        for (size_t k = 0; k < open.size(); ++k) {
          core::StatusOr<agents::Insertion> inserted = plans[static_cast<size_t>(r)].CalcInsertion(open[k]);
          ASSERT_TRUE(inserted.ok()) << inserted.status().message();
          if (best_rover < 0 || inserted->cost < best.cost) {
            best_rover = r;
            best_k = k;
            best = *inserted;
          }
        }
      }
      greedy[static_cast<size_t>(best_rover)].push_back(open[best_k]);
      plans[static_cast<size_t>(best_rover)].Commit(best);
      open.erase(open.begin() + static_cast<std::ptrdiff_t>(best_k));
    }
    std::vector<std::vector<int>> dealt(static_cast<size_t>(rovers));
    for (int r = 0; r < rovers; ++r) {
      for (const std::string& name : run.result.dealt[static_cast<size_t>(r)]) {
        dealt[static_cast<size_t>(r)].push_back(JobIndex(run.problem, name));
      }
    }
    EXPECT_EQ(dealt, greedy) << "seed " << seed;
    // Brute force over rovers^jobs assignments.
    core::Time best = std::numeric_limits<core::Time>::max();
    int assignments = 1;
    for (int j = 0; j < jobs; ++j) assignments *= rovers;
    for (int code = 0; code < assignments; ++code) {
      std::vector<std::vector<int>> deal(static_cast<size_t>(rovers));
      for (int j = 0, c = code; j < jobs; ++j, c /= rovers) deal[static_cast<size_t>(c % rovers)].push_back(j);
      best = std::min(best, FleetMakespan(run.problem, deal));
    }
    const core::Time auction = FleetMakespan(run.problem, dealt);
    EXPECT_GE(auction, best) << "seed " << seed;
    EXPECT_LE(auction, best + best / 4) << "seed " << seed << ": auction " << auction << ", best " << best;
  }
}

// The fleet's joint plan: every rover's planned activities placed in one model of all
// rovers (CompileRobotProblem with the deal), for the independent validator.
core::ValidationReport ValidateJointPlan(const FleetRun& run, bool actual) {
  std::vector<int> job_rover(run.problem.jobs.size(), 0);
  for (size_t r = 0; r < run.result.reports.size(); ++r) {
    for (const std::string& name : run.result.reports[r].jobs()) {
      job_rover[static_cast<size_t>(JobIndex(run.problem, name))] = static_cast<int>(r);
    }
  }
  core::StatusOr<core::RobotModel> joint = core::CompileRobotProblem(run.problem, job_rover);
  EXPECT_TRUE(joint.ok()) << joint.status().message();
  core::Schedule schedule;
  schedule.start.assign(joint->model.activities.size(), -1);
  for (const proto::AgentReport& report : run.result.reports) {
    for (const proto::ActivityReport& a : report.activities()) {
      const int job = JobIndex(run.problem, a.activity().job());
      for (core::ActivityId id : joint->job_activities[static_cast<size_t>(job)]) {
        const core::RobotActivity& info = joint->activities[static_cast<size_t>(id)];
        const bool kind = (info.kind == core::RobotActivityKind::kLoad && a.activity().kind() == proto::ActivityRef::LOAD) ||
                          (info.kind == core::RobotActivityKind::kUnload && a.activity().kind() == proto::ActivityRef::UNLOAD) ||
                          (info.kind == core::RobotActivityKind::kProcess && a.activity().kind() == proto::ActivityRef::PROCESS);
        if (kind && info.operation + 1 == a.activity().index()) {
          schedule.start[static_cast<size_t>(id)] = actual ? a.actual_start() : a.planned_start();
        }
      }
    }
  }
  for (core::Time start : schedule.start) EXPECT_GE(start, 0);
  schedule.makespan = core::CalcMakespan(joint->model, schedule.start);
  return core::ValidateSchedule(joint->model, schedule);
}

// With no events, every rover executes exactly what it planned, and the fleet's joint
// plan (facilities shared) satisfies every constraint of the whole problem.
TEST(SharedFacilities, TheJointPlanIsValidAndExecutedAsPlanned) {
  for (uint64_t seed : {1, 2, 3}) {
    for (Dispatch dispatch : {proto::TraceHeader::AUCTION, proto::TraceHeader::ROUND_ROBIN}) {
      // Few laboratories for many jobs: the rovers compete for them.
      const proto::Scenario scenario = Generated(3, 9, seed, 2);
      RunOptions options;
      options.dispatch = dispatch;
      const FleetRun run = RunFleet(scenario, options);
      ASSERT_TRUE(run.result.completed) << run.result.failure;
      for (const proto::AgentReport& report : run.result.reports) {
        if (report.jobs_size() == 0) continue;
        EXPECT_EQ(report.planned_makespan(), report.actual_makespan()) << report.rover() << " seed " << seed;
        for (const proto::ActivityReport& a : report.activities()) {
          EXPECT_EQ(a.planned_start(), a.actual_start()) << a.name() << " seed " << seed;
        }
      }
      const core::ValidationReport planned = ValidateJointPlan(run, false);
      EXPECT_TRUE(planned.valid) << "seed " << seed << ": "
                                 << (planned.violations.empty() ? "" : planned.violations.front().message);
      int published = 0;
      for (const proto::TraceRecord& record : run.records) {
        if (record.has_plan()) published += record.plan().reservations_size();
      }
      EXPECT_GT(published, 0);
    }
  }
}

// The reservations of the plans never overlap on one facility, rover against rover.
TEST(SharedFacilities, PublishedReservationsNeverOverlap) {
  const FleetRun run = RunFleet(Generated(4, 12, 9, 2), RunOptions{});
  ASSERT_TRUE(run.result.completed) << run.result.failure;
  // The plans kept: each rover's last (the first plans' rounds trace the plans tried).
  std::map<std::string, std::vector<proto::FacilityReservation>> kept;
  for (const proto::TraceRecord& record : run.records) {
    if (record.has_plan()) kept[record.plan().rover()].assign(record.plan().reservations().begin(), record.plan().reservations().end());
  }
  std::vector<proto::FacilityReservation> all;
  for (const auto& [rover, reservations] : kept) all.insert(all.end(), reservations.begin(), reservations.end());
  for (size_t a = 0; a < all.size(); ++a) {
    for (size_t b = a + 1; b < all.size(); ++b) {
      if (all[a].facility() != all[b].facility() || all[a].rover() == all[b].rover()) continue;
      EXPECT_TRUE(all[a].to() <= all[b].from() || all[b].to() <= all[a].from())
          << all[a].rover() << " " << all[a].job() << " [" << all[a].from() << ", " << all[a].to() << ") and "
          << all[b].rover() << " " << all[b].job() << " [" << all[b].from() << ", " << all[b].to() << ")";
    }
  }
}

// The executed joint schedule of the fleet, checked on its own: per facility, the
// intervals its items were there (from the end of the unload that brought each to the
// end of its process, as executed), rover against rover, never overlap. Returns the
// first overlap, or "".
std::string FindExecutedOverlap(const FleetRun& run) {
  struct Presence {
    std::string rover, job;
    int facility = -1;
    int64_t from = 0, to = 0;
  };
  std::vector<Presence> all;
  for (const proto::AgentReport& report : run.result.reports) {
    std::map<std::pair<std::string, int>, int64_t> unloaded;
    for (const proto::ActivityReport& a : report.activities()) {
      if (a.activity().kind() == proto::ActivityRef::UNLOAD) unloaded[{a.activity().job(), a.activity().index()}] = a.actual_end();
    }
    for (const proto::ActivityReport& a : report.activities()) {
      if (a.activity().kind() != proto::ActivityRef::PROCESS || a.actual_end() < 0) continue;
      const int job = JobIndex(run.problem, a.activity().job());
      const int facility = run.problem.jobs[static_cast<size_t>(job)].operations[static_cast<size_t>(a.activity().index() - 1)].facility;
      all.push_back({report.rover(), a.activity().job(), facility, unloaded[{a.activity().job(), a.activity().index()}], a.actual_end()});
    }
  }
  for (size_t i = 0; i < all.size(); ++i) {
    for (size_t k = i + 1; k < all.size(); ++k) {
      const Presence& a = all[i];
      const Presence& b = all[k];
      if (a.facility != b.facility || a.rover == b.rover || a.to <= b.from || b.to <= a.from) continue;
      return a.rover + " " + a.job + " [" + std::to_string(a.from) + ", " + std::to_string(a.to) + ") and " + b.rover +
             " " + b.job + " [" + std::to_string(b.from) + ", " + std::to_string(b.to) + ") at facility " +
             run.problem.facilities[static_cast<size_t>(a.facility)].name;
    }
  }
  return "";
}

// A scripted delay pushes rover A's process at a shared facility into rover B's
// reservation there (A planned first, so it did not hold B's). A's repaired
// reservations are published again; the collision is decided by the rule (the one
// under way keeps its place, else the one published later yields), the yielder is
// told the other's reservation and repairs around it, and the executed schedule never
// has two rovers' items at one facility at once; a thread pool gives the same trace.
TEST(SharedFacilities, ARepairedReservationThatCollidesYieldsByTheRule) {
  int decided = 0;
  for (uint64_t seed : {1, 2, 3, 4, 5, 6}) {
    const proto::Scenario scenario = Generated(2, 6, seed, 2);
    const FleetRun calm = RunFleet(scenario, RunOptions{});
    ASSERT_TRUE(calm.result.completed) << calm.result.failure;
    // A's reservation x, then B's y on the same facility, the closest such pair.
    std::vector<proto::FacilityReservation> a, b;
    for (const proto::TraceRecord& record : calm.records) {
      if (!record.has_plan()) continue;
      auto& into = record.plan().rover() == scenario.rovers(0).name() ? a : b;
      into.assign(record.plan().reservations().begin(), record.plan().reservations().end());
    }
    const proto::FacilityReservation* x = nullptr;
    const proto::FacilityReservation* y = nullptr;
    for (const proto::FacilityReservation& p : a) {
      for (const proto::FacilityReservation& q : b) {
        if (p.facility() != q.facility() || p.to() > q.from() || p.from() < 50) continue;
        if (x == nullptr || q.from() - p.to() < y->from() - x->to()) {
          x = &p;
          y = &q;
        }
      }
    }
    if (x == nullptr) continue;
    // Delay the load that brings x's item, known from the start, so that x starts
    // inside y.
    RunOptions options;
    proto::Event& delay = options.events.emplace_back();
    delay.set_time(0);
    proto::ActivityRef* load = delay.mutable_activity_delay()->mutable_activity();
    load->set_job(x->job());
    load->set_kind(proto::ActivityRef::LOAD);
    load->set_index(x->operation() - 1);
    delay.mutable_activity_delay()->set_amount(y->from() - x->from() + 1);
    const FleetRun run = RunFleet(scenario, options);
    ASSERT_TRUE(run.result.completed) << "seed " << seed << ": " << run.result.failure;
    EXPECT_EQ(FindExecutedOverlap(run), "") << "seed " << seed;
    for (size_t k = 0; k < run.records.size(); ++k) {
      if (!run.records[k].has_reservations()) continue;
      for (const proto::ReservationCollision& c : run.records[k].reservations().collisions()) {
        // The rule, restated: under way keeps its place; else the publisher (later) yields.
        const bool other_keeps = c.other().under_way() || !c.published().under_way();
        const std::string& yielder = other_keeps ? c.published().rover() : c.other().rover();
        const proto::FacilityReservation& kept = other_keeps ? c.other() : c.published();
        EXPECT_EQ(c.yielder(), yielder) << "seed " << seed;
        // The yielder is told the kept reservation at its next observation.
        bool told = false;
        for (size_t n = k + 1; n < run.records.size() && !told; ++n) {
          const proto::TraceRecord& later = run.records[n];
          if (!later.has_observation() || later.observation().rover() != yielder) continue;
          for (const proto::FacilityReservation& held : later.observation().reservations().reservations()) {
            told = told || (held.job() == kept.job() && held.operation() == kept.operation());
          }
          if (later.observation().has_reservations()) break;
        }
        EXPECT_TRUE(told || kept.to() <= run.records[k].reservations().time()) << "seed " << seed << ": " << yielder
                                                                               << " was not told of " << kept.job();
        ++decided;
      }
    }
    EXPECT_EQ(RunFleet(scenario, options, 2).result.trace_hash, run.result.trace_hash) << "seed " << seed;
  }
  EXPECT_GT(decided, 0) << "no delay made a collision: the test proves nothing";
}

// Every dispatch rule gives a lone rover every job, with no auction message: the run
// is the one it always was.
TEST(Dispatch, OneRoverGetsEveryJobWhateverTheRule) {
  const proto::Scenario scenario = Generated(1, 5, 3);
  std::string hash;
  for (Dispatch dispatch : {proto::TraceHeader::AUCTION, proto::TraceHeader::ROUND_ROBIN, proto::TraceHeader::CENTRAL}) {
    RunOptions options;
    options.dispatch = dispatch;
    const FleetRun run = RunFleet(scenario, options);
    ASSERT_TRUE(run.result.completed) << run.result.failure;
    EXPECT_EQ(run.result.auction_rounds, 0);
    ASSERT_EQ(run.result.dealt.size(), 1u);
    EXPECT_EQ(run.result.dealt[0].size(), 5u);
    for (const proto::TraceRecord& record : run.records) EXPECT_FALSE(record.has_auction());
  }
}

// The auction's messages give the same trace on a thread pool of any size.
TEST(Auction, SameTraceOnAThreadPool) {
  const proto::Scenario scenario = Generated(4, 8, 11);
  const std::string inproc = RunFleet(scenario, RunOptions{}).result.trace_hash;
  for (int threads : {1, 3}) EXPECT_EQ(RunFleet(scenario, RunOptions{}, threads).result.trace_hash, inproc) << threads;
}

// The central deal (one joint plan, core::SolveFleet) is the quality reference: its
// fleet's planned makespan (each rover planning as in a run) is no worse than
// round-robin's or the auction's, it deals every job, and the joint plan of the rovers'
// plans is valid for the whole problem.
TEST(Dispatch, CentralIsNoWorseThanRoundRobinAndAuction) {
  for (uint64_t seed : {1, 2, 3, 4}) {
    const proto::Scenario scenario = Generated(2 + static_cast<int>(seed % 3), 7, seed, 3);
    std::map<Dispatch, core::Time> makespan;
    for (Dispatch dispatch : {proto::TraceHeader::AUCTION, proto::TraceHeader::ROUND_ROBIN, proto::TraceHeader::CENTRAL}) {
      RunOptions options;
      options.dispatch = dispatch;
      options.plan_only = true;
      const FleetRun run = RunFleet(scenario, options);
      ASSERT_FALSE(run.result.failed) << DispatchName(dispatch) << " seed " << seed << ": " << run.result.failure;
      size_t dealt = 0;
      for (const std::vector<std::string>& jobs : run.result.dealt) dealt += jobs.size();
      EXPECT_EQ(dealt, run.problem.jobs.size()) << DispatchName(dispatch) << " seed " << seed;
      const core::ValidationReport planned = ValidateJointPlan(run, false);
      EXPECT_TRUE(planned.valid) << DispatchName(dispatch) << " seed " << seed << ": "
                                 << (planned.violations.empty() ? "" : planned.violations.front().message);
      makespan[dispatch] = run.result.planned_makespan;
    }
    // Within 5%: the agents plan with IFLAT's restarts, each rover's few jobs, and their
    // sequential plans can beat the joint IFLAT on an assignment (seed 3: central 1480,
    // round-robin 1423, 4.0%; SolveFleet finds the same 1480 with 10 IFLAT candidates and
    // max_fail 1000).
    EXPECT_LE(makespan[proto::TraceHeader::CENTRAL], makespan[proto::TraceHeader::ROUND_ROBIN] * 105 / 100) << "seed " << seed;
    EXPECT_LE(makespan[proto::TraceHeader::CENTRAL], makespan[proto::TraceHeader::AUCTION] * 105 / 100) << "seed " << seed;
  }
}

// The first plans' improvement rounds (coordinator/simulation.h): the fleet's planned
// makespan is that of each rover's last plan, never above the first round's; a round
// is kept only when it shortens it, and an undone one gives back the plans as before.
TEST(FirstPlans, RoundsKeepOnlyWhatShortensTheFleetPlan) {
  int tried = 0;
  int kept = 0;
  for (uint64_t seed : {1, 2, 3, 4, 5, 6}) {
    for (Dispatch dispatch : {proto::TraceHeader::AUCTION, proto::TraceHeader::ROUND_ROBIN}) {
      RunOptions options;
      options.dispatch = dispatch;
      options.plan_only = true;
      const FleetRun run = RunFleet(Generated(3 + static_cast<int>(seed % 4), 12, seed), options);
      ASSERT_FALSE(run.result.failed) << run.result.failure;
      // Each rover's first plan, its plan as the trace goes, and as kept.
      std::map<std::string, proto::PlanRecord> first;
      std::map<std::string, proto::PlanRecord> now;
      std::map<std::string, proto::PlanRecord> held;
      std::set<int> rounds;
      int round = 0;
      auto same = [](proto::PlanRecord a, proto::PlanRecord b) {
        a.clear_round();
        a.clear_undo();
        b.clear_round();
        b.clear_undo();
        return a.SerializeAsString() == b.SerializeAsString();
      };
      auto span = [](const std::map<std::string, proto::PlanRecord>& plans) {
        int64_t m = 0;
        for (const auto& [rover, plan] : plans) m = std::max(m, plan.makespan());
        return m;
      };
      // A round is kept when its plans (with those of the rovers it left alone)
      // shorten the fleet's plan.
      auto close_round = [&] {
        if (round == 0 || span(now) < span(held)) held = now;
      };
      bool undoing = false;
      for (const proto::TraceRecord& record : run.records) {
        if (!record.has_plan()) continue;
        const proto::PlanRecord& plan = record.plan();
        ASSERT_TRUE(plan.ok()) << plan.error();
        if (plan.undo()) {
          // After the rounds, an undone rover plans exactly its kept plan again.
          if (!undoing) close_round();
          undoing = true;
          ASSERT_TRUE(held.contains(plan.rover()));
          EXPECT_TRUE(same(plan, held[plan.rover()])) << plan.rover() << " seed " << seed;
          now[plan.rover()] = plan;
          continue;
        }
        ASSERT_FALSE(undoing) << "a round's plan after the undone ones, seed " << seed;
        if (plan.round() != round) {
          close_round();
          round = plan.round();
          rounds.insert(round);
        }
        if (round == 0) first[plan.rover()] = plan;
        now[plan.rover()] = plan;
      }
      if (!undoing) close_round();
      // Every agent ends with its kept plan.
      for (const auto& [rover, plan] : held) EXPECT_TRUE(same(now[rover], plan)) << rover << " seed " << seed;
      const int64_t first_span = span(first);
      const int64_t last_span = span(held);
      EXPECT_EQ(run.result.planned_makespan, last_span) << "seed " << seed;
      EXPECT_LE(last_span, first_span) << "seed " << seed;
      tried += static_cast<int>(rounds.size());
      if (last_span < first_span) ++kept;
    }
  }
  // The rounds do something on these fleets: some are tried, some shorten the plan.
  EXPECT_GT(tried, 0);
  EXPECT_GT(kept, 0);
}

// A rover disabled for good: its jobs not on board are auctioned again among the
// others and delivered; the run replays to the same trace.
TEST(RoverDisabled, ItsJobsAreAuctionedAgainAndDelivered) {
  const proto::Scenario scenario = ThreeRovers();
  RunOptions options;
  proto::Event& e = options.events.emplace_back();
  e.set_time(150);
  e.mutable_rover_disabled()->set_rover("r2");
  const FleetRun run = RunFleet(scenario, options);
  const proto::RoverDisabledRecord* disabled = nullptr;
  for (const proto::TraceRecord& record : run.records) {
    if (record.has_disabled()) disabled = &record.disabled();
  }
  ASSERT_NE(disabled, nullptr);
  EXPECT_EQ(disabled->rover(), "r2");
  EXPECT_EQ(run.result.rovers_disabled, 1);
  EXPECT_GT(disabled->transfers_size(), 0);
  for (const proto::JobTransfer& t : disabled->transfers()) EXPECT_NE(t.to_rover(), "r2");
  // Every job is delivered but those lost on board the disabled rover.
  EXPECT_EQ(run.result.completed_jobs + disabled->lost_jobs_size(), run.result.total_jobs) << run.result.failure;
  for (const JobOutcome& job : run.result.jobs) {
    if (!job.delivered) {
      EXPECT_NE(job.why.find("disabled"), std::string::npos) << job.why;
    }
  }
  // Replay from the trace's own options.
  core::StatusOr<std::unique_ptr<Simulation>> again = Simulation::Create(scenario, OptionsOfTrace(run.records));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ((*again)->Run(nullptr).trace_hash, run.result.trace_hash);
}

// lunar-oxygen-fleet with its terrain: hauler1 is disabled at 4000 while driving to the
// crater mine, and at 4278, one time unit into its load there (4277-4457).
FleetRun RunLunarFleetDisabling(core::Time at) {
  core::StatusOr<proto::Scenario> scenario =
      proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/lunar-oxygen-fleet.textproto");
  EXPECT_TRUE(scenario.ok()) << scenario.status().message();
  RunOptions options;
  options.seed = scenario->seed();
  proto::Event& e = options.events.emplace_back();
  e.set_time(at);
  e.mutable_rover_disabled()->set_rover("hauler1");
  return RunFleet(*scenario, options);
}

// The others bid for its jobs from where they stand, mid-drive ones from a site of their
// own: on ground with routes that site needs its routes too (it had none, and the
// dispatcher read past the route table).
TEST(RoverDisabled, RoversMidDriveOnTerrainTakeItsJobs) {
  const FleetRun run = RunLunarFleetDisabling(4000);
  EXPECT_TRUE(run.result.completed) << run.result.failure;
  EXPECT_EQ(run.result.completed_jobs, 8);
}

// What the disabled rover holds is lost with it: an item its arm holds (lunar-oxygen-fleet
// at 4278), and one whose load it began in the cycle before, which no report of its says
// (a generated fleet of 4 rovers, r1 disabled at 1744 as it loads j10; before, j10 was
// auctioned again and its new rover waited for the item until the run failed).
const proto::RoverDisabledRecord* DisabledRecord(const FleetRun& run) {
  for (const proto::TraceRecord& record : run.records) {
    if (record.has_disabled()) return &record.disabled();
  }
  return nullptr;
}
TEST(RoverDisabled, WhatItHoldsIsLostWithIt) {
  const FleetRun lunar = RunLunarFleetDisabling(4278);
  const proto::RoverDisabledRecord* disabled = DisabledRecord(lunar);
  ASSERT_NE(disabled, nullptr);
  ASSERT_EQ(disabled->lost_jobs_size(), 1);
  EXPECT_EQ(disabled->lost_jobs(0), "crater_batch2");
  for (const proto::JobTransfer& t : disabled->transfers()) EXPECT_NE(t.job(), "crater_batch2");
  EXPECT_TRUE(lunar.result.failure.empty()) << lunar.result.failure;
  EXPECT_EQ(lunar.result.completed_jobs, 7);

  proto::GeneratorOptions generator;
  generator.family = proto::ScenarioFamily::kShared;
  generator.rovers = 4;
  generator.jobs = 16;
  generator.facilities = 2;
  generator.min_operations = 2;
  generator.max_operations = 2;
  generator.seed = 20;
  RunOptions options;
  options.seed = 20;
  proto::Event& e = options.events.emplace_back();
  e.set_time(1744);
  e.mutable_rover_disabled()->set_rover("r1");
  const FleetRun fleet = RunFleet(proto::MakeGeneratedScenario(generator), options);
  disabled = DisabledRecord(fleet);
  ASSERT_NE(disabled, nullptr);
  std::vector<std::string> lost(disabled->lost_jobs().begin(), disabled->lost_jobs().end());
  EXPECT_EQ(lost, (std::vector<std::string>{"j10", "j14"}));
  for (const proto::JobTransfer& t : disabled->transfers()) EXPECT_NE(t.job(), "j10");
  EXPECT_TRUE(fleet.result.failure.empty()) << fleet.result.failure;
  EXPECT_EQ(fleet.result.completed_jobs, 14);
}

TEST(RoverDisabled, RandomCampaignsDrawThemButNeverTheLastRover) {
  proto::Scenario scenario = ThreeRovers();
  proto::RandomCampaign campaign;
  campaign.set_rover_disabled_rate(1.0);  // far more than there are rovers
  const std::vector<proto::Event> drawn = DrawCampaign(scenario, campaign, 1, 1000);
  std::vector<std::string> rovers;
  for (const proto::Event& e : drawn) {
    ASSERT_TRUE(e.has_rover_disabled());
    rovers.push_back(e.rover_disabled().rover());
  }
  std::sort(rovers.begin(), rovers.end());
  EXPECT_EQ(rovers.size(), 2u);
  EXPECT_EQ(std::unique(rovers.begin(), rovers.end()), rovers.end());
}

// The seed's mission for three haulers sharing the oxygen plant: without events each
// executes exactly its plan, and the joint plan is valid for the whole problem. Its
// rugged ground is left out: the planner's travel times do not know terrain yet (one
// rover on lunar-oxygen deviates from its plan there too).
TEST(SharedFacilities, LunarOxygenFleetRunsAsPlanned) {
  core::StatusOr<proto::Scenario> scenario =
      proto::LoadScenarioFile(std::string(ROVERLOOP_SCENARIOS_DIR) + "/lunar-oxygen-fleet.textproto");
  ASSERT_TRUE(scenario.ok()) << scenario.status().message();
  scenario->clear_terrain();
  RunOptions options;
  options.seed = scenario->seed();
  const FleetRun run = RunFleet(*scenario, options);
  ASSERT_TRUE(run.result.completed) << run.result.failure;
  int working = 0;
  for (const proto::AgentReport& report : run.result.reports) {
    if (report.jobs_size() == 0) continue;
    ++working;
    EXPECT_EQ(report.planned_makespan(), report.actual_makespan()) << report.rover();
  }
  EXPECT_GE(working, 2);
  const core::ValidationReport planned = ValidateJointPlan(run, false);
  EXPECT_TRUE(planned.valid) << (planned.violations.empty() ? "" : planned.violations.front().message);
  const core::ValidationReport actual = ValidateJointPlan(run, true);
  EXPECT_TRUE(actual.valid) << (actual.violations.empty() ? "" : actual.violations.front().message);
}

}  // namespace
}  // namespace roverloop::coordinator
