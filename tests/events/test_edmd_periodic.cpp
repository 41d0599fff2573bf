// An elastic, smooth hard-disk gas in a periodic box (no gravity): energy and momentum conserved.
#include <gtest/gtest.h>

#include <random>

#include "events/edmd_engine.hpp"
#include "tests/events/edmd_test_scenes.hpp"

namespace clogsim {
namespace {

// A periodic box of side l without gravity, walls or disks, for elastic smooth disks.
Scene elastic_box(double l) {
  Scene s;
  s.gravity = Vec2::Zero();
  s.material.restitution = 1.0;
  s.material.friction = 0.0;
  s.periodic = Vec2(l, l);
  return s;
}

Scene gas(int side, double spacing, double r, unsigned seed) {
  Scene s = elastic_box(side * spacing);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      test::add_disk(s, r, Vec2((i + 0.5) * spacing, (j + 0.5) * spacing), Vec2(g(rng), g(rng)));
  return s;
}

void check_gas(const Scene& s, double t_end, bool validate) {
  EdmdSettings set;
  set.tc = 0.0;
  set.validate = validate;
  EdmdEngine eng(s, set);
  const int n = static_cast<int>(s.disks.size());
  auto momentum = [&] {
    Vec2 p = Vec2::Zero();
    for (int i = 0; i < n; ++i) p += s.disks[i].mass * eng.state(i).velocity;
    return p;
  };
  const double e0 = eng.energy();
  const Vec2 p0 = momentum();
  eng.advance(t_end);
  const long long collisions = eng.counters()["events"]["disk-disk"].get<long long>();
  std::printf("periodic gas: %d disks, %lld collisions, %lld cell crossings, dE/E = %.3g\n", n,
              collisions, eng.counters()["events"]["cell"].get<long long>(),
              (eng.energy() - e0) / e0);
  EXPECT_GT(collisions, 10 * n);
  EXPECT_NEAR(eng.energy() / e0, 1.0, 1e-10);
  EXPECT_NEAR((momentum() - p0).norm(), 0.0, 1e-12 * (1 + p0.norm()) * n);
  for (int i = 0; i < n; ++i) {
    const Vec2 p = eng.state(i).position;
    EXPECT_TRUE(p.x() >= 0 && p.x() < s.periodic->x() && p.y() >= 0 && p.y() < s.periodic->y());
  }
}

// A predicted collision whose partner changed course in between is stale: dropped when it comes
// up, never executed. A (moving right) is due to hit B at t = 0.806 s; at 0.4 s C comes down onto
// B head-on and sends it down out of A's path (equal masses, elastic, smooth: they exchange
// velocities). Large cells keep A from crossing one, and so from being predicted again, before
// its stale event comes up.
TEST(EdmdPeriodic, AStaleCollisionIsDroppedNotExecuted) {
  Scene s = elastic_box(10.0);
  const double r = 0.1;
  test::add_disk(s, r, Vec2(0.5, 4.95), Vec2(1.0, 0.0));  // A
  test::add_disk(s, r, Vec2(1.5, 5.0));                   // B
  test::add_disk(s, r, Vec2(1.5, 5.6), Vec2(0.0, -1.0));  // C
  EdmdSettings set;
  set.tc = 0.0;
  set.validate = true;
  set.cell_factor = 10.0;  // cells of 2 m: A stays in its cell until t = 1.5 s
  EdmdEngine eng(s, set);
  eng.advance(1.2);
  const auto c = eng.counters();
  EXPECT_EQ(c["events"]["disk-disk"].get<long long>(), 1);  // B and C, at 0.4 s
  EXPECT_EQ(c["stale"].get<long long>(), 1);                // A's event with B
  EXPECT_EQ(c["rejected"].get<long long>(), 0);
  EXPECT_EQ(eng.state(0).velocity, Vec2(1.0, 0.0));
  EXPECT_NEAR((eng.state(1).velocity - Vec2(0.0, -1.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(eng.state(2).velocity.norm(), 0.0, 1e-15);
  EXPECT_NEAR((eng.state(0).position - Vec2(1.7, 4.95)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((eng.state(1).position - Vec2(1.5, 4.2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((eng.state(2).position - Vec2(1.5, 5.2)).norm(), 0.0, 1e-12);
}

TEST(EdmdPeriodic, DiluteElasticGasValidated) {
  check_gas(gas(10, 0.3, 0.065, 1), 5.0, true);
}

TEST(EdmdPeriodic, DenseElasticGas) {
  check_gas(gas(16, 0.14, 0.065, 2), 5.0, false);
}

// The pressure counters on one exact collision: two equal smooth disks head-on along x in a box
// large enough that nothing else happens. Disk 0 at x = 1 moving +u, disk 1 at x = 2 moving -u;
// they meet at distance 2 r and reverse (e = 1): J_0 = -2 m u along x, r_01 = -2 r along x, so
// r_01 . J_0 = 4 m u r. The kinetic energy is constant: its integral over [0, T] is m u^2 T.
TEST(EdmdPeriodic, VirialAndKineticIntegralOfOneCollision) {
  Scene s = elastic_box(10.0);
  const double r = 0.1, u = 0.5;
  test::add_disk(s, r, Vec2(1.0, 5.0), Vec2(u, 0.0));
  test::add_disk(s, r, Vec2(2.0, 5.0), Vec2(-u, 0.0));
  EdmdSettings set;
  set.tc = 0.0;
  EdmdEngine eng(s, set);
  const double m = s.disks[0].mass, T = 2.0;  // contact at t = 0.8, next image meeting far later
  eng.advance(T);
  const auto c = eng.counters();
  ASSERT_EQ(c["events"]["disk-disk"].get<long long>(), 1);
  EXPECT_NEAR(c["virial"].get<double>(), 4 * m * u * r, 1e-12);
  EXPECT_NEAR(c["kinetic_time_integral"].get<double>(), m * u * u * T, 1e-12);
}

// Under gravity the kinetic integral of a free fall from rest is m g^2 T^3 / 6, also when the
// flight is streamed in pieces (advance in steps) and read between events.
TEST(EdmdPeriodic, KineticIntegralOfFreeFall) {
  Scene s;
  s.gravity = Vec2(0.0, -9.8);
  s.periodic = Vec2(1.0, 1000.0);
  test::add_disk(s, 0.05, Vec2(0.5, 999.0));
  EdmdSettings set;
  EdmdEngine eng(s, set);
  const double m = s.disks[0].mass, g = 9.8;
  for (double t = 0.25; t <= 3.0; t += 0.25) {
    eng.advance(t);
    EXPECT_NEAR(eng.counters()["kinetic_time_integral"].get<double>(), m * g * g * t * t * t / 6,
                1e-10 * m * g * g * t * t * t);
  }
}

}  // namespace
}  // namespace clogsim
