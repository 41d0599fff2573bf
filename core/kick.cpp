#include "core/kick.hpp"

#include <cmath>

#include "core/random.hpp"

namespace clogsim {

std::vector<Vec2> kick_impulses(const ExperimentSettings& s, std::size_t n, std::uint64_t seed,
                                long k) {
  RandomStream rng(seed, Stream::kKick, static_cast<std::uint64_t>(k));
  auto draw = [&] {
    const double phi = 2.0 * M_PI * rng.uniform();
    const double j = s.kick_max_impulse * rng.uniform();
    return Vec2(j * std::cos(phi), j * std::sin(phi));
  };
  std::vector<Vec2> impulses(n);
  for (auto& j : impulses) j = draw();
  // The global kick is drawn after the individual ones, so switching it off leaves them alone.
  const Vec2 global = draw();
  if (s.global_kick)
    for (auto& j : impulses) j += global;
  return impulses;
}

}  // namespace clogsim
