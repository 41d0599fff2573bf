// Newton's cradle: a row of touching equal disks on a line, no gravity, no friction, and one more
// equal disk moving into the row with v0.
//
// Elastic (e = 1): an equal-mass elastic collision swaps the two velocities, so the velocity is
// handed along the row and the last disk leaves with v0, all the others at rest, after N - 1
// collisions, all at the instant of the first impact t_hit = gap / v0.
//
// Inelastic (e < 1), as sequential binary collisions at that same instant (EDMD with
// edmd.tc = 0): each one leaves the struck disk with (1 + e) / 2 of the striker's velocity, so
// the last disk leaves with ((1 + e) / 2)^(N - 1) v0 whatever the order of the rest; the disks
// behind it (slower, and hit again among themselves) share the remaining momentum in an
// order-dependent way. Exact for any order: the last velocity, the total momentum m v0, no
// approaching pair at the end, energy not above m v0^2 / 2. This holds while the last disk is
// not caught up again, as here (e = 0.5, N = 5); at small e the row collapses instead (e = 0.1:
// thousands of collisions in one instant, which EDMD's crash barrier ends by a plastic merge).
//
// Inelastic with the TC model, EDMD's default remedy (here edmd.tc = 1e-7 s; in a touching row,
// whose collisions are all at one instant, any tc > 0 gives the same: checked with 1e-7 and
// 1e-3 s): a collision of a disk that
// collided less than tc ago is elastic, so only the first impact has restitution e and the rest
// of the row is an elastic cradle: the last disk leaves with (1 + e) / 2 v0, the first one's
// (1 - e) / 2 v0 is handed along to disk N - 2, the others stop; 2 N - 3 collisions, kinetic
// energy m v0^2 (1 + e^2) / 4.
//
// The final states come from `clogsim simulate` (both engines), checked against the library.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "validation/mechanics/mechanics.hpp"

namespace clogsim::mechanics {
namespace {

constexpr double kUntil = 1.0;  // [s]

enum class Law { kElastic, kSequential, kTcModel };

int check_scene(const Setup& setup, const std::string& file, Law law) {
  const Scene scene = load_scene(setup, file);
  const int n = static_cast<int>(scene.disks.size());
  const double e = scene.material.restitution, m = scene.disks[0].mass;
  const double v0 = scene.initial[0].velocity.x();
  const double gap = scene.initial[1].position.x() - scene.initial[0].position.x() -
                     scene.disks[0].radius - scene.disks[1].radius;
  const double t_hit = gap / v0;
  Assignments sets;
  if (law == Law::kSequential) sets = {"edmd.tc=0"};
  if (law == Law::kTcModel) {
    sets = {"edmd.tc=1e-7"};
    if (has_setting("edmd.tc_speed")) sets.push_back("edmd.tc_speed=0");  // at any speed
  }
  const double v_last = law == Law::kSequential ? std::pow((1 + e) / 2, n - 1) * v0
                        : law == Law::kTcModel  ? (1 + e) / 2 * v0
                                                : v0;

  const auto re = simulate(setup, file, "edmd", kUntil, sets);
  const auto rb = simulate(setup, file, "box2d", kUntil);
  auto velocity = [](const nlohmann::json& r, int i) { return disk_state(r, i).velocity.x(); };
  auto momentum = [&](const nlohmann::json& r) {
    double p = 0.0;
    for (int i = 0; i < n; ++i) p += scene.disks[i].mass * velocity(r, i);
    return p;
  };
  auto approach = [&](const nlohmann::json& r) {  // the largest v_i - v_(i+1): > 0 approaching
    double worst = -1e300;
    for (int i = 0; i + 1 < n; ++i) worst = std::max(worst, velocity(r, i) - velocity(r, i + 1));
    return worst;
  };

  char title[200];
  const char* law_name = law == Law::kSequential ? ", edmd.tc = 0"
                         : law == Law::kTcModel  ? ", edmd.tc = 1e-7 s (TC model)"
                                                 : "";
  std::snprintf(title, sizeof title, "Newton's cradle: %s (%d disks, e = %g, v0 = %g m/s%s)",
                file.c_str(), n, e, v0, law_name);
  Table table(title);
  const std::string last = "disk " + std::to_string(n - 1);
  table.row(last + " (last) vx [m/s]", v_last, velocity(re, n - 1), relative(1e-12),
            velocity(rb, n - 1));
  table.row(last + " x at T [m]", scene.initial[n - 1].position.x() + v_last * (kUntil - t_hit),
            disk_state(re, n - 1).position.x(), absolute(1e-12),
            disk_state(rb, n - 1).position.x());
  if (law != Law::kSequential) {
    for (int i = 0; i + 1 < n; ++i) {
      const double v = law == Law::kTcModel && i == n - 2 ? (1 - e) / 2 * v0 : 0.0;
      table.row("disk " + std::to_string(i) + " vx [m/s]", v, velocity(re, i), absolute(1e-12 * v0),
                velocity(rb, i));
    }
    table.row("disk-disk collisions", law == Law::kTcModel ? 2 * n - 3 : n - 1,
              re["events"]["events"]["disk-disk"].get<double>(), absolute(0));
    const double ke = law == Law::kTcModel ? m * v0 * v0 * (1 + e * e) / 4 : 0.5 * m * v0 * v0;
    table.row("kinetic energy [J]", ke, re["kinetic_energy"]["total"].get<double>(),
              relative(1e-12), rb["kinetic_energy"]["total"].get<double>());
  } else {
    table.row("kinetic energy [J]", 0.5 * m * v0 * v0, re["kinetic_energy"]["total"].get<double>(),
              at_most(), rb["kinetic_energy"]["total"].get<double>());
    table.row("largest approach v_i - v_(i+1)", 1e-12 * v0, approach(re), at_most(), approach(rb));
    std::string others = "EDMD vx of disks 0.." + std::to_string(n - 2) + ":";
    std::string others_b = "Box2D:";
    char buf[40];
    for (int i = 0; i + 1 < n; ++i) {
      std::snprintf(buf, sizeof buf, " %.6g", velocity(re, i));
      others += buf;
      std::snprintf(buf, sizeof buf, " %.6g", velocity(rb, i));
      others_b += buf;
    }
    table.note(others + " (" +
               std::to_string(re["events"]["events"]["disk-disk"].get<long long>()) +
               " disk-disk collisions)");
    table.note(others_b);
  }
  table.row("total momentum [N s]", m * v0, momentum(re), relative(1e-12), momentum(rb));

  auto edmd = make_engine("edmd", scene, sets), box2d = make_engine("box2d", scene);
  edmd->advance(kUntil);
  box2d->advance(kUntil);
  table.row("|binary - library| state", 0.0, largest_difference(re, *edmd), absolute(0),
            largest_difference(rb, *box2d));
  return table.print();
}

}  // namespace
}  // namespace clogsim::mechanics

int main(int argc, char** argv) {
  using namespace clogsim::mechanics;
  const Setup setup = parse_command_line(argc, argv);
  int failed = check_scene(setup, "cradle_elastic.json", Law::kElastic);
  failed += check_scene(setup, "cradle_inelastic.json", Law::kSequential);
  failed += check_scene(setup, "cradle_inelastic.json", Law::kTcModel);
  return report_failures(argv[0], failed);
}
