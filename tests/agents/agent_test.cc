// Tests of one rover's SPA loop against a tiny fake functional layer: a test double
// of world/ that executes commands with the planned travel times, load and unload
// durations and processing times (no physics), applies scripted exogenous events, and
// reports what happened in Observation messages.
#include "agents/rover_agent.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "agents/activity_catalog.h"
#include "agents/schedule_chaining.h"
#include "core/solver.h"
#include "core/validator.h"

namespace roverloop::agents {
namespace {

using core::Time;

// Sites: depot (0, 0), mine (12, 0), lab (12, 9), store (0, 9). Jobs: "rock" from the
// mine through the lab to the store, "dust" from the store through the lab to the mine.
core::RobotProblem MakeProblem() {
  core::RobotProblem p;
  p.name = "two-jobs";
  p.sites = {{"depot", 0, 0}, {"mine", 12, 0}, {"lab", 12, 9}, {"store", 0, 9}};
  p.facilities = {{"lab", 2}};
  p.jobs = {{"rock", 1, {{0, 6}}, 3}, {"dust", 3, {{0, 4}}, 1}};
  core::RoverSpec rover;
  rover.name = "r1";
  rover.depot = 0;
  rover.speed = 1.0;
  rover.load_duration = 2;
  rover.unload_duration = 2;
  rover.capacity = 2;
  rover.energy_per_load = 1;
  rover.energy_per_unload = 1;
  rover.energy_per_metre = 1.0;
  rover.battery_capacity = 100;
  rover.usage_threshold = 0.9;
  rover.initial_level = 100;
  rover.charge_rate = 1;
  p.rovers = {rover};
  const size_t n = p.sites.size();
  p.travel.assign(1, std::vector<std::vector<Time>>(n, std::vector<Time>(n, 0)));
  p.transport_energy = p.travel;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      const double d = std::hypot(p.sites[i].x - p.sites[j].x, p.sites[i].y - p.sites[j].y);
      p.travel[0][i][j] = static_cast<Time>(std::ceil(d / rover.speed));
      p.transport_energy[0][i][j] = static_cast<int64_t>(std::ceil(d * rover.energy_per_metre));
    }
  }
  return p;
}

proto::ActivityRef Ref(const std::string& job, proto::ActivityRef::Kind kind, int index) {
  proto::ActivityRef ref;
  ref.set_job(job);
  ref.set_kind(kind);
  ref.set_index(index);
  return ref;
}

std::string Key(const proto::ActivityRef& ref) {
  return ref.job() + "/" + std::to_string(ref.kind()) + "/" + std::to_string(ref.index());
}

// The fake functional layer of one rover. Commands issued at time t take effect at t;
// Advance() moves to t + 1 and records what completed, reported at the next Observe().
class FakeRover {
 public:
  FakeRover(const core::RobotProblem& problem, std::vector<proto::Event> events)
      : p_(problem), events_(std::move(events)) {
    const core::RoverSpec& rover = p_.rovers[0];
    site_ = rover.depot;
    battery_ = rover.initial_level;
    for (const core::RobotJob& job : p_.jobs) item_site_[job.name] = job.origin;
    ApplyEventsAt(0);
  }

  // A duration change known to the world only (no event is sent).
  void AddHiddenExtra(const proto::ActivityRef& ref, Time extra) { extra_[Key(ref)] += extra; }

  Time time() const { return time_; }
  int carried() const { return static_cast<int>(on_board_.size()); }
  int max_carried() const { return max_carried_; }
  const std::vector<std::pair<Time, Time>>& processes() const { return processes_; }

