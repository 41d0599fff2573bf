// A ball dropped on a floor from height h (no spin): it hits the floor at t_1 = sqrt(2 h / g) with
// speed v0 = sqrt(2 g h) and leaves every impact with e times the impact speed, so impact k is at
//   t_k = t_1 + (2 v0 / g) (e + e^2 + ... + e^(k-1)),
// the apex after impact k is h_k = e^(2k) h (heights fall by e^2, flight times 2 e^k v0 / g by e),
// and the ball comes to rest at t_inf = t_1 (1 + e) / (1 - e). A vertical impact has no tangential
// contact velocity, so friction changes nothing.
//
// EDMD follows this exactly until the bounces reach the scale of its collapse remedies: the lift
// (after a collision with an immovable body the disk leaves at >= edmd.lift_speed = 1e-3 m/s) and
// sleeping (slower than edmd.sleep_speed = 1e-3 m/s and supported: frozen). The comparison of the
// bounces stops at take-off speeds below kCompareSpeed = 20 x those speeds (apex 2e-5 m, 400 times
// the lift's hop); beyond it only the rest time and the final state are checked.
//
// Time series (impact times, apexes) come from the library, sampled every step of Box2D and every
// 50 us of EDMD (the flights compared last at least 0.4 ms for e >= 0.1): right after a
// bounce the state (y, vy) gives, by free flight, the take-off speed u = sqrt(vy^2 + 2 g (y - y_c))
// and the impact time t - (u - vy) / g, with y_c = R + the engine's wall skin (Box2D's edges are
// 1 cm thick). The apex and the final state also come from `clogsim simulate`.
#include <cmath>
#include <cstdio>

#include "validation/mechanics/mechanics.hpp"

