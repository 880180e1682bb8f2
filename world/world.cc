#include "world/world.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "core/check.h"
#include "proto/scenario_loader.h"
#include "core/fnv1a.h"
#include "world/world_state.h"

namespace roverloop::world {
namespace {

// Mixes 64-bit words into a hash, order-sensitive.
class Hasher {
 public:
  void Add(int64_t v) { h_.AddWord(static_cast<uint64_t>(v)); }
  void AddRounded(double v, double scale) { Add(std::llround(v * scale)); }
  uint64_t value() const { return h_.value(); }

 private:
  core::Fnv1a h_;
};

}  // namespace

World::World(const proto::Scenario& scenario, uint64_t seed, WorldOptions options)
    : impl_(std::make_unique<Impl>(scenario, seed, options)) {}

core::StatusOr<std::unique_ptr<World>> World::Create(const proto::Scenario& scenario,
                                                     uint64_t seed, WorldOptions options) {
  if (options.arrival_tolerance_m <= 0 || !std::isfinite(options.arrival_tolerance_m)) {
    return core::Status::Error("WorldOptions.arrival_tolerance_m = " +
                               std::to_string(options.arrival_tolerance_m) + ": must be > 0");
  }
  if (options.substeps_per_time_unit < 1) {
    return core::Status::Error("WorldOptions.substeps_per_time_unit = " +
                               std::to_string(options.substeps_per_time_unit) +
                               ": must be >= 1");
  }
  return std::make_unique<World>(scenario, seed, options);
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

World::Impl::Impl(const proto::Scenario& scenario, uint64_t seed, WorldOptions opts)
    : options(opts),
      terrain(scenario),
      physics(DrivePhysics::BodyOptions{opts.body_length_m, opts.body_width_m,
                                        opts.linear_damping, opts.angular_damping}) {
  for (const proto::Site& s : scenario.sites()) {
    site_index[s.name()] = static_cast<int>(sites.size());
    sites.push_back({s.name(), s.kind(), s.x(), s.y()});
  }
  for (const proto::Facility& f : scenario.facilities()) {
    facility_index[f.name()] = static_cast<int>(facilities.size());
    FacilityInfo info{f.name(), SiteOf(f.site())};
    facility_infos.push_back(info);
    facilities.emplace_back(info);
  }
  for (const proto::Job& j : scenario.jobs()) {
    job_index[j.name()] = static_cast<int>(jobs.size());
    JobTruth job;
    job.name = j.name();
    job.origin = SiteOf(j.origin());
    job.destination = SiteOf(j.destination());
    for (const proto::Operation& op : j.operations()) {
      auto it = facility_index.find(op.facility());
      job.operations.push_back({it == facility_index.end() ? 0 : it->second, op.processing_time()});
    }
    job.site = job.origin;
    jobs.push_back(std::move(job));
  }
  for (const proto::Rover& r : scenario.rovers()) {
    rover_index[r.name()] = static_cast<int>(rovers.size());
    rover_names.push_back(r.name());
    RoverTruth rover(core::Prng::SeedFor(seed, "world/slip/" + r.name()));
    rover.name = r.name();
    rover.speed = r.speed();
    rover.turn_rate = proto::TurnRateOf(r);
    rover.load_duration = r.load_duration();
    rover.unload_duration = r.unload_duration();
    rover.capacity = r.capacity();
    rover.energy_per_load = r.energy_per_load();
    rover.energy_per_unload = r.energy_per_unload();
    rover.battery = Battery(r.battery_capacity(),
                            r.has_initial_level() ? r.initial_level() : r.battery_capacity(),
                            r.charge_rate(), r.energy_per_metre());
    const SiteInfo& depot = sites[static_cast<size_t>(SiteOf(r.depot()))];
    rover.body = physics.AddBody({depot.x, depot.y, 0.0});
    rovers.push_back(std::move(rover));
  }
  if (options.inject_scenario_events) {
    for (const proto::Event& e : scenario.events()) {
      // The loader validated them; an invalid one is dropped rather than crash.
      (void)Inject(e);
    }
  }
}

int World::Impl::SiteOf(const std::string& name) const {
  auto it = site_index.find(name);
  return it == site_index.end() ? -1 : it->second;
}

// ---------------------------------------------------------------------------------------
// Clock.

void World::Impl::Advance(core::Time dt) {
  while (dt > 0) {
    if (AnyDriving()) {
      StepDriveUnit();
      Progress(1);
      dt -= 1;
    } else {
      const core::Time k = std::clamp<core::Time>(NextChange() - now, 1, dt);
      Progress(k);
      dt -= k;
    }
  }
}

void World::Impl::Progress(core::Time k) {
  // Facilities work during [now, now + k): NextChange() guarantees that no breakdown
  // starts or ends inside a jump, and that no process ends before its last unit.
  for (Facility& f : facilities) f.Work(now, k);
  for (RoverTruth& r : rovers) r.battery.Charge(k);
  now += k;
  Settle();
}

bool World::Impl::AnyDriving() const {
  return std::any_of(rovers.begin(), rovers.end(), [](const RoverTruth& r) { return r.driving; });
}

bool World::Impl::Busy() const {
  if (AnyDriving()) return true;
  for (const RoverTruth& r : rovers) {
    if (r.arm.active) return true;
  }
  for (const Facility& f : facilities) {
    if (f.Busy()) return true;
  }
  return false;
}

core::Time World::Impl::NextChange() const {
  core::Time next = kNever;
  auto consider = [&](core::Time t) {
    if (t > now && t < next) next = t;
  };
  if (!pending_events.empty()) consider(pending_events.begin()->first);
  for (const RoverTruth& r : rovers) {
    if (r.arm.active) consider(r.arm.started ? r.arm.end_time : r.arm.start_time);
    for (const CapacityLossTruth& loss : r.losses) {
      consider(loss.from);
      consider(loss.to);
    }
  }
  for (const Facility& f : facilities) consider(f.NextChange(now));
  return next;
}

// Applies whatever falls due at `now`, until nothing more does (a zero-length action
// or process can make another one due at the same time).
void World::Impl::Settle() {
  bool changed = true;
  while (changed) {
    changed = false;
    while (!pending_events.empty() && pending_events.begin()->first <= now) {
      proto::Event e = std::move(pending_events.begin()->second);
      pending_events.erase(pending_events.begin());
      TakeEffect(e);
      known_events.push_back(std::move(e));
      changed = true;
    }
    for (size_t r = 0; r < rovers.size(); ++r) changed |= SettleArm(static_cast<int>(r));
    for (Facility& f : facilities) changed |= SettleFacility(f);
  }
}

// ---------------------------------------------------------------------------------------
// Events.

core::Status World::Impl::Inject(const proto::Event& event) {
  auto bad = [&](const std::string& what) {
    return core::Status::Error("Inject: event at time " + std::to_string(event.time()) + ": " +
                               what);
  };
  switch (event.kind_case()) {
    case proto::Event::kActivityDelay: {
      const proto::ActivityRef& a = event.activity_delay().activity();
      if (!job_index.contains(a.job())) return bad("activity.job = '" + a.job() + "': no such job");
      if (a.kind() == proto::ActivityRef::ACTIVITY_KIND_UNSPECIFIED) {
        return bad("activity.kind unspecified: say LOAD, UNLOAD or PROCESS");
      }
      break;
    }
    case proto::Event::kDurationChange: {
      const proto::ActivityRef& a = event.duration_change().activity();
      if (!job_index.contains(a.job())) return bad("activity.job = '" + a.job() + "': no such job");
      if (a.kind() == proto::ActivityRef::ACTIVITY_KIND_UNSPECIFIED) {
        return bad("activity.kind unspecified: say LOAD, UNLOAD or PROCESS");
      }
      break;
    }
    case proto::Event::kFacilityBreakdown:
      if (!facility_index.contains(event.facility_breakdown().facility())) {
        return bad("facility_breakdown.facility = '" + event.facility_breakdown().facility() +
                   "': no such facility");
      }
      break;
    case proto::Event::kCapacityLoss:
      if (!rover_index.contains(event.capacity_loss().rover())) {
        return bad("capacity_loss.rover = '" + event.capacity_loss().rover() + "': no such rover");
      }
      break;
    case proto::Event::kEnergyLoss:
      if (!rover_index.contains(event.energy_loss().rover())) {
        return bad("energy_loss.rover = '" + event.energy_loss().rover() + "': no such rover");
      }
      break;
    case proto::Event::kRoverDisabled:
      if (!rover_index.contains(event.rover_disabled().rover())) {
        return bad("rover_disabled.rover = '" + event.rover_disabled().rover() + "': no such rover");
      }
      break;
    case proto::Event::KIND_NOT_SET:
      return bad("no kind: set one of activity_delay, duration_change, facility_breakdown, "
                 "capacity_loss, energy_loss, rover_disabled");
  }
  pending_events.emplace(event.time(), event);
  Settle();
  return core::Status();
}

World::Impl::ActivityKey World::Impl::KeyOf(const proto::ActivityRef& a) const {
  auto it = job_index.find(a.job());
  return {it == job_index.end() ? -1 : it->second, static_cast<int>(a.kind()), a.index()};
}

void World::Impl::TakeEffect(const proto::Event& e) {
  switch (e.kind_case()) {
    case proto::Event::kActivityDelay: {
      const ActivityKey key = KeyOf(e.activity_delay().activity());
      const core::Time amount = e.activity_delay().amount();
      // An action already waiting to start waits longer; one not yet commanded will
      // wait when it is; one already started is past delaying.
      for (RoverTruth& r : rovers) {
        if (r.arm.active && !r.arm.started && r.arm.key == key) {
          r.arm.start_time += amount;
          return;
        }
      }
      for (Facility& f : facilities) {
        if (f.DelayQueued(key, amount)) return;
      }
      known_delays[key] += amount;
      return;
    }
    case proto::Event::kDurationChange: {
      const ActivityKey key = KeyOf(e.duration_change().activity());
      const core::Time extra = e.duration_change().extra();
      for (RoverTruth& r : rovers) {
        if (r.arm.active && r.arm.started && r.arm.key == key) {
          r.arm.end_time += extra;
          return;
        }
      }
      for (Facility& f : facilities) {
        if (f.ExtendProcess(key, extra)) return;
      }
      known_extras[key] += extra;
      return;
    }
    case proto::Event::kFacilityBreakdown: {
      const proto::FacilityBreakdown& b = e.facility_breakdown();
      facilities[static_cast<size_t>(facility_index.at(b.facility()))].AddBreakdown(b.from(), b.to());
      return;
    }
    case proto::Event::kCapacityLoss: {
      const proto::CapacityLoss& c = e.capacity_loss();
      rovers[static_cast<size_t>(rover_index.at(c.rover()))].losses.push_back(
          {c.amount(), c.from(), c.to()});
      return;
    }
    case proto::Event::kEnergyLoss: {
      const proto::EnergyLoss& l = e.energy_loss();
      rovers[static_cast<size_t>(rover_index.at(l.rover()))].battery.Lose(l.amount());
      return;
    }
    case proto::Event::kRoverDisabled: {
      // It stops where it stands; an arm action under way never ends (Apply refuses
      // every later command).
      RoverTruth& rover = rovers[static_cast<size_t>(rover_index.at(e.rover_disabled().rover()))];
      rover.disabled = true;
      rover.driving = false;
      rover.arm.active = false;
      return;
    }
    case proto::Event::KIND_NOT_SET:
      return;
  }
}

core::Time World::Impl::TakeKnown(std::map<ActivityKey, core::Time>& known,
                                  const ActivityKey& key) {
  auto it = known.find(key);
  if (it == known.end()) return 0;
  const core::Time amount = it->second;
  known.erase(it);
  return amount;
}

// ---------------------------------------------------------------------------------------
// Observation and hashing.

int World::Impl::SiteAt(int rover) const {
  const RoverTruth& r = rovers[static_cast<size_t>(rover)];
  if (r.driving) return -1;
  const Pose p = physics.pose(r.body);
  int best = -1;
  double best_d = options.arrival_tolerance_m;
  for (size_t s = 0; s < sites.size(); ++s) {
    const double d = std::hypot(sites[s].x - p.x, sites[s].y - p.y);
    if (d <= best_d) {
      best = static_cast<int>(s);
      best_d = d;
    }
  }
  return best;
}

int World::Impl::Carried(int rover) const {
  int n = 0;
  for (const JobTruth& j : jobs) n += (j.place == ItemPlace::kOnRover && j.rover == rover);
  return n;
}

int World::Impl::CapacityNow(int rover) const {
  const RoverTruth& r = rovers[static_cast<size_t>(rover)];
  int lost = 0;
  for (const CapacityLossTruth& loss : r.losses) {
    if (loss.from <= now && now < loss.to) lost += loss.amount;
  }
  return std::max(0, r.capacity - lost);
}

proto::Observation World::Impl::Observe(int rover) {
  ROVERLOOP_CHECK(rover >= 0 && rover < static_cast<int>(rovers.size()));
  RoverTruth& r = rovers[static_cast<size_t>(rover)];
  proto::Observation o;
  o.set_time(now);
  o.set_rover(r.name);
  const Pose p = physics.pose(r.body);
  o.set_x(p.x);
  o.set_y(p.y);
  o.set_heading(p.heading);
  o.set_battery_level(r.battery.level());
  o.set_carried(Carried(rover));
  o.set_capacity_now(CapacityNow(rover));
  const int site = SiteAt(rover);
  if (site >= 0) o.set_at_site(sites[static_cast<size_t>(site)].name);
  for (proto::ActionReport& report : r.reports) *o.add_reports() = std::move(report);
  r.reports.clear();
  for (const Facility& f : facilities) {
    proto::FacilityState* s = o.add_facilities();
    s->set_facility(f.info().name);
    s->set_available(f.Available(now));
    if (f.processing()) s->set_processing_job(jobs[static_cast<size_t>(f.processing_job())].name);
  }
  for (; r.events_seen < known_events.size(); ++r.events_seen) {
    *o.add_events() = known_events[r.events_seen];
  }
  return o;
}

uint64_t World::Impl::StateHash() const {
  Hasher h;
  h.Add(now);
  for (const RoverTruth& r : rovers) {
    const Pose p = physics.pose(r.body);
    h.AddRounded(p.x, 1e6);
    h.AddRounded(p.y, 1e6);
    h.AddRounded(p.heading, 1e6);
    h.Add(r.driving);
    h.Add(r.target);
    // Only drives along waypoints add to the hash (straight drives keep their hashes).
    if (!r.waypoints.empty()) {
      h.Add(static_cast<int64_t>(r.waypoints.size()));
      h.Add(static_cast<int64_t>(r.next_waypoint));
    }
    h.AddRounded(r.odometer, 1e6);
    h.Add(r.battery.level());
    h.AddRounded(r.battery.pending_fraction(), 1e9);
    h.Add(r.arm.active);
    h.Add(r.arm.started);
    h.Add(r.arm.is_load);
    h.Add(r.arm.job);
    h.Add(r.arm.start_time);
    h.Add(r.arm.end_time);
    h.Add(r.slip_draws);
    h.Add(static_cast<int64_t>(r.losses.size()));
  }
  for (const JobTruth& j : jobs) {
    h.Add(static_cast<int64_t>(j.place));
    h.Add(j.site);
    h.Add(j.rover);
    h.Add(j.facility);
    h.Add(j.ops_done);
    h.Add(j.busy);
  }
  for (const Facility& f : facilities) {
    h.Add(f.processing_job());
    h.Add(f.remaining());
    h.Add(static_cast<int64_t>(f.breakdowns().size()));
    for (const QueuedItem& q : f.queue()) {
      h.Add(q.job);
      h.Add(q.ready);
    }
  }
  h.Add(static_cast<int64_t>(pending_events.size()));
  h.Add(static_cast<int64_t>(known_events.size()));
  return h.value();
}

// ---------------------------------------------------------------------------------------
// World: forwarding to the truth.

core::Time World::time() const { return impl_->now; }
void World::Advance(core::Time dt) { impl_->Advance(dt); }
bool World::Busy() const { return impl_->Busy(); }
core::Time World::NextChange() const { return impl_->NextChange(); }
core::Status World::Inject(const proto::Event& event) { return impl_->Inject(event); }
core::Status World::Apply(const proto::Command& command) { return impl_->Apply(command); }
proto::Observation World::Observe(int rover) { return impl_->Observe(rover); }
uint64_t World::StateHash() const { return impl_->StateHash(); }
int World::rover_count() const { return static_cast<int>(impl_->rovers.size()); }
int World::FindRover(const std::string& name) const {
  auto it = impl_->rover_index.find(name);
  return it == impl_->rover_index.end() ? -1 : it->second;
}
const std::vector<std::string>& World::rover_names() const { return impl_->rover_names; }
Pose World::rover_pose(int rover) const {
  ROVERLOOP_CHECK(rover >= 0 && rover < rover_count());
  return impl_->physics.pose(impl_->rovers[static_cast<size_t>(rover)].body);
}
int64_t World::battery_level(int rover) const {
  ROVERLOOP_CHECK(rover >= 0 && rover < rover_count());
  return impl_->rovers[static_cast<size_t>(rover)].battery.level();
}
bool World::driving(int rover) const {
  ROVERLOOP_CHECK(rover >= 0 && rover < rover_count());
  return impl_->rovers[static_cast<size_t>(rover)].driving;
}
int World::arm_job(int rover) const {
  ROVERLOOP_CHECK(rover >= 0 && rover < rover_count());
  return impl_->rovers[static_cast<size_t>(rover)].arm.job;  // -1 once the arm is idle
}
const std::vector<PathPoint>& World::path(int rover) const {
  ROVERLOOP_CHECK(rover >= 0 && rover < rover_count());
  return impl_->rovers[static_cast<size_t>(rover)].path;
}

const std::vector<std::vector<Point2>>& World::routes(int rover) const {
  ROVERLOOP_CHECK(rover >= 0 && rover < rover_count());
  return impl_->rovers[static_cast<size_t>(rover)].routes;
}
const std::vector<SiteInfo>& World::sites() const { return impl_->sites; }
const std::vector<TerrainZone>& World::terrain() const { return impl_->terrain.zones(); }
const std::vector<FacilityInfo>& World::facilities() const { return impl_->facility_infos; }
int World::completed_jobs() const {
  int n = 0;
  for (const JobTruth& j : impl_->jobs) n += j.Delivered();
  return n;
}
int World::job_count() const { return static_cast<int>(impl_->jobs.size()); }

std::vector<ItemStatus> World::items() const {
  std::vector<ItemStatus> out;
  for (const JobTruth& job : impl_->jobs) {
    ItemStatus& item = out.emplace_back();
    item.job = job.name;
    item.operations_done = job.ops_done;
    item.delivered = job.Delivered();
    item.busy = job.busy;
    switch (job.place) {
      case ItemPlace::kOnRover:
        item.on_board = impl_->rovers[static_cast<size_t>(job.rover)].name;
        item.where = "is on board '" + item.on_board + "'";
        break;
      case ItemPlace::kInFacility:
        item.in_facility = impl_->facilities[static_cast<size_t>(job.facility)].info().name;
        item.where = "is in '" + item.in_facility + "'";
        break;
      case ItemPlace::kAtSite:
        item.at_site = impl_->sites[static_cast<size_t>(job.site)].name;
        item.where = (item.delivered ? "was delivered to '" : "lies at '") + item.at_site + "'";
        break;
    }
  }
  return out;
}

}  // namespace roverloop::world