  proto::Observation Observe() {
    proto::Observation obs;
    obs.set_time(time_);
    obs.set_rover(p_.rovers[0].name);
    obs.set_battery_level(battery_);
    obs.set_carried(carried());
    obs.set_capacity_now(CapacityAt(time_));
    if (!moving_ || arrived_) obs.set_at_site(p_.sites[static_cast<size_t>(moving_ ? target_ : site_)].name);
    for (auto& r : pending_) *obs.add_reports() = r;
    pending_.clear();
    for (size_t f = 0; f < p_.facilities.size(); ++f) {
      proto::FacilityState* s = obs.add_facilities();
      s->set_facility(p_.facilities[f].name);
      s->set_available(Available(static_cast<int>(f), time_));
      s->set_processing_job(facility_[f].job);
    }
    for (const proto::Event& e : events_) {
      if (e.time() == time_) *obs.add_events() = e;
    }
    return obs;
  }

  void Apply(const std::vector<proto::Command>& commands) {
    for (const proto::Command& c : commands) Execute(c);
  }

  void Advance() {
    const core::RoverSpec& rover = p_.rovers[0];
    // Processing during [t, t + 1) on available facilities.
    for (size_t f = 0; f < facility_.size(); ++f) {
      Facility& fac = facility_[f];
      if (fac.job.empty() || !Available(static_cast<int>(f), time_)) continue;
      if (--fac.remaining <= 0) FinishProcess(static_cast<int>(f), time_ + 1);
    }
    ++time_;
    battery_ = std::min(rover.battery_capacity, battery_ + rover.charge_rate);
    ApplyEventsAt(time_);
    if (moving_ && !arrived_ && arrive_at_ <= time_) {
      arrived_ = true;
      Report(proto::ActionReport::ARRIVED, arrive_at_, "", {})->set_site(p_.sites[static_cast<size_t>(target_)].name);
    }
    if (arm_busy_ && !arm_done_ && arm_end_ <= time_) CompleteArm();
    StartProcesses();
  }

 private:
  struct Facility {
    std::string job;
    Time remaining = 0;
    Time started = 0;
    std::vector<std::string> queue;
  };

  proto::ActionReport* Report(proto::ActionReport::Kind kind, Time t, const std::string& job,
                              const proto::ActivityRef& ref) {
    proto::ActionReport& r = pending_.emplace_back();
    r.set_kind(kind);
    r.set_time(t);
    r.set_job(job);
    if (!ref.job().empty()) *r.mutable_activity() = ref;
    return &r;
  }
  void Refuse(const proto::Command& c, const std::string& why) {
    Report(proto::ActionReport::REFUSED, time_, c.job(), c.activity())->set_reason(why);
  }

  bool Available(int f, Time t) const {
    for (const proto::Event& e : events_) {
      if (e.time() <= t && e.has_facility_breakdown() && e.facility_breakdown().facility() == p_.facilities[static_cast<size_t>(f)].name &&
          e.facility_breakdown().from() <= t && t < e.facility_breakdown().to()) {
        return false;
      }
    }
    return true;
  }
  int CapacityAt(Time t) const {
    int capacity = p_.rovers[0].capacity;
    for (const proto::Event& e : events_) {
      if (e.time() <= t && e.has_capacity_loss() && e.capacity_loss().from() <= t && t < e.capacity_loss().to()) {
        capacity -= e.capacity_loss().amount();
      }
    }
    return capacity;
  }
  void ApplyEventsAt(Time t) {
    for (const proto::Event& e : events_) {
      if (e.time() != t) continue;
      if (e.has_energy_loss()) battery_ -= e.energy_loss().amount();
      if (e.has_duration_change()) extra_[Key(e.duration_change().activity())] += e.duration_change().extra();
      if (e.has_activity_delay()) release_[Key(e.activity_delay().activity())] = t + e.activity_delay().amount();
    }
  }
  int JobIndex(const std::string& name) const {
    for (size_t j = 0; j < p_.jobs.size(); ++j) {
      if (p_.jobs[j].name == name) return static_cast<int>(j);
    }
    return -1;
  }
  int SiteIndex(const std::string& name) const {
    for (size_t s = 0; s < p_.sites.size(); ++s) {
      if (p_.sites[s].name == name) return static_cast<int>(s);
    }
    return -1;
  }

