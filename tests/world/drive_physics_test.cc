// The rigid-body drive (world/drive_physics.h): a commanded speed is the speed the body
// really moves at despite the damping, headings wrap into (-pi, pi], (0, 0) stops a
// body dead, and the local frames keep millimetres far from the origin.

#include "world/drive_physics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace roverloop::world {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(CalcWrappedAngleTest, WrapsIntoMinusPiExclusiveToPiInclusive) {
  EXPECT_DOUBLE_EQ(CalcWrappedAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(CalcWrappedAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(CalcWrappedAngle(-kPi), kPi) << "-pi is the same heading as pi";
  EXPECT_NEAR(CalcWrappedAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(CalcWrappedAngle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(CalcWrappedAngle(10 * kPi + 0.25), 0.25, 1e-9);
}

// `steps` substeps of `h` time units each.
void StepFor(DrivePhysics& physics, int steps, double h) {
  for (int i = 0; i < steps; ++i) physics.Step(h);
}

TEST(DrivePhysicsTest, BodiesAreNumberedAndStartAtTheirPose) {
  DrivePhysics physics({});
  EXPECT_EQ(physics.AddBody({1.0, 2.0, 0.5}), 0);
  EXPECT_EQ(physics.AddBody({-3.0, 4.0, 3 * kPi}), 1);
  EXPECT_DOUBLE_EQ(physics.pose(0).x, 1.0);
  EXPECT_DOUBLE_EQ(physics.pose(0).y, 2.0);
  EXPECT_NEAR(physics.pose(0).heading, 0.5, 1e-7);
  EXPECT_NEAR(physics.pose(1).heading, kPi, 1e-7) << "3 pi wraps to pi";
  StepFor(physics, 10, 0.1);
  EXPECT_DOUBLE_EQ(physics.pose(0).x, 1.0) << "an undriven body stays at rest";
}

// The velocities are pre-compensated for the damping: 2 m per time unit for 5 units
// moves the body 10 m along its heading, whatever the damping.
TEST(DrivePhysicsTest, ADrivenBodyMovesAtItsCommandedSpeedDespiteDamping) {
  for (double damping : {0.0, 2.0, 8.0}) {
    DrivePhysics physics({1.5, 1.0, damping, damping});
    const int body = physics.AddBody({0.0, 0.0, kPi / 2});  // heading north
    physics.SetDrive(body, 2.0, 0.0);
    for (int unit = 0; unit < 5; ++unit) {
      StepFor(physics, 10, 0.1);
      physics.Rebase(body);
    }
    const Pose p = physics.pose(body);
    EXPECT_NEAR(p.x, 0.0, 1e-3) << "damping " << damping;
    EXPECT_NEAR(p.y, 10.0, 1e-3) << "damping " << damping;
    EXPECT_NEAR(p.heading, kPi / 2, 1e-5);
  }
}

TEST(DrivePhysicsTest, TurnsInPlaceAtItsTurnRate) {
  DrivePhysics physics({});
  const int body = physics.AddBody({5.0, 5.0, 0.0});
  physics.SetDrive(body, 0.0, 0.5);  // a quarter turn takes pi time units
  StepFor(physics, 100, kPi / 100);
  const Pose p = physics.pose(body);
  EXPECT_NEAR(p.heading, kPi / 2, 1e-4);
  EXPECT_NEAR(p.x, 5.0, 1e-6);
  EXPECT_NEAR(p.y, 5.0, 1e-6);
}

TEST(DrivePhysicsTest, ZeroDriveStopsDeadWithoutCoasting) {
  DrivePhysics physics({});
  const int body = physics.AddBody({0.0, 0.0, 0.0});
  physics.SetDrive(body, 1.0, 0.0);
  StepFor(physics, 10, 0.1);
  physics.SetDrive(body, 0.0, 0.0);
  const double stopped_at = physics.pose(body).x;
  EXPECT_NEAR(stopped_at, 1.0, 1e-4);
  StepFor(physics, 50, 0.1);
  EXPECT_DOUBLE_EQ(physics.pose(body).x, stopped_at);
}

TEST(DrivePhysicsTest, BodiesDoNotCollide) {
  DrivePhysics physics({});
  const int east = physics.AddBody({0.0, 0.0, 0.0});
  const int west = physics.AddBody({4.0, 0.0, kPi});
  physics.SetDrive(east, 1.0, 0.0);
  physics.SetDrive(west, 1.0, 0.0);
  StepFor(physics, 40, 0.1);  // they pass through each other
  EXPECT_NEAR(physics.pose(east).x, 4.0, 1e-3);
  EXPECT_NEAR(physics.pose(west).x, 0.0, 1e-3);
  EXPECT_NEAR(physics.pose(east).y, 0.0, 1e-6);
}

// Far from the origin single precision alone would keep only centimetres; the local
// frame keeps a 1 mm step exact.
TEST(DrivePhysicsTest, SetPoseAndRebaseKeepMillimetresFarFromTheOrigin) {
  DrivePhysics physics({});
  const int body = physics.AddBody({0.0, 0.0, 0.0});
  physics.SetPose(body, {1e6, -2e6, 0.0});
  EXPECT_DOUBLE_EQ(physics.pose(body).x, 1e6);
  EXPECT_DOUBLE_EQ(physics.pose(body).y, -2e6);
  physics.SetDrive(body, 0.001, 0.0);
  StepFor(physics, 10, 0.1);
  physics.Rebase(body);
  EXPECT_NEAR(physics.pose(body).x - 1e6, 0.001, 1e-6);
  EXPECT_NEAR(physics.pose(body).y, -2e6, 1e-6);
}

TEST(DrivePhysicsTest, TheSameCallsGiveTheSamePoses) {
  auto drive = [] {
    DrivePhysics physics({});
    const int body = physics.AddBody({1.0, 1.0, 0.3});
    physics.SetDrive(body, 1.3, 0.2);
    StepFor(physics, 200, 0.05);
    return physics.pose(body);
  };
  const Pose a = drive();
  const Pose b = drive();
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.heading, b.heading);
}

}  // namespace
}  // namespace roverloop::world
