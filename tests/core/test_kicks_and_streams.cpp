// Kick distributions (statistically, with fixed seeds) and the named random streams.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/experiment.hpp"
#include "core/random.hpp"

namespace clogsim {
namespace {

/// Kolmogorov-Smirnov distance of a sample from a cdf.
template <class Cdf>
double ks_distance(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  double d = 0.0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    d = std::max({d, std::abs(cdf(x[i]) - i / n), std::abs(cdf(x[i]) - (i + 1) / n)});
  return d;
}

ExperimentSettings no_global() {
  ExperimentSettings s;
  s.global_kick = false;
  return s;
}

TEST(Kicks, IndividualImpulsesHaveUniformDirectionAndMagnitude) {
  const ExperimentSettings s = no_global();
  const Experiment ex(s, 12345);
  std::vector<double> angle, magnitude;
  for (long k = 1; k <= 40; ++k)
    for (const Vec2& j : ex.kick_impulses(k)) {
      angle.push_back(std::atan2(j.y(), j.x()));
      magnitude.push_back(j.norm());
    }
  ASSERT_EQ(angle.size(), 40u * 250u);
  // KS critical distance at the 0.1 % level: 1.95 / sqrt(n). A wrong distribution (e.g. a
  // magnitude uniform in the square of the impulse) is many times farther.
  const double crit = 1.95 / std::sqrt(static_cast<double>(angle.size()));
  const double jmax = s.kick_max_impulse;
  EXPECT_LT(ks_distance(angle, [](double a) { return (a + M_PI) / (2.0 * M_PI); }), crit);
  EXPECT_LT(ks_distance(magnitude, [&](double m) { return m / jmax; }), crit);
  EXPECT_LE(*std::max_element(magnitude.begin(), magnitude.end()), jmax);
  // The uniform-magnitude law has mean jmax/2 (not 2/3 jmax as a uniform disk would).
  double mean = 0.0;
  for (double m : magnitude) mean += m / magnitude.size();
  EXPECT_NEAR(mean / jmax, 0.5, 0.01);
}

TEST(Kicks, GlobalKickIsTheSameForEveryDiskAndDrawnFromTheSameLaw) {
  ExperimentSettings with = ExperimentSettings{};
  const Experiment a(with, 99), b(no_global(), 99);
  std::vector<double> g_angle, g_mag;
  for (long k = 1; k <= 2000; ++k) {
    const auto ja = a.kick_impulses(k), jb = b.kick_impulses(k);
    const Vec2 g = ja[0] - jb[0];
    for (std::size_t i = 1; i < ja.size(); ++i)
      ASSERT_NEAR((ja[i] - jb[i] - g).norm(), 0.0, 1e-18) << "kick " << k << " disk " << i;
    g_angle.push_back(std::atan2(g.y(), g.x()));
    g_mag.push_back(g.norm());
  }
  const double crit = 1.95 / std::sqrt(2000.0);
  EXPECT_LT(ks_distance(g_angle, [](double x) { return (x + M_PI) / (2.0 * M_PI); }), crit);
  EXPECT_LT(ks_distance(g_mag, [&](double m) { return m / with.kick_max_impulse; }), crit);
}

// The other reading of the global kick: the same velocity change for every disk. Its share of
// each disk's impulse is then the impulse reading's global kick times m_i / m_original: equal for
// the originals, r^2 times it for the added disks; the individual kicks are untouched.
TEST(Kicks, GlobalKickAsVelocityGivesEveryDiskTheOriginalsVelocityChange) {
  ExperimentSettings velocity;  // r = 0.4, chi = 0.4: two masses
  velocity.global_kick_velocity = true;
  const Experiment a(ExperimentSettings{}, 7), v(velocity, 7), none(no_global(), 7);
  const double m_o = M_PI * 0.065 * 0.065, m_a = M_PI * 0.026 * 0.026;
  int originals = 0, added = 0;
  for (long k = 1; k <= 20; ++k) {
    const auto ja = a.kick_impulses(k), jv = v.kick_impulses(k), j0 = none.kick_impulses(k);
    const Vec2 g = ja[0] - j0[0];
    ASSERT_GT(g.norm(), 0.0);
    for (std::size_t i = 0; i < jv.size(); ++i) {
      const double m = v.disks().properties[i].mass;
      // velocity change from the global kick, the same for every disk: g / m_o
      EXPECT_NEAR(((jv[i] - j0[i]) / m - g / m_o).norm(), 0.0, 1e-12 * g.norm() / m_o)
          << "kick " << k << " disk " << i;
      if (std::abs(m - m_o) < 1e-12 * m_o) ++originals;
      if (std::abs(m - m_a) < 1e-12 * m_a) ++added;
    }
  }
  EXPECT_EQ(originals, 20 * 150);
  EXPECT_EQ(added, 20 * 100);
}

TEST(Kicks, SameSeedSameKicksDifferentSeedDifferentKicks) {
  const ExperimentSettings s;
  const Experiment a(s, 5), b(s, 5), c(s, 6);
  EXPECT_EQ(a.kick_impulses(3), b.kick_impulses(3));
  EXPECT_NE(a.kick_impulses(3), c.kick_impulses(3));
  EXPECT_NE(a.kick_impulses(3), a.kick_impulses(4));
}

TEST(Streams, PurposesAndIndicesAreIndependent) {
  RandomStream a(1, Stream::kKick, 0), b(1, Stream::kKick, 1), c(1, Stream::kDeposit, 0),
      d(1, Stream::kKick, 0);
  const auto x = a.bits();
  EXPECT_NE(x, b.bits());
  EXPECT_NE(x, c.bits());
  EXPECT_EQ(x, d.bits());
  RandomStream u(42, Stream::kSweep);
  for (int i = 0; i < 1000; ++i) {
    const double v = u.uniform();
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 1.0);
    ASSERT_LT(u.below(7), 7u);
  }
}

}  // namespace
}  // namespace clogsim
