#include "coordinator/simulation.h"

#include <algorithm>
#include <limits>

#include "coordinator/event_campaign.h"
#include "core/check.h"
#include "proto/scenario_loader.h"

namespace roverloop::coordinator {
namespace {

constexpr const char* kTraceVersion = "roverloop-trace-1";

std::string StrategyText(const RunOptions& options) {
  return std::string(agents::RepairStrategyName(options.strategy)) +
         (options.iflat_after_repair ? "+iflat" : "");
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

proto::TraceRecord MakeHeader(const proto::Scenario& scenario, const RunOptions& options) {
  proto::TraceRecord record;
  proto::TraceHeader* header = record.mutable_header();
  header->set_scenario_name(scenario.name());
  *header->mutable_scenario() = scenario;
  header->set_seed(options.seed);
  header->set_strategy(StrategyText(options));
  header->set_step(options.step);
  header->set_version(kTraceVersion);
  return record;
}

RunOptions OptionsOfTrace(const std::vector<proto::TraceRecord>& records) {
  RunOptions options;
  if (records.empty() || !records.front().has_header()) return options;
  const proto::TraceHeader& header = records.front().header();
  options.seed = header.seed();
  const std::string& strategy = header.strategy();
  options.strategy = strategy.rfind("global", 0) == 0 ? agents::RepairStrategy::kGlobal
                                                       : agents::RepairStrategy::kLocal;
  options.iflat_after_repair = strategy.find("+iflat") != std::string::npos;
  options.step = std::max<int64_t>(1, header.step());
  // The events are recorded right after the header, before the first observation.
  for (size_t i = 1; i < records.size() && records[i].has_event(); ++i) {
    options.events.push_back(records[i].event());
  }
  return options;
}

core::StatusOr<std::unique_ptr<Simulation>> Simulation::Create(const proto::Scenario& scenario,
                                                               RunOptions options) {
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
  // One agent per rover; with several, jobs are dealt round-robin (a coordinator's
  // goal dispatch refines this).
  const int rovers = static_cast<int>(sim->problem_.rovers.size());
  for (int r = 0; r < rovers; ++r) {
    std::vector<int> jobs;
    for (int j = r; j < static_cast<int>(sim->problem_.jobs.size()); j += rovers) jobs.push_back(j);
    agents::AgentOptions agent_options;
    agent_options.strategy = sim->options_.strategy;
    agent_options.iflat_after_repair = sim->options_.iflat_after_repair;
    agent_options.seed = sim->options_.seed;
    sim->links_.push_back(std::make_unique<InProcessLink>(
        std::make_unique<agents::RoverAgent>(sim->problem_, r, agent_options, std::move(jobs))));
  }
  return sim;
}

RunResult Simulation::Run(const RecordSink& sink) {
  RunResult result;
  TraceWriter hash;
  auto emit = [&](const proto::TraceRecord& record) {
    hash.Write(record);
    if (sink && !sink(record)) result.aborted = true;
    return !result.aborted;
  };
  result.total_jobs = static_cast<int>(problem_.jobs.size());
  const size_t rovers = links_.size();
  result.lowest_battery.assign(rovers, std::numeric_limits<int64_t>::max());
  result.lowest_battery_time.assign(rovers, 0);

  auto finish = [&](core::Time now) {
    proto::TraceRecord footer;
    proto::TraceFooter* f = footer.mutable_footer();
    result.end_time = now;
    result.completed_jobs = world_->completed_jobs();
    result.completed = !result.failed && result.completed_jobs == result.total_jobs;
    for (const auto& link : links_) {
      result.planned_makespan = std::max(result.planned_makespan, link->agent().planned_makespan());
      result.actual_makespan = std::max(result.actual_makespan, link->agent().actual_makespan());
    }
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

  if (!emit(MakeHeader(scenario_, options_))) return finish(0);
  for (const auto& link : links_) {
    if (core::Status status = link->agent().Plan(); !status.ok()) {
      result.failed = true;
      result.failure = "rover " + link->agent().rover_name() + " has no plan: " + status.message();
      return finish(0);
    }
  }
  core::Time planned = 0;
  for (const auto& link : links_) planned = std::max(planned, link->agent().planned_makespan());
  // Every event, drawn campaigns included, is recorded before the first observation.
  std::vector<proto::Event> events = options_.events;
  for (const proto::RandomCampaign& campaign : options_.campaigns) {
    for (proto::Event& e : DrawCampaign(scenario_, campaign, options_.seed, std::max<core::Time>(planned, 1))) {
      events.push_back(std::move(e));
    }
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const proto::Event& a, const proto::Event& b) { return a.time() < b.time(); });
  injected_events_ = events;
  for (const proto::Event& event : events) {
    if (core::Status status = world_->Inject(event); !status.ok()) {
      result.failed = true;
      result.failure = "bad event: " + status.message();
      return finish(0);
    }
    proto::TraceRecord record;
    *record.mutable_event() = event;
    if (!emit(record)) return finish(0);
  }
  const core::Time max_time = options_.max_time > 0 ? options_.max_time : 10 * planned + 1000;

  std::vector<bool> done(rovers, false);
  std::vector<core::Time> next_start(rovers, world::kNever);
  int repairs_made = 0;
  core::Time now = 0;
  while (true) {
    ++result.cycles;
    bool commanded = false;
    for (size_t r = 0; r < rovers; ++r) {
      proto::Observation observation = world_->Observe(static_cast<int>(r));
      if (observation.battery_level() < result.lowest_battery[r]) {
        result.lowest_battery[r] = observation.battery_level();
        result.lowest_battery_time[r] = now;
      }
      proto::TraceRecord seen;
      *seen.mutable_observation() = observation;
      if (!emit(seen)) return finish(now);
      // The agent is reached only through its link: the observation out, its reply in.
      const proto::AgentReply reply = links_[r]->Exchange(observation);
      for (const proto::RepairRecord& made : reply.repairs()) {
        proto::TraceRecord repair;
        *repair.mutable_repair() = made;
        if (!emit(repair)) return finish(now);
      }
      for (const proto::Command& command : reply.commands()) {
        proto::TraceRecord sent;
        *sent.mutable_command() = command;
        if (!emit(sent)) return finish(now);
        // The world refuses what it cannot do in a report; an unknown rover is a bug.
        const core::Status applied = world_->Apply(command);
        ROVERLOOP_CHECK(applied.ok());
        commanded = true;
      }
      done[r] = reply.done();
      next_start[r] = reply.has_next_start() ? reply.next_start() : world::kNever;
      repairs_made += reply.repairs_size();
      if (reply.failed()) {
        result.failed = true;
        result.failure = "rover " + world_->rover_names()[r] + ": " + reply.failure();
      }
    }
    const bool all_done = std::all_of(done.begin(), done.end(), [](bool d) { return d; });
    if (result.failed || all_done) break;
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
      const core::Time wake =
          std::min(world_->NextChange(), *std::min_element(next_start.begin(), next_start.end()));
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
  return finish(now);
}

}  // namespace roverloop::coordinator
