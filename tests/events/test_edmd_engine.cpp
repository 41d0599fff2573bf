// Unit tests of the event-driven engine on small scenes with analytic answers.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>

#include "events/edmd_engine.hpp"
#include "tests/events/edmd_test_scenes.hpp"

namespace clogsim {
namespace {

using test::add_disk;
using test::box_scene;
using test::kRo;

constexpr double kG = 9.8;

EdmdSettings validating() {
  EdmdSettings s;
  s.validate = true;
  return s;
}

long long events_of(const EdmdEngine& e, const char* kind) {
  return e.counters()["events"][kind].get<long long>();
}

// A ball dropped on a floor: first impact at sqrt(2h/g); every bounce leaves with e times the
// impact speed, so bounce heights fall by e^2, until the ball is slow enough to sleep.
TEST(EdmdEngine, BallDroppedOnFloor) {
  Scene s = box_scene(1.0, 3.0);
  const double h = 1.0;
  add_disk(s, kRo, Vec2(0.5, kRo + h));
  const double e = s.material.restitution;
  EdmdEngine eng(s, validating());
  const double v0 = std::sqrt(2 * kG * h), t1 = v0 / kG;
  eng.advance(t1 * (1 - 1e-9));
  EXPECT_EQ(events_of(eng, "disk-wall"), 0);
  eng.advance(t1 * (1 + 1e-9));
  EXPECT_EQ(events_of(eng, "disk-wall"), 1);
  // Right after the impact the ball rises at e v0 (minus the few ns of gravity).
  EXPECT_NEAR(eng.state(0).velocity.y(), e * v0, 1e-6);

  double t = t1, u = e * v0, prev_height = h;
  int bounces = 0;
  while (u > 1e-3) {  // well above the sleep speed: free bounces
    const double apex = t + u / kG;
    eng.advance(apex);
    const double height = eng.state(0).position.y() - kRo;
    EXPECT_NEAR(height, u * u / (2 * kG), 1e-12 + 1e-9 * height);
    EXPECT_NEAR(height / prev_height, e * e, 1e-6) << "bounce " << bounces;
    prev_height = height;
    t += 2 * u / kG;
    u *= e;
    ++bounces;
  }
  EXPECT_GE(bounces, 3);
  eng.advance(t + 1.0);
  EXPECT_TRUE(eng.asleep(0));
  EXPECT_NEAR(eng.state(0).position.y(), kRo, 1e-9);
  const long long events = eng.counters()["events_total"].get<long long>();
  EXPECT_LT(events, 30);
  const Vec2 rest = eng.state(0).position;
  eng.advance(t + 10.0);
  EXPECT_EQ(eng.state(0).position, rest);  // stays put, bit for bit
  EXPECT_EQ(eng.counters()["events_total"].get<long long>(), events);
}

// The cell grid's rows are 2 R (1 + 1e-6) high from the scene's lowest point less one row
// (edmd_setup.cpp). A disk at rest exactly on a row boundary, linked to the cell above, used to
// fall through the floor: its downward crossing was at t = 0, which was refused, so it never left
// the cell above and never saw the floor's cell.
TEST(EdmdEngine, ADiskOnACellBoundaryLandsOnTheFloor) {
  const double r = 0.5, row = 2.0 * r * (1.0 + 1e-6);
  for (const double y : {row, std::nextafter(row, 0.0), std::nextafter(row, 2.0), 2.0 * row}) {
    Scene s;
    s.walls.push_back({{Vec2(-1, 0), Vec2(1, 0)}, false});
    add_disk(s, r, Vec2(0.0, y));
    EdmdEngine eng(s, validating());
    eng.advance(1.0);
    EXPECT_NEAR(eng.state(0).position.y(), r, 1e-6) << "dropped from y = " << y;
    EXPECT_GE(events_of(eng, "disk-wall"), 1);
  }
}

// A disk bouncing between two walls where its contact with one of them falls within ulps of a cell
// boundary: the bounce reverses it right after (or before) the crossing, with its centre on the
// boundary or an ulp beyond it. It used to stay linked to the cell it had left and fly through
// the other wall (2 of 12 such disks).
TEST(EdmdEngine, ABounceOnACellBoundaryKeepsTheDiskBetweenTheWalls) {
  const double r = 0.5, side = 2.0 * r * (1.0 + 1e-6);
  const double boundary = -side + 3.0 * side;  // the grid starts one cell below x = 0
  int runs = 0;
  for (int ulps = -2; ulps <= 2; ++ulps) {
    double contact = boundary;
    for (int k = 0; k < std::abs(ulps); ++k) contact = std::nextafter(contact, ulps * 10.0);
    for (const double speed : {108.28444469894649, 250.5, 777.125}) {
      for (const double x0 : {0.6, 1.2, 1.745604016598802}) {
        Scene s;
        s.gravity = Vec2::Zero();
        s.material.restitution = 1.0;
        s.material.friction = 0.0;
        s.walls.push_back({{Vec2(0, -1), Vec2(0, 1)}, false});
        s.walls.push_back({{Vec2(contact + r, -1), Vec2(contact + r, 1)}, false});
        add_disk(s, r, Vec2(x0, 0.0), Vec2(speed, 0.0));
        EdmdEngine eng(s, validating());
        eng.advance(0.5);
        const double x = eng.state(0).position.x();
        EXPECT_TRUE(x >= r * (1 - 1e-9) && x <= contact * (1 + 1e-15))
            << "x = " << x << ", contact " << ulps << " ulps from the boundary, v = " << speed
            << ", x0 = " << x0;
        ++runs;
      }
    }
  }
  EXPECT_EQ(runs, 45);
}

// Two disks head-on without gravity: momentum conserved, the energy lost is (1 - e^2) of the
// kinetic energy of the relative motion.
TEST(EdmdEngine, HeadOnCollision) {
  Scene s;
  s.gravity = Vec2::Zero();
  s.material.friction = 0.5;
  const double r1 = kRo, r2 = 0.4 * kRo;
  add_disk(s, r1, Vec2(0.0, 0.0), Vec2(1.0, 0.0));
  add_disk(s, r2, Vec2(0.5, 0.0), Vec2(-0.3, 0.0));
  EdmdEngine eng(s, validating());
  const double m1 = s.disks[0].mass, m2 = s.disks[1].mass;
  const Vec2 p0 = m1 * s.initial[0].velocity + m2 * s.initial[1].velocity;
  const double e0 = eng.energy();
  const double gap = 0.5 - r1 - r2, t_hit = gap / 1.3;
  eng.advance(t_hit * (1 - 1e-9));
  EXPECT_EQ(events_of(eng, "disk-disk"), 0);
  eng.advance(1.0);
  EXPECT_EQ(events_of(eng, "disk-disk"), 1);
  const Vec2 p1 = m1 * eng.state(0).velocity + m2 * eng.state(1).velocity;
  EXPECT_NEAR((p1 - p0).norm(), 0.0, 1e-15);
  const double mu = m1 * m2 / (m1 + m2), e = s.material.restitution;
  const double loss = (1 - e * e) * 0.5 * mu * 1.3 * 1.3;
  EXPECT_NEAR(e0 - eng.energy(), loss, 1e-14);
  EXPECT_NEAR(eng.state(0).velocity.x() - eng.state(1).velocity.x(), -e * 1.3, 1e-14);
  EXPECT_EQ(eng.state(0).omega, 0.0);
}

// A disk at rest on a floor falls asleep at once and never moves.
TEST(EdmdEngine, RestingDiskSleepsAndStaysPut) {
  Scene s = box_scene(1.0, 1.0);
  add_disk(s, kRo, Vec2(0.3, kRo));
  EdmdEngine eng(s, validating());
  eng.advance(5.0);
  EXPECT_TRUE(eng.asleep(0));
  EXPECT_EQ(eng.state(0).position, Vec2(0.3, kRo));
  EXPECT_LE(eng.counters()["events_total"].get<long long>(), 2);
}

// A disk touching the floor with a subnormal approach speed (1e-320 m/s): the lift's restitution
// v_min / approach would overflow to infinity and the rule give NaN; the disk must leave with the
// lift's speed instead, its energy finite, and the audit flag nothing.
TEST(EdmdEngine, LiftFromAVanishingApproachStaysFinite) {
  Scene s = box_scene(1.0, 1.0);
  add_disk(s, kRo, Vec2(0.3, kRo), Vec2(0.0, -1e-320));
  EdmdSettings set = validating();
  set.sleep_speed = 0.0;  // keep it awake, hopping on the lift
  EdmdEngine eng(s, set);
  eng.advance(1e-5);  // one collision, then part of the hop (~2e-4 s)
  EXPECT_EQ(events_of(eng, "disk-wall"), 1);
  EXPECT_EQ(eng.counters()["lifts"].get<long long>(), 1);
  EXPECT_EQ(eng.counters()["energy_gains"].get<long long>(), 0);
  const DiskState d = eng.state(0);
  ASSERT_TRUE(std::isfinite(d.velocity.y()));
  EXPECT_NEAR(d.velocity.y(), set.lift_speed - kG * 1e-5, 1e-12);
  EXPECT_EQ(d.velocity.x(), 0.0);
  EXPECT_NEAR(d.position.y(), kRo + set.lift_speed * 1e-5 - 0.5 * kG * 1e-10, 1e-15);
}

// A disk on an incline (friction 0.5 > tan(theta)/3) rolls without slipping: a = (2/3) g
// sin(theta). The engine has no sustained contact: the disk chatters down the slope with period ~tc
// (the lift of edmd_engine.cpp), and the mean acceleration follows.
TEST(EdmdEngine, DiskRollsDownIncline) {
  const double theta = 0.3;
  Scene s;
  const Vec2 dir(std::cos(theta), -std::sin(theta));  // down the slope
  const Vec2 nrm(std::sin(theta), std::cos(theta));   // out of the slope
  s.walls.push_back({{Vec2(0, 0), Vec2(0, 0) + 10.0 * dir}, false});
  const Vec2 p0 = 0.5 * dir + kRo * nrm;
  add_disk(s, kRo, p0);
  EdmdEngine eng(s, EdmdSettings{});
  const double t = 0.2;
  eng.advance(t);
  const double travelled = (eng.state(0).position - p0).dot(dir);
  const double expected = 0.5 * (2.0 / 3.0) * kG * std::sin(theta) * t * t;
  EXPECT_NEAR(travelled / expected, 1.0, 0.02);
  const double off = (eng.state(0).position - p0).dot(nrm);
  EXPECT_LT(std::abs(off), 1e-6);  // stays on the slope
  // Rolling: the rim speed matches the speed along the slope.
  const DiskState st = eng.state(0);
  EXPECT_NEAR(-st.omega * kRo / st.velocity.dot(dir), 1.0, 0.05);
  std::printf("incline: travelled/expected = %.4f, events %lld\n", travelled / expected,
              eng.counters()["events_total"].get<long long>());
}

// A disk falling fast along a vertical wall and drifting into it at 1e-8 m/s: the collision is
// executed when the gap closes. The recheck before execution measures the distance the gap closes
// (normal speed), not the path length (0.3 m/s of sliding): it used to reject this contact once
// per ~1e-9 s of simulated time for ever (6e8 rejected events in the experiment).
TEST(EdmdEngine, FastSlideAlongWallCollides) {
  // The silo's side walls are at x = -0.5 and 0.5; small disks there rejected all the time.
  const double r = 0.4 * kRo;
  long long rejected = 0, collisions = 0, events = 0;
  for (int k = 0; k < 8; ++k) {
    Scene s;
    s.walls.push_back({{Vec2(-0.5, 0.0), Vec2(-0.5, 3.0)}, false});
    s.walls.push_back({{Vec2(0.5, 3.0), Vec2(0.5, 0.0)}, false});
    const double side = k % 2 == 0 ? -1.0 : 1.0;
    const double x = side * (0.5 - r) * (1.0 - k * 1e-15);
    add_disk(s, r, Vec2(x, 2.0 - 0.1 * k), Vec2(side * 1.8e-8, -0.31));
    EdmdEngine eng(s, validating());
    eng.advance(1e-3);
    rejected += eng.counters()["rejected"].get<long long>();
    collisions += events_of(eng, "disk-wall");
    events += eng.counters()["events_total"].get<long long>();
    EXPECT_LE(eng.state(0).velocity.x() * side, 0.0) << k;  // bounced off the wall (or touching)
  }
  std::printf("fast slides: %lld events, %lld wall collisions, %lld rejected\n", events, collisions,
              rejected);
  EXPECT_GE(collisions, 8);
  EXPECT_LE(rejected, 16);
  EXPECT_LE(events, 100);
}

// The centre crossing the exit line stops advance at the analytic time; it is reported once,
// and again after place_disk.
TEST(EdmdEngine, ExitEvent) {
  Scene s;
  s.exit_line = 0.0;
  add_disk(s, kRo, Vec2(0.0, 2.0));
  add_disk(s, kRo, Vec2(1.0, 3.0), Vec2(0.0, 1.0));
  EdmdEngine eng(s, validating());
  auto out = eng.advance(10.0);
  ASSERT_EQ(out, std::vector<int>{0});
  EXPECT_NEAR(eng.time(), std::sqrt(2 * 2.0 / kG), 1e-14);
  EXPECT_NEAR(eng.state(0).position.y(), 0.0, 1e-14);
  // disk 1: y = 3 + t - g t^2 / 2 = 0
  const double t1 = (1.0 + std::sqrt(1.0 + 2 * kG * 3.0)) / kG;
  out = eng.advance(10.0);
  ASSERT_EQ(out, std::vector<int>{1});
  EXPECT_NEAR(eng.time(), t1, 1e-14);
  out = eng.advance(10.0);
  EXPECT_TRUE(out.empty());  // both below, both reported
  EXPECT_EQ(eng.time(), 10.0);
  eng.place_disk(0, Vec2(0.0, 1.0));
  out = eng.advance(20.0);
  ASSERT_EQ(out, std::vector<int>{0});
  EXPECT_NEAR(eng.time(), 10.0 + std::sqrt(2 * 1.0 / kG), 1e-13);
  // A disk placed below the line is reported at once.
  eng.place_disk(1, Vec2(1.0, -1.0));
  const double now = eng.time();
  out = eng.advance(20.0);
  ASSERT_EQ(out, std::vector<int>{1});
  EXPECT_EQ(eng.time(), now);
}

TEST(EdmdEngine, RejectsInvalidScenes) {
  {
    Scene s;
    add_disk(s, kRo, Vec2(0, 0));
    add_disk(s, kRo, Vec2(0.1, 0));
    EXPECT_THROW(EdmdEngine(s, EdmdSettings{}), std::invalid_argument);
  }
  {
    Scene s;
    add_disk(s, kRo, Vec2(0, 0));
    s.disks[0].radius = 0.0;
    EXPECT_THROW(EdmdEngine(s, EdmdSettings{}), std::invalid_argument);
  }
  {
    Scene s;
    s.periodic = Vec2(1.0, 1.0);
    add_disk(s, 0.05, Vec2(1.2, 0.5));
    EXPECT_THROW(EdmdEngine(s, EdmdSettings{}), std::invalid_argument);
  }
  {
    Scene s = box_scene(1.0, 1.0);
    add_disk(s, kRo, Vec2(0.5, 0.5 * kRo));  // through the floor
    EXPECT_THROW(EdmdEngine(s, EdmdSettings{}), std::invalid_argument);
  }
  {
    Scene s;
    add_disk(s, kRo, Vec2(0, 0));
    s.initial.pop_back();
    EXPECT_THROW(EdmdEngine(s, EdmdSettings{}), std::invalid_argument);
  }
  {
    Scene s;
    add_disk(s, kRo, Vec2(0, 0));
    s.exit_line = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(EdmdEngine(s, EdmdSettings{}), std::invalid_argument);
  }
  {
    Scene s;
    add_disk(s, kRo, Vec2(0, 0));
    EdmdSettings bad;
    bad.cell_factor = 0.5;
    EXPECT_THROW(EdmdEngine(s, bad), SettingsError);
  }
}

// Without sleeping, the lift and the TC model a dropped ball collapses (infinitely many bounces in
// finite time, then contact at t = 0 forever): the stall guard must throw, not hang.
// The message of the stall guard's error when `eng` advances to `until`, or "" if none.
std::string stall_message(EdmdEngine& eng, double until) {
  try {
    eng.advance(until);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(EdmdEngine, StallGuardThrows) {
  Scene s = box_scene(1.0, 1.0);
  add_disk(s, kRo, Vec2(0.5, kRo + 0.1));
  EdmdSettings set;
  set.sleep_speed = 0.0;
  set.tc = 0.0;
  set.lift_speed = 0.0;
  set.stall_events = 1000;
  EdmdEngine eng(s, set);
  const std::string msg = stall_message(eng, 10.0);
  EXPECT_NE(msg.find("stalled"), std::string::npos) << "no stall detected: " << msg;
  EXPECT_NE(msg.find("disk 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("inelastic collapse"), std::string::npos) << msg;
}

// A disk of 1e-5 m at 2e5 m/s, elastic, in a 1 m box: after 8 ms one ulp of the clock (1.7e-18 s)
// moves it 3.4e-8 of its radius, beyond the gap the recheck accepts (1e-8), and the recheck
// rejects its wall contact for ever. The stall guard must name that cause, not a collapse.
TEST(EdmdEngine, StallOfADiskTooFastForTheClockNamesTheSpeed) {
  Scene s = box_scene(1.0, 1.0);
  s.walls.push_back({{Vec2(0, 1), Vec2(1, 1)}, false});
  s.material.restitution = 1.0;
  add_disk(s, 1e-5, Vec2(0.5, 0.5), Vec2(2e5, 7e4));
  // Not validated (the sanitizer build's default): one ulp of the clock (2e-19 s at t = 2e-3 s)
  // moves this disk 4e-14 m, beyond 1e-9 of its radius, so the overlap check fires first; that
  // the clock cannot time its contacts is what the stall message is to say.
  EdmdSettings set;
  set.validate = false;
  EdmdEngine eng(s, set);
  const std::string msg = stall_message(eng, 2.0);
  EXPECT_NE(msg.find("stalled"), std::string::npos) << "no stall detected: " << msg;
  EXPECT_NE(msg.find("too fast for its contacts to be timed"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("inelastic collapse"), std::string::npos) << msg;
}

// The crash barrier's "instant" is a setting: a ball on a floor, with sleeping off, settles into
// the lift's hops (period 2 lift_speed / g = 2e-4 s). With the default instant_time (1e-12 s)
// they are separate collisions and never jam; with instant_time = 1e-3 s every hop counts as
// "the same instant", so the barrier stops the ball (a jam) after instant_collisions of them.
TEST(EdmdEngine, InstantTimeSetsTheCrashBarrierWindow) {
  for (const double window : {1e-12, 1e-3}) {
    Scene s = box_scene(1.0, 1.0);
    add_disk(s, kRo, Vec2(0.5, kRo + 0.01));
    EdmdSettings set = validating();
    set.sleep_speed = 0.0;
    set.instant_time = window;
    EdmdEngine eng(s, set);
    eng.advance(1.0);
    const long long jams = eng.counters()["jams"].get<long long>();
    if (window < 1e-6)
      EXPECT_EQ(jams, 0);
    else
      EXPECT_GT(jams, 0);
    // The audit covers the jams too: a stop plus the lift's hop adds nothing beyond the lift.
    EXPECT_EQ(eng.counters()["energy_gains"].get<long long>(), 0);
    EXPECT_GT(eng.counters()["lifts"].get<long long>(), 1000);  // hopping, in both cases
    EXPECT_NEAR(eng.state(0).position.y(), kRo, 1e-6);
  }
  EdmdSettings bad;
  bad.instant_time = -1.0;
  EXPECT_THROW(bad.validate_settings(), SettingsError);
}

// With instant_time = 1e-3 s the lift's hops jam, and a disk still jammed after twice
// instant_collisions of them is forced asleep without the support test. On a floor the support
// test puts it to sleep first; on a slope it could only slide down, the forced sleep freezes it
// there, and the counter "forced_sleeps_unsupported" says so. How long it stays frozen is counted
// too: the disk-seconds grow with the time asleep, and end at the kick that wakes it, where the
// support test still would not hold it.
TEST(EdmdEngine, AForcedSleepTheSupportTestWouldNotHoldIsCounted) {
  for (const double theta : {0.0, 0.3}) {
    Scene s;
    s.material.friction = 0.1;  // below tan 0.3: on the slope it slides
    const Vec2 dir(std::cos(theta), -std::sin(theta)), nrm(std::sin(theta), std::cos(theta));
    s.walls.push_back({{Vec2(0, 0), 10.0 * dir}, false});
    add_disk(s, kRo, 0.5 * dir + kRo * nrm);
    EdmdSettings set;
    set.instant_time = 1e-3;
    EdmdEngine eng(s, set);
    eng.advance(0.5);
    const auto c = eng.counters();
    EXPECT_EQ(c["forced_sleeps"].get<long long>(), theta > 0.0 ? 1 : 0) << "theta " << theta;
    EXPECT_EQ(c["forced_sleeps_unsupported"].get<long long>(), theta > 0.0 ? 1 : 0)
        << "theta " << theta;
    EXPECT_EQ(c["asleep_now"].get<long long>(), 1) << "theta " << theta;
    const double frozen = c["forced_sleeps_unsupported_seconds"].get<double>();
    if (theta == 0.0) {
      EXPECT_EQ(frozen, 0.0);
      continue;
    }
    EXPECT_GT(frozen, 0.0);
    EXPECT_LT(frozen, 0.5);
    eng.advance(0.7);
    EXPECT_NEAR(eng.counters()["forced_sleeps_unsupported_seconds"].get<double>(), frozen + 0.2,
                1e-12);
    eng.apply_impulses({Vec2::Zero()});  // wakes nothing: nothing counted
    EXPECT_EQ(eng.counters()["forced_sleeps_unsupported_until_kick"].get<long long>(), 0);
    EXPECT_TRUE(eng.asleep(0));
    eng.apply_impulses({Vec2(0.0, 1e-6)});
    const auto k = eng.counters();
    // Closed by the wake, not only summed up to now by counters():
    const nlohmann::json saved = eng.save_state()["forced_unsupported_frozen"];
    EXPECT_EQ(saved["since"][0].get<double>(), -1.0);
    EXPECT_NEAR(saved["seconds"].get<double>(), frozen + 0.2, 1e-12);
    EXPECT_EQ(k["asleep_now"].get<long long>(), 0);
    EXPECT_EQ(k["forced_sleeps_unsupported_until_kick"].get<long long>(), 1);
    EXPECT_EQ(k["forced_sleeps_unsupported_at_kick"].get<long long>(), 1);
    EXPECT_NEAR(k["forced_sleeps_unsupported_seconds"].get<double>(), frozen + 0.2, 1e-12);
    EXPECT_EQ(k["forced_sleeps_unsupported_longest"].get<double>(),
              k["forced_sleeps_unsupported_seconds"].get<double>());  // one sleep
  }
}

// Validate mode fails loudly with the event after which something overlaps. A disk put (by
// place_disk, which checks nothing) 0.1 mm into a sleeper from above (it hits it at once), beside
// it on the floor (it hits only the floor: the sleeper has no event, and is found from the moving
// disk), or into the floor, is caught after the next event, which names both; without validate
// mode the same run goes on.
TEST(EdmdEngine, ValidateModeNamesTheEventAfterWhichDisksOverlap) {
  enum Where { kAbove, kBeside, kIntoTheFloor };
  for (const Where where : {kAbove, kBeside, kIntoTheFloor})
    for (const bool validate : {true, false}) {
      Scene s = box_scene(1.0, 1.0);
      add_disk(s, kRo, Vec2(0.3, kRo));
      add_disk(s, kRo, Vec2(0.7, kRo));
      EdmdSettings set;
      set.validate = validate;
      EdmdEngine eng(s, set);
      eng.advance(1.0);
      ASSERT_TRUE(eng.asleep(0));
      const Vec2 at = where == kAbove    ? Vec2(0.3, 3.0 * kRo - 1e-4)
                      : where == kBeside ? Vec2(0.3 + 2.0 * kRo - 1e-4, kRo)
                                         : Vec2(0.7, kRo - 1e-4);
      eng.place_disk(1, at);
      if (!validate) {
        EXPECT_NO_THROW(eng.advance(1.1));
        continue;
      }
      try {
        eng.advance(1.1);
        ADD_FAILURE() << "no overlap found, case " << where;
      } catch (const std::logic_error& e) {
        const std::string what = e.what();
        if (where == kIntoTheFloor)
          EXPECT_NE(what.find("disk 1 overlaps wall"), std::string::npos) << what;
        else
          EXPECT_TRUE(what.find("disks 0 and 1 overlap by") != std::string::npos ||
                      what.find("disks 1 and 0 overlap by") != std::string::npos)
              << what;
        EXPECT_NE(what.find(" after "), std::string::npos) << what;
      }
    }
}

// A stack of two on a removable lid: it sleeps; removing the lid wakes both (cascade) and they
// fall.
TEST(EdmdEngine, RemoveWallWakesTheStack) {
  Scene s;
  s.walls.push_back({{Vec2(-1, 0), Vec2(1, 0)}, true});
  s.walls.push_back({{Vec2(-1, -5), Vec2(1, -5)}, false});
  add_disk(s, kRo, Vec2(0, kRo));
  add_disk(s, kRo, Vec2(0, 3 * kRo));
  EdmdEngine eng(s, validating());
  eng.advance(1.0);
  EXPECT_TRUE(eng.asleep(0));
  EXPECT_TRUE(eng.asleep(1));
  EXPECT_THROW(eng.remove_wall(1), std::invalid_argument);
  eng.remove_wall(0);
  EXPECT_FALSE(eng.asleep(0));
  EXPECT_FALSE(eng.asleep(1));
  eng.advance(1.2);
  EXPECT_NEAR(eng.state(0).position.y(), kRo - 0.5 * kG * 0.04, 1e-12);
  EXPECT_NEAR(eng.state(1).position.y(), 3 * kRo - 0.5 * kG * 0.04, 1e-12);
  eng.advance(5.0);
  EXPECT_TRUE(eng.asleep(0));
  EXPECT_TRUE(eng.asleep(1));
  EXPECT_NEAR(eng.state(1).position.y(), -5 + 3 * kRo, 1e-9);
}

// Moving the bottom disk of a sleeping stack away wakes the one on top, which falls.
TEST(EdmdEngine, PlaceDiskWakesWhatItSupported) {
  Scene s = box_scene(2.0, 2.0);
  add_disk(s, kRo, Vec2(0.5, kRo));
  add_disk(s, kRo, Vec2(0.5, 3 * kRo));
  EdmdEngine eng(s, validating());
  eng.advance(1.0);
  ASSERT_TRUE(eng.asleep(1));
  eng.place_disk(0, Vec2(1.5, kRo));
  EXPECT_FALSE(eng.asleep(1));
  eng.advance(3.0);
  EXPECT_TRUE(eng.asleep(1));
  EXPECT_NEAR(eng.state(1).position.y(), kRo, 1e-9);
}

// The wake cascade wakes only the sleepers that lose their support: kicking the top disk of a
// sleeping stack of three sideways wakes it alone (the two below are still supported by the
// floor); kicking the bottom one wakes the two resting on it.
TEST(EdmdEngine, WakeCascadeGoesUpNotDown) {
  for (const int kicked : {2, 1, 0}) {
    Scene s = box_scene(2.0, 2.0);
    for (int k = 0; k < 3; ++k) add_disk(s, kRo, Vec2(0.5, (2 * k + 1) * kRo));
    EdmdEngine eng(s, validating());
    eng.advance(1.0);
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(eng.asleep(k)) << k;
    std::vector<Vec2> j(3, Vec2::Zero());
    j[kicked] = Vec2(0.5 * s.disks[kicked].mass, 0.0);  // 0.5 m/s to the right
    eng.apply_impulses(j);
    EXPECT_EQ(eng.counters()["wakes"].get<long long>(), 3 - kicked) << "kicked " << kicked;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(eng.asleep(k), k < kicked) << "kicked " << kicked;
    EXPECT_NO_THROW(eng.advance(3.0)) << "kicked " << kicked;  // validate mode: no overlaps
  }
}

// A kick is an impulse at the centre: each disk's velocity changes by J / m, its own mass (an
// original and an added disk of r = 0.4, in flight and asleep on the floor), its spin not at all,
// and a disk given no impulse keeps its velocity bit for bit.
TEST(EdmdEngine, ImpulsesChangeEachVelocityByJOverItsOwnMass) {
  Scene s = box_scene(2.0, 2.0);
  add_disk(s, kRo, Vec2(0.3, 1.0), Vec2(0.2, 0.1), 3.0);          // in flight, spinning
  add_disk(s, 0.4 * kRo, Vec2(0.9, 1.2), Vec2(-0.1, 0.0), -5.0);  // in flight, added size
  add_disk(s, 0.4 * kRo, Vec2(1.5, 0.4 * kRo));                   // on the floor
  add_disk(s, kRo, Vec2(1.2, 1.5), Vec2(0.05, 0.0));              // no impulse
  EdmdEngine eng(s, validating());
  eng.advance(0.1);
  ASSERT_TRUE(eng.asleep(2));
  std::vector<DiskState> before;
  for (int k = 0; k < 4; ++k) before.push_back(eng.state(k));
  const std::vector<Vec2> j = {Vec2(3e-5, -1e-5), Vec2(-2e-5, 4e-5), Vec2(1e-5, 2e-5),
                               Vec2::Zero()};
  eng.apply_impulses(j);
  for (int k = 0; k < 4; ++k) {
    const DiskState after = eng.state(k);
    const Vec2 expected = before[k].velocity + j[k] / s.disks[k].mass;
    EXPECT_NEAR((after.velocity - expected).norm(), 0.0, 1e-15) << "disk " << k;
    EXPECT_EQ(after.omega, before[k].omega) << "disk " << k;
    EXPECT_EQ(after.position, before[k].position) << "disk " << k;
  }
  EXPECT_EQ(eng.state(3).velocity, before[3].velocity);
  EXPECT_FALSE(eng.asleep(2));  // kicked awake
}

// A fast disk hitting a sleeper wakes it: momentum goes into the sleeper.
TEST(EdmdEngine, FastImpactWakesSleeper) {
  Scene s = box_scene(2.0, 2.0);
  add_disk(s, kRo, Vec2(0.5, kRo));
  add_disk(s, kRo, Vec2(1.5, kRo + 0.01));
  EdmdEngine eng(s, validating());
  eng.advance(1.0);
  ASSERT_TRUE(eng.asleep(0));
  eng.place_disk(1, Vec2(1.5, kRo + 1e-6));
  eng.advance(1.5);
  ASSERT_TRUE(eng.asleep(1));
  std::vector<Vec2> j(2, Vec2::Zero());
  j[1] = Vec2(-0.5 * s.disks[1].mass, 0.0);  // 0.5 m/s to the left
  eng.apply_impulses(j);
  EXPECT_FALSE(eng.asleep(1));
  eng.advance(1.5 + 4.0);
  EXPECT_LT(eng.state(0).position.x(), 0.5);  // pushed left
  EXPECT_GT(eng.counters()["wakes"].get<long long>(), 0);
}

// A slow disk touching a sleeper sees an immovable body: the sleeper stays put.
TEST(EdmdEngine, SlowImpactLeavesSleeperAsleep) {
  Scene s = box_scene(2.0, 2.0);
  add_disk(s, kRo, Vec2(0.5, kRo));
  s.material.friction = 0.0;  // friction would stop the slider (mu g = 4.9 m/s^2) before contact
  add_disk(s, kRo, Vec2(0.5 + 2 * kRo + 1e-7, kRo), Vec2(-2e-4, 0.0));
  EdmdEngine eng(s, validating());
  eng.advance(0.0);
  eng.advance(1.0);
  EXPECT_TRUE(eng.asleep(0));
  EXPECT_EQ(eng.state(0).position, Vec2(0.5, kRo));
  EXPECT_GT(eng.state(1).position.x(), 0.5 + 2 * kRo);
}

// TC model with a speed condition: A runs into B, which touches C. B hits C right after (within
// tc): the TC model makes that collision elastic, unless its approach speed is above tc_speed.
TEST(EdmdEngine, TcSpeedLimitsTheTcModel) {
  auto elastic_tc = [](double tc_speed) {
    Scene s;
    s.gravity = Vec2::Zero();
    s.material.restitution = 0.1;
    s.material.friction = 0.0;
    add_disk(s, 0.1, Vec2(0.0, 0.0), Vec2(1.0, 0.0));
    add_disk(s, 0.1, Vec2(0.5, 0.0));
    add_disk(s, 0.1, Vec2(0.7 + 1e-12, 0.0));
    EdmdSettings set;
    set.tc = 1e-6;
    set.tc_speed = tc_speed;
    EdmdEngine eng(s, set);
    eng.advance(1.0);
    return eng.counters()["elastic_tc"].get<long long>();
  };
  EXPECT_GE(elastic_tc(0.0), 1);   // no speed condition
  EXPECT_GE(elastic_tc(10.0), 1);  // approach speeds are below 1 m/s
  EXPECT_EQ(elastic_tc(1e-9), 0);  // every approach is faster than 1e-9 m/s
}

// A stop request makes advance() return early, at a consistent time before t_end; without it the
// same engine goes on to t_end.
TEST(EdmdEngine, StopFlagEndsAdvanceEarly) {
  Scene s = box_scene(1.0, 1.0);
  add_disk(s, kRo, Vec2(0.5, 0.5));
  EdmdEngine eng(s, EdmdSettings{});
  std::atomic<bool> stop{true};
  eng.set_stop_flag(&stop);
  EXPECT_TRUE(eng.advance(1.0).empty());
  EXPECT_EQ(eng.time(), 0.0);
  EXPECT_EQ(eng.counters()["events_total"].get<long long>(), 0);
  stop = false;
  eng.advance(1.0);
  EXPECT_EQ(eng.time(), 1.0);
  EXPECT_GT(eng.counters()["events_total"].get<long long>(), 0);
}

TEST(EdmdEngine, SettingsAndCounters) {
  Scene s = box_scene(1.0, 1.0);
  add_disk(s, kRo, Vec2(0.5, 0.5));
  EdmdEngine eng(s, EdmdSettings{});
  const auto j = eng.settings();
  EXPECT_TRUE(j.contains("edmd"));
  EXPECT_EQ(j["edmd"]["tc"].get<double>(), EdmdSettings{}.tc);
  EXPECT_EQ(j["edmd"]["validate"].get<bool>(), kValidateByDefault);
  const auto c = eng.counters();
  EXPECT_TRUE(c["events"].contains("disk-disk"));
  EXPECT_EQ(eng.name(), "edmd");
}

}  // namespace
}  // namespace clogsim
