// The world's terrain lookup (world/terrain_map.h): zones from the scenario in file
// order, a rectangle as its four corners counter-clockwise, and the slowest zone
// governing where zones overlap (the first in file order on a tie).

#include "world/terrain_map.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "proto/scenario.pb.h"

namespace roverloop::world {
namespace {

proto::TerrainZone* AddRectangle(proto::Scenario& s, const std::string& name, double min_x, double min_y,
                                 double max_x, double max_y, double speed_factor) {
  proto::TerrainZone* zone = s.add_terrain();
  zone->set_name(name);
  proto::Rectangle* r = zone->mutable_rectangle();
  r->set_x_min(min_x);
  r->set_y_min(min_y);
  r->set_x_max(max_x);
  r->set_y_max(max_y);
  zone->set_speed_factor(speed_factor);
  return zone;
}

TEST(TerrainMapTest, NoZonesIsOpenGroundEverywhere) {
  const TerrainMap map{proto::Scenario()};
  EXPECT_TRUE(map.zones().empty());
  EXPECT_EQ(map.ZoneAt(0, 0), nullptr);
  EXPECT_EQ(map.CalcSpeedFactor(1e6, -1e6), 1.0);
}

TEST(TerrainMapTest, ARectangleBecomesItsCornersCounterClockwise) {
  proto::Scenario s;
  proto::TerrainZone* zone = AddRectangle(s, "dunes", 0, 0, 10, 4, 0.5);
  zone->set_slip_probability(0.25);
  zone->set_slip_size_m(0.1);
  const TerrainMap map(s);
  ASSERT_EQ(map.zones().size(), 1u);
  const TerrainZone& z = map.zones()[0];
  EXPECT_EQ(z.name, "dunes");
  ASSERT_EQ(z.vertices.size(), 4u);
  double twice_area = 0.0;  // the shoelace sum: positive for counter-clockwise
  for (size_t i = 0; i < 4; ++i) {
    const Point2& p = z.vertices[i];
    const Point2& q = z.vertices[(i + 1) % 4];
    twice_area += p.x * q.y - q.x * p.y;
    EXPECT_TRUE((p.x == 0 || p.x == 10) && (p.y == 0 || p.y == 4)) << p.x << ", " << p.y;
  }
  EXPECT_DOUBLE_EQ(twice_area, 80.0);
  EXPECT_EQ(z.speed_factor, 0.5);
  EXPECT_EQ(z.slip_probability, 0.25);
  EXPECT_EQ(z.slip_size_m, 0.1);
  EXPECT_EQ(map.ground().zones().size(), 1u);
}

TEST(TerrainMapTest, APointInsideAPolygonGetsItsZone) {
  proto::Scenario s;
  proto::TerrainZone* zone = s.add_terrain();
  zone->set_name("scree");
  zone->set_speed_factor(0.7);
  // A triangle with its right angle at the origin.
  for (auto [x, y] : {std::pair{0.0, 0.0}, {8.0, 0.0}, {0.0, 8.0}}) {
    proto::Point* p = zone->mutable_polygon()->add_vertices();
    p->set_x(x);
    p->set_y(y);
  }
  const TerrainMap map(s);
  ASSERT_NE(map.ZoneAt(1, 1), nullptr);
  EXPECT_EQ(map.ZoneAt(1, 1)->name, "scree");
  EXPECT_EQ(map.CalcSpeedFactor(1, 1), 0.7);
  EXPECT_EQ(map.ZoneAt(5, 5), nullptr) << "beyond the hypotenuse";
  EXPECT_EQ(map.CalcSpeedFactor(5, 5), 1.0);
  EXPECT_EQ(map.ZoneAt(-1, 1), nullptr);
}

TEST(TerrainMapTest, WhereZonesOverlapTheSlowestGoverns) {
  proto::Scenario s;
  AddRectangle(s, "gravel", 0, 0, 10, 10, 0.8);
  AddRectangle(s, "boulders", 5, 5, 15, 15, 0.3);
  AddRectangle(s, "sand", 5, 5, 15, 15, 0.3);  // as slow as boulders, later in the file
  const TerrainMap map(s);
  EXPECT_EQ(map.ZoneAt(2, 2)->name, "gravel");
  EXPECT_EQ(map.ZoneAt(7, 7)->name, "boulders") << "slowest, first in file order on a tie";
  EXPECT_EQ(map.ZoneAt(12, 12)->name, "boulders");
  EXPECT_EQ(map.CalcSpeedFactor(7, 7), 0.3);
  EXPECT_EQ(map.CalcSpeedFactor(2, 2), 0.8);
}

}  // namespace
}  // namespace roverloop::world
