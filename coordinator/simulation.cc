#include "coordinator/simulation.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <set>
#include <optional>
#include <thread>

#include "coordinator/event_campaign.h"
#include "coordinator/in_process_agents.h"
#include "coordinator/reservation_table.h"
#include "proto/link_frame.h"
#include "proto/scenario_loader.h"

namespace roverloop::coordinator {
namespace {

constexpr const char* kTraceVersion = "roverloop-trace-2";

// Keeps of `observation` what concerns the rover whose jobs are `jobs` (job names):
// its own arm and drive, the processes of its jobs, breakdowns (facilities are
// shared), and the events that name it or its jobs. The world tells every rover of
// every process; an agent of a large fleet would otherwise wake for all of them.
void KeepWhatConcerns(proto::Observation& observation, const std::set<std::string>& jobs) {
  auto mine = [&](const std::string& job) { return job.empty() || jobs.contains(job); };
  google::protobuf::RepeatedPtrField<proto::ActionReport> reports;
  for (proto::ActionReport& report : *observation.mutable_reports()) {
    const bool process = report.kind() == proto::ActionReport::PROCESS_STARTED ||
                         report.kind() == proto::ActionReport::PROCESS_DONE;
    if (!process || mine(report.job())) *reports.Add() = std::move(report);
  }
  *observation.mutable_reports() = std::move(reports);
  google::protobuf::RepeatedPtrField<proto::Event> events;
  for (proto::Event& e : *observation.mutable_events()) {
    bool keep = true;
    if (e.has_capacity_loss()) keep = e.capacity_loss().rover() == observation.rover();
    if (e.has_energy_loss()) keep = e.energy_loss().rover() == observation.rover();
    if (e.has_activity_delay()) keep = jobs.contains(e.activity_delay().activity().job());
    if (e.has_duration_change()) keep = jobs.contains(e.duration_change().activity().job());
    if (e.has_rover_disabled()) keep = false;  // the coordinator acts on it
    if (keep) *events.Add() = std::move(e);
  }
  *observation.mutable_events() = std::move(events);
}

// The improvement rounds of the first plans stop once they have made this many plans
// per rover (Simulation::Run): a fleet of R rovers can try 2 R orders of up to R plans
// each (unbounded, a 32-rover auction plan took 88 s instead of 31); below 8 rovers the
// rounds cannot reach it.
constexpr int64_t kRoundPlansPerRover = 16;

// Whether two plan requests ask for the same plan (`again` aside).
bool SameRequest(const proto::Envelope& a, const proto::Envelope& b) {
  proto::Envelope x = a;
  proto::Envelope y = b;
  x.mutable_plan_request()->set_again(false);
  y.mutable_plan_request()->set_again(false);
  return x.SerializeAsString() == y.SerializeAsString();
}

// What an agent needs to hear about (once KeepWhatConcerns has filtered it): anything
// it senses that is not just time, pose or charge passing, or another rover's item
// moving through a facility.
bool HasNews(const proto::Observation& now, const proto::Observation* last) {
  if (last == nullptr || now.reports_size() > 0 || now.events_size() > 0) return true;
  if (now.carried() != last->carried() || now.capacity_now() != last->capacity_now() ||
      now.at_site() != last->at_site() || now.facilities_size() != last->facilities_size()) {
    return true;
  }
  for (int f = 0; f < now.facilities_size(); ++f) {
    if (now.facilities(f).available() != last->facilities(f).available()) return true;
  }
  return false;
}

int64_t FrameBytes(const proto::Envelope& envelope) {
  return static_cast<int64_t>(proto::kFrameHeaderBytes + envelope.ByteSizeLong());
}

}  // namespace

void GatherEvents(const proto::Scenario& scenario, const proto::EventScript* script,
                  RunOptions& options) {
  options.events.insert(options.events.end(), scenario.events().begin(), scenario.events().end());
  if (scenario.has_random_events()) options.campaigns.push_back(scenario.random_events());
  if (script != nullptr) {
    options.events.insert(options.events.end(), script->events().begin(), script->events().end());
    if (script->has_random_events()) options.campaigns.push_back(script->random_events());
  }
}

proto::Welcome MakeWelcome(const proto::Scenario& scenario, const RunOptions& options, int rover) {
  proto::Welcome welcome;
  welcome.set_protocol_version(proto::kLinkProtocolVersion);
  if (rover >= 0 && rover < scenario.rovers_size()) welcome.set_rover(scenario.rovers(rover).name());
  welcome.set_rover_index(rover);
  *welcome.mutable_scenario() = scenario;
  proto::AgentSetup* setup = welcome.mutable_setup();
  setup->set_seed(options.seed);
  setup->set_strategy(options.strategy);
  setup->set_iflat_after_repair(options.iflat_after_repair);
  return welcome;
}

proto::TraceRecord MakeHeader(const proto::Scenario& scenario, const RunOptions& options) {
  proto::TraceRecord record;
  proto::TraceHeader* header = record.mutable_header();
  header->set_scenario_name(scenario.name());
  *header->mutable_scenario() = scenario;
  header->set_seed(options.seed);
  header->set_strategy(options.strategy);
  header->set_iflat_after_repair(options.iflat_after_repair);
  header->set_dispatch(options.dispatch);
  header->set_step(options.step);
  header->set_version(kTraceVersion);
  return record;
}

RunOptions OptionsOfTrace(const std::vector<proto::TraceRecord>& records) {
  RunOptions options;
  if (records.empty() || !records.front().has_header()) return options;
  const proto::TraceHeader& header = records.front().header();
  options.seed = header.seed();
  options.strategy = header.strategy() == proto::RepairRecord::GLOBAL ? proto::RepairRecord::GLOBAL
                                                                      : proto::RepairRecord::LOCAL;
  options.iflat_after_repair = header.iflat_after_repair();
  options.dispatch = header.dispatch();
  options.step = std::max<int64_t>(1, header.step());
  // The events are recorded after the auction and the plans, before the first
  // observation.
  size_t i = 1;
  while (i < records.size() && (records[i].has_plan() || records[i].has_auction())) ++i;
  for (; i < records.size() && records[i].has_event(); ++i) options.events.push_back(records[i].event());
  for (const proto::TraceRecord& record : records) {
    if (record.has_link()) options.link_events.push_back(record.link());
  }
  return options;
}

core::StatusOr<std::unique_ptr<Simulation>> Simulation::Create(const proto::Scenario& scenario,
                                                               RunOptions options) {
  // The scenario's one validation in a run: MakeRobotProblem validates, and the world
  // is built from what it accepted without validating again.
  core::StatusOr<core::RobotProblem> problem = proto::MakeRobotProblem(scenario);
  if (!problem.ok()) return problem.status();
  if (options.step < 1) {
    return core::Status::Error("step = " + std::to_string(options.step) + ": must be >= 1");
  }
  std::unique_ptr<Simulation> sim(new Simulation());
  sim->scenario_ = scenario;
  sim->options_ = std::move(options);
  sim->problem_ = std::move(problem).value();
  world::WorldOptions world_options;
  world_options.inject_scenario_events = false;  // the trace carries every event
  core::StatusOr<std::unique_ptr<world::World>> made =
      world::World::Create(scenario, sim->options_.seed, world_options);
  if (!made.ok()) return made.status();
  sim->world_ = std::move(made).value();
  return sim;
}

RunResult Simulation::Run(const RecordSink& sink) {
  InProcessAgents agents;
  return Run(sink, agents);
}

namespace {

// One rover's agent as the host sees it.
struct AgentSlot {
  std::unique_ptr<AgentLink> link;
  bool lost = false;
  bool done = false;
  // Disabled for good (Event.rover_disabled): it gets no more observations.
  bool disabled = false;
  core::Time disabled_at = 0;
  // The rover's jobs (scenario indices) and their names, kept together by SetJobs.
  std::vector<int> jobs;
  std::set<std::string> job_names;
  // The last observation sent, to tell news from time passing.
  std::optional<proto::Observation> last_sent;
  // When the agent asked to be observed even without news (world::kNever: never).
  core::Time wake = world::kNever;
  bool awaiting = false;
  proto::Envelope::BodyCase request = proto::Envelope::BODY_NOT_SET;
  std::string lost_reason;
  core::Time lost_at = 0;
  // The others' facility reservations it was last told to hold, and whether the table
  // says otherwise now (it is told with its next observation).
  std::vector<proto::FacilityReservation> told;
  bool retell = false;

