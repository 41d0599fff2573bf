// Tests of Walton's collision rule: conservation laws, the restitution targets, the sticking and
// sliding regimes, energy, and walls. The signs derived in collision_rule.hpp are checked here by
// physics (momentum, angular momentum, a spinning disk landing on a floor), not by re-deriving
// them.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "events/collision_rule.hpp"

namespace clogsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A uniform disk of radius r and areal density 1 (the paper's disks).
Body uniform_disk(double r, const Vec2& v, double omega) {
  const double m = kPi * r * r;
  const double inertia = 0.5 * m * r * r;
  return Body{v, omega, 1.0 / m, 1.0 / inertia, r};
}

Body wall() {
  return Body{Vec2::Zero(), 0.0, 0.0, 0.0, 0.0};
}

double mass(const Body& b) {
  return b.inv_mass > 0.0 ? 1.0 / b.inv_mass : 0.0;
}
double inertia(const Body& b) {
  return b.inv_inertia > 0.0 ? 1.0 / b.inv_inertia : 0.0;
}

double energy(const Body& b) {
  return 0.5 * mass(b) * b.velocity.squaredNorm() + 0.5 * inertia(b) * b.omega * b.omega;
}

/// Angular momentum about point c of a body whose centre is at r.
double angular_momentum(const Body& b, const Vec2& r, const Vec2& c) {
  return inertia(b) * b.omega + mass(b) * cross(r - c, b.velocity);
}

/// Contact-point relative velocity g = v1 - v2 - (R1 omega1 + R2 omega2) t, computed from the
/// rigid-body kinematics omega z x r directly (not from the formula in the code under test).
Vec2 contact_velocity(const Body& b1, const Body& b2, const Vec2& n) {
  const auto z_cross = [](double w, const Vec2& r) { return Vec2(-w * r.y(), w * r.x()); };
  const Vec2 u1 = b1.velocity + z_cross(b1.omega, -b1.radius * n);
  const Vec2 u2 = b2.velocity + z_cross(b2.omega, b2.radius * n);
  return u1 - u2;
}

struct RandomPair {
  Body b1, b2;
  Vec2 n;
  Vec2 r1, r2;  // centres, at contact: r1 - r2 = (R1 + R2) n
};

/// Random disks of random radii, densities and inertia factors, at contact and approaching.
RandomPair random_pair(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto body = [&]() {
    const double r = 0.01 + 0.1 * u(rng);
    const double m = (0.2 + 2.0 * u(rng)) * kPi * r * r;
    const double inertia = (0.1 + 0.5 * u(rng)) * m * r * r;  // between thin ring and point-like
    const Vec2 v(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0);
    const double omega = 200.0 * (2.0 * u(rng) - 1.0);
    return Body{v, omega, 1.0 / m, 1.0 / inertia, r};
  };
  RandomPair p{body(), body(), Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
  const double a = 2.0 * kPi * u(rng);
  p.n = Vec2(std::cos(a), std::sin(a));
  // Make it approaching: (v1 - v2).n < 0.
  const double gn = (p.b1.velocity - p.b2.velocity).dot(p.n);
  if (gn >= 0.0) p.b1.velocity -= (gn + 0.1) * p.n;
  p.r2 = Vec2(u(rng), u(rng));
  p.r1 = p.r2 + (p.b1.radius + p.b2.radius) * p.n;
  return p;
}

CollisionRule random_rule(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return CollisionRule{u(rng), 2.0 * u(rng), 2.0 * u(rng) - 1.0};
}

TEST(CollisionRule, LinearMomentumConserved) {
  // Random pairs and rules: |dP| <= 1e-12 |P-scale| (relative to the momenta involved).
  std::mt19937_64 rng(1);
  for (int i = 0; i < 1000; ++i) {
    RandomPair p = random_pair(rng);
    const CollisionRule rule = random_rule(rng);
    const Vec2 before = mass(p.b1) * p.b1.velocity + mass(p.b2) * p.b2.velocity;
    const double scale = mass(p.b1) * p.b1.velocity.norm() + mass(p.b2) * p.b2.velocity.norm();
    const CollisionResult res = collide(rule, p.n, p.b1, p.b2);
    const Vec2 after = mass(p.b1) * p.b1.velocity + mass(p.b2) * p.b2.velocity;
    EXPECT_LE((after - before).norm(), 1e-12 * scale) << "case " << i;
    EXPECT_GT(res.impulse.dot(p.n), 0.0) << "the normal impulse pushes body 1 along n";
  }
}

TEST(CollisionRule, AngularMomentumAboutContactPointConservedPerDisk) {
  // The impulse on each disk acts at the contact point c, so each disk's angular momentum about c,
  // I omega + m (r - c) x v, is unchanged (this pins the sign of the torque, -R J_t, for each disk
  // separately). The total about any fixed origin is then conserved too (the two linear impulses
  // are equal and opposite and act at the same point). Tolerance 1e-12 relative to I|omega| +
  // m |r - c| |v| summed over both disks.
  std::mt19937_64 rng(2);
  for (int i = 0; i < 1000; ++i) {
    RandomPair p = random_pair(rng);
    const CollisionRule rule = random_rule(rng);
    const Vec2 c = p.r1 - p.b1.radius * p.n;
    const auto scale = [&](const Body& b, const Vec2& r) {
      return inertia(b) * std::abs(b.omega) + mass(b) * (r - c).norm() * b.velocity.norm();
    };
    const double s = scale(p.b1, p.r1) + scale(p.b2, p.r2);
    const double l1 = angular_momentum(p.b1, p.r1, c);
    const double l2 = angular_momentum(p.b2, p.r2, c);
    const Vec2 origin(-3.0, 7.0);
    const double total =
        angular_momentum(p.b1, p.r1, origin) + angular_momentum(p.b2, p.r2, origin);
    const double total_scale =
        s + (mass(p.b1) * p.b1.velocity.norm() + mass(p.b2) * p.b2.velocity.norm()) *
                (c - origin).norm();
    collide(rule, p.n, p.b1, p.b2);
    EXPECT_NEAR(angular_momentum(p.b1, p.r1, c), l1, 1e-12 * s) << "case " << i;
    EXPECT_NEAR(angular_momentum(p.b2, p.r2, c), l2, 1e-12 * s) << "case " << i;
    const double total_after =
        angular_momentum(p.b1, p.r1, origin) + angular_momentum(p.b2, p.r2, origin);
    EXPECT_NEAR(total_after, total, 1e-12 * total_scale) << "case " << i;
  }
}

TEST(CollisionRule, NormalContactVelocityReversedTimesE) {
  // g_n after = -e g_n before, whatever the friction regime (tolerance 1e-12 |g|).
  std::mt19937_64 rng(3);
  for (int i = 0; i < 1000; ++i) {
    RandomPair p = random_pair(rng);
    const CollisionRule rule = random_rule(rng);
    const Vec2 g0 = contact_velocity(p.b1, p.b2, p.n);
    const CollisionResult res = collide(rule, p.n, p.b1, p.b2);
    const Vec2 g1 = contact_velocity(p.b1, p.b2, p.n);
    EXPECT_NEAR(g1.dot(p.n), -rule.restitution * g0.dot(p.n), 1e-12 * g0.norm()) << "case " << i;
    EXPECT_NEAR(res.normal_speed, -g0.dot(p.n), 1e-12 * g0.norm());
  }
}

TEST(CollisionRule, SmoothHeadOnEnergyRatio) {
  // Centre-of-mass frame, smooth (beta0 = -1): E_after / E_before = e^2, i.e. a loss of 1 - e^2.
  for (const double e : {0.0, 0.1, 0.5, 0.9, 1.0}) {
    Body a = uniform_disk(0.065, Vec2(-1.0, 0.0), 3.0);
    Body b = uniform_disk(0.065, Vec2(1.0, 0.0), -5.0);
    const double rot = 0.5 * inertia(a) * 9.0 + 0.5 * inertia(b) * 25.0;  // untouched when smooth
    const double before = energy(a) + energy(b) - rot;
    collide(CollisionRule{e, 0.5, -1.0}, Vec2(1.0, 0.0), a, b);
    EXPECT_NEAR((energy(a) + energy(b) - rot) / before, e * e, 1e-14) << "e " << e;
    EXPECT_EQ(a.omega, 3.0);
    EXPECT_EQ(b.omega, -5.0);
  }
  // Frictionless (mu = 0) is smooth too, whatever beta0.
  Body a = uniform_disk(0.04, Vec2(-0.3, 0.2), 0.0);
  Body b = uniform_disk(0.04, Vec2(0.3, 0.2), 0.0);
  const double before = energy(a) + energy(b);
  collide(CollisionRule{0.5, 0.0, 0.0}, Vec2(1.0, 0.0), a, b);
  // Normal part: each 0.3 -> 0.15; tangential 0.2 kept.
  const double m = mass(a);
  EXPECT_NEAR(energy(a) + energy(b), before - 2.0 * 0.5 * m * (0.09 - 0.0225), 1e-14);
}

TEST(CollisionRule, StickingBetaZeroStopsTheContactPoint) {
  // Large mu: sticking. beta0 = 0 leaves no tangential contact velocity (tolerance 1e-12 |g|).
  std::mt19937_64 rng(4);
  for (int i = 0; i < 500; ++i) {
    RandomPair p = random_pair(rng);
    const Vec2 g0 = contact_velocity(p.b1, p.b2, p.n);
    const CollisionResult res = collide(CollisionRule{0.3, 1e6, 0.0}, p.n, p.b1, p.b2);
    EXPECT_FALSE(res.sliding);
    EXPECT_NEAR(contact_velocity(p.b1, p.b2, p.n).dot(perp(p.n)), 0.0, 1e-12 * g0.norm());
  }
}

TEST(CollisionRule, StickingBetaOneReversesTheContactPointAndConservesEnergy) {
  std::mt19937_64 rng(5);
  for (int i = 0; i < 500; ++i) {
    RandomPair p = random_pair(rng);
    const Vec2 t = perp(p.n);
    const Vec2 g0 = contact_velocity(p.b1, p.b2, p.n);
    const double e0 = energy(p.b1) + energy(p.b2);
    const CollisionResult res = collide(CollisionRule{1.0, 1e6, 1.0}, p.n, p.b1, p.b2);
    EXPECT_FALSE(res.sliding);
    const Vec2 g1 = contact_velocity(p.b1, p.b2, p.n);
    EXPECT_NEAR(g1.dot(t), -g0.dot(t), 1e-12 * g0.norm());
    EXPECT_NEAR(g1.dot(p.n), -g0.dot(p.n), 1e-12 * g0.norm());
    EXPECT_NEAR(energy(p.b1) + energy(p.b2), e0, 1e-12 * e0) << "case " << i;
  }
}

TEST(CollisionRule, StickingAnyBetaZeroScalesTheTangentialContactVelocity) {
  // Sticking (mu huge) with beta0 drawn in (-1, 1): g_t' = -beta0 g_t and g_n' = -e g_n, from the
  // rigid-body kinematics (1e-12 |g|). Tests at beta0 = -1, 0, 1 alone would pass a rule that
  // used, say, beta0^2 in place of beta0.
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 500; ++i) {
    RandomPair p = random_pair(rng);
    const Vec2 t = perp(p.n);
    const double e = u(rng), beta0 = 2.0 * u(rng) - 1.0;
    const Vec2 g0 = contact_velocity(p.b1, p.b2, p.n);
    const CollisionResult res = collide(CollisionRule{e, 1e9, beta0}, p.n, p.b1, p.b2);
    EXPECT_FALSE(res.sliding);
    const Vec2 g1 = contact_velocity(p.b1, p.b2, p.n);
    EXPECT_NEAR(g1.dot(t), -beta0 * g0.dot(t), 1e-12 * g0.norm()) << "case " << i;
    EXPECT_NEAR(g1.dot(p.n), -e * g0.dot(p.n), 1e-12 * g0.norm()) << "case " << i;
  }
}

TEST(CollisionRule, SlidingExactlyWhenStickingWouldExceedCoulomb) {
  // Random pairs of unequal disks with random inertia factors (so k = 1 + mu_m (R1^2/I1 + R2^2/I2)
  // varies): the rule slides iff the sticking impulse for beta0 would exceed mu J_n, i.e. iff
  // 1 + beta0 > mu (1 + e) k |g_n| / |g_t|, with k computed here from the bodies. Cases within
  // 1e-9 of the boundary are skipped (round-off may take either side).
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int sliding = 0, sticking = 0;
  for (int i = 0; i < 2000; ++i) {
    RandomPair p = random_pair(rng);
    const CollisionRule rule{u(rng), 0.05 + u(rng), 2.0 * u(rng) - 1.0};
    const Vec2 g0 = contact_velocity(p.b1, p.b2, p.n);
    const double gn = std::abs(g0.dot(p.n)), gt = std::abs(g0.dot(perp(p.n)));
    const double mu_m = 1.0 / (p.b1.inv_mass + p.b2.inv_mass);
    const double k = 1.0 + mu_m * (p.b1.radius * p.b1.radius * p.b1.inv_inertia +
                                   p.b2.radius * p.b2.radius * p.b2.inv_inertia);
    const double lhs = (1.0 + rule.tangential_restitution) * gt;
    const double rhs = rule.friction * (1.0 + rule.restitution) * k * gn;
    if (std::abs(lhs - rhs) <= 1e-9 * (lhs + rhs)) continue;
    const CollisionResult res = collide(rule, p.n, p.b1, p.b2);
    EXPECT_EQ(res.sliding, lhs > rhs) << "case " << i;
    (lhs > rhs ? sliding : sticking)++;
  }
  EXPECT_GT(sliding, 200);
  EXPECT_GT(sticking, 200);
}

TEST(CollisionRule, SlidingRegimeAtTheCoulombLimit) {
  // Mostly tangential contact velocity and small mu: sliding, |J_t| = mu J_n (1e-12 relative),
  // J_t opposing g_t, and the tangential contact velocity keeps its sign (it is only slowed).
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int count = 0;
  for (int i = 0; i < 500; ++i) {
    RandomPair p = random_pair(rng);
    const Vec2 t = perp(p.n);
    const double mu = 0.05 + 0.2 * u(rng);
    const Vec2 g0 = contact_velocity(p.b1, p.b2, p.n);
    // With beta0 = 0: sliding iff mu (1 + e) k |g_n| < |g_t|.
    const CollisionResult res = collide(CollisionRule{0.1, mu, 0.0}, p.n, p.b1, p.b2);
    const double jn = res.impulse.dot(p.n);
    const double jt = res.impulse.dot(t);
    if (!res.sliding) continue;
    ++count;
    EXPECT_NEAR(std::abs(jt), mu * jn, 1e-12 * jn) << "case " << i;
    EXPECT_LT(jt * g0.dot(t), 0.0);
    const double gt1 = contact_velocity(p.b1, p.b2, p.n).dot(t);
    EXPECT_GE(gt1 * g0.dot(t), -1e-12 * g0.squaredNorm()) << "slowed, not reversed (beta0 = 0)";
  }
  EXPECT_GT(count, 100);  // the spins of random_pair make large |g_t| common
}

TEST(CollisionRule, SlidingVersusStickingBoundary) {
  // Uniform disk on a wall (k = 3), e = 0, beta0 = 0: sticks iff mu k |g_n| >= |g_t|, i.e. for
  // |g_t| = 1 and |g_n| = 1: mu >= 1/3.
  for (const double mu : {0.3, 0.34}) {
    Body d = uniform_disk(0.065, Vec2(1.0, -1.0), 0.0);
    Body w = wall();
    const CollisionResult res = collide(CollisionRule{0.0, mu, 0.0}, Vec2(0.0, 1.0), d, w);
    EXPECT_EQ(res.sliding, mu < 1.0 / 3.0) << "mu " << mu;
  }
}

TEST(CollisionRule, NeverGainsEnergy) {
  // e in [0, 1], beta0 in [-1, 1], any mu: E_after <= E_before (1 + 1e-12). The derivation gives
  // dE = (mu_m/2) [(e^2-1) g_n^2 + (beta^2-1) g_t^2/k], checked here too (1e-10 relative).
  std::mt19937_64 rng(7);
  for (int i = 0; i < 2000; ++i) {
    RandomPair p = random_pair(rng);
    const CollisionRule rule = random_rule(rng);
    const double e0 = energy(p.b1) + energy(p.b2);
    collide(rule, p.n, p.b1, p.b2);
    EXPECT_LE(energy(p.b1) + energy(p.b2), e0 * (1.0 + 1e-12)) << "case " << i;
  }
  // The closed form, on one sliding and one sticking case.
  for (const double mu : {0.1, 10.0}) {
    Body a = uniform_disk(0.05, Vec2(0.4, -1.0), 30.0);
    Body b = uniform_disk(0.03, Vec2(-0.2, 0.5), -10.0);
    const Vec2 n = Vec2(0.3, 0.8).normalized();
    const CollisionRule rule{0.4, mu, 0.5};
    const Vec2 g0 = contact_velocity(a, b, n);
    const double mu_m = 1.0 / (a.inv_mass + b.inv_mass);
    const double k =
        1.0 + mu_m * (a.radius * a.radius * a.inv_inertia + b.radius * b.radius * b.inv_inertia);
    const double e0 = energy(a) + energy(b);
    collide(rule, n, a, b);
    const Vec2 g1 = contact_velocity(a, b, n);
    const double beta = -g1.dot(perp(n)) / g0.dot(perp(n));
    const double gn = g0.dot(n), gt = g0.dot(perp(n));
    const double de = 0.5 * mu_m * ((0.16 - 1.0) * gn * gn + (beta * beta - 1.0) * gt * gt / k);
    EXPECT_NEAR(energy(a) + energy(b) - e0, de, 1e-10 * e0) << "mu " << mu;
  }
}

TEST(CollisionRule, SpinningDiskLandingOnFloorRollsAway) {
  // A counter-clockwise spinning disk dropped on a floor: its bottom point moves +x, so friction
  // pushes the disk towards -x and slows the spin. With sticking and beta0 = 0 (k = 3):
  // v_x' = -R omega / 3, omega' = omega / 3, and then v_x' + R omega' = 0 (rolling). The wall is
  // body 2 with n from the wall into the disk; the same collision with the roles exchanged (wall as
  // body 1, n from the disk into the wall) must give the same result.
  const double r = 0.065, w = 10.0;
  {
    Body d = uniform_disk(r, Vec2(0.0, -1.0), w);
    Body floor = wall();
    const CollisionResult res = collide(CollisionRule{0.5, 0.5, 0.0}, Vec2(0.0, 1.0), d, floor);
    EXPECT_FALSE(res.sliding);
    EXPECT_NEAR(d.velocity.x(), -r * w / 3.0, 1e-14);
    EXPECT_NEAR(d.velocity.y(), 0.5, 1e-14);
    EXPECT_NEAR(d.omega, w / 3.0, 1e-12);
    EXPECT_EQ(floor.velocity, Vec2::Zero());
    EXPECT_EQ(floor.omega, 0.0);
  }
  {
    Body d = uniform_disk(r, Vec2(0.0, -1.0), w);
    Body floor = wall();
    const CollisionResult res = collide(CollisionRule{0.5, 0.5, 0.0}, Vec2(0.0, -1.0), floor, d);
    EXPECT_NEAR(d.velocity.x(), -r * w / 3.0, 1e-14);
    EXPECT_NEAR(d.velocity.y(), 0.5, 1e-14);
    EXPECT_NEAR(d.omega, w / 3.0, 1e-12);
    EXPECT_NEAR(res.impulse.y(), -mass(d) * 1.5, 1e-15);  // on body 1 (the wall)
  }
}

TEST(CollisionRule, WallBounceAndCorner) {
  // Smooth bounce on a floor: v_y -> -e v_y, v_x kept.
  Body d = uniform_disk(0.065, Vec2(0.7, -2.0), 0.0);
  Body w = wall();
  collide(CollisionRule{0.1, 0.5, -1.0}, Vec2(0.0, 1.0), d, w);
  EXPECT_NEAR(d.velocity.x(), 0.7, 1e-15);
  EXPECT_NEAR(d.velocity.y(), 0.2, 1e-15);
  // A corner: n from the corner to the centre, at 45 degrees. Falling straight down with e = 1 and
  // no friction: the normal component (-1/sqrt2) is reversed, so v' = (1, 0).
  Body c = uniform_disk(0.065, Vec2(0.0, -1.0), 0.0);
  Body corner = wall();
  collide(CollisionRule{1.0, 0.0, 0.0}, Vec2(1.0, 1.0).normalized(), c, corner);
  EXPECT_NEAR(c.velocity.x(), 1.0, 1e-15);
  EXPECT_NEAR(c.velocity.y(), 0.0, 1e-15);
  // Energy of a disk on a wall never grows, random cases (rotation included, k = 3).
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    Body b = uniform_disk(0.05, Vec2(u(rng), -std::abs(u(rng)) - 1e-3), 50.0 * u(rng));
    Body floor = wall();
    const CollisionRule rule = random_rule(rng);
    const double e0 = energy(b);
    const double gn0 = b.velocity.y();
    collide(rule, Vec2(0.0, 1.0), b, floor);
    EXPECT_LE(energy(b), e0 * (1.0 + 1e-12));
    EXPECT_NEAR(b.velocity.y(), -rule.restitution * gn0, 1e-14);
  }
}

