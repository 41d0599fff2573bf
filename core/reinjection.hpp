// Where a disk that left (or a disk of a removed arch) goes back in.
//
// The rule: draw an abscissa x uniformly in the silo's width (keeping the disk clear of the side
// walls), drop the disk along the vertical line x onto whatever is below it (other disks, the
// hopper walls), and place it at rest at the landing height plus a small clearance. This puts it
// on top of the column where it lands, overlapping nothing, without moving any other disk. (The
// walls are the geometric ones: on Box2D a disk drawn within its edge skin, box2d.edge_radius, of
// a side wall starts inside the skin, and Box2D pushes it out.) Stacking
// above the highest disk instead would overflow the silo after an arch removal (tens of disks
// re-enter within a second), so if the landing point is too high (the disk would stick out of the
// silo) another x is drawn; the first x whose landing fits is used. If none of `tries` draws
// fits below the top of the silo, the silo is full and the run stops with an error. A
// line with nothing below it (it passes through an open aperture) places the disk at the top of
// the silo, from where it falls.
//
// The other reading (experiment.reinjection = top): the disk starts at rest at the top of the
// silo, at the first of `tries` random abscissae where it overlaps no disk, and falls onto the
// column. After an arch removal more disks re-enter than there is room for at the top; those wait
// in a queue, outside the container, until a place at the top is free (core/experiment.cpp).
#pragma once

#include <optional>
#include <vector>

#include "core/random.hpp"
#include "geometry/silo.hpp"

namespace clogsim {

struct PlacementWorld {
  const SiloShape* silo;
  const std::vector<Vec2>* positions;  ///< current centres of all disks
  const std::vector<double>* radii;
  bool lid_closed = false;
};

/// Position for disk `id` (whose own current position is ignored). Throws std::runtime_error if
/// the silo is full.
Vec2 reinjection_position(const PlacementWorld& world, int id, double gap, int tries,
                          RandomStream& rng);

/// Position at the top of the silo (centre at total_height - radius - gap) for disk `id`, at the
/// first of `tries` random abscissae where it is at least `gap` clear of every other disk above
/// the exit line (disks below it have left or are waiting); nullopt if none of them is free.
std::optional<Vec2> top_position(const PlacementWorld& world, int id, double gap, int tries,
                                 RandomStream& rng);

}  // namespace clogsim
