#pragma once
/// The rigid-body side of the world: one Box2D body per rover in a zero-gravity,
/// top-down Box2D world, driven by commanded forward and turn speeds. Box2D stays
/// behind this interface (pimpl): no Box2D type appears in any header.
///
/// Precision. Box2D works in single precision; to keep millimetres on a map of any
/// size each body lives in a local frame around a double-precision origin, and
/// Rebase() moves the origin to the body (call it every time unit), so Box2D only ever
/// integrates small displacements.

#include <memory>

namespace roverloop::world {

/// A pose in the world frame: metres, and the heading in radians (counter-clockwise
/// from +x, in (-pi, pi]).
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;
};

/// `radians` wrapped into (-pi, pi].
double CalcWrappedAngle(double radians);

/// Rover bodies and their drive. Rovers do not collide with each other (the planner
/// does not model traffic, and rovers share depots); linear and angular damping stand
/// in for ground friction, so a body that is no longer driven coasts to a stop.
class DrivePhysics {
 public:
  /// Body dimensions (metres) and damping (per time unit) of every rover.
  struct BodyOptions {
    double length_m = 1.5;         ///< along the heading, metres
    double width_m = 1.0;          ///< metres
    double linear_damping = 2.0;   ///< per time unit
    double angular_damping = 2.0;  ///< per time unit
  };

  /// An empty zero-gravity world whose bodies will have `options`.
  explicit DrivePhysics(BodyOptions options);
  ~DrivePhysics();
  DrivePhysics(DrivePhysics&&) noexcept;
  DrivePhysics& operator=(DrivePhysics&&) noexcept;
  DrivePhysics(const DrivePhysics&) = delete;
  DrivePhysics& operator=(const DrivePhysics&) = delete;

  /// Adds a rover body at `pose`, at rest; returns its index (0, 1, ... in order).
  int AddBody(const Pose& pose);

  /// The drive of body `index` for the coming substeps: `forward_speed` metres per time
  /// unit along its heading, `turn_rate` radians per time unit (counter-clockwise
  /// positive). The velocities are pre-compensated for the damping, so an unobstructed
  /// body moves exactly at them; (0, 0) stops it dead.
  void SetDrive(int index, double forward_speed, double turn_rate);

  /// Integrates every body over `h` time units (one Box2D step, 8 velocity and 3
  /// position iterations). Deterministic for the same sequence of calls.
  void Step(double h);

  /// The pose of body `index` in the world frame.
  Pose pose(int index) const;

  /// Moves body `index` to `pose` (world frame), keeping its velocities; used for slips.
  void SetPose(int index, const Pose& pose);

  /// Re-centres body `index`'s local frame on the body (see the precision note).
  void Rebase(int index);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace roverloop::world