TEST(CollisionRule, NotApproachingDoesNothing) {
  Body a = uniform_disk(0.065, Vec2(1.0, 0.0), 2.0);
  Body b = uniform_disk(0.065, Vec2(-1.0, 0.0), 1.0);
  const CollisionResult res = collide(CollisionRule{0.5, 0.5, 0.0}, Vec2(1.0, 0.0), a, b);
  EXPECT_EQ(res.impulse, Vec2::Zero());
  EXPECT_EQ(res.normal_speed, 0.0);
  EXPECT_EQ(a.velocity, Vec2(1.0, 0.0));
  EXPECT_EQ(a.omega, 2.0);
}

TEST(CollisionRule, RejectsBadInput) {
  Body w1 = wall(), w2 = wall();
  w1.velocity = Vec2(0.0, -1.0);
  EXPECT_THROW(collide(CollisionRule{0.5, 0.5, 0.0}, Vec2(0.0, 1.0), w1, w2),
               std::invalid_argument);
  Body a = uniform_disk(0.065, Vec2(0.0, -1.0), 0.0);
  EXPECT_THROW(collide(CollisionRule{0.5, 0.5, 0.0}, Vec2(0.0, 2.0), a, w2), std::invalid_argument);
  EXPECT_NO_THROW(validate(CollisionRule{0.1, 0.5, 0.0}));
  EXPECT_THROW(validate(CollisionRule{1.1, 0.5, 0.0}), std::invalid_argument);
  EXPECT_THROW(validate(CollisionRule{-0.1, 0.5, 0.0}), std::invalid_argument);
  EXPECT_THROW(validate(CollisionRule{0.1, -0.5, 0.0}), std::invalid_argument);
  EXPECT_THROW(validate(CollisionRule{0.1, std::nan(""), 0.0}), std::invalid_argument);
  EXPECT_THROW(validate(CollisionRule{0.1, 0.5, 1.5}), std::invalid_argument);
}

