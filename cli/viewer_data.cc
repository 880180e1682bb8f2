#include "cli/viewer_data.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include <google/protobuf/util/json_util.h>

#include "cli/gantt_svg.h"
#include "cli/robot_report.h"
#include "cli/viewer_assets.h"

namespace roverloop::cli {
namespace {

using nlohmann::ordered_json;

// Decimation of the driven path: a sample goes when the line between the samples kept
// around it passes this close to it, and never more than kMaxDropped in a row.
constexpr double kPositionTolerance_m = 0.05;
constexpr double kBatteryTolerance = 0.5;
constexpr size_t kMaxDropped = 50;

// Millimetres are plenty on a map of metres, and keep the file small.
double Round3(double v) { return std::round(v * 1000.0) / 1000.0; }

// Any record as protobuf's JSON, field names as in the .proto: what the viewer shows of
// a mark in full, new fields included.
ordered_json MessageJson(const google::protobuf::Message& message) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  if (!google::protobuf::util::MessageToJsonString(message, &json, options).ok()) return ordered_json::object();
  return ordered_json::parse(json, nullptr, false);
}

struct TrackPoint {
  double t = 0.0;
  double x = 0.0;
  double y = 0.0;
  double battery = 0.0;
  bool exact = false;  // an observation: what the rover sensed
};

// Is `m` within tolerance of the line from `a` to `b` at its time?
bool OnLine(const TrackPoint& a, const TrackPoint& b, const TrackPoint& m) {
  const double f = (m.t - a.t) / (b.t - a.t);
  return std::abs(a.x + f * (b.x - a.x) - m.x) <= kPositionTolerance_m &&
         std::abs(a.y + f * (b.y - a.y) - m.y) <= kPositionTolerance_m &&
         std::abs(a.battery + f * (b.battery - a.battery) - m.battery) <= kBatteryTolerance;
}

// Keeps the observations, the ends, and every sample that linear interpolation between
// the kept ones would miss (where the heading, the speed or the battery's slope changes).
std::vector<TrackPoint> Decimate(const std::vector<TrackPoint>& points) {
  if (points.size() <= 2) return points;
  std::vector<TrackPoint> kept = {points.front()};
  size_t last = 0;
  for (size_t i = 1; i + 1 < points.size(); ++i) {
    const TrackPoint& next = points[i + 1];
    bool drop = !points[i].exact && i - last <= kMaxDropped && next.t > points[i].t && points[i].t > points[last].t;
    for (size_t m = last + 1; drop && m <= i; ++m) drop = OnLine(points[last], next, points[m]);
    if (!drop) {
      kept.push_back(points[i]);
      last = i;
    }
  }
  kept.push_back(points.back());
  return kept;
}

// One thing that moves a rover's position or battery, in time order; at equal times,
// what the world does while advancing (order -1) comes before the observation (0),
// and an arm start reported later (1) after it.
struct TrackItem {
  int64_t t = 0;
  int order = 0;
  size_t seq = 0;
  enum Kind { kPath, kLoss, kObservation, kArm } kind = kPath;
  double x = 0.0, y = 0.0;
  int64_t amount = 0;
  const proto::Observation* observation = nullptr;
};

// The rover's track: exact at its observations, estimated in between.
std::vector<TrackPoint> MakeTrack(const coordinator::Simulation& sim, int rover, bool with_path,
                                  const std::vector<const proto::Observation*>& observations,
                                  const std::vector<proto::Event>& events) {
  const core::RoverSpec& spec = sim.problem().rovers[static_cast<size_t>(rover)];
  const std::string& name = spec.name;
  std::vector<TrackItem> items;
  auto add = [&](TrackItem item) {
    item.seq = items.size();
    items.push_back(item);
  };
  if (with_path) {
    for (const world::PathPoint& p : sim.world().path(rover)) add({p.time, -1, 0, TrackItem::kPath, p.x, p.y});
  }
  for (const proto::Event& e : events) {
    if (e.has_energy_loss() && e.energy_loss().rover() == name) {
      add({e.time(), -1, 0, TrackItem::kLoss, 0, 0, e.energy_loss().amount()});
    }
  }
  for (const proto::Observation* o : observations) {
    add({o->time(), 0, 0, TrackItem::kObservation, o->x(), o->y(), 0, o});
    for (const proto::ActionReport& report : o->reports()) {
      // An arm start spends its energy at once; one at the observation's own time is in
      // the level observed.
      const bool load = report.kind() == proto::ActionReport::LOAD_STARTED;
      if ((load || report.kind() == proto::ActionReport::UNLOAD_STARTED) && report.time() < o->time()) {
        add({report.time(), 1, 0, TrackItem::kArm, 0, 0, load ? spec.energy_per_load : spec.energy_per_unload});
      }
    }
  }
  std::stable_sort(items.begin(), items.end(), [](const TrackItem& a, const TrackItem& b) {
    return a.t != b.t ? a.t < b.t : a.order != b.order ? a.order < b.order : a.seq < b.seq;
  });

  const core::Site& depot = sim.problem().sites[static_cast<size_t>(spec.depot)];
  const double ceiling = static_cast<double>(spec.battery_capacity);
  const double rate = static_cast<double>(spec.charge_rate);
  TrackPoint now{0.0, depot.x, depot.y, static_cast<double>(spec.initial_level), false};
  std::vector<TrackPoint> track;
  auto charge_until = [&](double t) {
    if (t <= now.t) return;
    if (rate > 0 && now.battery < ceiling) {
      const double full_at = now.t + (ceiling - now.battery) / rate;
      if (full_at < t) {
        track.push_back({full_at, now.x, now.y, ceiling, false});
        now.battery = ceiling;
      } else {
        now.battery += rate * (t - now.t);
      }
    }
    now.t = t;
  };
  for (const TrackItem& item : items) {
    charge_until(static_cast<double>(item.t));
    switch (item.kind) {
      case TrackItem::kPath:
        now.battery -= spec.energy_per_metre * std::hypot(item.x - now.x, item.y - now.y);
        now.x = item.x;
        now.y = item.y;
        break;
      case TrackItem::kLoss:
      case TrackItem::kArm:
        now.battery -= static_cast<double>(item.amount);
        break;
      case TrackItem::kObservation:
        // What was estimated for this instant gives way to what was sensed.
        while (!track.empty() && track.back().t == now.t) track.pop_back();
        now.x = item.x;
        now.y = item.y;
        now.battery = static_cast<double>(item.observation->battery_level());
        break;
    }
    now.battery = std::max(0.0, now.battery);
    TrackPoint point = now;
    point.exact = item.kind == TrackItem::kObservation;
    track.push_back(point);
  }
  if (track.empty()) track.push_back(now);
  return Decimate(track);
}

// What the rover's arm or drive does, from its commands: [start, end (null: to the end
// of the run), what].
ordered_json MakeActivities(const std::vector<const proto::TraceRecord*>& records) {
  ordered_json out = ordered_json::array();
  auto close = [&](int64_t t) {
    if (!out.empty() && out.back()[1].is_null()) out.back()[1] = t;
  };
  for (const proto::TraceRecord* record : records) {
    if (record->has_link()) {
      if (record->link().kind() == proto::LinkEvent::LOST) {
        close(record->link().time());
        out.push_back({record->link().time(), nullptr, "agent lost: " + record->link().reason()});
      } else {
        close(record->link().time());
      }
      continue;
    }
    const proto::Command& c = record->command();
    switch (c.kind()) {
      case proto::Command::START_LOAD:
        close(c.time());
        out.push_back({c.time(), nullptr, "load " + c.job() + " at " + c.location()});
        break;
      case proto::Command::START_UNLOAD:
        close(c.time());
        out.push_back({c.time(), nullptr, "unload " + c.job() + " at " + c.location()});
        break;
      case proto::Command::START_MOVING:
        close(c.time());
        out.push_back({c.time(), nullptr, "drive to " + c.location()});
        break;
      case proto::Command::END_LOAD:
      case proto::Command::END_UNLOAD:
      case proto::Command::END_MOVING:
        close(c.time());
        break;
      default:
        break;
    }
  }
  return out;
}

std::string EventText(const proto::Event& e) {
  if (e.has_activity_delay()) {
    const proto::ActivityRef& a = e.activity_delay().activity();
    return "delay of " + a.job() + " " + proto::ActivityRef::Kind_Name(a.kind()) + std::to_string(a.index()) +
           " by " + std::to_string(e.activity_delay().amount());
  }
  if (e.has_duration_change()) return "duration change of " + e.duration_change().activity().job();
  if (e.has_facility_breakdown()) {
    const proto::FacilityBreakdown& b = e.facility_breakdown();
    return "breakdown of " + b.facility() + " over [" + std::to_string(b.from()) + ", " + std::to_string(b.to()) + ")";
  }
  if (e.has_capacity_loss()) {
    return "capacity loss of " + e.capacity_loss().rover() + " (" + std::to_string(e.capacity_loss().amount()) + ")";
  }
  if (e.has_energy_loss()) {
    return "energy loss of " + e.energy_loss().rover() + " (" + std::to_string(e.energy_loss().amount()) + ")";
  }
  return "event";
}

}  // namespace

