// The static support test of sleeping (edmd_sleep.cpp, supported()) at its edges: a disk wedged
// between two immovable contacts whose friction cones hold opposite directions
// (edmd.wedge_friction), and a jammed disk without gravity (the forced sleep, which needs a weight
// to support).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "core/settings.hpp"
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

// Disk 0 on a floor; disk 1 on disk 0 (line of centres 30 degrees from the vertical) and against
// a wall on its right; all at rest, 1e-8 R from contact. Each stands when tested alone (1 leans
// on 0 and on the wall), but together only for mu >= 1 (tests/events/test_group_statics.cpp): at
// mu = 0.5 disk 1 pushes disk 0 away and falls. With edmd.group_balance = false the pair falls
// asleep at the first landing and stays. With true, disk 1 ends on the floor (down by
// 2 R cos 30 = 1.73 R) and disk 0 where it goes without sleeping (sleep_speed = 0): 0.18 m to the
// left. (Before a moving disk touching the group kept it awake, disk 0 fell asleep alone between
// two hops of disk 1, was woken as an overloaded carrier, lost its speed each time and crept
// 0.4 mm in 1 s.)
Scene leaning_pair(double drop = 0.0) {
  const double r = test::kRo, gap = 1e-8 * test::kRo;
  const double c30 = std::cos(test::kPi / 6.0), s30 = 0.5;
  Scene s;
  s.walls.push_back({{Vec2(-2.0, 0.0), Vec2(2.0, 0.0)}, false});
  const Vec2 a(0.0, r + gap);
  const Vec2 b = a + (2.0 * r + gap) * Vec2(s30, c30);
  s.walls.push_back({{Vec2(b.x() + r + gap, 0.0), Vec2(b.x() + r + gap, 1.0)}, false});
  test::add_disk(s, r, a);
  test::add_disk(s, r, b + Vec2(0.0, drop));
  return s;
}

// `scene` after 1 s with `set` (validated); the settings with group_balance as given, or with
// sleeping off.
std::unique_ptr<EdmdEngine> one_second(const Scene& scene, EdmdSettings set) {
  set.validate = true;
  auto eng = std::make_unique<EdmdEngine>(scene, set);
  eng->advance(1.0);
  return eng;
}
EdmdSettings balancing(bool on) {
  EdmdSettings set;
  set.group_balance = on;
  return set;
}
EdmdSettings no_sleeping() {
  EdmdSettings set;
  set.sleep_speed = 0.0;
  return set;
}

// The leaning pair asleep where it started, nothing refused; or come apart after refusals, disk 1
// on the floor.
void expect_pair_asleep_in_place(const EdmdEngine& eng) {
  EXPECT_TRUE(eng.asleep(0) && eng.asleep(1));
  EXPECT_NEAR(eng.state(1).position.y(), leaning_pair().initial[1].position.y(), 1e-6);
  EXPECT_EQ(eng.counters()["unbalanced_groups"].get<long long>(), 0);
}
void expect_pair_apart(const EdmdEngine& eng) {
  EXPECT_GT(eng.counters()["unbalanced_groups"].get<long long>(), 0);
  EXPECT_NEAR(eng.state(1).position.y(), test::kRo, 1e-3 * test::kRo);
}

TEST(EdmdSupport, AGroupThatCannotStandAsAWholeStaysAwakeIfAsked) {
  const auto free = one_second(leaning_pair(), no_sleeping());
  ASSERT_LT(free->state(0).position.x(), -0.1);
  for (bool balance : {false, true}) {
    const auto eng = one_second(leaning_pair(), balancing(balance));
    if (!balance) {
      expect_pair_asleep_in_place(*eng);
    } else {
      expect_pair_apart(*eng);
      EXPECT_NEAR(eng->state(0).position.x(), free->state(0).position.x(), 1e-6);
    }
  }
}

// edmd.sleep_retry: a refused group waits before it is tested again, fewer tests for the same
// outcome (the pair comes apart, disk 1 on the floor).
TEST(EdmdSupport, ARefusedGroupWaitsBeforeItIsTestedAgain) {
  long long tests[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    EdmdSettings set = balancing(true);
    set.sleep_retry = k == 0 ? 0.0 : 1e-2;
    const auto eng = one_second(leaning_pair(), set);
    tests[k] = eng->counters()["unbalanced_groups"].get<long long>();
    EXPECT_NEAR(eng->state(1).position.y(), test::kRo, 1e-3 * test::kRo) << k;
  }
  EXPECT_GT(tests[1], 0);
  EXPECT_LT(tests[1], tests[0]);
}

