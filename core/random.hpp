// Named random streams (after HOOMD-blue's RNGIdentifiers): every consumer of randomness draws
// from its own stream, derived from (seed, purpose, index), so that adding a consumer, or an
// engine taking a different number of steps, never shifts another consumer's numbers. The same
// seed therefore gives the same deposit, the same kicks and the same re-injection positions on
// either engine.
//
// The generator is std::mt19937_64, whose output sequence the C++ standard fixes; the conversion
// to doubles is done here (53 random bits), not by std::uniform_real_distribution, whose algorithm
// differs between standard libraries. Results are thus bit-identical across platforms.
#pragma once

#include <cstdint>
#include <random>

namespace clogsim {

/// Who consumes the stream. Values are part of the output's reproducibility: never renumber.
enum class Stream : std::uint64_t {
  kSpecies = 1,      ///< which disks are original and which added
  kDeposit = 2,      ///< the initial random deposit
  kKick = 3,         ///< index = kick number
  kReinjection = 4,  ///< index = re-injection number
  kSweep = 5,        ///< index = realization number (seeds of a sweep)
  kClogTrial = 6,    ///< index = (clog index << 20) + trial (kick seeds of `clog-survival`)
};

/// splitmix64 finaliser: a bijective 64-bit mixer.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, Stream purpose, std::uint64_t index = 0)
      : engine_(mix64(mix64(mix64(seed) ^ static_cast<std::uint64_t>(purpose)) ^ index)) {}

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Uniform integer in [0, n), n > 0 (rejection sampling, no modulo bias).
  std::uint64_t below(std::uint64_t n) {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t x;
    do x = engine_();
    while (x >= limit);
    return x % n;
  }
  std::uint64_t bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace clogsim