  void Execute(const proto::Command& c) {
    const core::RoverSpec& rover = p_.rovers[0];
    switch (c.kind()) {
      case proto::Command::START_MOVING: {
        const int to = SiteIndex(c.location());
        if (moving_ || arm_busy_ || to < 0) return Refuse(c, "busy");
        moving_ = true;
        arrived_ = false;
        target_ = to;
        arrive_at_ = time_ + p_.travel[0][static_cast<size_t>(site_)][static_cast<size_t>(to)];
        battery_ -= p_.transport_energy[0][static_cast<size_t>(site_)][static_cast<size_t>(to)];
        Report(proto::ActionReport::MOVE_STARTED, time_, "", {});
        if (arrive_at_ <= time_) {
          arrived_ = true;
          Report(proto::ActionReport::ARRIVED, time_, "", {})->set_site(c.location());
        }
        return;
      }
      case proto::Command::END_MOVING:
        if (moving_ && arrived_) {
          site_ = target_;
          moving_ = false;
        }
        return;
      case proto::Command::START_LOAD:
      case proto::Command::START_UNLOAD: {
        const bool load = c.kind() == proto::Command::START_LOAD;
        const int job = JobIndex(c.job());
        if (moving_ || arm_busy_ || job < 0 || SiteIndex(c.location()) != site_) return Refuse(c, "not ready");
        auto release = release_.find(Key(c.activity()));
        if (release != release_.end() && time_ < release->second) return Refuse(c, "delayed");
        if (load) {
          if (item_site_.count(c.job()) == 0 || item_site_[c.job()] != site_ || !processed_[c.job()].empty()) {
            if (!(item_site_.count(c.job()) && item_site_[c.job()] == site_ && processed_[c.job()] == "done")) {
              return Refuse(c, "no item to load");
            }
          }
          if (carried() >= CapacityAt(time_)) return Refuse(c, "full");
          item_site_.erase(c.job());
          processed_[c.job()].clear();
          on_board_.push_back(c.job());
          max_carried_ = std::max(max_carried_, carried());
          battery_ -= rover.energy_per_load;
        } else {
          auto it = std::find(on_board_.begin(), on_board_.end(), c.job());
          if (it == on_board_.end()) return Refuse(c, "not carried");
          battery_ -= rover.energy_per_unload;
        }
        arm_busy_ = true;
        arm_done_ = false;
        arm_load_ = load;
        arm_job_ = c.job();
        arm_ref_ = c.activity();
        arm_end_ = time_ + (load ? rover.load_duration : rover.unload_duration) + extra_[Key(c.activity())];
        Report(load ? proto::ActionReport::LOAD_STARTED : proto::ActionReport::UNLOAD_STARTED, time_, c.job(), c.activity());
        return;
      }
      case proto::Command::END_LOAD:
      case proto::Command::END_UNLOAD:
        if (arm_busy_ && arm_done_) arm_busy_ = false;
        return;
      default:
        return;
    }
  }

  void CompleteArm() {
    arm_done_ = true;
    Report(arm_load_ ? proto::ActionReport::LOAD_DONE : proto::ActionReport::UNLOAD_DONE, arm_end_, arm_job_, arm_ref_);
    if (arm_load_) return;
    on_board_.erase(std::find(on_board_.begin(), on_board_.end(), arm_job_));
    item_site_[arm_job_] = site_;
    // An unload at a facility's site queues the item there (its next operation).
    const int j = JobIndex(arm_job_);
    const int op = arm_ref_.index() - 1;
    if (op < static_cast<int>(p_.jobs[static_cast<size_t>(j)].operations.size())) {
      const int f = p_.jobs[static_cast<size_t>(j)].operations[static_cast<size_t>(op)].facility;
      facility_[static_cast<size_t>(f)].queue.push_back(arm_job_);
      processed_[arm_job_] = "waiting";
    }
  }

