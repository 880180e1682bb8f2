#pragma once
/// The ground truth of a run (DESIGN.md, "The SPA loop"): rover bodies driving in a
/// Box2D world over rugged terrain, their arms, carrying capacity and batteries, the
/// facilities processing the items, and the exogenous events that perturb them. An
/// agent reaches it only through proto::Command (Apply) and proto::Observation
/// (Observe); the coordinator owns it and its clock (Advance, NextChange).
///
/// Units: metres, radians, the scenario's integer time units (one time unit is one
/// second of physics), integer energy units.
///
/// The functional layer, per rover:
/// - START_MOVING(site, waypoints): for each waypoint in order, then the site: turn in
///   place towards it, then drive at speed x terrain speed factor, re-aiming as it
///   goes, until on it (a waypoint is then passed without a report); at the site,
///   within the arrival tolerance, an ARRIVED report (metres driven, radians turned).
///   Driving to the site it stands at, without waypoints, arrives at once. A route
///   with a waypoint out of range or a leg across impassable ground (speed factor 0)
///   is REFUSED. END_MOVING stops the rover where it is.
///   Inside a zone with slips, each time unit driven slips with the zone's
///   probability and loses slip_size_m of progress (pushed back along its heading).
///   The drive spends energy_per_metre per metre the wheels drive (slips included).
/// - START_LOAD / START_UNLOAD(site, job): at the site, with the arm idle and not
///   driving. The arm starts after any injected delay of the activity, spends the
///   activity's energy then (LOAD_STARTED / UNLOAD_STARTED), and is busy for the
///   rover's duration plus any injected duration change (LOAD_DONE / UNLOAD_DONE);
///   then the item is on board / at the site. An unload at the site of the job's next
///   operation hands the item to that facility, which processes it (PROCESS_STARTED,
///   PROCESS_DONE) for its processing time plus any duration change, after any delay,
///   pausing while broken down; items wait their turn there (one at a time, first
///   come first served). An unload elsewhere must be at the job's destination, after
///   its last operation. END_LOAD / END_UNLOAD are acknowledgements: the arm ends on
///   its own, they change nothing.
/// - A command that cannot be carried out gets a REFUSED report whose reason names the
///   rover, the command and the rule, e.g. "robot: START_LOAD 'sample3' at 'intake':
///   capacity now 1 (2 less 1 lost over [400, 700)), already carrying 1".
/// - The battery charges by charge_rate every time unit, up to its capacity. A drive
///   that would take it below 0 stops the rover (a REFUSED report says so), and so
///   does an arm action whose energy it lacks; exogenous energy losses drop it at once
///   (to 0 at worst).
///
/// One time unit [t, t+1): while any rover drives, Box2D steps in fixed substeps
/// (WorldOptions::substeps_per_time_unit, 1/10 by default), the controller re-aiming
/// each rover before every substep and checking its arrival after it (ARRIVED is stamped
/// t+1); facilities not broken down at t do one unit of work; every battery charges.
/// Then, at t+1, events due become known, delayed arm actions start, finished ones end,
/// finished processes end and waiting items start, until nothing more falls due.
///
/// Events become known, and take effect, when the clock reaches their time; each
/// rover's next observation lists them (every rover sees every event), and
/// PROCESS_STARTED / PROCESS_DONE reports go to every rover (facilities are shared).
///
/// Determinism: the truth is a function of (scenario, seed, the sequence of Apply,
/// Inject and Advance calls); slips draw from one stream per rover seeded with
/// Prng::DeriveSeed(seed, a hash of the rover's name). StateHash() checks it.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/model.h"
#include "core/status.h"
#include "proto/scenario.pb.h"
#include "proto/spa.pb.h"
#include "world/drive_physics.h"
#include "world/terrain_map.h"