// The engine's lift (events/edmd_collisions.cpp, lifted_restitution) asks a disk that touches an
// immovable body almost at rest for an outgoing normal speed v_min, as a restitution
// e = v_min / approach: up to ~1e19. The rule must then give v_min, whatever the disk's spin: a
// normal speed that carried the rounding of the spin term launched a disk at 129 m/s (the seventh
// session of 2026-12-18, validation/paper/edmd-sweep/README.md).
TEST(CollisionRule, HugeRestitutionOfTheLiftGivesTheAskedSpeedWhateverTheSpin) {
  const double v_min = 8.6e-4;
  int cases = 0;
  for (int k = 0; k < 200; ++k) {
    const double angle = 0.3 + 0.0137 * k;
    const Vec2 n(std::cos(angle), std::sin(angle));
    const Vec2 t = perp(n);
    // Nearly tangential, barely approaching: the approach is what the engine computes.
    const Vec2 v = 4e-8 * t - 1e-22 * n;
    const double approach = -v.dot(n);
    if (!(approach > 0.0)) continue;
    ++cases;
    const double e = v_min / approach;  // ~1e18-1e19
    Body disk = uniform_disk(0.065, v, 1.026);
    Body floor = wall();
    collide(CollisionRule{e, 0.5, 0.0}, n, disk, floor);
    EXPECT_NEAR(disk.velocity.dot(n), v_min, 1e-9 * v_min) << "k = " << k;
    EXPECT_LT(disk.velocity.norm(), 0.1) << "k = " << k;
  }
  EXPECT_GT(cases, 100);
}