  void StartProcesses() {
    for (size_t f = 0; f < facility_.size(); ++f) {
      Facility& fac = facility_[f];
      if (!fac.job.empty() || fac.queue.empty() || !Available(static_cast<int>(f), time_)) continue;
      fac.job = fac.queue.front();
      fac.queue.erase(fac.queue.begin());
      const int j = JobIndex(fac.job);
      int op = 0;
      while (p_.jobs[static_cast<size_t>(j)].operations[static_cast<size_t>(op)].facility != static_cast<int>(f)) ++op;
      const proto::ActivityRef ref = Ref(fac.job, proto::ActivityRef::PROCESS, op + 1);
      fac.remaining = p_.jobs[static_cast<size_t>(j)].operations[static_cast<size_t>(op)].processing + extra_[Key(ref)];
      fac.started = time_;
      Report(proto::ActionReport::PROCESS_STARTED, time_, fac.job, ref)->set_facility(p_.facilities[f].name);
      if (fac.remaining <= 0) FinishProcess(static_cast<int>(f), time_);
    }
  }

  void FinishProcess(int f, Time t) {
    Facility& fac = facility_[static_cast<size_t>(f)];
    const int j = JobIndex(fac.job);
    int op = 0;
    while (p_.jobs[static_cast<size_t>(j)].operations[static_cast<size_t>(op)].facility != f) ++op;
    Report(proto::ActionReport::PROCESS_DONE, t, fac.job, Ref(fac.job, proto::ActivityRef::PROCESS, op + 1))
        ->set_facility(p_.facilities[static_cast<size_t>(f)].name);
    processes_.push_back({fac.started, t});
    processed_[fac.job] = "done";
    fac.job.clear();
  }

  core::RobotProblem p_;
  std::vector<proto::Event> events_;
  Time time_ = 0;
  int site_ = 0;
  bool moving_ = false;
  bool arrived_ = false;
  int target_ = 0;
  Time arrive_at_ = 0;
  int64_t battery_ = 0;
  bool arm_busy_ = false;
  bool arm_done_ = false;
  bool arm_load_ = false;
  std::string arm_job_;
  proto::ActivityRef arm_ref_;
  Time arm_end_ = 0;
  std::vector<std::string> on_board_;
  int max_carried_ = 0;
  std::map<std::string, int> item_site_;
  std::map<std::string, std::string> processed_;  // "", "waiting" or "done"
  std::vector<Facility> facility_ = std::vector<Facility>(1);
  std::map<std::string, Time> extra_;
  std::map<std::string, Time> release_;
  std::vector<proto::ActionReport> pending_;
  std::vector<std::pair<Time, Time>> processes_;
};

// Runs the loop until the agent is done or failed (or a step bound, a hang guard).
std::vector<proto::Command> RunMission(RoverAgent& agent, FakeRover& world, Time max_steps = 2000) {
  std::vector<proto::Command> all;
  for (Time step = 0; step < max_steps; ++step) {
    const std::vector<proto::Command> commands = agent.Cycle(world.Observe());
    all.insert(all.end(), commands.begin(), commands.end());
    world.Apply(commands);
    if (agent.done() || agent.failed()) break;
    world.Advance();
  }
  return all;
}

void ExpectValidExecution(const RoverAgent& agent) {
  const core::Model model = agent.MakeExecutedModel();
  const core::ValidationReport report = core::ValidateSchedule(model, agent.MakeExecutedSchedule());
  for (const core::Violation& v : report.violations) ADD_FAILURE() << v.message;
  EXPECT_TRUE(report.valid);
  for (const ActivityExecution& a : agent.report().activities) {
    EXPECT_GE(a.actual_start, 0) << a.name;
    EXPECT_GE(a.actual_end, a.actual_start) << a.name;
  }
}

bool HasGhost(const RoverAgent& agent, const std::string& text) {
  for (const core::Activity& a : agent.model().activities) {
    if (a.name.rfind(kGhostPrefix, 0) == 0 && a.name.find(text) != std::string::npos) return true;
  }
  return false;
}

proto::Event DurationChange(Time time, const proto::ActivityRef& ref, Time extra) {
  proto::Event e;
  e.set_time(time);
  *e.mutable_duration_change()->mutable_activity() = ref;
  e.mutable_duration_change()->set_extra(extra);
  return e;
}

