#include "world/drive_physics.h"

#include <box2d/box2d.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/check.h"

namespace roverloop::world {

double CalcWrappedAngle(double radians) {
  const double a = std::remainder(radians, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

struct DrivePhysics::Impl {
  struct Body {
    b2Body* body = nullptr;
    double origin_x = 0.0;  // world frame position of the local origin, metres
    double origin_y = 0.0;
    double heading_base = 0.0;  // world heading = heading_base + body angle
    double forward_speed = 0.0;
    double turn_rate = 0.0;
  };

  explicit Impl(BodyOptions o) : options(o), world(b2Vec2(0.0f, 0.0f)) {
    // Bodies are driven by velocity every step; sleeping would only add state.
    world.SetAllowSleeping(false);
  }

  BodyOptions options;
  b2World world;
  std::vector<Body> bodies;
};

DrivePhysics::DrivePhysics(BodyOptions options) : impl_(std::make_unique<Impl>(options)) {}
DrivePhysics::~DrivePhysics() = default;
DrivePhysics::DrivePhysics(DrivePhysics&&) noexcept = default;
DrivePhysics& DrivePhysics::operator=(DrivePhysics&&) noexcept = default;

int DrivePhysics::AddBody(const Pose& pose) {
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position.Set(0.0f, 0.0f);
  def.angle = 0.0f;
  def.linearDamping = static_cast<float>(impl_->options.linear_damping);
  def.angularDamping = static_cast<float>(impl_->options.angular_damping);
  b2Body* body = impl_->world.CreateBody(&def);

  b2PolygonShape box;
  box.SetAsBox(static_cast<float>(impl_->options.length_m / 2),
               static_cast<float>(impl_->options.width_m / 2));
  b2FixtureDef fixture;
  fixture.shape = &box;
  fixture.density = 1.0f;
  fixture.friction = 0.0f;
  // A shared negative group: rover bodies never collide with each other.
  fixture.filter.groupIndex = -1;
  body->CreateFixture(&fixture);

  impl_->bodies.push_back({body, pose.x, pose.y, CalcWrappedAngle(pose.heading), 0.0, 0.0});
  return static_cast<int>(impl_->bodies.size()) - 1;
}

void DrivePhysics::SetDrive(int index, double forward_speed, double turn_rate) {
  ROVERLOOP_CHECK(index >= 0 && index < static_cast<int>(impl_->bodies.size()));
  Impl::Body& b = impl_->bodies[static_cast<size_t>(index)];
  b.forward_speed = forward_speed;
  b.turn_rate = turn_rate;
  if (forward_speed == 0.0 && turn_rate == 0.0) {
    b.body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    b.body->SetAngularVelocity(0.0f);
  }
}

void DrivePhysics::Step(double h) {
  const double lin = 1.0 + h * impl_->options.linear_damping;
  const double ang = 1.0 + h * impl_->options.angular_damping;
  for (Impl::Body& b : impl_->bodies) {
    if (b.forward_speed == 0.0 && b.turn_rate == 0.0) continue;
    // Box2D divides velocities by (1 + h * damping) before moving the body: command
    // the wheel speeds that leave exactly the wanted velocity after the ground's drag.
    const double angle = b.heading_base + static_cast<double>(b.body->GetAngle());
    const double v = b.forward_speed * lin;
    b.body->SetLinearVelocity(b2Vec2(static_cast<float>(v * std::cos(angle)),
                                     static_cast<float>(v * std::sin(angle))));
    b.body->SetAngularVelocity(static_cast<float>(b.turn_rate * ang));
  }
  impl_->world.Step(static_cast<float>(h), 8, 3);
}

Pose DrivePhysics::pose(int index) const {
  ROVERLOOP_CHECK(index >= 0 && index < static_cast<int>(impl_->bodies.size()));
  const Impl::Body& b = impl_->bodies[static_cast<size_t>(index)];
  const b2Vec2 p = b.body->GetPosition();
  return {b.origin_x + static_cast<double>(p.x), b.origin_y + static_cast<double>(p.y),
          CalcWrappedAngle(b.heading_base + static_cast<double>(b.body->GetAngle()))};
}

void DrivePhysics::SetPose(int index, const Pose& pose) {
  ROVERLOOP_CHECK(index >= 0 && index < static_cast<int>(impl_->bodies.size()));
  Impl::Body& b = impl_->bodies[static_cast<size_t>(index)];
  b.origin_x = pose.x;
  b.origin_y = pose.y;
  b.heading_base = CalcWrappedAngle(pose.heading);
  b.body->SetTransform(b2Vec2(0.0f, 0.0f), 0.0f);
}

void DrivePhysics::Rebase(int index) { SetPose(index, pose(index)); }

}  // namespace roverloop::world
