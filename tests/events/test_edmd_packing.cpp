// Integration tests of the event-driven engine on packings in the paper's silo: settling, kicks,
// determinism.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "events/edmd_engine.hpp"
#include "tests/events/edmd_test_scenes.hpp"

namespace clogsim {
namespace {

long long total_events(const EdmdEngine& e) {
  return e.counters()["events_total"].get<long long>();
}

int count_asleep(const EdmdEngine& e, int n) {
  int k = 0;
  for (int i = 0; i < n; ++i) k += e.asleep(i) ? 1 : 0;
  return k;
}

double max_speed(const EdmdEngine& e, int n) {
  double v = 0.0;
  for (int i = 0; i < n; ++i) v = std::max(v, e.state(i).velocity.norm());
  return v;
}

// Largest energy a lift can add (see edmd_engine.cpp): m (2 lift_speed)^2 / 2 per lift.
double lift_energy_bound(const Scene& s, const EdmdSettings& set) {
  double m = 0.0;
  for (const auto& d : s.disks) m = std::max(m, d.mass);
  const double v = 2 * set.lift_speed;
  return 0.5 * m * v * v;
}

// Settle `eng` until every disk sleeps or t_max; check the energy on the way. Returns the time.
double settle(EdmdEngine& eng, const Scene& s, const EdmdSettings& set, double t_max, double dt,
              bool check_energy) {
  const int n = static_cast<int>(s.disks.size());
  double e_prev = eng.energy();
  long long lifts_prev = eng.counters()["lifts"].get<long long>();
  const double lift_e = lift_energy_bound(s, set);
  while (eng.time() < t_max) {
    eng.advance(eng.time() + dt);
    const double e = eng.energy();
    const long long lifts = eng.counters()["lifts"].get<long long>();
    if (check_energy) {
      const double tol = 1e-12 * std::abs(e_prev) + (lifts - lifts_prev) * lift_e;
      EXPECT_LE(e, e_prev + tol) << "energy grew at t = " << eng.time();
    }
    e_prev = e;
    lifts_prev = lifts;
    if (count_asleep(eng, n) == n) break;
  }
  return eng.time();
}

// Disks (30 % of ratio 0.4) dropped into the closed silo with e = 0.1, mu = 0.5, validating
// every event: no overlap ever, bounded events, energy never grows, and everything sleeps.
TEST(EdmdPacking, DenseSettlingValidated) {
  const Scene s = test::silo_scene(40, 0.3, 0.4, 11);
  EdmdSettings set;
  set.validate = true;
  EdmdEngine eng(s, set);
  const auto t0 = std::chrono::steady_clock::now();
  const double t = settle(eng, s, set, 8.0, 0.05, true);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int n = static_cast<int>(s.disks.size());
  std::printf(
      "settling of %d disks: t = %.2f s, %lld events, %d asleep, max speed %.3g m/s, "
      "%.2f s wall\ncounters %s\n",
      n, t, total_events(eng), count_asleep(eng, n), max_speed(eng, n), wall,
      eng.counters().dump().c_str());
  EXPECT_LT(total_events(eng), 20000000);
  EXPECT_EQ(count_asleep(eng, n), n);
  EXPECT_LT(max_speed(eng, n), 1e-3);
}

// A settled packing of 250 original disks (hexagonal, in a box) kicked every 0.1 s with the
// paper's kicks keeps a bounded event rate. Prints the measured rate (events per simulated
// second) and checks that the packing falls asleep again between kicks.
TEST(EdmdPacking, KickedPackingEventRate) {
  const int n = 250;
  const Scene s = test::hex_packing(n, 7, test::kRo);
  EdmdSettings set;
  EdmdEngine eng(s, set);
  settle(eng, s, set, 1.0, 0.1, true);
  ASSERT_EQ(count_asleep(eng, n), n);
  std::mt19937_64 rng(42);
  const long long before = total_events(eng);
  const double t_start = eng.time();
  const int kicks = 20;
  const auto t0 = std::chrono::steady_clock::now();
  int asleep_at_next_kick = 0;
  double e_prev = eng.energy();
  const double lift_e = lift_energy_bound(s, set);
  for (int k = 0; k < kicks; ++k) {
    eng.apply_impulses(test::paper_kick(n, rng));
    const double e_kicked = eng.energy();
    EXPECT_GE(e_kicked, e_prev - 1e-9);
    // Between kicks the mechanical energy (kinetic, rotational, potential) of the packing never
    // rises, in steps of 5 ms, beyond what the lifts in the step may add and round-off: no
    // drift of energy into the packing. (A check against the kick's energy alone would pass
    // while the packing dissipates most of it.)
    double e_step = e_kicked;
    long long lifts_prev = eng.counters()["lifts"].get<long long>();
    for (int step = 1; step <= 20; ++step) {
      eng.advance(eng.time() + 0.005);
      const double e = eng.energy();
      const long long lifts = eng.counters()["lifts"].get<long long>();
      EXPECT_LE(e, e_step + 1e-12 * std::abs(e_step) + (lifts - lifts_prev) * lift_e)
          << "kick " << k << ", step " << step << ": the energy rose by " << e - e_step << " J";
      e_step = e;
      lifts_prev = lifts;
    }
    e_prev = eng.energy();
    asleep_at_next_kick += count_asleep(eng, n);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double sim = eng.time() - t_start;
  const double rate = (total_events(eng) - before) / sim;
  std::printf(
      "kicked packing of %d disks: %.3g events per simulated second, %.3g wall s per "
      "simulated s, mean asleep just before a kick %.1f / %d\ncounters %s\n",
      n, rate, wall / sim, double(asleep_at_next_kick) / kicks, n, eng.counters().dump().c_str());
  EXPECT_LT(rate, 1e7);
  EXPECT_GT(asleep_at_next_kick, kicks * n * 9 / 10);
  // Lifts happened, and no collision added energy beyond its restitution (the energy audit).
  EXPECT_GT(eng.counters()["lifts"].get<long long>(), 1000);
  EXPECT_EQ(eng.counters()["energy_gains"].get<long long>(), 0);
}

// The same scene twice: identical counters, bit-identical final states.
TEST(EdmdPacking, Deterministic) {
  auto run = [] {
    const Scene s = test::silo_scene(30, 0.3, 0.3, 3);
    EdmdSettings set;
    auto eng = std::make_unique<EdmdEngine>(s, set);
    eng->advance(1.0);
    std::mt19937_64 rng(7);
    for (int k = 0; k < 3; ++k) {
      eng->apply_impulses(test::paper_kick(30, rng));
      eng->advance(eng->time() + 0.1);
    }
    eng->remove_wall(SiloShape::kLid);
    eng->advance(eng->time() + 0.2);
    return eng;
  };
  const auto a = run(), b = run();
  EXPECT_EQ(a->counters().dump(), b->counters().dump());
  EXPECT_EQ(a->time(), b->time());
  for (int i = 0; i < 30; ++i) {
    const DiskState sa = a->state(i), sb = b->state(i);
    EXPECT_EQ(sa.position, sb.position) << i;
    EXPECT_EQ(sa.velocity, sb.velocity) << i;
    EXPECT_EQ(sa.angle, sb.angle) << i;
    EXPECT_EQ(sa.omega, sb.omega) << i;
  }
}

}  // namespace
}  // namespace clogsim