proto::Event Breakdown(Time time, const std::string& facility, Time from, Time to) {
  proto::Event e;
  e.set_time(time);
  e.mutable_facility_breakdown()->set_facility(facility);
  e.mutable_facility_breakdown()->set_from(from);
  e.mutable_facility_breakdown()->set_to(to);
  return e;
}

AgentOptions Options(RepairStrategy strategy, bool iflat = false) {
  AgentOptions options;
  options.strategy = strategy;
  options.iflat_after_repair = iflat;
  options.plan_max_fail = 50;
  options.repair_max_fail = 20;
  options.repair_max_iterations = 100;
  return options;
}

TEST(ActivityCatalogTest, RefsRoundTripThroughTheChain) {
  const core::RobotProblem problem = MakeProblem();
  const core::RobotModel robot = core::CompileRobotProblem(problem).value();
  const ActivityCatalog catalog(problem, robot);
  for (core::ActivityId a = 0; a < catalog.num_activities(); ++a) {
    const auto found = catalog.Find(catalog.RefOf(a));
    ASSERT_TRUE(found.has_value());
    EXPECT_EQ(*found, a);
  }
  EXPECT_EQ(robot.model.activities[static_cast<size_t>(*catalog.Find(Ref("rock", proto::ActivityRef::UNLOAD, 2)))].name,
            "rock.Uend");
  EXPECT_EQ(robot.model.activities[static_cast<size_t>(*catalog.Find(Ref("dust", proto::ActivityRef::PROCESS, 1)))].name,
            "dust.P1");
  EXPECT_FALSE(catalog.Find(Ref("rock", proto::ActivityRef::PROCESS, 2)).has_value());
  EXPECT_FALSE(catalog.Find(Ref("rock", proto::ActivityRef::LOAD, -1)).has_value());
  EXPECT_FALSE(catalog.Find(Ref("nope", proto::ActivityRef::LOAD, 0)).has_value());
  EXPECT_FALSE(catalog.Find(Ref("rock", proto::ActivityRef::ACTIVITY_KIND_UNSPECIFIED, 0)).has_value());
}

TEST(ScheduleChainingTest, ChainsHoldOnTheScheduleAndOrderTheArm) {
  const core::RobotProblem problem = MakeProblem();
  const core::RobotModel robot = core::CompileRobotProblem(problem).value();
  core::SolverOptions solver;
  const core::SolveResult solved = core::Solve(robot.model, solver);
  ASSERT_TRUE(solved.found);
  const std::vector<core::Precedence> chains = MakeChainPrecedences(robot.model, solved.schedule);
  // Every chain holds on the schedule it came from.
  auto time_of = [&](core::PointId p) {
    const core::ActivityId a = core::ActivityOf(p);
    return solved.schedule.start[static_cast<size_t>(a)] +
           (core::IsStart(p) ? 0 : robot.model.activities[static_cast<size_t>(a)].duration);
  };
  for (const core::Precedence& c : chains) EXPECT_GE(time_of(c.to) - time_of(c.from), c.lag);
  // The arm's 6 activities give 5 chain links; the lab's 2 processes one.
  EXPECT_GE(chains.size(), 6u);
  // With the chains posted, the earliest-start schedule has no unary or capacity conflict.
  core::PartialOrderSchedule pos = core::PartialOrderSchedule::Make(robot.model).value();
  for (const core::Precedence& c : chains) ASSERT_TRUE(pos.Post(c));
  for (const core::ResourceConflict& conflict : core::CalcResourceConflicts(pos, core::McsSampling::kLinear)) {
    EXPECT_EQ(conflict.resource.rfind("battery", 0), 0u) << conflict.resource;
  }
}

