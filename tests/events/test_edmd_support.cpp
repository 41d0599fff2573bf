// The static support test of sleeping (edmd_sleep.cpp, supported()) at its edges: a disk wedged
// between two immovable contacts whose friction cones hold opposite directions
// (edmd.wedge_friction), and a jammed disk without gravity (the forced sleep, which needs a weight
// to support).
#include <gtest/gtest.h>

#include <cmath>

#include "events/edmd_engine.hpp"
#include "tests/events/edmd_test_scenes.hpp"

namespace clogsim {
namespace {

// A narrow inverted V of two walls, each 10 degrees from the vertical, meeting at (0, 1): a disk
// below the apex that touches both has its contact normals at -10 and 190 degrees, 160 degrees
// apart (more than pi - 2 atan 0.5 = 126.9 degrees: the friction cones hold opposite directions).
// Gravity pulls it away from both. Started 1e-8 R below contact and rising at 0.5 mm/s (below
// sleep_speed), it touches both walls at once, slowly: with the wedge held by friction (any
// squeeze balances the weight) it falls asleep under the apex and stays there; without, it falls
// (1.2 m in 0.5 s).
Scene inverted_v() {
  const double theta = 10.0 * test::kPi / 180.0;
  Scene s;
  const Vec2 apex(0.0, 1.0);
  s.walls.push_back({{apex, apex + Vec2(-std::sin(theta), -std::cos(theta))}, false});
  s.walls.push_back({{apex, apex + Vec2(std::sin(theta), -std::cos(theta))}, false});
  const double touch_y = 1.0 - test::kRo / std::sin(theta);
  const double below = 1e-8 * test::kRo / std::sin(theta);  // gap 1e-8 R to each wall
  const double g = 9.8, v0 = 5e-4;
  EXPECT_LT(below, v0 * v0 / (2.0 * g));  // it reaches the walls
  test::add_disk(s, test::kRo, Vec2(0.0, touch_y - below), Vec2(0.0, v0));
  return s;
}

TEST(EdmdSupport, AWedgeBetweenTwoWallsHoldsByFrictionOnlyIfAllowed) {
  for (bool friction : {true, false}) {
    EdmdSettings set;
    set.wedge_friction = friction;
    set.validate = true;
    EdmdEngine eng(inverted_v(), set);
    const double y0 = eng.state(0).position.y();
    eng.advance(0.5);
    const auto c = eng.counters();
    EXPECT_GT(c["events"]["disk-wall"].get<long long>(), 0) << friction;
    if (friction) {
      EXPECT_TRUE(eng.asleep(0));
      EXPECT_NEAR(eng.state(0).position.y(), y0, 1e-6);
    } else {
      EXPECT_FALSE(eng.asleep(0));
      EXPECT_LT(eng.state(0).position.y(), y0 - 1.0);  // free fall: 1.225 m
      EXPECT_EQ(c["sleeps"].get<long long>(), 0);
    }
  }
}

// The same wedge opened to 30 degrees from the vertical (normals 60 degrees apart, cones that do
// not hold opposite directions) with the disk resting IN it, apex down: a V pocket. It is supported
// without friction, so it sleeps with either setting.
TEST(EdmdSupport, APocketSleepsWithEitherSetting) {
  const double theta = 30.0 * test::kPi / 180.0;
  for (bool friction : {true, false}) {
    Scene s;
    s.walls.push_back({{Vec2(0, 0), Vec2(-std::sin(theta), std::cos(theta))}, false});
    s.walls.push_back({{Vec2(0, 0), Vec2(std::sin(theta), std::cos(theta))}, false});
    test::add_disk(s, test::kRo, Vec2(0.0, test::kRo / std::sin(theta) + 1e-4));
    EdmdSettings set;
    set.wedge_friction = friction;
    EdmdEngine eng(s, set);
    eng.advance(1.0);
    EXPECT_TRUE(eng.asleep(0)) << friction;
  }
}

// Without gravity nothing sleeps, forced sleeps included: a row of three touching disks against a
// wall, the last one pushed in at 1 m/s, without the TC model (tc = 0), collapses at the wall
// (the crash barrier's jams stop it); the disk at the wall used to be forced asleep there (1
// forced sleep in this scene), a frozen obstacle in a weightless box.
TEST(EdmdSupport, NoForcedSleepWithoutGravity) {
  Scene s;
  s.gravity = Vec2::Zero();
  s.walls.push_back({{Vec2(0, -1), Vec2(0, 1)}, false});
  for (int k = 0; k < 3; ++k)
    test::add_disk(s, test::kRo, Vec2((2 * k + 1) * test::kRo, 0.0),
                   Vec2(k == 2 ? -1.0 : 0.0, 0.0));
  EdmdSettings set;
  set.tc = 0.0;
  EdmdEngine eng(s, set);
  eng.advance(1.0);
  const auto c = eng.counters();
  EXPECT_GT(c["jams"].get<long long>(), 0);
  EXPECT_EQ(c["forced_sleeps"].get<long long>(), 0);
  EXPECT_EQ(c["sleeps"].get<long long>(), 0);
}

}  // namespace
}  // namespace clogsim
