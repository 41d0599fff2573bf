#include "core/deposit.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "core/random.hpp"

namespace clogsim {

const char* species_name(Species s) {
  return s == Species::kOriginal ? "original" : "added";
}

DiskSet make_disks(const ExperimentSettings& s) {
  DiskSet d;
  const int n_o = s.n_original();
  for (int i = 0; i < s.n_disks; ++i) {
    const bool original = i < n_o;
    const double r = original ? s.original_radius : s.added_radius();
    const double m = s.mass_of(r);
    d.properties.push_back({r, m, 0.5 * m * r * r});
    d.species.push_back(original ? Species::kOriginal : Species::kAdded);
  }
  return d;
}

Deposit deposit(const ExperimentSettings& s, const DiskSet& disks, std::uint64_t seed) {
  const double pitch = 2.0 * s.original_radius * (1.0 + s.deposit_gap);
  const double clearance = 0.5 * pitch;  // every disk stays inside the circle of this radius
  const auto walls = s.silo.walls();
  const int columns = static_cast<int>(std::floor(s.silo.width / pitch));
  const std::size_t n = disks.properties.size();
  std::vector<Vec2> sites;
  for (double y = clearance; y + clearance <= s.silo.total_height && sites.size() < n; y += pitch) {
    for (int k = 0; k < columns && sites.size() < n; ++k) {
      const Vec2 p((k - 0.5 * (columns - 1)) * pitch, y);
      // Inside the silo (not beside the hopper, under its sloping walls) and clear of every wall.
      bool fits = std::abs(p.x()) < s.silo.half_width_at(p.y());
      for (const auto& w : walls) fits = fits && distance(w, p) >= clearance;
      if (fits) sites.push_back(p);
    }
  }
  if (sites.size() < n) {
    std::ostringstream os;
    os << "experiment.n_disks = " << n << ": only " << sites.size() << " disks of radius "
       << s.original_radius << " m fit in the silo for the initial deposit";
    throw SettingsError(os.str());
  }
  RandomStream rng(seed, Stream::kDeposit);
  // Random order: a Fisher-Yates shuffle of the disk ids over the lowest sites.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  Deposit d{std::vector<Vec2>(n), std::vector<Vec2>(n)};
  for (std::size_t k = 0; k < n; ++k) {
    const int id = order[k];
    const double room = clearance - disks.properties[id].radius;
    const double rho = room * std::sqrt(rng.uniform()), phi = 2.0 * M_PI * rng.uniform();
    d.positions[id] = sites[k] + rho * Vec2(std::cos(phi), std::sin(phi));
  }
  // Velocities are drawn after all positions, so changing deposit_speed moves no disk.
  for (auto& v : d.velocities) {
    const double phi = 2.0 * M_PI * rng.uniform();
    v = s.deposit_speed * Vec2(std::cos(phi), std::sin(phi));
  }
  return d;
}

Scene make_scene(const ExperimentSettings& s, const DiskSet& disks, const Deposit& d) {
  Scene scene;
  scene.gravity = Vec2(0.0, -s.gravity);
  scene.material = s.material;
  for (const auto& w : s.silo.walls()) scene.walls.push_back({w, false});
  scene.walls[SiloShape::kLid].removable = true;
  scene.disks = disks.properties;
  for (std::size_t i = 0; i < d.positions.size(); ++i) {
    DiskState st;
    st.position = d.positions[i];
    st.velocity = d.velocities[i];
    scene.initial.push_back(st);
  }
  scene.exit_line = 0.0;
  return scene;
}

}  // namespace clogsim
