// Joint static equilibrium of a group of rigid disks resting on immovable bodies and on each
// other: can contact forces inside the Coulomb cones hold every disk of the group at rest at once?
// The sleeping code asks it of a sleep group (edmd.group_balance, edmd_sleep.cpp), and of the whole
// sleeping pile with residual forces (edmd.pile_check, edmd_pile_check.cpp); linear problems,
// solved with GLPK's simplex.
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
/// over its contacts, whatever its radius. It is relaxed to |sum T| <= tilt sum N over the
/// disk's contacts, and the Coulomb cones to |T| <= max(mu, tilt) N: one contact tilted by
/// theta from `up` holds its disk, and whatever rests on it, exactly when tan(theta) <= tilt
/// (pass tan(edmd.support_angle): the tolerance of the single-contact test, at any mu).
/// Weights in any one unit (masses). A failure of the simplex itself (never seen) answers false.
/// Throws std::invalid_argument for a contact naming a disk outside the group, a negative or
/// non-finite input.
bool group_in_balance(const std::vector<StaticContact>& contacts, const std::vector<double>& weight,
                      const Vec2& up, double mu, double tilt);

/// The same problem for a whole sleeping pile, with a residual force (x, y) and torque excess
/// allowed on every disk, the total of their magnitudes (L1) as small as it can be: per disk the
/// residual it needs, |r_x| + |r_y| + the torque excess beyond tilt sum N, in the weights' unit.
/// All zero (up to the simplex's tolerance, 1e-7 of the largest weight) where the pile stands;
/// elsewhere the residual sits where the least of it does (the L1 optimum is sparse, and among
/// disks that could share it, which one carries it is the simplex's choice, deterministic for the
/// same input). A failure of the simplex itself (never seen) answers every disk's whole weight.
/// Same arguments and refusals as group_in_balance.
std::vector<double> pile_imbalance(const std::vector<StaticContact>& contacts,
                                   const std::vector<double>& weight, const Vec2& up, double mu,
                                   double tilt);

}  // namespace clogsim