TEST(RoverAgentTest, BadArgumentsAreErrorsNotCrashes) {
  const core::RobotProblem problem = MakeProblem();
  RoverAgent bad_rover(problem, 3, AgentOptions{});
  EXPECT_EQ(bad_rover.Plan().message(), "rover = 3: must be in [0, 1) with a travel and energy matrix per rover");
  RoverAgent bad_job(problem, 0, AgentOptions{}, {0, 0});
  EXPECT_EQ(bad_job.Plan().message(), "jobs[1] = 0: must be a distinct job index in [0, 2)");
  EXPECT_TRUE(bad_job.Cycle(proto::Observation{}).empty());
}

TEST(RoverAgentTest, WithoutEventsExecutionFollowsThePlan) {
  const core::RobotProblem problem = MakeProblem();
  RoverAgent agent(problem, 0, Options(RepairStrategy::kLocal));
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {});
  const std::vector<proto::Command> commands = RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_FALSE(agent.failed());
  EXPECT_TRUE(agent.report().repairs.empty());
  EXPECT_EQ(agent.report().propagations, 0);
  for (const ActivityExecution& a : agent.report().activities) {
    EXPECT_EQ(a.actual_start, a.planned_start) << a.name;
    EXPECT_EQ(a.actual_end, a.planned_end) << a.name;
  }
  EXPECT_EQ(agent.actual_makespan(), agent.planned_makespan());
  EXPECT_GT(agent.planned_makespan(), 0);
  ExpectValidExecution(agent);
  // Six arm activities: a start and an end each, and loads and unloads name their job.
  int loads = 0, unloads = 0;
  for (const proto::Command& c : commands) {
    EXPECT_EQ(c.rover(), "r1");
    if (c.kind() == proto::Command::START_LOAD) ++loads;
    if (c.kind() == proto::Command::START_UNLOAD) ++unloads;
    if (c.kind() == proto::Command::START_LOAD || c.kind() == proto::Command::START_UNLOAD) {
      EXPECT_FALSE(c.job().empty());
      EXPECT_EQ(c.activity().job(), c.job());
    }
  }
  EXPECT_EQ(loads, 4);
  EXPECT_EQ(unloads, 4);
}

// A repair strategy, with or without IFLAT after the repair.
struct StrategyCase {
  RepairStrategy strategy;
  bool iflat;
};

// The case's name in ctest: "local", "globalWithIflat", ...
std::string CaseName(const StrategyCase& c) {
  return std::string(RepairStrategyName(c.strategy)) + (c.iflat ? "WithIflat" : "");
}

// ctest shows the case by name, not by its bytes.
void PrintTo(const StrategyCase& c, std::ostream* out) { *out << CaseName(c); }

class StrategyTest : public ::testing::TestWithParam<StrategyCase> {
 protected:
  AgentOptions options() const { return Options(GetParam().strategy, GetParam().iflat); }
};

TEST_P(StrategyTest, DurationChangeIsRepairedAndEveryJobCompletes) {
  const core::RobotProblem problem = MakeProblem();
  RoverAgent agent(problem, 0, options());
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {DurationChange(1, Ref("rock", proto::ActivityRef::PROCESS, 1), 9)});
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  ASSERT_FALSE(agent.report().repairs.empty());
  const proto::RepairRecord& repair = agent.report().repairs.front();
  EXPECT_EQ(repair.time(), 1);
  EXPECT_EQ(repair.cause(), "duration change of rock.P1 (+9)");
  EXPECT_TRUE(repair.succeeded());
  EXPECT_EQ(repair.strategy(), GetParam().strategy == RepairStrategy::kGlobal ? proto::RepairRecord::GLOBAL
                                                                                 : proto::RepairRecord::LOCAL);
  EXPECT_EQ(repair.rover(), "r1");
  EXPECT_EQ(agent.report().repairs.size(), agent.report().repair_wall_seconds.size());
  EXPECT_EQ(agent.report().events.size(), 1u);
  ExpectValidExecution(agent);
  // The process really took 6 + 9.
  const ActivityExecution& p1 = agent.report().activities[2];
  EXPECT_EQ(p1.name, "rock.P1");
  EXPECT_EQ(p1.actual_end - p1.actual_start, 15);
}