namespace clogsim::mechanics {
namespace {

constexpr double kSampleBox2D = 1e-3;   // [s] sampling of the library runs: Box2D's step
constexpr double kSampleEdmd = 5e-5;    // [s] and finer for EDMD (a flight of 2e-3 m/s: 0.4 ms)
constexpr double kCompareSpeed = 0.02;  // [m/s] compare bounces that leave faster than this
constexpr double kSleepSpeed = 1e-3;    // edmd.sleep_speed (EdmdSettings default)
constexpr double kBounceDetect = 1e-4;  // [m/s] an upward speed after a downward one: a bounce

struct Flight {
  double impact_time;
  double takeoff_speed;
  long long wall_collisions;  // EDMD's disk-wall counter when the bounce was seen (-1: Box2D)
};

struct BallRun {
  std::vector<Flight> flights;
  double rest_time = 0.0;  // from here on the apex is below kSleepSpeed^2 / 2 g = 5e-8 m
};

BallRun record(Engine& engine, double radius, double g, double until, double sample) {
  BallRun run;
  const double yc = radius + engine.wall_skin();
  double prev_vy = 0.0, last_moving = 0.0;
  for (long long k = 1; k * sample <= until + 1e-12; ++k) {
    const double t = k * sample;
    engine.advance(t);
    const DiskState s = engine.state(0);
    const double vy = s.velocity.y();
    const double height = s.position.y() - yc + vy * vy / (2 * g);  // of this flight's apex
    if (height >= kSleepSpeed * kSleepSpeed / (2 * g)) last_moving = t;
    if (prev_vy < 0.0 && vy > kBounceDetect) {
      const double u = std::sqrt(vy * vy + 2 * g * std::max(0.0, s.position.y() - yc));
      const auto c = engine.counters();
      const long long walls = c.contains("events") ? c["events"]["disk-wall"].get<long long>() : -1;
      run.flights.push_back({t - (u - vy) / g, u, walls});
    }
    prev_vy = vy;
  }
  run.rest_time = last_moving + sample;
  return run;
}

int check_scene(const Setup& setup, const std::string& file) {
  const Scene scene = load_scene(setup, file);
  const double g = scene.gravity.norm(), e = scene.material.restitution;
  const double radius = scene.disks[0].radius, h = scene.initial[0].position.y() - radius;
  const double v0 = std::sqrt(2 * g * h), t1 = v0 / g;
  const double t_rest = t1 * (1 + e) / (1 - e), until = std::ceil(t_rest) + 1.0;

  auto edmd = make_engine("edmd", scene), box2d = make_engine("box2d", scene);
  const BallRun re = record(*edmd, radius, g, until, kSampleEdmd);
  const BallRun rb = record(*box2d, radius, g, until, kSampleBox2D);

  char title[200];
  std::snprintf(title, sizeof title, "ball dropped on a floor: %s (e = %g, mu = %g, h = %g m)",
                file.c_str(), e, scene.material.friction, h);
  Table table(title);
  auto box2d_flight = [&](std::size_t k) -> const Flight* {
    return k < rb.flights.size() ? &rb.flights[k] : nullptr;
  };
  // Impact k (k = 1, 2, ...) arrives with e^(k-1) v0 and leaves with e^k v0.
  double t_impact = t1, arrive = v0;
  std::size_t compared = 0;
  for (int k = 1; arrive >= kCompareSpeed; ++k) {
    const double leave = e * arrive;
    const std::size_t f = k - 1;
    if (f >= re.flights.size()) {
      table.row("impact " + std::to_string(k) + " detected", 1, 0, absolute(0));
      break;
    }
    const Flight* b = box2d_flight(f);
    table.row("impact " + std::to_string(k) + " time [s]", t_impact, re.flights[f].impact_time,
              relative(1e-12), b ? std::optional<double>(b->impact_time) : std::nullopt);
    if (leave >= kCompareSpeed) {
      const double apex = re.flights[f].takeoff_speed * re.flights[f].takeoff_speed / (2 * g);
      std::optional<double> b_apex;
      if (b) b_apex = b->takeoff_speed * b->takeoff_speed / (2 * g);
      table.row("apex " + std::to_string(k) + " height [m]", std::pow(e, 2 * k) * h, apex,
                relative(1e-10), b_apex);
    }
    compared = k;
    t_impact += 2 * leave / g;
    arrive = leave;
  }
  if (compared > 0 && compared <= re.flights.size())
    table.row("disk-wall collisions to impact " + std::to_string(compared),
              static_cast<double>(compared),
              static_cast<double>(re.flights[compared - 1].wall_collisions), absolute(0));
  // At rest: EDMD stops bouncing once a take-off is below the sleep speed; the flights it skips
  // then last at most 2 kSleepSpeed / (g (1 - e)) in all.
  table.row("at rest (apex < 5e-8 m) from [s]", t_rest, re.rest_time,
            absolute(2 * kSleepSpeed / (g * (1 - e)) + 2 * kSampleEdmd), rb.rest_time);

  // Through the binary: the apex after impact 2, and the final state.
  const double t_apex2 = t1 + 2 * e * v0 / g + e * e * v0 / g;
  const auto apex_e = simulate(setup, file, "edmd", t_apex2);
  // Box2D's state lives on its step grid: its apex row is at the grid point nearest t_apex2.
  const double step = box2d->settings()["time_step"].get<double>();
  const auto apex_b = simulate(setup, file, "box2d", std::round(t_apex2 / step) * step);
  const double skin_b = box2d->wall_skin();
  table.row("simulate to apex 2: y - R [m]", std::pow(e, 4) * h,
            disk_state(apex_e, 0).position.y() - radius, relative(1e-10),
            disk_state(apex_b, 0).position.y() - radius - skin_b);
  table.row("simulate to apex 2: vy [m/s]", 0.0, disk_state(apex_e, 0).velocity.y(),
            absolute(1e-12), disk_state(apex_b, 0).velocity.y());
  const auto end_e = simulate(setup, file, "edmd", until);
  const auto end_b = simulate(setup, file, "box2d", until);
  table.row("simulate to " + std::to_string(static_cast<int>(until)) + " s: y - R [m]", 0.0,
            disk_state(end_e, 0).position.y() - radius, absolute(1e-9 * radius),
            disk_state(end_b, 0).position.y() - radius - skin_b);
  table.row("  kinetic energy [J]", 0.0, end_e["kinetic_energy"]["total"].get<double>(),
            absolute(0), end_b["kinetic_energy"]["total"].get<double>());
  // EDMD sleeps at the first impact that leaves slower than the sleep speed.
  const int last_impact =
      static_cast<int>(std::floor(std::log(kSleepSpeed / v0) / std::log(e))) + 1;
  table.row("  disk-wall collisions", last_impact,
            end_e["events"]["events"]["disk-wall"].get<double>(), absolute(0));
  table.row("  asleep", 1, end_e["events"]["asleep_now"].get<double>(), absolute(0));
  table.row("  |binary - library| state", 0.0, largest_difference(end_e, *edmd), absolute(0),
            largest_difference(end_b, *box2d));
  table.note("Box2D heights (y - R) are measured above its contact level y = R + edge_radius (its");
  table.note("floor is 1 cm thick), so its drop is h - 1 cm; its impacts slower than");
  table.note("box2d.restitution_threshold = 1 m/s are perfectly inelastic.");
  table.note("Box2D bounces: " + std::to_string(rb.flights.size()) +
             ", steps: " + std::to_string(end_b["events"]["steps"].get<long long>()) + ".");
  return table.print();
}

}  // namespace
}  // namespace clogsim::mechanics

int main(int argc, char** argv) {
  using namespace clogsim::mechanics;
  const Setup setup = parse_command_line(argc, argv);
  int failed = check_scene(setup, "ball_paper_rough.json");
  failed += check_scene(setup, "ball_bouncy_smooth.json");
  return report_failures(argv[0], failed);
}