// A disk taken out and put back (place_disk, the experiment's re-injection) leaves the wait of
// a group refused at its old place behind: with a wait of 10 s, disk 1 of the leaning pair, put
// at rest on the floor far from disk 0 once the pair has come apart, falls asleep there at once.
TEST(EdmdSupport, AReinjectedDiskDoesNotKeepTheWaitOfItsOldGroup) {
  EdmdSettings set = balancing(true);
  set.sleep_retry = 10.0;
  set.validate = true;
  EdmdEngine eng(leaning_pair(), set);
  eng.advance(0.5);
  ASSERT_GT(eng.counters()["unbalanced_groups"].get<long long>(), 0);
  ASSERT_FALSE(eng.asleep(1));
  eng.place_disk(1, Vec2(1.5, test::kRo * (1.0 + 1e-8)));
  eng.advance(0.6);
  EXPECT_TRUE(eng.asleep(1));
}

// edmd.balance_rolling grants the joint test a rolling resistance: the pair stands with one of
// 0.0362 or more (test_group_statics.cpp), so with 0.037 it falls asleep at once as with the
// defaults, and with 0.035 it comes apart as with the joint test alone.
TEST(EdmdSupport, TheJointTestWithRollingResistanceHoldsThePairFromItsThreshold) {
  for (double rolling : {0.035, 0.037}) {
    EdmdSettings set = balancing(true);
    set.balance_rolling = rolling;
    const auto eng = one_second(leaning_pair(), set);
    if (rolling > 0.0362)
      expect_pair_asleep_in_place(*eng);
    else
      expect_pair_apart(*eng);
  }
}

// The same pair with disk 1 dropped from 1e-5 R above its place: disk 0 lands first and falls
// asleep alone (it stands on the floor); disk 1 lands on it at 3.6 mm/s (below wake_speed: disk 0
// is immovable to it) and could sleep on it and the wall, but disk 0 cannot take that load
// (group_balance's carrier test): disk 0 wakes, and the pair comes apart as before.
TEST(EdmdSupport, ASleeperThatCannotTakeTheLoadWakes) {
  for (bool balance : {false, true}) {
    const auto eng = one_second(leaning_pair(1e-5 * test::kRo), balancing(balance));
    const auto c = eng->counters();
    if (!balance) {
      EXPECT_TRUE(eng->asleep(0) && eng->asleep(1));
      EXPECT_GT(eng->state(1).position.y(), 2.7 * test::kRo);
    } else {
      EXPECT_GT(c["overloaded_carriers"].get<long long>(), 0);
      EXPECT_NEAR(eng->state(1).position.y(), test::kRo, 1e-3 * test::kRo);
      EXPECT_LT(eng->state(0).position.x(), -0.1);
    }
  }
}

// A stack on a floor: disk Z, disk 0 right on top of it, and disk 1 dropped from 1e-5 R onto
// disk 0 (line of centres 30 degrees from the vertical) and against a wall; mu = 1.5. Z can take
// no sideways push at its top (its two contacts, top and bottom, balance its torque only with
// vertical forces), so disk 0 gets only a vertical force from it, cannot push back on disk 1, and
// the three fall apart at any friction. Disk 1 on disk 0 held in place, and disk 0 on Z held in
// place, each stand (mu >= 1, as the leaning pair): only a test of the whole sleeping stack sees
// it. Z and 0 fall asleep first; when 1 lands, the test of the sleepers under it (the carriers
// and what they rest on) refuses, and the stack comes down as without sleeping: disk 1 ends on
// the floor.
Scene dropped_stack() {
  const double r = test::kRo, gap = 1e-8 * test::kRo;
  const double c30 = std::cos(test::kPi / 6.0), s30 = 0.5;
  Scene s;
  s.material.friction = 1.5;
  s.walls.push_back({{Vec2(-2.0, 0.0), Vec2(2.0, 0.0)}, false});
  const Vec2 z(0.0, r + gap), a(0.0, 3.0 * r + 2.0 * gap);
  const Vec2 b = a + (2.0 * r + gap) * Vec2(s30, c30);
  s.walls.push_back({{Vec2(b.x() + r + gap, 0.0), Vec2(b.x() + r + gap, 1.0)}, false});
  test::add_disk(s, r, z);
  test::add_disk(s, r, a);
  test::add_disk(s, r, b + Vec2(0.0, 1e-5 * r));
  return s;
}