TEST_P(StrategyTest, FacilityBreakdownBecomesAGhostAndEveryJobCompletes) {
  const core::RobotProblem problem = MakeProblem();
  RoverAgent planned(problem, 0, options());
  ASSERT_TRUE(planned.Plan().ok());
  // Break the lab down over the first planned process.
  Time first = planned.report().activities[2].planned_start;
  for (const ActivityExecution& a : planned.report().activities) {
    if (a.ref.kind() == proto::ActivityRef::PROCESS) first = std::min(first, a.planned_start);
  }
  const Time from = first, to = first + 12;
  RoverAgent agent(problem, 0, options());
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {Breakdown(0, "lab", from, to)});
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_TRUE(HasGhost(agent, "breakdown of facility 'lab'"));
  ASSERT_FALSE(agent.report().repairs.empty());
  EXPECT_EQ(agent.report().repairs.front().cause(),
            "breakdown of facility 'lab' over [" + std::to_string(from) + ", " + std::to_string(to) + ")");
  ExpectValidExecution(agent);
  for (const auto& [start, end] : world.processes()) EXPECT_TRUE(end <= from || start >= to) << start << ".." << end;
  EXPECT_GT(agent.actual_makespan(), agent.planned_makespan());
}

TEST_P(StrategyTest, CapacityLossIsAGhostUse) {
  core::RobotProblem problem = MakeProblem();
  RoverAgent planned(problem, 0, options());
  ASSERT_TRUE(planned.Plan().ok());
  const Time makespan = planned.planned_makespan();
  // Capacity 2 -> 1 over the whole mission: never two items on board.
  proto::Event loss;
  loss.set_time(0);
  loss.mutable_capacity_loss()->set_rover("r1");
  loss.mutable_capacity_loss()->set_amount(1);
  loss.mutable_capacity_loss()->set_from(0);
  loss.mutable_capacity_loss()->set_to(10 * makespan);
  RoverAgent agent(problem, 0, options());
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {loss});
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_TRUE(HasGhost(agent, "capacity loss of 1"));
  EXPECT_EQ(world.max_carried(), 1);
  ExpectValidExecution(agent);
}

TEST_P(StrategyTest, EnergyLossIsAGhostConsumptionAndTheRoverWaitsToRecharge) {
  const core::RobotProblem problem = MakeProblem();
  // The floor is 10; at time 1 the rover has 100 - 12 (the trip to the mine) + 1 = 89.
  // Losing 78 leaves 11: it must recharge before going on.
  proto::Event loss;
  loss.set_time(1);
  loss.mutable_energy_loss()->set_rover("r1");
  loss.mutable_energy_loss()->set_amount(78);
  RoverAgent agent(problem, 0, options());
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {loss});
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_TRUE(HasGhost(agent, "energy loss of 78 at 1"));
  // The world and the model agree on the level, so no resynchronisation was needed.
  EXPECT_FALSE(HasGhost(agent, "battery resynchronisation"));
  EXPECT_GT(agent.actual_makespan(), agent.planned_makespan());
  ExpectValidExecution(agent);
}

TEST_P(StrategyTest, HiddenOverrunIsSensedAndAbsorbed) {
  const core::RobotProblem problem = MakeProblem();
  RoverAgent agent(problem, 0, options());
  ASSERT_TRUE(agent.Plan().ok());
  FakeRover world(problem, {});
  world.AddHiddenExtra(Ref("rock", proto::ActivityRef::LOAD, 0), 5);
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_GT(agent.report().propagations + static_cast<int64_t>(agent.report().repairs.size()), 0);
  const ActivityExecution& l0 = agent.report().activities[0];
  EXPECT_EQ(l0.name, "rock.L0");
  EXPECT_EQ(l0.actual_end - l0.actual_start, 7);
  ExpectValidExecution(agent);
}

