#include "core/kick.hpp"

#include <cmath>

#include "core/random.hpp"

namespace clogsim {

std::vector<Vec2> kick_impulses(const ExperimentSettings& s,
                                const std::vector<DiskProperties>& disks, std::uint64_t seed,
                                long k) {
  RandomStream rng(seed, Stream::kKick, static_cast<std::uint64_t>(k));
  auto draw = [&] {
    const double phi = 2.0 * M_PI * rng.uniform();
    const double j = s.kick_max_impulse * rng.uniform();
    return Vec2(j * std::cos(phi), j * std::sin(phi));
  };
  std::vector<Vec2> impulses(disks.size());
  for (auto& j : impulses) j = draw();
  // The global kick is drawn after the individual ones, so switching it off leaves them alone.
  const Vec2 global = draw();
  if (!s.global_kick) return impulses;
  const double original_mass = s.mass_of(s.original_radius);
  for (std::size_t i = 0; i < impulses.size(); ++i)
    impulses[i] += s.global_kick_velocity ? (disks[i].mass / original_mass) * global : global;
  return impulses;
}

}  // namespace clogsim
