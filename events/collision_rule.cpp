// Walton's collision rule; the derivation of every sign is at the top of collision_rule.hpp.
#include "events/collision_rule.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace clogsim {

void validate(const CollisionRule& rule) {
  if (!(rule.restitution >= 0.0 && rule.restitution <= 1.0)) {
    throw std::invalid_argument("restitution must be between 0 and 1, got " +
                                std::to_string(rule.restitution));
  }
  if (!(rule.friction >= 0.0) || !std::isfinite(rule.friction)) {
    throw std::invalid_argument("friction coefficient must be a finite number >= 0, got " +
                                std::to_string(rule.friction));
  }
  if (!(rule.tangential_restitution >= -1.0 && rule.tangential_restitution <= 1.0)) {
    throw std::invalid_argument("tangential restitution (beta0) must be between -1 and 1, got " +
                                std::to_string(rule.tangential_restitution));
  }
}

CollisionResult collide(const CollisionRule& rule, const Vec2& n, Body& b1, Body& b2) {
  const double inv_m = b1.inv_mass + b2.inv_mass;
  if (!(inv_m > 0.0)) {
    throw std::invalid_argument("collide: both bodies have infinite mass");
  }
  if (!(std::abs(n.squaredNorm() - 1.0) <= 1e-9)) {
    throw std::invalid_argument("collide: the contact normal is not a unit vector");
  }
  const Vec2 t = perp(n);

  // Relative velocity of the contact points: g = v1 - v2 - (R1 omega1 + R2 omega2) t.
  const Vec2 dv = b1.velocity - b2.velocity;
  const Vec2 g = dv - (b1.radius * b1.omega + b2.radius * b2.omega) * t;
  // The spin term is along t, so g.n is dv.n exactly; taken from g, it would carry the
  // rounding of the spin speed (~1e-17 of R omega), which the lift's restitution (up to ~1e19
  // for a disk at rest on a sleeper, see lifted_restitution) turned into launches of 100 m/s.
  const double gn = dv.dot(n);
  const double gt = g.dot(t);

  CollisionResult result{Vec2::Zero(), false, 0.0};
  if (!(gn < 0.0)) return result;  // separating or sliding past: no impulse
  result.normal_speed = -gn;

  const double mu_m = 1.0 / inv_m;
  const double k = 1.0 + mu_m * (b1.radius * b1.radius * b1.inv_inertia +
                                 b2.radius * b2.radius * b2.inv_inertia);
  const double e = rule.restitution;

  // Normal: g_n' = -e g_n.
  const double jn = -mu_m * (1.0 + e) * gn;  // > 0

  // Tangential: g_t' = -beta g_t with beta = min(beta0, Coulomb cap).
  double jt = 0.0;
  if (gt != 0.0) {
    const double beta_cap = -1.0 + rule.friction * (1.0 + e) * k * (-gn) / std::abs(gt);
    if (beta_cap < rule.tangential_restitution) {
      result.sliding = true;
      jt = -std::copysign(rule.friction * jn, gt);  // |J_t| = mu J_n, opposing g_t
    } else {
      jt = -mu_m * (1.0 + rule.tangential_restitution) * gt / k;
    }
  }

  const Vec2 J = jn * n + jt * t;
  b1.velocity += b1.inv_mass * J;
  b2.velocity -= b2.inv_mass * J;
  // Torques (-R1 n) x J = -R1 J_t on body 1 and (R2 n) x (-J) = -R2 J_t on body 2.
  b1.omega -= b1.radius * jt * b1.inv_inertia;
  b2.omega -= b2.radius * jt * b2.inv_inertia;
  result.impulse = J;
  return result;
}

double kinetic_energy(const Body& b) {
  if (!(b.inv_mass > 0.0)) return 0.0;
  const double rotational = b.inv_inertia > 0.0 ? 0.5 * b.omega * b.omega / b.inv_inertia : 0.0;
  return 0.5 * b.velocity.squaredNorm() / b.inv_mass + rotational;
}

double energy_gain_beyond_restitution(double restitution, double approach, double inv_mass,
                                      double before, double after) {
  const double lifted = restitution * approach;  // e approach: finite where e^2 may not be
  const double allowance =
      restitution > 1.0 ? 0.5 / inv_mass * (lifted * lifted - approach * approach) : 0.0;
  return after - before - allowance;
}

}  // namespace clogsim
