// The drive controller of the functional layer: turn towards the target site, drive
// at the rover's speed scaled by the terrain, re-aim on the way, stop on arrival;
// terrain slips; drive energy. See world.h for the behaviour it promises.

#include <algorithm>
#include <cmath>

#include "world/world_state.h"

namespace roverloop::world {
namespace {

// Once this close the rover has reached the site itself; aiming stops mattering.
constexpr double kCaptureRadiusM = 0.01;
// Box2D clamps a body's translation to 2 m per step: stay well below.
constexpr double kMaxMetresPerSubstep = 1.0;
constexpr int kMaxSubsteps = 10000;

}  // namespace

void World::Impl::StartMoving(int rover, int site) {
  RoverTruth& r = rovers[static_cast<size_t>(rover)];
  const Pose p = physics.pose(r.body);
  r.target = site;
  r.odometer = 0.0;
  r.rotation = 0.0;
  if (r.path.empty() || r.path.back().time != now) r.path.push_back({now, p.x, p.y});

  const SiteInfo& s = sites[static_cast<size_t>(site)];
  if (std::hypot(s.x - p.x, s.y - p.y) <= options.arrival_tolerance_m) {
    StopMoving(rover);
    proto::ActionReport arrived;
    arrived.set_kind(proto::ActionReport::ARRIVED);
    arrived.set_time(now);
    arrived.set_site(s.name);
    r.reports.push_back(std::move(arrived));
    return;
  }
  r.driving = true;
}

void World::Impl::StopMoving(int rover) {
  RoverTruth& r = rovers[static_cast<size_t>(rover)];
  r.driving = false;
  physics.SetDrive(r.body, 0.0, 0.0);
}

void World::Impl::StepDriveUnit() {
  double fastest = 0.0;
  double fastest_turn = 0.0;
  for (const RoverTruth& r : rovers) {
    if (!r.driving) continue;
    fastest = std::max(fastest, r.speed);
    fastest_turn = std::max(fastest_turn, r.turn_rate);
  }
  const int substeps = std::clamp(
      std::max(options.substeps_per_time_unit,
               static_cast<int>(std::ceil(std::max(fastest / kMaxMetresPerSubstep, fastest_turn)))),
      1, kMaxSubsteps);
  const double h = 1.0 / substeps;

  // A slip is drawn once per time unit driven on slippery ground, where the unit
  // starts; it costs its progress at the end of the unit.
  std::vector<double> slip_m(rovers.size(), 0.0);
  std::vector<int> moving;
  for (size_t i = 0; i < rovers.size(); ++i) {
    RoverTruth& r = rovers[i];
    if (!r.driving) continue;
    moving.push_back(static_cast<int>(i));
    const Pose p = physics.pose(r.body);
    const TerrainZone* zone = terrain.ZoneAt(p.x, p.y);
    if (zone != nullptr && zone->slip_probability > 0.0) {
      ++r.slip_draws;
      if (r.slip.Bernoulli(zone->slip_probability)) slip_m[i] = zone->slip_size_m;
    }
  }

  std::vector<Pose> before(rovers.size());
  for (int s = 0; s < substeps; ++s) {
    for (int i : moving) {
      RoverTruth& r = rovers[static_cast<size_t>(i)];
      if (!r.driving) continue;
      const Pose p = physics.pose(r.body);
      before[static_cast<size_t>(i)] = p;
      const SiteInfo& target = sites[static_cast<size_t>(r.target)];
      const double dx = target.x - p.x;
      const double dy = target.y - p.y;
      const double dist = std::hypot(dx, dy);
      const double error = CalcWrappedAngle(std::atan2(dy, dx) - p.heading);
      const double turn = std::clamp(error / h, -r.turn_rate, r.turn_rate);
      double forward = 0.0;
      if (std::abs(error) <= options.drive_heading_tolerance_rad) {
        // Land on the site rather than overshoot it in the last substep.
        forward = std::min(r.speed * terrain.CalcSpeedFactor(p.x, p.y), dist / h);
      }
      if (!r.battery.CanDrive(forward * h)) {
        StopMoving(i);
        proto::ActionReport refused;
        refused.set_kind(proto::ActionReport::REFUSED);
        refused.set_site(target.name);
        refused.set_distance_m(r.odometer);
        refused.set_rotation_rad(r.rotation);
        refused.set_time(now + 1);
        refused.set_reason(r.name + ": START_MOVING to '" + target.name +
                           "': battery empty (level " + std::to_string(r.battery.level()) +
                           "): stopped " + std::to_string(dist) + " m short after driving " +
                           std::to_string(r.odometer) + " m");
        r.reports.push_back(std::move(refused));
        continue;
      }
      physics.SetDrive(r.body, forward, turn);
    }

    physics.Step(h);

    for (int i : moving) {
      RoverTruth& r = rovers[static_cast<size_t>(i)];
      if (!r.driving) continue;
      const Pose& b = before[static_cast<size_t>(i)];
      const Pose p = physics.pose(r.body);
      const double driven = std::hypot(p.x - b.x, p.y - b.y);
      r.odometer += driven;
      r.rotation += std::abs(CalcWrappedAngle(p.heading - b.heading));
      r.battery.Drive(driven);

      const SiteInfo& target = sites[static_cast<size_t>(r.target)];
      const double dx = target.x - p.x;
      const double dy = target.y - p.y;
      const double dist = std::hypot(dx, dy);
      const double error = CalcWrappedAngle(std::atan2(dy, dx) - p.heading);
      // Arrived on the site, or within tolerance with the site off the nose (it would
      // only turn on the spot to come closer).
      if (dist <= kCaptureRadiusM ||
          (dist <= options.arrival_tolerance_m &&
           std::abs(error) > options.drive_heading_tolerance_rad)) {
        StopMoving(i);
        slip_m[static_cast<size_t>(i)] = 0.0;
        proto::ActionReport arrived;
        arrived.set_kind(proto::ActionReport::ARRIVED);
        arrived.set_time(now + 1);
        arrived.set_site(target.name);
        arrived.set_distance_m(r.odometer);
        arrived.set_rotation_rad(r.rotation);
        r.reports.push_back(std::move(arrived));
      }
    }
  }

  for (int i : moving) {
    RoverTruth& r = rovers[static_cast<size_t>(i)];
    Pose p = physics.pose(r.body);
    const double slip = slip_m[static_cast<size_t>(i)];
    if (slip > 0.0 && r.driving) {
      p.x -= slip * std::cos(p.heading);
      p.y -= slip * std::sin(p.heading);
      physics.SetPose(r.body, p);
    } else {
      physics.Rebase(r.body);
    }
    r.path.push_back({now + 1, p.x, p.y});
  }
}

}  // namespace roverloop::world
