#include "core/reinjection.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "geometry/drop.hpp"

namespace clogsim {

Vec2 reinjection_position(const PlacementWorld& world, int id, double gap, int tries,
                          RandomStream& rng) {
  const SiloShape& silo = *world.silo;
  const auto& pos = *world.positions;
  const auto& rad = *world.radii;
  const double r = rad[id];
  const auto walls = silo.walls();
  const double half = 0.5 * silo.width - r - gap;
  const double top = silo.total_height - r;  // highest centre inside the silo
  Vec2 best(0.0, geometry::kNoLanding);
  double best_y = std::numeric_limits<double>::infinity();
  for (int k = 0; k < tries; ++k) {
    const double x = rng.uniform(-half, half);
    double land = geometry::kNoLanding;
    for (int w = SiloShape::kLeftHopper; w <= SiloShape::kRightHopper; ++w)
      land = std::max(land, geometry::landing_on_segment(x, r, walls[w]));
    if (world.lid_closed)
      land = std::max(land, geometry::landing_on_segment(x, r, walls[SiloShape::kLid]));
    for (std::size_t j = 0; j < pos.size(); ++j)
      if (static_cast<int>(j) != id)
        land = std::max(land, geometry::landing_on_disk(x, r, pos[j], rad[j]));
    const double y = land == geometry::kNoLanding ? top - gap : land + gap;
    if (y <= top) return Vec2(x, y);
    if (y < best_y) best_y = y, best = Vec2(x, y);
  }
  std::ostringstream os;
  os << "the silo is full: no place for disk " << id << " of radius " << r
     << " m below the top of the silo after " << tries << " tries (lowest landing at y = " << best_y
     << " m, top " << silo.total_height << " m)";
  throw std::runtime_error(os.str());
}

std::optional<Vec2> top_position(const PlacementWorld& world, int id, double gap, int tries,
                                 RandomStream& rng) {
  const SiloShape& silo = *world.silo;
  const auto& pos = *world.positions;
  const auto& rad = *world.radii;
  const double r = rad[id];
  const double half = 0.5 * silo.width - r - gap;
  const double y = silo.total_height - r - gap;
  for (int k = 0; k < tries; ++k) {
    const Vec2 p(rng.uniform(-half, half), y);
    bool free = true;
    for (std::size_t j = 0; j < pos.size() && free; ++j)
      if (static_cast<int>(j) != id && pos[j].y() > 0.0)
        free = (pos[j] - p).norm() >= r + rad[j] + gap;
    if (free) return p;
  }
  return std::nullopt;
}

}  // namespace clogsim