TEST(CollisionRule, KineticEnergyCountsTranslationAndSpin) {
  const Body d = uniform_disk(0.065, Vec2(0.3, -0.4), 2.0);
  EXPECT_NEAR(kinetic_energy(d), energy(d), 1e-15 * energy(d));
  const Body spin_only = uniform_disk(0.065, Vec2::Zero(), 2.0);
  EXPECT_NEAR(kinetic_energy(spin_only), 0.25 * mass(spin_only) * 0.065 * 0.065 * 4.0, 1e-18);
  EXPECT_EQ(kinetic_energy(wall()), 0.0);
}

// The energy audit of the event-driven engine: the rule, with e in [0, 1] or with the lift's
// huge e, never adds energy beyond what e allows (up to round-off, 1e-9 relative as in the
// engine); a launch of delta along n after a lift adds m (v_min delta + delta^2 / 2) to the gain.
// (The audit sees a net gain: a launch smaller than the collision's frictional loss passes.)
TEST(CollisionRule, GainBeyondRestitutionIsRoundOffForTheRuleAndAllOfALaunch) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 2000; ++i) {
    RandomPair p = random_pair(rng);
    const CollisionRule rule = random_rule(rng);
    const double approach = -(p.b1.velocity - p.b2.velocity).dot(p.n);
    const double before = kinetic_energy(p.b1) + kinetic_energy(p.b2);
    collide(rule, p.n, p.b1, p.b2);
    const double after = kinetic_energy(p.b1) + kinetic_energy(p.b2);
    EXPECT_LE(energy_gain_beyond_restitution(rule.restitution, approach,
                                             p.b1.inv_mass + p.b2.inv_mass, before, after),
              1e-12 * before)
        << "case " << i;
  }
  // Lifts: a slow, spinning disk barely approaching a wall or a sleeper, leaving at v_min.
  const double v_min = 8.6e-4;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const double angle = 2.0 * kPi * u(rng);
    const Vec2 n(std::cos(angle), std::sin(angle));
    const double approach = std::pow(10.0, -22.0 + 19.0 * u(rng));  // 1e-22 to 1e-3 m/s
    Body disk = uniform_disk(0.065, 1e-3 * u(rng) * perp(n) - approach * n, 2.0 * u(rng) - 1.0);
    Body other = wall();
    const double e = std::max(0.1, v_min / (-disk.velocity.dot(n)));
    const double before = kinetic_energy(disk);
    const double asked = -disk.velocity.dot(n);
    collide(CollisionRule{e, 0.5, 0.0}, n, disk, other);
    const double after = kinetic_energy(disk);
    EXPECT_LE(energy_gain_beyond_restitution(e, asked, disk.inv_mass, before, after),
              1e-9 * std::max(before, after))
        << "k = " << k << ", e = " << e;
    if (e > 1.0) {  // a launch on top of the lift: its energy is added to the gain
      const double delta = 1e-6, out = disk.velocity.dot(n);
      EXPECT_NEAR(out, v_min, 1e-9 * v_min) << "k = " << k;
      Body launched = disk;
      launched.velocity += delta * n;
      const double extra = energy_gain_beyond_restitution(e, asked, disk.inv_mass, before,
                                                          kinetic_energy(launched)) -
                           energy_gain_beyond_restitution(e, asked, disk.inv_mass, before, after);
      const double m = mass(disk);
      EXPECT_NEAR(extra, m * (out * delta + 0.5 * delta * delta), 1e-6 * m * out * delta)
          << "k = " << k;
    }
  }
}

}  // namespace
}  // namespace clogsim
