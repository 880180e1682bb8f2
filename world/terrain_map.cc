#include "world/terrain_map.h"

#include <algorithm>

namespace roverloop::world {

TerrainMap::TerrainMap(const proto::Scenario& scenario) {
  for (const proto::TerrainZone& in : scenario.terrain()) {
    TerrainZone zone;
    zone.name = in.name();
    if (in.has_rectangle()) {
      const proto::Rectangle& r = in.rectangle();
      zone.vertices = {{r.x_min(), r.y_min()},
                       {r.x_max(), r.y_min()},
                       {r.x_max(), r.y_max()},
                       {r.x_min(), r.y_max()}};
    } else {
      for (const proto::Point& p : in.polygon().vertices()) zone.vertices.push_back({p.x(), p.y()});
    }
    zone.speed_factor = in.speed_factor();
    zone.slip_probability = in.slip_probability();
    zone.slip_size_m = in.slip_size_m();

    Bounds b{zone.vertices.empty() ? 0.0 : zone.vertices[0].x,
             zone.vertices.empty() ? 0.0 : zone.vertices[0].y,
             zone.vertices.empty() ? 0.0 : zone.vertices[0].x,
             zone.vertices.empty() ? 0.0 : zone.vertices[0].y};
    for (const Point2& p : zone.vertices) {
      b.x_min = std::min(b.x_min, p.x);
      b.y_min = std::min(b.y_min, p.y);
      b.x_max = std::max(b.x_max, p.x);
      b.y_max = std::max(b.y_max, p.y);
    }
    zones_.push_back(std::move(zone));
    bounds_.push_back(b);
  }
}

const TerrainZone* TerrainMap::ZoneAt(double x, double y) const {
  const TerrainZone* best = nullptr;
  for (size_t i = 0; i < zones_.size(); ++i) {
    const Bounds& b = bounds_[i];
    if (x < b.x_min || x > b.x_max || y < b.y_min || y > b.y_max) continue;
    if (best != nullptr && zones_[i].speed_factor >= best->speed_factor) continue;
    if (CalcInsidePolygon(zones_[i].vertices, x, y)) best = &zones_[i];
  }
  return best;
}

double TerrainMap::CalcSpeedFactor(double x, double y) const {
  const TerrainZone* zone = ZoneAt(x, y);
  return zone == nullptr ? 1.0 : zone->speed_factor;
}

bool CalcInsidePolygon(const std::vector<Point2>& vertices, double x, double y) {
  // Ray casting towards +x: count the edges crossed.
  bool inside = false;
  const size_t n = vertices.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2& a = vertices[i];
    const Point2& b = vertices[j];
    if ((a.y > y) != (b.y > y)) {
      const double cross_x = a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (x < cross_x) inside = !inside;
    }
  }
  return inside;
}

}  // namespace roverloop::world