  void SetJobs(std::vector<int> indices, const core::RobotProblem& problem) {
    jobs = std::move(indices);
    job_names.clear();
    for (int j : jobs) job_names.insert(problem.jobs[static_cast<size_t>(j)].name);
  }
};

}  // namespace

RunResult Simulation::Run(const RecordSink& sink, AgentConnector& agents) {
  RunResult result;
  TraceWriter hash;
  auto emit = [&](const proto::TraceRecord& record) {
    hash.Write(record);
    if (sink && !sink(record)) result.aborted = true;
    return !result.aborted;
  };
  result.total_jobs = static_cast<int>(problem_.jobs.size());
  const size_t rovers = problem_.rovers.size();
  const std::vector<std::string>& names = world_->rover_names();
  result.lowest_battery.assign(rovers, std::numeric_limits<int64_t>::max());
  result.lowest_battery_time.assign(rovers, 0);
  std::vector<AgentSlot> slots(rovers);
  int64_t cycle = 0;
  core::Time now = 0;

  auto send = [&](size_t r, const proto::Envelope& request) {
    slots[r].link->Send(request);
    slots[r].awaiting = true;
    slots[r].request = request.body_case();
    ++result.messages;
    result.message_bytes += FrameBytes(request);
  };
  auto receive = [&](size_t r) -> core::StatusOr<proto::Envelope> {
    slots[r].awaiting = false;
    core::StatusOr<proto::Envelope> answer = slots[r].link->Receive();
    if (answer.ok()) {
      ++result.messages;
      result.message_bytes += FrameBytes(*answer);
    }
    return answer;
  };
  // The auction's lockstep: every request out, then every answer in rover order.
  auto exchange = [&](const std::vector<std::optional<proto::Envelope>>& requests) {
    std::vector<std::optional<core::StatusOr<proto::Envelope>>> answers(rovers);
    for (size_t r = 0; r < rovers; ++r) {
      if (requests[r]) send(r, *requests[r]);
    }
    for (size_t r = 0; r < rovers; ++r) {
      if (requests[r]) answers[r] = receive(r);
    }
    return answers;
  };
  auto job_name = [&](int j) -> const std::string& { return problem_.jobs[static_cast<size_t>(j)].name; };
  auto record_round = [&](const proto::AuctionRecord& round) {
    proto::TraceRecord record;
    *record.mutable_auction() = round;
    return emit(record);
  };
  // A link event recorded for (cycle, rover, kind), when this run reproduces a trace.
  auto recorded = [&](size_t r, proto::LinkEvent::Kind kind) -> const proto::LinkEvent* {
    for (const proto::LinkEvent& e : options_.link_events) {
      if (e.cycle() == cycle && e.kind() == kind && e.rover() == names[r]) return &e;
    }
    return nullptr;
  };
  // What has been done of every job, by whichever rover, from the reports.
  std::map<std::string, std::map<std::pair<int, int>, proto::ExecutedActivity>> history;
  auto record_history = [&](const proto::Observation& observation) {
    for (const proto::ActionReport& report : observation.reports()) {
      const bool start = report.kind() == proto::ActionReport::LOAD_STARTED ||
                         report.kind() == proto::ActionReport::UNLOAD_STARTED ||
                         report.kind() == proto::ActionReport::PROCESS_STARTED;
      const bool end = report.kind() == proto::ActionReport::LOAD_DONE ||
                       report.kind() == proto::ActionReport::UNLOAD_DONE ||
                       report.kind() == proto::ActionReport::PROCESS_DONE;
      if ((!start && !end) || report.activity().job().empty()) continue;
      const std::pair<int, int> key{static_cast<int>(report.activity().kind()), report.activity().index()};
      auto [it, added] = history[report.activity().job()].try_emplace(key);
      proto::ExecutedActivity& done = it->second;
      if (added) {
        *done.mutable_activity() = report.activity();
        done.set_start(report.time());
        done.set_end(-1);
        if (report.activity().kind() != proto::ActivityRef::PROCESS) done.set_rover(observation.rover());
      }
      if (end) done.set_end(report.time());
    }
  };
  // The rover whose arm holds job j's item now (a load started, the next unload not);
  // empty when none.
  auto holder = [&](int j) -> std::string {
    auto it = history.find(problem_.jobs[static_cast<size_t>(j)].name);
    if (it == history.end()) return "";
    std::string rover;
    int latest = -1;
    for (const auto& [key, done] : it->second) {
      if (done.activity().kind() == proto::ActivityRef::PROCESS) continue;
      // Chain order: LOAD i sits at 3i, UNLOAD i at 3i - 2.
      const int position = done.activity().kind() == proto::ActivityRef::LOAD ? 3 * key.second : 3 * key.second - 2;
      if (position > latest) {
        latest = position;
        rover = done.activity().kind() == proto::ActivityRef::LOAD ? done.rover() : "";
      }
    }
    return rover;
  };
  std::vector<proto::Observation> state(rovers);
  // The facility reservations each rover's plan published (DESIGN.md, "Shared
  // facilities"), and what rover r is told of: every other rover's, in rover order.
  // After a repair, changed reservations are published again; when two collide, the
  // table's rule says who yields (reservation_table.h).
  ReservationTable table(static_cast<int>(rovers));
  bool table_changed = false;
  // A plan made now is made after every other: it holds all the others' reservations.
  auto add_others = [&](size_t r, proto::PlanRequest& plan) {
    for (const proto::FacilityReservation& res : table.HeldBy(static_cast<int>(r), true)) *plan.add_reservations() = res;
  };
  // A reservation is under way once the unload that brings its item has started.
  auto is_under_way = [&](const proto::FacilityReservation& res) {
    auto it = history.find(res.job());
    return it != history.end() && it->second.contains({static_cast<int>(proto::ActivityRef::UNLOAD), res.operation()});
  };
  // Rover r's reservations, marked so; the table's marks brought up to date.
  auto under_way = [&](const google::protobuf::RepeatedPtrField<proto::FacilityReservation>& list) {
    table.MarkUnderWay(is_under_way);
    std::vector<proto::FacilityReservation> out(list.begin(), list.end());
    for (proto::FacilityReservation& res : out) res.set_under_way(is_under_way(res));
    return out;
  };
  // Takes the reservations of rover r's plan into the table and its trace record.
  auto publish = [&](size_t r, const proto::PlanReply& reply, proto::PlanRecord& plan) {
    (void)table.Publish(static_cast<int>(r), under_way(reply.reservations()), now, true);
    table_changed = true;
    if (rovers > 1) *plan.mutable_reservations() = reply.reservations();
  };
  // Every rover whose held reservations the table now changes is told at its next
  // observation.
  auto retell = [&]() {
    if (!table_changed) return;
    table_changed = false;
    table.MarkUnderWay(is_under_way);
    auto same = [](const proto::FacilityReservation& a, const proto::FacilityReservation& b) {
      return a.SerializeAsString() == b.SerializeAsString();
    };
    for (size_t r = 0; r < rovers; ++r) {
      AgentSlot& slot = slots[r];
      if (slot.lost || slot.done || slot.disabled || !slot.link) continue;
      const std::vector<proto::FacilityReservation> held = table.HeldBy(static_cast<int>(r));
      slot.retell = !std::equal(held.begin(), held.end(), slot.told.begin(), slot.told.end(), same);
    }
  };
  // The plan request `request` to rover r: what it holds from now on.
  auto send_plan = [&](size_t r, const proto::Envelope& request) {
    slots[r].told.assign(request.plan_request().reservations().begin(), request.plan_request().reservations().end());
    slots[r].retell = false;
    send(r, request);
  };
  // The slot's jobs whose items are not delivered, by `items` (world_->items()).
  auto undelivered_of = [&](const AgentSlot& slot, const std::vector<world::ItemStatus>& items) {
    std::vector<int> left;
    for (int j : slot.jobs) {
      if (!items[static_cast<size_t>(j)].delivered) left.push_back(j);
    }
    return left;
  };
  auto undelivered = [&](const AgentSlot& slot) { return undelivered_of(slot, world_->items()); };
  // A plan from the current state (mission_resume.h) for rover r's undelivered jobs
  // and `extra`, with the history of `candidates` too (the jobs it bids for).
  auto make_resume = [&](size_t r, const std::vector<int>& extra = {}, const std::vector<int>& candidates = {}) {
    proto::Envelope request;
    proto::PlanRequest* plan = request.mutable_plan_request();
    plan->set_time(now);
    auto add_history = [&](int j) {
      if (auto it = history.find(job_name(j)); it != history.end()) {
        for (const auto& [key, done] : it->second) *plan->add_history() = done;
      }
    };
    std::vector<int> jobs = undelivered(slots[r]);
    jobs.insert(jobs.end(), extra.begin(), extra.end());
    for (int j : jobs) {
      plan->add_jobs(job_name(j));
      add_history(j);
    }
    for (int j : candidates) add_history(j);
    add_others(r, *plan);
    *plan->mutable_state() = state[r];
    for (const proto::Event& e : result.events) {
      if (e.time() > now) break;
      const bool on = (e.has_facility_breakdown() && e.facility_breakdown().to() > now) ||
                      (e.has_capacity_loss() && e.capacity_loss().rover() == names[r] && e.capacity_loss().to() > now) ||
                      e.has_activity_delay() || e.has_duration_change();
      if (on) *plan->add_events() = e;
    }
    return request;
  };
  // Takes rover r's answer to a plan request; false when the run must stop.
  auto take_plan = [&](size_t r) {
    core::StatusOr<proto::Envelope> answer = receive(r);
    proto::TraceRecord record;
    proto::PlanRecord* plan = record.mutable_plan();
    plan->set_time(now);
    plan->set_rover(names[r]);
    for (int j : undelivered(slots[r])) plan->add_jobs(problem_.jobs[static_cast<size_t>(j)].name);
    if (!answer.ok()) {
      plan->set_error(answer.status().message());
    } else {
      plan->set_ok(answer->plan_reply().ok());
      plan->set_error(answer->plan_reply().error());
      plan->set_makespan(answer->plan_reply().makespan());
      publish(r, answer->plan_reply(), *plan);
    }
    if (!emit(record)) return false;
    if (!plan->ok()) {
      result.failed = true;
      result.failure = "rover " + names[r] + " has no plan at t=" + std::to_string(now) + ": " + plan->error();
      return false;
    }
    slots[r].done = false;
    slots[r].last_sent.reset();
    slots[r].wake = now;
    return true;
  };
  std::vector<size_t> replan;  // rovers given jobs this cycle

  // Jobs given back by a lost agent or a disabled rover, with the record that says so
  // (its transfers filled in once they are auctioned again among the others).
  struct GiveBack {
    size_t rover = 0;
    std::vector<int> jobs;
    proto::TraceRecord record;
  };
  std::vector<GiveBack> given_back;
  // Whether rover r keeps job j's item when it stops. A disabled rover keeps what is on
  // board and what its arm handles, which it never lets go (world.h), whether or not a
  // report has said so yet (a load commanded in its last cycle). A lost agent's rover
  // finishes what its arm does, and may have it refused: it keeps what the reports say
  // its arm took.
  auto holds = [&](size_t r, int j, const std::vector<world::ItemStatus>& items) {
    if (!slots[r].disabled) return holder(j) == names[r];
    return items[static_cast<size_t>(j)].on_board == names[r] || world_->arm_job(static_cast<int>(r)) == j;
  };
  // Takes from rover r the jobs it can no longer do: not delivered, item not held by it.
  auto take_back = [&](size_t r) {
    const std::vector<world::ItemStatus> items = world_->items();
    std::vector<int> back;
    std::vector<int> kept;
    for (int j : slots[r].jobs) {
      (!items[static_cast<size_t>(j)].delivered && !holds(r, j, items) ? back : kept).push_back(j);
    }
    slots[r].SetJobs(std::move(kept), problem_);
    return back;
  };
  // The agent of rover r is lost: its rover stops where it is; the jobs whose items it
  // does not hold are given back (auctioned again by settle_give_backs); the loss is
  // traced once they are.
  auto lose = [&](size_t r, const std::string& reason) {
    AgentSlot& slot = slots[r];
    if (slot.awaiting) (void)slot.link->Receive();
    slot.link->Close(reason);
    slot.lost = true;
    slot.awaiting = false;
    slot.lost_reason = reason;
    slot.lost_at = now;
    slot.wake = world::kNever;
    table.Withdraw(static_cast<int>(r));
    table_changed = true;
    ++result.agents_lost;
    if (world_->driving(static_cast<int>(r))) {
      proto::Command halt;
      halt.set_kind(proto::Command::END_MOVING);
      halt.set_rover(names[r]);
      halt.set_time(now);
      (void)world_->Apply(halt);
    }
    GiveBack back;
    back.rover = r;
    proto::LinkEvent* event = back.record.mutable_link();
    event->set_kind(proto::LinkEvent::LOST);
    event->set_cycle(cycle);
    event->set_time(now);
    event->set_rover(names[r]);
    event->set_reason(reason);
    back.jobs = take_back(r);
    given_back.push_back(std::move(back));
    return true;
  };
  // Rover r is disabled for good: no more observations; what it holds is lost with it,
  // the rest is given back.
  auto disable = [&](size_t r) {
    AgentSlot& slot = slots[r];
    slot.disabled = true;
    slot.disabled_at = now;
    slot.done = true;
    slot.wake = world::kNever;
    table.Withdraw(static_cast<int>(r));
    table_changed = true;
    ++result.rovers_disabled;
    GiveBack back;
    back.rover = r;
    proto::RoverDisabledRecord* record = back.record.mutable_disabled();
    record->set_time(now);
    record->set_rover(names[r]);
    const std::vector<world::ItemStatus> items = world_->items();
    for (int j : slot.jobs) {
      if (!items[static_cast<size_t>(j)].delivered && holds(r, j, items)) record->add_lost_jobs(job_name(j));
    }
    back.jobs = take_back(r);
    given_back.push_back(std::move(back));
  };
  // Auctions every job given back among the rovers that can still work (mid-run bids:
  // each agent's mission as a resume would plan it, with the job added); the winners
  // replan once all are settled. Agents whose links fail meanwhile are lost in turn.
  auto settle_give_backs = [&]() {
    for (size_t k = 0; k < given_back.size(); ++k) {
      GiveBack back = given_back[k];
      std::vector<int> bidders;
      for (size_t q = 0; q < rovers; ++q) {
        if (q != back.rover && slots[q].link && !slots[q].lost && !slots[q].disabled) bidders.push_back(static_cast<int>(q));
      }
      AuctionHooks hooks;
      hooks.exchange = exchange;
      hooks.call_for_bids = [&](int q, const std::vector<int>& won, const std::vector<int>& jobs) {
        proto::Envelope request;
        proto::BidRequest* bid = request.mutable_bid_request();
        for (int j : jobs) bid->add_jobs(job_name(j));
        *bid->mutable_resume() = make_resume(static_cast<size_t>(q), won, jobs).plan_request();
        return request;
      };
      // Mid-run the winner commits by replanning from the current state.
      hooks.commit = [](int, int, const proto::Bid& winning) -> core::StatusOr<proto::Bid> { return winning; };
      hooks.record = record_round;
      const AuctionOutcome outcome = RunAuction(problem_, names, back.jobs, bidders, now, hooks);
      result.auction_rounds += outcome.rounds;
      result.bids += outcome.bids;
      if (!outcome.completed) return false;
      auto* transfers = back.record.has_link() ? back.record.mutable_link()->mutable_transfers()
                                               : back.record.mutable_disabled()->mutable_transfers();
      for (size_t q = 0; q < rovers; ++q) {
        if (outcome.won[q].empty()) continue;
        std::vector<int> grown = slots[q].jobs;
        grown.insert(grown.end(), outcome.won[q].begin(), outcome.won[q].end());
        slots[q].SetJobs(std::move(grown), problem_);
        if (std::find(replan.begin(), replan.end(), q) == replan.end()) replan.push_back(q);
        for (int j : outcome.won[q]) {
          proto::JobTransfer* transfer = transfers->Add();
          transfer->set_job(job_name(j));
          transfer->set_to_rover(names[q]);
        }
      }
      // What nobody can take stays with the rover that gave it back (the report says why).
      if (!outcome.unawarded.empty()) {
        std::vector<int> kept = slots[back.rover].jobs;
        kept.insert(kept.end(), outcome.unawarded.begin(), outcome.unawarded.end());
        slots[back.rover].SetJobs(std::move(kept), problem_);
      }
      if (!emit(back.record)) return false;
      for (const auto& [q, why] : outcome.failed) {
        // The winners' replans must not go to a lost agent.
        replan.erase(std::remove(replan.begin(), replan.end(), static_cast<size_t>(q)), replan.end());
        lose(static_cast<size_t>(q), why);
      }
    }
    given_back.clear();
    return true;
  };
  // Rover r's agent joined again with `link`: it gets the current state and replans.
  auto rejoin = [&](size_t r, std::unique_ptr<AgentLink> link) {
    AgentSlot& slot = slots[r];
    slot.link = std::move(link);
    slot.lost = false;
    ++result.agents_rejoined;
    proto::TraceRecord record;
    proto::LinkEvent* event = record.mutable_link();
    event->set_kind(proto::LinkEvent::JOINED);
    event->set_cycle(cycle);
    event->set_time(now);
    event->set_rover(names[r]);
    if (!emit(record)) return false;
    send_plan(r, make_resume(r));
    return take_plan(r);
  };
  // Lost rovers whose agents are back (recorded ones when replaying a trace).
  auto rejoin_all = [&]() {
    for (size_t r = 0; r < rovers; ++r) {
      if (!slots[r].lost || slots[r].disabled) continue;
      const proto::Welcome welcome = MakeWelcome(scenario_, options_, static_cast<int>(r));
      std::unique_ptr<AgentLink> link;
      if (recorded(r, proto::LinkEvent::JOINED) != nullptr) {
        core::StatusOr<std::unique_ptr<AgentLink>> made = agents.Connect(static_cast<int>(r), welcome);
        if (made.ok()) link = std::move(made).value();
      } else if (options_.link_events.empty()) {
        link = agents.Rejoined(static_cast<int>(r), welcome);
      }
      if (link && !rejoin(r, std::move(link))) return false;
    }
    return true;
  };

  auto finish = [&]() {
    // The execution reports arrive as messages, like everything else.
    for (size_t r = 0; r < rovers; ++r) {
      AgentSlot& slot = slots[r];
      proto::AgentReport report;
      report.set_rover(names[r]);
      if (slot.link && !slot.lost) {
        if (slot.awaiting) (void)receive(r);
        proto::Envelope request;
        request.mutable_report_request();
        send(r, request);
        core::StatusOr<proto::Envelope> answer = receive(r);
        if (answer.ok()) {
          report = answer->report();
        } else {
          report.set_failed(true);
          report.set_failure("no report: " + answer.status().message());
        }
        slot.link->Close("");
      } else if (slot.lost) {
        report.set_failed(true);
        report.set_failure("agent lost at t=" + std::to_string(slot.lost_at) + ": " + slot.lost_reason);
      }
      result.planned_makespan = std::max<core::Time>(result.planned_makespan, report.planned_makespan());
      result.actual_makespan = std::max<core::Time>(result.actual_makespan, report.actual_makespan());
      result.reports.push_back(std::move(report));
    }
    result.end_time = now;
    result.completed_jobs = world_->completed_jobs();
    result.completed = !result.failed && result.completed_jobs == result.total_jobs;
    const std::vector<world::ItemStatus> items = world_->items();
    for (size_t j = 0; j < problem_.jobs.size(); ++j) {
      JobOutcome outcome;
      outcome.job = problem_.jobs[j].name;
      outcome.delivered = j < items.size() && items[j].delivered;
      for (size_t r = 0; r < rovers; ++r) {
        if (std::find(slots[r].jobs.begin(), slots[r].jobs.end(), static_cast<int>(j)) != slots[r].jobs.end()) {
          outcome.rover = names[r];
          if (!outcome.delivered) {
            // An item an arm still handles when the run ends lies at the site, in that arm.
            const std::string gripped =
                items[j].busy && items[j].on_board.empty() ? ", held by the arm of rover " + names[r] : "";
            outcome.why = slots[r].disabled
                              ? "its item " + items[j].where + gripped + ", and rover " + names[r] +
                                    " was disabled at t=" + std::to_string(slots[r].disabled_at)
                          : slots[r].lost ? "its item " + items[j].where + ", and rover " + names[r] +
                                                "'s agent was lost at t=" + std::to_string(slots[r].lost_at) +
                                                " (" + slots[r].lost_reason + ")"
                                          : "its item " + items[j].where + " when the run ended";
          }
        }
      }
      result.jobs.push_back(std::move(outcome));
    }
    proto::TraceRecord footer;
    proto::TraceFooter* f = footer.mutable_footer();
    f->set_end_time(now);
    f->set_completed_jobs(result.completed_jobs);
    f->set_total_jobs(result.total_jobs);
    f->set_failed(result.failed);
    f->set_failure(result.failure);
    if (!result.aborted) emit(footer);
    result.trace_hash = hash.hash().hex();
    result.num_records = hash.num_records();
    return result;
  };
  auto fail = [&](const std::string& why) {
    result.failed = true;
    result.failure = why;
    return finish();
  };

  if (!emit(MakeHeader(scenario_, options_))) return finish();
  for (size_t r = 0; r < rovers; ++r) {
    core::StatusOr<std::unique_ptr<AgentLink>> link =
        agents.Connect(static_cast<int>(r), MakeWelcome(scenario_, options_, static_cast<int>(r)));
    if (!link.ok()) return fail("rover " + names[r] + " has no agent: " + link.status().message());
    slots[r].link = std::move(link).value();
  }
  // The jobs are dealt (goal_dispatch.h); one rover gets them all, with no message.
  const int num_jobs = static_cast<int>(problem_.jobs.size());
  std::vector<std::vector<int>> dealt = DealRoundRobin(num_jobs, static_cast<int>(rovers));
  // Central: each rover's part of the joint plan, the plan its agent starts from.
  std::vector<std::vector<proto::PlannedActivity>> hints(rovers);
  std::vector<std::vector<proto::FacilityReservation>> guides(rovers);
  // Auction: the makespan each rover's plan became at its last award (the first plans'
  // order).
  std::vector<core::Time> committed_makespan(rovers, 0);
  if (rovers > 1 && options_.dispatch == proto::TraceHeader::CENTRAL) {
    core::StatusOr<CentralDeal> central = DealCentral(problem_, options_.seed);
    if (!central.ok()) return fail(central.status().message());
    dealt = std::move(central->jobs);
    // Each rover plans around the final reservations of the rovers before it and the
    // joint plan's of those after it: its own part of the joint plan stays feasible.
    guides = std::move(central->reservations);
    hints = std::move(central->plans);
  } else if (rovers > 1 && options_.dispatch == proto::TraceHeader::AUCTION) {
    AuctionHooks hooks;
    hooks.exchange = exchange;
    hooks.call_for_bids = [&](int, const std::vector<int>&, const std::vector<int>& jobs) {
      proto::Envelope request;
      for (int j : jobs) request.mutable_bid_request()->add_jobs(job_name(j));
      return request;
    };
    hooks.commit = [&](int r, int j, const proto::Bid&) -> core::StatusOr<proto::Bid> {
      proto::Envelope award;
      award.mutable_award()->set_job(job_name(j));
      send(static_cast<size_t>(r), award);
      core::StatusOr<proto::Envelope> answer = receive(static_cast<size_t>(r));
      if (!answer.ok()) return answer.status();
      const proto::Bid& committed = answer->award_reply().committed();
      if (!committed.ok()) {
        return core::Status::Error("rover " + names[static_cast<size_t>(r)] + " could not commit job '" + job_name(j) +
                                   "': " + committed.error());
      }
      return committed;
    };
    hooks.record = record_round;
    std::vector<int> all(static_cast<size_t>(num_jobs));
    std::vector<int> bidders(rovers);
    for (int j = 0; j < num_jobs; ++j) all[static_cast<size_t>(j)] = j;
    for (size_t r = 0; r < rovers; ++r) bidders[r] = static_cast<int>(r);
    AuctionOutcome outcome = RunAuction(problem_, names, all, bidders, 0, hooks);
    result.auction_rounds += outcome.rounds;
    result.bids += outcome.bids;
    if (!outcome.completed) return finish();
    if (!outcome.failed.empty()) {
      const auto& [r, why] = outcome.failed.front();
      return fail("rover " + names[static_cast<size_t>(r)] + " failed in the auction: " + why);
    }
    if (!outcome.unawarded.empty()) {
      return fail("no rover can take job '" + job_name(outcome.unawarded.front()) +
                  "': every bid for it was refused (see the auction records of the trace)");
    }
    dealt = std::move(outcome.won);
    committed_makespan = std::move(outcome.makespan);
  }
  for (size_t r = 0; r < rovers; ++r) {
    std::vector<std::string>& named = result.dealt.emplace_back();
    for (int j : dealt[r]) named.push_back(job_name(j));
    slots[r].SetJobs(std::move(dealt[r]), problem_);
  }
  // The first plans (DESIGN.md, "Shared facilities"): the rovers plan one after another,
  // each around the reservations of those before it in the plan order, so the fleet's
  // plan never has two items on one facility at once. The auction's rovers plan in
  // decreasing order of the makespan they committed to (the bottleneck first, ties by
  // rover order), the others in rover order. Then improvement rounds, each trying one
  // order: the rover whose plan ends last moves to the front, else one place further
  // back each round, up to just before where it is, and the rovers plan again in that
  // order (one whose request is unchanged keeps its plan); a round is kept only if the
  // fleet's makespan goes down. At most 2 R rounds, R - 1 of them kept, and none once the
  // rounds have made kRoundPlansPerRover plans per rover. Rounds not kept are undone at
  // the end: an agent left with a tried plan plans its kept one again (plans are a
  // function of their requests). Each plan is traced with its round.
  std::vector<size_t> order(rovers);
  for (size_t r = 0; r < rovers; ++r) order[r] = r;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return committed_makespan[a] > committed_makespan[b]; });
  for (size_t r = 0; r < rovers; ++r) slots[r].done = slots[r].jobs.empty();
  // Per rover: the request of its plan and the plan, as kept; and the request of the
  // plan its agent holds, and that plan (a round not kept leaves the tried plans with
  // the agents until they are asked for another: undone at the end, not per round).
  std::vector<proto::Envelope> asked(rovers);
  std::vector<proto::PlanReply> plans(rovers);
  std::vector<proto::Envelope> holds_from(rovers);
  std::vector<proto::PlanReply> held(rovers);
  enum class Planned { kDone, kRefused, kStop };
  std::string plan_failure;
  // One plan of rover r from `request`, traced; its reply goes to `into`.
  auto plan_one = [&](size_t r, const proto::Envelope& request, int round, bool undo, proto::PlanReply& into) {
    send(r, request);
    core::StatusOr<proto::Envelope> answer = receive(r);
    if (!answer.ok()) {
      plan_failure = "rover " + names[r] + " has no plan: " + answer.status().message();
      return Planned::kStop;
    }
    into = answer->plan_reply();
    proto::TraceRecord record;
    proto::PlanRecord* plan = record.mutable_plan();
    plan->set_time(0);
    plan->set_rover(names[r]);
    for (int j : slots[r].jobs) plan->add_jobs(job_name(j));
    plan->set_ok(into.ok());
    plan->set_error(into.error());
    plan->set_makespan(into.makespan());
    plan->set_round(round);
    plan->set_undo(undo);
    if (rovers > 1) *plan->mutable_reservations() = into.reservations();
    if (!emit(record)) return Planned::kStop;
    if (!into.ok()) {
      plan_failure = "rover " + names[r] + " has no plan: " + into.error();
      return Planned::kRefused;
    }
    return Planned::kDone;
  };
  // Every rover with jobs plans in `plan_order`, around the plans of the rovers before
  // it (in round 0 of the central dispatch also around the joint plan's intervals of
  // those after it, its own part of the joint plan as a hint).
  auto plan_round = [&](const std::vector<size_t>& plan_order, int round, std::vector<proto::PlanReply>& into,
                        std::vector<proto::Envelope>& requests) {
    for (size_t k = 0; k < plan_order.size(); ++k) {
      const size_t r = plan_order[k];
      if (slots[r].jobs.empty()) continue;
      proto::Envelope& request = requests[r];
      request.Clear();
      proto::PlanRequest* plan = request.mutable_plan_request();
      for (int j : slots[r].jobs) plan->add_jobs(job_name(j));
      plan->set_time(0);
      plan->set_again(round > 0);
      for (size_t q = 0; q < k; ++q) {
        for (const proto::FacilityReservation& res : into[plan_order[q]].reservations()) *plan->add_reservations() = res;
      }
      if (round == 0) {
        for (size_t q = k + 1; q < plan_order.size(); ++q) {
          for (const proto::FacilityReservation& res : guides[plan_order[q]]) *plan->add_reservations() = res;
        }
        for (const proto::PlannedActivity& a : hints[r]) *plan->add_hint() = a;
      }
      // A rover asked for the plan it holds keeps it (no message).
      if (round > 0 && SameRequest(request, holds_from[r])) {
        into[r] = held[r];
        continue;
      }
      const Planned done = plan_one(r, request, round, false, into[r]);
      if (round > 0) ++result.first_plans_in_rounds;
      if (done != Planned::kDone) return done;  // a refused plan leaves the agent's as it was
      holds_from[r] = request;
      held[r] = into[r];
    }
    return Planned::kDone;
  };
  auto fleet_makespan = [&](const std::vector<proto::PlanReply>& of) {
    core::Time m = 0;
    for (const proto::PlanReply& reply : of) m = std::max<core::Time>(m, reply.makespan());
    return m;
  };
  if (const Planned done = plan_round(order, 0, plans, asked); done != Planned::kDone) {
    return result.aborted ? finish() : fail(plan_failure);
  }
  core::Time planned = fleet_makespan(plans);
  // Rounds: each tries one order; at most 2 R of them, R - 1 kept, and no round starts
  // once the rounds have made kRoundPlansPerRover plans per rover (a count, not a time).
  const int max_rounds = 2 * static_cast<int>(rovers);
  const int64_t plan_budget = kRoundPlansPerRover * static_cast<int64_t>(rovers);
  int round = 0;
  auto may_try = [&] { return round < max_rounds && result.first_plans_in_rounds < plan_budget; };
  for (int kept = 1; kept < static_cast<int>(rovers) && may_try(); ++kept) {
    size_t bottleneck = order.front();
    for (size_t r = 0; r < rovers; ++r) {
      if (plans[r].makespan() > plans[bottleneck].makespan()) bottleneck = r;
    }
    const size_t at = static_cast<size_t>(std::find(order.begin(), order.end(), bottleneck) - order.begin());
    bool improved = false;
    // The bottleneck moves to the front, else one place further back each round, up to
    // just before where it is.
    for (size_t to = 0; to < at && may_try() && !improved; ++to) {
      ++round;
      std::vector<size_t> tried = order;
      tried.erase(tried.begin() + static_cast<std::ptrdiff_t>(at));
      tried.insert(tried.begin() + static_cast<std::ptrdiff_t>(to), bottleneck);
      std::vector<proto::PlanReply> tried_plans = plans;
      std::vector<proto::Envelope> tried_asked = asked;
      const Planned done = plan_round(tried, round, tried_plans, tried_asked);
      if (done == Planned::kStop) return result.aborted ? finish() : fail(plan_failure);
      if (done == Planned::kDone && fleet_makespan(tried_plans) < planned) {
        order = std::move(tried);
        plans = std::move(tried_plans);
        asked = std::move(tried_asked);
        planned = fleet_makespan(plans);
        improved = true;
        continue;
      }
    }
    if (!improved) break;
    ++result.first_plan_rounds_kept;
  }
  result.first_plan_rounds = round;
  // Undone: a rover whose agent holds a plan of a round not kept plans again as it was.
  for (size_t r : order) {
    if (slots[r].jobs.empty() || SameRequest(holds_from[r], asked[r])) continue;
    proto::Envelope request = asked[r];
    request.mutable_plan_request()->set_again(true);
    proto::PlanReply again;
    if (plan_one(r, request, round, true, again) == Planned::kStop) return result.aborted ? finish() : fail(plan_failure);
    if (again.SerializeAsString() != plans[r].SerializeAsString()) {
      return fail("rover " + names[r] + " did not plan again as before when the rounds of the first plans were "
                  "undone (a plan must be a function of its request)");
    }
  }
  // What each rover holds from now on (the joint plan's intervals guided the first
  // plans only): the plans published in the plan order, each rover those before it.
  for (size_t r : order) {
    if (!slots[r].jobs.empty()) (void)table.Publish(static_cast<int>(r), under_way(plans[r].reservations()), 0, true);
  }
  for (size_t r = 0; r < rovers; ++r) slots[r].told = table.HeldBy(static_cast<int>(r));
  table_changed = false;
  if (options_.plan_only) return finish();
  // Every event, drawn campaigns included, is recorded before the first observation.
  std::vector<proto::Event> events = options_.events;
  for (const proto::RandomCampaign& campaign : options_.campaigns) {
    for (proto::Event& e : DrawCampaign(scenario_, campaign, options_.seed, std::max<core::Time>(planned, 1))) {
      events.push_back(std::move(e));
    }
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const proto::Event& a, const proto::Event& b) { return a.time() < b.time(); });
  result.events = events;
  for (const proto::Event& event : events) {
    if (core::Status status = world_->Inject(event); !status.ok()) return fail("bad event: " + status.message());
    proto::TraceRecord record;
    *record.mutable_event() = event;
    if (!emit(record)) return finish();
  }
  const core::Time max_time = options_.max_time > 0 ? options_.max_time : 10 * planned + 1000;

  int repairs_made = 0;
  while (true) {
    ++cycle;
    ++result.cycles;
    bool commanded = false;
    // Phase 1: observe every rover; send the observation to each agent with news.
    for (size_t r = 0; r < rovers; ++r) {
      proto::Observation observation = world_->Observe(static_cast<int>(r));
      record_history(observation);
      state[r] = observation;
      state[r].clear_reports();
      state[r].clear_events();
      if (observation.battery_level() < result.lowest_battery[r]) {
        result.lowest_battery[r] = observation.battery_level();
        result.lowest_battery_time[r] = now;
      }
      AgentSlot& slot = slots[r];
      if (slot.lost || slot.done) continue;
      KeepWhatConcerns(observation, slot.job_names);
      const bool due = slot.wake <= now || slot.retell;
      if (!due && !HasNews(observation, slot.last_sent ? &*slot.last_sent : nullptr)) continue;
      if (slot.retell) {
        slot.told = table.HeldBy(static_cast<int>(r));
        slot.retell = false;
        proto::ReservationUpdate* update = observation.mutable_reservations();
        for (const proto::FacilityReservation& res : slot.told) *update->add_reservations() = res;
      }
      proto::TraceRecord seen;
      *seen.mutable_observation() = observation;
      if (!emit(seen)) return finish();
      proto::Envelope request;
      *request.mutable_observation() = observation;
      send(r, request);
      ++result.observations;
      observation.clear_reports();
      observation.clear_events();
      observation.clear_reservations();
      slot.last_sent = std::move(observation);
    }
    // Phase 2: every answer, in rover order; then the commands, in rover order.
    std::vector<std::optional<proto::AgentReply>> replies(rovers);
    for (size_t r = 0; r < rovers; ++r) {
      AgentSlot& slot = slots[r];
      if (!slot.awaiting) continue;
      if (const proto::LinkEvent* loss = recorded(r, proto::LinkEvent::LOST)) {
        if (!lose(r, loss->reason())) return finish();
        continue;
      }
      core::StatusOr<proto::Envelope> answer = receive(r);
      if (!answer.ok()) {
        if (!lose(r, answer.status().message())) return finish();
        continue;
      }
      replies[r] = answer->reply();
    }
    for (size_t r = 0; r < rovers; ++r) {
      if (!replies[r]) continue;
      const proto::AgentReply& reply = *replies[r];
      AgentSlot& slot = slots[r];
      // What came over the link is input: a command for another rover fails this
      // rover's link, never the host.
      std::string fault;
      for (const proto::Command& command : reply.commands()) {
        if (command.rover() != names[r]) {
          fault = "it sent a command for rover '" + command.rover() + "'";
          break;
        }
      }
      for (const proto::FacilityReservation& res : reply.reservations().reservations()) {
        if (fault.empty() && res.rover() != names[r]) {
          fault = "it published a reservation for rover '" + res.rover() + "'";
        }
      }
      if (!fault.empty()) {
        if (!lose(r, "rover '" + names[r] + "': " + fault)) return finish();
        continue;
      }
      for (const proto::RepairRecord& made : reply.repairs()) {
        proto::TraceRecord repair;
        *repair.mutable_repair() = made;
        if (!emit(repair)) return finish();
      }
      if (reply.has_reservations() && rovers > 1) {
        proto::TraceRecord record;
        proto::ReservationRecord* published = record.mutable_reservations();
        published->set_time(now);
        published->set_rover(names[r]);
        *published->mutable_reservations() = reply.reservations().reservations();
        for (proto::ReservationCollision& c :
             table.Publish(static_cast<int>(r), under_way(reply.reservations().reservations()), now, false)) {
          *published->add_collisions() = std::move(c);
        }
        table_changed = true;
        if (!emit(record)) return finish();
      }
      for (const proto::Command& command : reply.commands()) {
        proto::TraceRecord sent;
        *sent.mutable_command() = command;
        if (!emit(sent)) return finish();
        // The world refuses what it cannot do in a report to the rover.
        (void)world_->Apply(command);
        commanded = true;
      }
      slot.done = reply.done();
      slot.wake = reply.has_next_start() ? reply.next_start() : world::kNever;
      repairs_made += reply.repairs_size();
      if (reply.failed()) {
        result.failed = true;
        result.failure = "rover " + names[r] + ": " + reply.failure();
      }
    }
    if (result.failed) break;
    // Rovers disabled by now give their jobs back.
    for (const proto::Event& e : result.events) {
      if (e.time() > now) break;
      if (!e.has_rover_disabled()) continue;
      const int r = world_->FindRover(e.rover_disabled().rover());
      if (r >= 0 && !slots[static_cast<size_t>(r)].disabled) disable(static_cast<size_t>(r));
    }
    // Jobs given back are auctioned again; the rovers given them replan from the
    // current state, then lost agents that came back rejoin.
    if (!settle_give_backs()) return finish();
    std::sort(replan.begin(), replan.end());
    for (size_t r : replan) send_plan(r, make_resume(r));
    for (size_t r : replan) {
      if (!take_plan(r)) return finish();
    }
    replan.clear();
    if (!rejoin_all()) return finish();
    retell();
    auto work_left = [&](bool lost) {
      for (const AgentSlot& slot : slots) {
        if (slot.lost == lost && (lost ? !undelivered(slot).empty() : !slot.done)) return true;
      }
      return false;
    };
    if (!work_left(false) && work_left(true) && options_.link_events.empty()) {
      // Only lost rovers' jobs are left: they wait a while for their agents to return.
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(options_.rejoin_wait_ms);
      while (!work_left(false) && std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        if (!rejoin_all()) return finish();
      }
    }
    if (!work_left(false)) {
      if (work_left(true)) {
        result.failed = true;
        result.failure = "the jobs left wait for lost agents (see the jobs)";
      }
      break;
    }
    if (options_.progress) options_.progress({now, world_->completed_jobs(), result.total_jobs, repairs_made});
    if (now >= max_time) {
      result.failed = true;
      result.failure = "the mission did not finish by t=" + std::to_string(max_time);
      break;
    }
    // Step while anything drives or was just commanded; otherwise jump to the next
    // time something can change, on the step grid.
    bool driving = false;
    for (size_t r = 0; r < rovers; ++r) driving = driving || world_->driving(static_cast<int>(r));
    core::Time next = now + options_.step;
    if (!driving && !commanded) {
      core::Time wake = world_->NextChange();
      for (const AgentSlot& slot : slots) {
        if (!slot.lost && !slot.done) wake = std::min(wake, slot.wake);
      }
      if (wake >= world::kNever) {
        result.failed = true;
        result.failure = "the mission is stuck at t=" + std::to_string(now) +
                         ": nothing moves, nothing is due and no activity is scheduled";
        break;
      }
      const core::Time steps = (std::max(wake, next) - now + options_.step - 1) / options_.step;
      next = now + steps * options_.step;
    }
    next = std::min(next, std::max(max_time, now + options_.step));
    world_->Advance(next - now);
    now = next;
  }
  return finish();
}

}  // namespace roverloop::coordinator