TEST_P(StrategyTest, ActivityDelayPostponesTheStart) {
  const core::RobotProblem problem = MakeProblem();
  RoverAgent agent(problem, 0, options());
  ASSERT_TRUE(agent.Plan().ok());
  const ActivityExecution planned_l0 = agent.report().activities[0];
  proto::Event delay;
  delay.set_time(0);
  *delay.mutable_activity_delay()->mutable_activity() = planned_l0.ref;
  delay.mutable_activity_delay()->set_amount(planned_l0.planned_start + 8);  // from time 0 in the fake
  FakeRover world(problem, {delay});
  RunMission(agent, world);
  ASSERT_TRUE(agent.done()) << agent.failure();
  EXPECT_GE(agent.report().activities[0].actual_start, 2 * planned_l0.planned_start + 8);
  ExpectValidExecution(agent);
}

TEST_P(StrategyTest, BreakdownPastTheHorizonFailsTheMissionWithAReason) {
  const core::RobotProblem problem = MakeProblem();
  RoverAgent agent(problem, 0, options());
  ASSERT_TRUE(agent.Plan().ok());
  const Time horizon = agent.model().horizon;
  FakeRover world(problem, {Breakdown(0, "lab", 0, horizon + 1000)});
  RunMission(agent, world, horizon + 10);
  EXPECT_FALSE(agent.done());
  ASSERT_TRUE(agent.failed());
  EXPECT_LT(world.time(), 5) << "the failure must be found at once, not at the horizon";
  EXPECT_NE(agent.failure().find("mission failed at time 0: no schedule repairs breakdown of facility 'lab' over [0, " +
                                 std::to_string(horizon + 1000) + ")"),
            std::string::npos)
      << agent.failure();
  EXPECT_FALSE(agent.report().repairs.empty());
  EXPECT_FALSE(agent.report().repairs.back().succeeded());
  EXPECT_FALSE(agent.report().repairs.back().failure().empty());
  // Once failed, the agent commands nothing.
  EXPECT_TRUE(agent.Cycle(world.Observe()).empty());
}

INSTANTIATE_TEST_SUITE_P(Strategies, StrategyTest,
                         ::testing::Values(StrategyCase{RepairStrategy::kLocal, false},
                                           StrategyCase{RepairStrategy::kGlobal, false},
                                           StrategyCase{RepairStrategy::kLocal, true},
                                           StrategyCase{RepairStrategy::kGlobal, true}),
                         [](const auto& param_info) { return CaseName(param_info.param); });

TEST(RoverAgentTest, SameInputsGiveTheSameCommands) {
  const core::RobotProblem problem = MakeProblem();
  auto run = [&](RepairStrategy strategy) {
    RoverAgent agent(problem, 0, Options(strategy, true));
    EXPECT_TRUE(agent.Plan().ok());
    FakeRover world(problem, {DurationChange(1, Ref("dust", proto::ActivityRef::LOAD, 0), 4),
                              Breakdown(2, "lab", 20, 30)});
    std::string trace;
    for (const proto::Command& c : RunMission(agent, world)) trace += c.SerializeAsString();
    for (const proto::RepairRecord& r : agent.report().repairs) trace += r.SerializeAsString();
    EXPECT_TRUE(agent.done()) << agent.failure();
    return trace;
  };
  for (RepairStrategy strategy : {RepairStrategy::kLocal, RepairStrategy::kGlobal}) {
    const std::string first = run(strategy);
    EXPECT_FALSE(first.empty());
    EXPECT_EQ(first, run(strategy));
  }
}

TEST(RoverAgentTest, ServesOnlyItsJobs) {
  const core::RobotProblem problem = MakeProblem();
  RoverAgent agent(problem, 0, Options(RepairStrategy::kLocal), {1});
  ASSERT_TRUE(agent.Plan().ok());
  EXPECT_EQ(agent.robot_model().job_activities.size(), 1u);
  EXPECT_EQ(agent.report().activities.front().ref.job(), "dust");
  FakeRover world(problem, {});
  for (const proto::Command& c : RunMission(agent, world)) EXPECT_NE(c.job(), "rock");
  EXPECT_TRUE(agent.done()) << agent.failure();
}

}  // namespace
}  // namespace roverloop::agents
