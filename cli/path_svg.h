#pragma once
/// The rovers' paths drawn over the map: terrain zones shaded by how much they slow a
/// rover, sites with their names, each rover's driven path.

#include <string>

#include "world/world.h"

namespace roverloop::cli {

/// An SVG of `world`'s map (sites, terrain zones) and every rover's path so far.
std::string MakePathSvg(const world::World& world, const std::string& title);

}  // namespace roverloop::cli
