// Small vectors for clogsim: Eigen's fixed-size 2-vector, and the few helpers the physics uses
// everywhere (the 2D cross product and the left-hand perpendicular).
#pragma once

#include <Eigen/Core>

namespace clogsim {

using Vec2 = Eigen::Vector2d;

/// z-component of the 3D cross product of (a, 0) and (b, 0).
inline double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// a rotated by +90 degrees: (-a_y, a_x). For a unit normal n this is the tangent t of the
/// collision rule (events/collision_rule.hpp).
inline Vec2 perp(const Vec2& a) {
  return Vec2(-a.y(), a.x());
}

}  // namespace clogsim