TEST(EdmdSupport, TheSleepersUnderAGroupAreTestedAsAWhole) {
  const auto free = one_second(dropped_stack(), no_sleeping());
  ASSERT_LT(free->state(2).position.y(), 1.01 * test::kRo);  // disk 1 on the floor
  const double y1 = dropped_stack().initial[2].position.y();
  for (bool balance : {false, true}) {
    const auto eng = one_second(dropped_stack(), balancing(balance));
    const auto c = eng->counters();
    if (!balance) {
      EXPECT_TRUE(eng->asleep(0) && eng->asleep(1) && eng->asleep(2));
      EXPECT_NEAR(eng->state(2).position.y(), y1, 1e-4 * test::kRo);
    } else {
      EXPECT_GT(c["overloaded_carriers"].get<long long>(), 0);
      EXPECT_LT(eng->state(2).position.y(), 1.01 * test::kRo);
    }
  }
}

// A pile that does not stand even without the group that lands on it (balance_of's
// kCarriersFall). Disk Z is frozen unsupported on a slope it slides down (friction 0.1 below
// tan 0.3): with instant_time = 1e-3 s the lift's hops jam and the crash barrier forces it
// asleep (as in test_edmd_engine.cpp). Disk 1 is then put on top of it, 1e-6 R above the vertical
// contact, and lands at 0.3 mm/s (below wake_speed: Z is immovable to it). Tested alone, disk 1
// stands on Z. Without group_balance it sleeps there and the two stay frozen. With it, the pile
// under disk 1 (Z alone) does not stand even without it, so its unsupported forced sleeper wakes:
// Z slides on, 2.8 microns (measured) before the barrier freezes it again. (Without the wake, Z
// stays where it was, to the bit.)
TEST(EdmdSupport, APileThatCannotStandWithoutTheGroupWakesItsForcedSleepers) {
  const double theta = 0.3, r = test::kRo;
  const Vec2 dir(std::cos(theta), -std::sin(theta)), nrm(std::sin(theta), std::cos(theta));
  for (bool balance : {false, true}) {
    Scene s;
    s.material.friction = 0.1;
    s.walls.push_back({{Vec2(0, 0), 10.0 * dir}, false});
    s.walls.push_back({{Vec2(20, 0), Vec2(21, 0)}, false});  // disk 1 waits on a floor of its own
    test::add_disk(s, r, 0.5 * dir + r * nrm);
    test::add_disk(s, r, Vec2(20.5, r));
    EdmdSettings set = balancing(balance);
    set.instant_time = 1e-3;
    set.validate = true;
    EdmdEngine eng(s, set);
    eng.advance(0.5);
    ASSERT_EQ(eng.counters()["forced_sleeps_unsupported"].get<long long>(), 1) << balance;
    ASSERT_TRUE(eng.asleep(0) && eng.asleep(1)) << balance;
    const Vec2 z = eng.state(0).position;
    const Vec2 landing = z + Vec2(0.0, 2.0 * r * (1.0 + 1e-6));
    eng.place_disk(1, landing);
    eng.advance(1.0);
    const auto c = eng.counters();
    if (!balance) {
      EXPECT_TRUE(eng.asleep(0) && eng.asleep(1));
      EXPECT_EQ(eng.state(0).position, z);
      EXPECT_NEAR(eng.state(1).position.y(), landing.y() - 1e-6 * 2.0 * r, 1e-9);
      EXPECT_EQ(c["overloaded_carriers"].get<long long>(), 0);
    } else {
      EXPECT_GT(c["overloaded_carriers"].get<long long>(), 0);
      EXPECT_GT((eng.state(0).position - z).dot(dir), 1e-7);  // Z went on down the slope
      // The barrier freezes Z again a few microns on (the hops jam): the second unsupported
      // forced sleep. That the pile stands now is not claimed; only that the path woke Z.
      EXPECT_EQ(c["forced_sleeps_unsupported"].get<long long>(), 2);
    }
  }
}

