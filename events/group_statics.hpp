// Joint static equilibrium of a group of rigid disks resting on immovable bodies and on each
// other: can contact forces inside the Coulomb cones hold every disk of the group at rest at once?
// The sleeping code asks it of a sleep group (edmd.group_balance, edmd_sleep.cpp); it is a linear
// feasibility problem, solved with GLPK's simplex.
#pragma once

#include <vector>

#include "geometry/vec.hpp"

namespace clogsim {

/// A contact of group disk `a` with group disk `b`, or with an immovable body (b = -1: a wall, a
/// corner, a sleeper). `normal` is the unit vector from the contact point to a's centre. The force
/// on a is N normal + T perp(normal) with N >= 0 and |T| <= mu N; b feels the opposite.
struct StaticContact {
  int a = 0;
  int b = -1;
  Vec2 normal = Vec2::Zero();
};

/// True if forces at `contacts` balance the weights: for every disk k, the contact forces sum to
/// weight[k] * up and their torques to zero. A tangential force T at a contact turns both disks
/// it touches the same way (torque -R T on each), so the torque balance of disk k is sum T = 0
/// over its contacts, whatever its radius; it is relaxed to |sum T| <= torque_slack weight[k],
/// the tangential force that one contact tilted by asin(torque_slack) from the vertical needs
/// (pass sin(edmd.support_angle): the tolerance of the single-contact test). Weights in any one
/// unit (masses). Throws std::invalid_argument for a contact naming a disk outside the group, a
/// negative or non-finite input.
bool group_in_balance(const std::vector<StaticContact>& contacts, const std::vector<double>& weight,
                      const Vec2& up, double mu, double torque_slack);

}  // namespace clogsim
