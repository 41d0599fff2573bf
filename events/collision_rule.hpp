// Walton's collision rule for hard frictional disks (O. R. Walton, in "Particulate Two-Phase Flow",
// 1993; also Luding et al., PRE 58, 3416, 1998): an instantaneous impulse that sets the normal
// contact velocity to -e times its value and the tangential one to -beta times its value, with
// beta capped so that the tangential impulse never exceeds the Coulomb limit mu |J_n|.
//
// Conventions (derived here, checked by tests/events/test_collision_rule.cpp):
//   n  unit normal from body 2 towards body 1 (for a wall: from the wall into the disk);
//   t  = perp(n) = (-n_y, n_x) = z x n, the tangent;
//   the contact point is at r1 - R1 n = r2 + R2 n.
// Contact-point velocities (omega z x r for a rotation, and z x n = t):
//   body 1: v1 + omega1 z x (-R1 n) = v1 - R1 omega1 t
//   body 2: v2 + omega2 z x (+R2 n) = v2 + R2 omega2 t
//   relative g = v1 - v2 - (R1 omega1 + R2 omega2) t,   g_n = g.n,   g_t = g.t.
// An impulse J = J_n n + J_t t on body 1 at the contact point (and -J on body 2):
//   torque on 1: (-R1 n) x J = -R1 J_t  ->  omega1 += -R1 J_t inv_I1
//   torque on 2: (+R2 n) x (-J) = -R2 J_t  ->  omega2 += -R2 J_t inv_I2        (n x t = 1)
//   so  dg = J (inv_m1 + inv_m2) - (R1 domega1 + R2 domega2) t
//          = J_n / mu_m n + J_t (1/mu_m + R1^2 inv_I1 + R2^2 inv_I2) t
//          = (J_n n + k J_t t) / mu_m,
//   mu_m = 1 / (inv_m1 + inv_m2),   k = 1 + mu_m (R1^2 inv_I1 + R2^2 inv_I2)
//   (k = 3 for two equal uniform disks and for a uniform disk on a wall, k = 1 without rotation).
// Targets g_n' = -e g_n and g_t' = -beta g_t give
//   J_n = -mu_m (1 + e) g_n   (> 0 for an approaching pair, g_n < 0: body 1 is pushed along n)
//   J_t = -mu_m (1 + beta) g_t / k.
// Coulomb |J_t| <= mu J_n  <=>  1 + beta <= mu (1 + e) k |g_n| / |g_t|, hence
//   beta = min(beta0, -1 + mu (1 + e) k |g_n| / |g_t|).
// Sticking: beta = beta0 (beta0 = -1 smooth, 0 stops the contact point, 1 reverses it). Sliding:
// the cap is active and J_t = -mu J_n sign(g_t) exactly.
// Energy: with the mobility above, dE = (mu_m/2) [(e^2 - 1) g_n^2 + (beta^2 - 1) g_t^2 / k], and
// beta is in [-1, beta0], so no collision with e <= 1 and -1 <= beta0 <= 1 ever gains energy.
// The design notes clogsim started from (DESIGN.md, kept outside this repository) give the same
// signs; they are derived above, not copied.
#pragma once

#include "geometry/vec.hpp"

namespace clogsim {

/// The contact law of one collision.
struct CollisionRule {
  double restitution;             ///< normal restitution e, in [0, 1]
  double friction;                ///< Coulomb coefficient mu, >= 0
  double tangential_restitution;  ///< Walton's beta0, in [-1, 1]
};

/// What the rule needs of a colliding body. A wall or a corner: inv_mass = 0, inv_inertia = 0,
/// radius = 0, velocity 0, omega 0.
struct Body {
  Vec2 velocity;       ///< [m/s]
  double omega;        ///< angular velocity [rad/s], counter-clockwise positive
  double inv_mass;     ///< 1/m [1/kg]; 0 for a wall
  double inv_inertia;  ///< 1/I about the centre [1/(kg m^2)]; 0 for a wall or a non-rotating body
  double radius;       ///< distance from the centre to the contact point [m]; 0 for a wall
};

struct CollisionResult {
  Vec2 impulse;  ///< impulse applied to body 1 [N s] (body 2 received -impulse)
  bool sliding;  ///< true if the Coulomb limit capped the tangential impulse
  double
      normal_speed;  ///< approach speed -g_n >= 0 before the collision [m/s]; 0 if not approaching
};

/// Throws std::invalid_argument, with a sentence naming the field, if e is not in [0, 1], mu is
/// negative or not finite, or beta0 is not in [-1, 1].
void validate(const CollisionRule& rule);

/// Applies Walton's rule to bodies 1 and 2 in contact with unit normal n (from body 2 towards
/// body 1): v1 += J inv_m1, v2 -= J inv_m2, omega_i -= R_i (J.t) inv_I_i. If the pair is not
/// approaching (g_n >= 0) nothing is applied and the result has impulse 0, normal_speed 0: the
/// rule never pulls bodies together. Throws std::invalid_argument if both bodies have infinite
/// mass or n is not a unit vector (|n|^2 off by more than 1e-9). The rule itself is not validated
/// here (see validate()).
CollisionResult collide(const CollisionRule& rule, const Vec2& n, Body& b1, Body& b2);

/// Kinetic energy, translational plus rotational, of a body of finite mass [J]; 0 for a wall
/// (inv_mass = 0) and no rotational part without inertia (inv_inertia = 0).
double kinetic_energy(const Body& b);

/// The energy that a collision added beyond what its restitution e allows [J], from the kinetic
/// energies of the two bodies before and after it, the normal approach speed and
/// inv_mass = 1/m1 + 1/m2. By the energy balance above, Walton's rule with e <= 1 adds nothing, so
/// the result is after - before; with e > 1 (the event-driven engine's lift) the normal mode gains
/// (mu_m / 2)(e^2 - 1) approach^2 and the tangential mode still only loses, so that much is
/// subtracted. Up to round-off, a correct rule gives a result <= 0.
double energy_gain_beyond_restitution(double restitution, double approach, double inv_mass,
                                      double before, double after);

}  // namespace clogsim