// edmd.pile_check tests the whole sleeping pile at regular times. The leaning pair falls asleep
// in place by the default rule; checked every 10 ms, the pile is found not to stand, both disks
// wake (the unbalanced one and the sleeper it touches), and, kept from sleeping for 3 ms, the
// pair comes apart as without sleeping. A disk on a floor stands: one check, after it fell asleep,
// and never woken. Off, no check is made.
TEST(EdmdSupport, ThePileCheckWakesAPileThatCannotStand) {
  EdmdSettings set;
  set.pile_check = 1e-2;  // (and pile_check_wait at its default, 3 ms)
  const auto eng = one_second(leaning_pair(), set);
  auto c = eng->counters();
  EXPECT_GT(c["pile_checks"].get<long long>(), 0);
  EXPECT_GT(c["pile_check_unbalanced"].get<long long>(), 0);
  EXPECT_GE(c["pile_check_woken"].get<long long>(), 2);
  EXPECT_NEAR(eng->state(1).position.y(), test::kRo, 1e-3 * test::kRo);
  EXPECT_LT(eng->state(0).position.x(), -0.1);
  // Woken for only 1 ms at a time, the pair creeps: 0.07 mm in 1 s (from 2 ms on, it comes
  // apart as above; measured).
  EdmdSettings brief = set;
  brief.pile_check_wait = 1e-3;
  const auto creeping = one_second(leaning_pair(), brief);
  EXPECT_GT(creeping->counters()["pile_check_woken"].get<long long>(), 10);
  EXPECT_LT(creeping->state(0).position.x(), -1e-5);
  EXPECT_GT(creeping->state(0).position.x(), -1e-3);
  const auto off = one_second(leaning_pair(), EdmdSettings{});
  EXPECT_EQ(off->counters()["pile_checks"].get<long long>(), 0);
  expect_pair_asleep_in_place(*off);
  Scene floor;
  floor.walls.push_back({{Vec2(-2.0, 0.0), Vec2(2.0, 0.0)}, false});
  test::add_disk(floor, test::kRo, Vec2(0.0, test::kRo * (1.0 + 1e-8)));
  const auto rest = one_second(floor, set);
  c = rest->counters();
  EXPECT_TRUE(rest->asleep(0));
  EXPECT_EQ(c["pile_checks"].get<long long>(), 1);
  EXPECT_EQ(c["pile_check_unbalanced"].get<long long>(), 0);
  EXPECT_EQ(c["wakes"].get<long long>(), 0);
  // An interval the clock cannot add at late times is refused (it would check for ever at one
  // instant).
  EdmdSettings tiny;
  tiny.pile_check = 1e-17;
  EXPECT_THROW(tiny.validate_settings(), SettingsError);
  tiny.pile_check = 1e-6;
  EXPECT_NO_THROW(tiny.validate_settings());
}

// edmd.audit_balance counts what group_balance would refuse, and changes nothing: on the leaning
// pair (it falls asleep as a group that cannot stand) and on the dropped pair (disk 1 sleeps on a
// carrier that cannot take its load) the events and end states are those without the audit; the
// refused group and its disks are counted, and they sleep from then to the end (t = 1 s).
TEST(EdmdSupport, TheBalanceAuditCountsWithoutActing) {
  for (double drop : {0.0, 1e-5 * test::kRo}) {
    EdmdSettings plain, audit;
    audit.audit_balance = true;
    EdmdEngine a(leaning_pair(drop), plain), b(leaning_pair(drop), audit);
    a.advance(1.0);
    b.advance(1.0);
    auto ca = a.counters(), cb = b.counters();
    EXPECT_EQ(ca["events_total"], cb["events_total"]) << drop;
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(a.state(i).position, b.state(i).position) << drop;
      EXPECT_TRUE(b.asleep(i)) << drop;
    }
    EXPECT_EQ(ca["balance_audit_disks"].get<long long>(), 0);
    const bool dropped = drop > 0.0;
    EXPECT_EQ(cb["balance_audit_falling_groups"].get<long long>(), dropped ? 0 : 1) << drop;
    EXPECT_EQ(cb["balance_audit_overloading_groups"].get<long long>(), dropped ? 1 : 0) << drop;
    EXPECT_EQ(cb["balance_audit_disks"].get<long long>(), dropped ? 1 : 2) << drop;
    // Asleep from (nearly) the start: the landings take under 2 ms.
    const double seconds = cb["balance_audit_seconds"].get<double>();
    EXPECT_GT(seconds, (dropped ? 1 : 2) * 0.99) << drop;
    EXPECT_LE(seconds, (dropped ? 1 : 2) * 1.0) << drop;
    // Both groups would stand with a rolling resistance of 0.0362 (test_group_statics.cpp: the
    // same three contacts, the carrier of the dropped pair included): the class 1e-2 to 1e-1.
    const std::vector<long long> groups{0, 0, 1, 0};
    EXPECT_EQ(cb["balance_audit_rolling_groups"].get<std::vector<long long>>(), groups) << drop;
    const auto by_class = cb["balance_audit_rolling_seconds"].get<std::vector<double>>();
    ASSERT_EQ(by_class.size(), 4u);
    EXPECT_EQ(by_class[2], seconds) << drop;
    EXPECT_EQ(by_class[0] + by_class[1] + by_class[3], 0.0) << drop;
  }
}

}  // namespace
}  // namespace clogsim