namespace roverloop::world {

/// NextChange() when nothing is scheduled to change, time units.
inline constexpr core::Time kNever = int64_t{1} << 62;

/// One sample of a rover's path: at `time` (time units) it stood at (x, y), metres.
struct PathPoint {
  /// Time units.
  core::Time time = 0;
  /// Position, metres.
  double x = 0.0;
  double y = 0.0;
};

/// A site of the map, as drawn.
struct SiteInfo {
  /// The scenario's name of the site.
  std::string name;
  /// What the site is for (informational).
  proto::Site::Kind kind = proto::Site::OTHER;
  /// Position, metres.
  double x = 0.0;
  double y = 0.0;
};

/// A facility and the index of its site in World::sites().
struct FacilityInfo {
  /// The scenario's name of the facility.
  std::string name;
  /// Index into World::sites().
  int site = 0;
};

/// Where one job's item is and how far it has come.
struct ItemStatus {
  std::string job;
  /// Operations of the job done so far.
  int operations_done = 0;
  /// At its destination with every operation done.
  bool delivered = false;
  /// Where it is, in words: "lies at 'store_in'", "is on board 'r1'", "is in 'lab2'".
  std::string where;
  /// The rover carrying it (empty when none).
  std::string on_board;
  /// The site it lies at (empty when on board or in a facility).
  std::string at_site;
  /// The facility holding it (empty when none).
  std::string in_facility;
  /// An arm is loading or unloading it now.
  bool busy = false;
};

/// Tunables of the simulation; the defaults are the reference settings (traces and
/// state hashes are stated for them).
struct WorldOptions {
  /// A rover has arrived, and stands at a site, within this distance of it, metres.
  double arrival_tolerance_m = 0.5;
  /// Physics substeps per time unit (at least this many; more for rovers faster than
  /// 1 m per substep, so that Box2D never clamps a step).
  int substeps_per_time_unit = 10;
  /// The rover drives forward only while its heading is within this angle of the
  /// target's bearing, radians; beyond it, it turns in place.
  double drive_heading_tolerance_rad = 0.1;
  /// Rover body length along the heading, metres.
  double body_length_m = 1.5;
  /// Rover body width, metres.
  double body_width_m = 1.0;
  /// Ground friction stand-in on translation, per time unit (Box2D linear damping);
  /// the drive compensates it, so it shapes stops, not cruising speed.
  double linear_damping = 2.0;
  /// Ground friction stand-in on rotation, per time unit (Box2D angular damping).
  double angular_damping = 2.0;
  /// Inject the scenario's own scripted events (Scenario.events) at construction.
  /// Random campaigns are never drawn here: whoever draws them injects them.
  bool inject_scenario_events = true;
};

/// The simulated world. Not copyable (it owns a physics world); movable.
class World {
 public:
  /// Builds the world at time 0: every rover at rest at its depot, heading east
  /// (heading 0), with its initial battery level; every item at its job's origin.
  /// Precondition: `scenario` is valid (proto::ValidateScenario; the loader checks
  /// it). `seed` roots the slip streams (usually the scenario's seed).
  World(const proto::Scenario& scenario, uint64_t seed, WorldOptions options = {});
  /// As the constructor, but checks `options` first. The scenario is not validated
  /// again: validate it once, before (proto::MakeRobotProblem does, as Simulation::Create
  /// calls it; or proto::ValidateScenario). Precondition: as the constructor's.
  /// Errors: an option out of range (arrival_tolerance_m, substeps_per_time_unit).
  static core::StatusOr<std::unique_ptr<World>> Create(const proto::Scenario& scenario,
                                                       uint64_t seed,
                                                       WorldOptions options = {});
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Simulated time now, time units.
  core::Time time() const;

  /// Advances the clock by `dt` time units (dt >= 0; negative does nothing): physics in
  /// fixed substeps while anything drives, arms, facilities, charging and every event
  /// that falls due. While nothing drives it jumps from change to change, with the same
  /// result as stepping one unit at a time.
  void Advance(core::Time dt);

  /// True while any rover drives, any arm acts (or waits out a delay) or any facility
  /// processes or holds an item waiting to be processed.
  bool Busy() const;

  /// The earliest time after time() at which an arm action starts or ends, a process
  /// ends or starts, a breakdown or capacity loss starts or ends, or an injected event
  /// falls due; kNever when none. Arrivals are not predicted: while a rover drives,
  /// advance one time unit at a time.
  core::Time NextChange() const;

  /// Schedules `event`: it becomes known and takes effect when the clock reaches
  /// event.time() (at once when that is not after time()). Errors, with nothing
  /// scheduled: an event naming an unknown rover, facility or job, or without a kind.
  core::Status Inject(const proto::Event& event);

  /// Carries out `command` at time() for rover `command.rover()`; what happens comes
  /// back in that rover's reports (REFUSED with a reason when it cannot be done).
  /// Errors, with nothing done: an unknown rover name (there is no one to report to).
  core::Status Apply(const proto::Command& command);

  /// What rover `rover` (an index, 0 <= rover < rover_count()) senses now. Drains its
  /// reports and the events it had not seen yet: the next Observe lists only newer ones.
  proto::Observation Observe(int rover);

  /// A hash of the whole truth: time, every rover's pose (rounded to 1e-6 m and
  /// 1e-6 rad), drive state, battery, arm and items, every item's place and progress,
  /// every facility's queue and remaining work, and the slip streams. Equal for equal
  /// runs on every platform with the same Box2D build.
  uint64_t StateHash() const;

  /// Number of rovers; rover indices follow the scenario's order.
  int rover_count() const;
  /// The index of the rover called `name`, or -1.
  int FindRover(const std::string& name) const;
  /// Rover names, by index.
  const std::vector<std::string>& rover_names() const;
  /// Rover `rover`'s pose now.
  Pose rover_pose(int rover) const;
  /// Rover `rover`'s battery level now, energy units.
  int64_t battery_level(int rover) const;
  /// True while rover `rover` drives.
  bool driving(int rover) const;
  /// The job whose item rover `rover`'s arm handles now (commanded, waiting out a delay,
  /// acting, or stopped for good by the rover's disabling), or -1.
  int arm_job(int rover) const;
  /// Rover `rover`'s path: its position at the start of every drive and at the end of
  /// every time unit it drove, in time order.
  const std::vector<PathPoint>& path(int rover) const;
  /// Rover `rover`'s commanded routes, one per START_MOVING it accepted: where it
  /// stood, the waypoints, the site.
  const std::vector<std::vector<Point2>>& routes(int rover) const;

  /// The sites, in scenario order.
  const std::vector<SiteInfo>& sites() const;
  /// The terrain zones, in scenario order.
  const std::vector<TerrainZone>& terrain() const;
  /// The facilities, in scenario order.
  const std::vector<FacilityInfo>& facilities() const;
  /// Jobs whose item lies at its destination with every operation done.
  int completed_jobs() const;
  /// Number of jobs.
  int job_count() const;
  /// Every job's item, in scenario order.
  std::vector<ItemStatus> items() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roverloop::world
