// The paper's vibration (README, "The experiment (core/)"): every kick_period, each disk receives
// an impulse of uniform random direction and magnitude uniform in [0, kick_max_impulse], plus
// (global_kick) one more impulse drawn from the same distribution and given identically to every
// disk, or, with global_kick_velocity, scaled by each disk's mass over an original disk's so that
// every disk gets the velocity change it gives an original disk (a shake of the whole silo).
#pragma once

#include <cstdint>
#include <vector>

#include "core/experiment_settings.hpp"
#include "geometry/vec.hpp"

namespace clogsim {

/// The impulses [N s] of kick number k (k = 1, 2, ...) on `disks`, from the kick stream of `seed`:
/// the same (seed, k) gives the same impulses on any engine and machine.
std::vector<Vec2> kick_impulses(const ExperimentSettings& s,
                                const std::vector<DiskProperties>& disks, std::uint64_t seed,
                                long k);

}  // namespace clogsim