ordered_json MakeViewerData(const coordinator::Simulation& sim, const coordinator::RunResult* result,
                            const std::vector<proto::TraceRecord>& records) {
  const world::World& world = sim.world();
  const core::RobotProblem& problem = sim.problem();
  const int rovers = world.rover_count();
  ordered_json data;
  data["format"] = 1;
  data["scenario"] = sim.scenario().name();
  data["time_unit"] = sim.scenario().time_unit();
  data["seed"] = sim.options().seed;
  data["strategy"] = sim.options().strategy == proto::RepairRecord::GLOBAL ? "global" : "local";
  data["replayed"] = result != nullptr;

  // Who did what, by rover, in record order; unknown record kinds are skipped.
  std::vector<std::vector<const proto::Observation*>> observations(static_cast<size_t>(rovers));
  std::vector<std::vector<const proto::TraceRecord*>> acts(static_cast<size_t>(rovers));
  std::vector<proto::Event> events;
  int64_t end_time = 0;
  ordered_json marks = ordered_json::array();
  ordered_json footer = nullptr;
  auto mark = [&](int64_t t, const char* kind, const std::string& rover, const std::string& text,
                  const google::protobuf::Message& record) {
    marks.push_back({{"t", t}, {"kind", kind}, {"rover", rover}, {"text", text}, {"record", MessageJson(record)}});
  };
  for (const proto::TraceRecord& record : records) {
    switch (record.record_case()) {
      case proto::TraceRecord::kObservation: {
        const int r = world.FindRover(record.observation().rover());
        if (r >= 0) observations[static_cast<size_t>(r)].push_back(&record.observation());
        end_time = std::max(end_time, record.observation().time());
        break;
      }
      case proto::TraceRecord::kCommand: {
        const int r = world.FindRover(record.command().rover());
        if (r >= 0) acts[static_cast<size_t>(r)].push_back(&record);
        end_time = std::max(end_time, record.command().time());
        break;
      }
      case proto::TraceRecord::kLink: {
        const proto::LinkEvent& link = record.link();
        const int r = world.FindRover(link.rover());
        if (r >= 0) acts[static_cast<size_t>(r)].push_back(&record);
        const bool lost = link.kind() == proto::LinkEvent::LOST;
        mark(link.time(), "link", link.rover(),
             (lost ? "agent of " + link.rover() + " lost: " + link.reason() : "agent of " + link.rover() + " joined") +
                 (link.transfers_size() > 0 ? " (" + std::to_string(link.transfers_size()) + " jobs handed over)" : ""),
             link);
        break;
      }
      case proto::TraceRecord::kEvent:
        events.push_back(record.event());
        mark(record.event().time(), "event", "", EventText(record.event()), record.event());
        break;
      case proto::TraceRecord::kRepair: {
        const proto::RepairRecord& repair = record.repair();
        std::string text = std::string(repair.strategy() == proto::RepairRecord::GLOBAL ? "global" : "local") +
                           " repair of " + repair.rover() + " (" + repair.cause() + "): ";
        text += repair.succeeded() ? "makespan " + std::to_string(repair.makespan_before()) + " -> " +
                                         std::to_string(repair.makespan_after())
                                   : "failed: " + repair.failure();
        mark(repair.time(), "repair", repair.rover(), text, repair);
        break;
      }
      case proto::TraceRecord::kPlan: {
        const proto::PlanRecord& plan = record.plan();
        mark(plan.time(), "plan", plan.rover(),
             "plan of " + plan.rover() + ": " + std::to_string(plan.jobs_size()) + " jobs, " +
                 (plan.ok() ? "makespan " + std::to_string(plan.makespan()) : "failed: " + plan.error()),
             plan);
        break;
      }
      case proto::TraceRecord::kFooter:
        footer = MessageJson(record.footer());
        end_time = std::max(end_time, record.footer().end_time());
        break;
      default:
        break;
    }
  }
  data["end_time"] = end_time;
  data["footer"] = footer;

  ordered_json map;
  for (const world::SiteInfo& s : world.sites()) {
    map["sites"].push_back({{"name", s.name}, {"kind", proto::Site::Kind_Name(s.kind)}, {"x", s.x}, {"y", s.y}});
  }
  map["terrain"] = ordered_json::array();
  for (const world::TerrainZone& z : world.terrain()) {
    ordered_json points = ordered_json::array();
    for (const world::Point2& p : z.vertices) points.push_back({Round3(p.x), Round3(p.y)});
    map["terrain"].push_back({{"name", z.name},
                              {"speed_factor", z.speed_factor},
                              {"slip_probability", z.slip_probability},
                              {"points", std::move(points)}});
  }
  data["map"] = std::move(map);

  ordered_json rover_data = ordered_json::array();
  for (int r = 0; r < rovers; ++r) {
    const core::RoverSpec& spec = problem.rovers[static_cast<size_t>(r)];
    ordered_json rover;
    rover["name"] = spec.name;
    rover["capacity"] = spec.capacity;
    rover["battery_capacity"] = spec.battery_capacity;
    rover["battery_floor"] = spec.floor();
    ordered_json track = ordered_json::array();
    for (const TrackPoint& p :
         MakeTrack(sim, r, result != nullptr, observations[static_cast<size_t>(r)], events)) {
      track.push_back({p.t, Round3(p.x), Round3(p.y), std::round(p.battery), p.exact ? 1 : 0});
    }
    rover["track"] = std::move(track);
    // Items on board, capacity now and the site it stands at: a step at every change.
    ordered_json load = ordered_json::array();
    for (const proto::Observation* o : observations[static_cast<size_t>(r)]) {
      const ordered_json step = {o->time(), o->carried(), o->capacity_now(), o->at_site()};
      if (load.empty() || load.back()[1] != step[1] || load.back()[2] != step[2] || load.back()[3] != step[3]) {
        load.push_back(step);
      }
    }
    rover["load"] = std::move(load);
    rover["activities"] = MakeActivities(acts[static_cast<size_t>(r)]);
    rover_data.push_back(std::move(rover));
  }
  data["rovers"] = std::move(rover_data);

  // Facilities: availability and the job processed as sensed (a step at every change),
  // and every visit of an item, from the reports: queued (unloaded), processing, done,
  // picked up.
  std::map<std::string, size_t> facility_index;
  ordered_json facilities = ordered_json::array();
  for (size_t f = 0; f < problem.facilities.size(); ++f) {
    const core::RobotFacility& info = problem.facilities[f];
    facility_index[info.name] = f;
    facilities.push_back({{"name", info.name},
                          {"site", problem.sites[static_cast<size_t>(info.site)].name},
                          {"states", ordered_json::array()},
                          {"visits", ordered_json::array()}});
  }
  std::map<std::pair<std::string, int>, ordered_json> visits;  // (job, operation) -> [f, queued, start, done, picked]
  auto visit = [&](const std::string& job, int operation, int64_t f) -> ordered_json& {
    ordered_json& v = visits[{job, operation}];
    if (v.is_null()) v = {f, nullptr, nullptr, nullptr, nullptr, job};
    return v;
  };
  std::map<std::string, size_t> job_index;
  for (size_t j = 0; j < problem.jobs.size(); ++j) job_index[problem.jobs[j].name] = j;
  std::vector<const proto::Observation*> all;
  for (const auto& list : observations) all.insert(all.end(), list.begin(), list.end());
  std::stable_sort(all.begin(), all.end(),
                   [](const proto::Observation* a, const proto::Observation* b) { return a->time() < b->time(); });
  for (const proto::Observation* o : all) {
    for (const proto::FacilityState& s : o->facilities()) {
      auto it = facility_index.find(s.facility());
      if (it == facility_index.end()) continue;
      ordered_json& states = facilities[it->second]["states"];
      const ordered_json step = {o->time(), s.available() ? 1 : 0, s.processing_job()};
      if (states.empty() || states.back()[1] != step[1] || states.back()[2] != step[2]) states.push_back(step);
    }
    for (const proto::ActionReport& report : o->reports()) {
      const std::string& job = report.activity().job();
      const int index = report.activity().index();
      auto j = job_index.find(job);
      if (j == job_index.end()) continue;
      const std::vector<core::RobotOperation>& ops = problem.jobs[j->second].operations;
      // Operation i (1-based) is unloaded as U_i, processed as P_i, loaded again as L_i.
      if (index < 1 || index > static_cast<int>(ops.size())) continue;
      const int64_t f = ops[static_cast<size_t>(index - 1)].facility;
      switch (report.kind()) {
        case proto::ActionReport::UNLOAD_DONE:
          if (report.activity().kind() == proto::ActivityRef::UNLOAD) visit(job, index, f)[1] = report.time();
          break;
        case proto::ActionReport::PROCESS_STARTED:
          visit(job, index, f)[2] = report.time();
          break;
        case proto::ActionReport::PROCESS_DONE:
          visit(job, index, f)[3] = report.time();
          break;
        case proto::ActionReport::LOAD_STARTED:
          if (report.activity().kind() == proto::ActivityRef::LOAD) visit(job, index, f)[4] = report.time();
          break;
        default:
          break;
      }
    }
  }
  for (auto& [key, v] : visits) {
    const size_t f = v[0].get<size_t>();
    facilities[f]["visits"].push_back({v[5], v[1], v[2], v[3], v[4]});
  }
  data["facilities"] = std::move(facilities);

  // The Gantt: per rover, planned and executed times of its activities.
  ordered_json gantt = ordered_json::array();
  if (result != nullptr) {
    for (size_t r = 0; r < result->reports.size() && r < problem.rovers.size(); ++r) {
      const proto::AgentReport& report = result->reports[r];
      const std::optional<RoverRun> run = MakeRoverRun(problem, static_cast<int>(r), report);
      if (!run) continue;
      ordered_json activities = ordered_json::array();
      for (size_t a = 0; a < run->reported.size(); ++a) {
        if (run->reported[a] < 0) continue;
        const proto::ActivityReport& act = report.activities(run->reported[a]);
        ordered_json entry =
            ActivityJson(run->problem, run->robot, static_cast<core::ActivityId>(a), run->planned.start[a]);
        entry["actual_start"] = act.actual_start() >= 0 ? ordered_json(act.actual_start()) : ordered_json();
        entry["actual_end"] = act.actual_end() >= 0 ? ordered_json(act.actual_end()) : ordered_json();
        activities.push_back(std::move(entry));
      }
      gantt.push_back({{"rover", report.rover()},
                       {"planned_makespan", run->planned.makespan},
                       {"executed_makespan", run->executed.makespan},
                       {"activities", std::move(activities)}});
    }
  }
  data["gantt"] = std::move(gantt);
  std::stable_sort(marks.begin(), marks.end(),
                   [](const ordered_json& a, const ordered_json& b) { return a["t"] < b["t"]; });
  data["marks"] = std::move(marks);
  return data;
}

std::string MakeViewerHtml(const ordered_json& data) {
  std::string json = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  // Inside a <script> element, "</" could end it early.
  std::string safe;
  safe.reserve(json.size());
  for (size_t i = 0; i < json.size(); ++i) {
    safe += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') safe += '\\';
  }
  std::string html = kViewerHtml;
  auto put = [&html](const std::string& placeholder, const std::string& text) {
    const size_t at = html.find(placeholder);
    if (at != std::string::npos) html.replace(at, placeholder.size(), text);
  };
  put("/*ROVERLOOP_VIEWER_JS*/", kViewerJs);
  put("/*ROVERLOOP_DATA*/", safe);
  return html;
}

}  // namespace roverloop::cli
