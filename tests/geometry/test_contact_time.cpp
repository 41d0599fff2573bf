// Tests of the contact-time kernels against analytic times, the 'approaching' convention at t = 0,
// the after-collision re-prediction, and (for the quartic) brute-force sampling plus bisection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "geometry/contact_time.hpp"

namespace clogsim::geometry {
namespace {

constexpr double kG = 9.8;
const Vec2 kGravity(0.0, -kG);

// ---------------------------------------------------------------------------------------------
// smallest_nonnegative_root, descending_root

TEST(SmallestNonnegativeRoot, QuadraticLinearAndDegenerate) {
  EXPECT_DOUBLE_EQ(smallest_nonnegative_root(1.0, -3.0, 2.0), 1.0);       // roots 1, 2
  EXPECT_DOUBLE_EQ(smallest_nonnegative_root(1.0, 1.0, -2.0), 1.0);       // roots -2, 1
  EXPECT_EQ(smallest_nonnegative_root(1.0, 3.0, 2.0), kNever);            // roots -1, -2
  EXPECT_EQ(smallest_nonnegative_root(1.0, 0.0, 1.0), kNever);            // complex
  EXPECT_DOUBLE_EQ(smallest_nonnegative_root(0.0, 2.0, -4.0), 2.0);       // linear
  EXPECT_EQ(smallest_nonnegative_root(0.0, 2.0, 4.0), kNever);            // linear, root -2
  EXPECT_EQ(smallest_nonnegative_root(0.0, 0.0, 1.0), kNever);            // no root
  EXPECT_EQ(smallest_nonnegative_root(0.0, 0.0, 0.0), 0.0);               // every t
  EXPECT_EQ(smallest_nonnegative_root(1.0, 0.0, 0.0), 0.0);               // double root at 0
  EXPECT_FALSE(std::signbit(smallest_nonnegative_root(2.0, -1.0, 0.0)));  // never -0.0
}

TEST(SmallestNonnegativeRoot, StableForSmallRootNextToLargeOne) {
  // Roots 1e-9 and 1e9: the textbook formula loses every digit of the small one.
  const double b = -(1e9 + 1e-9);
  EXPECT_NEAR(smallest_nonnegative_root(1.0, b, 1.0), 1e-9, 1e-24);
}

TEST(DescendingRoot, PicksTheRootWhereTheGapDecreases) {
  // G = (t - 1)(t - 2): decreasing through 1.
  EXPECT_DOUBLE_EQ(descending_root(1.0, -3.0, 2.0), 1.0);
  // G = -(t - 1)(t - 2): decreasing through 2.
  EXPECT_DOUBLE_EQ(descending_root(-1.0, 3.0, -2.0), 2.0);
  // Linear G = 4 - 2t: root 2. Increasing linear: none.
  EXPECT_DOUBLE_EQ(descending_root(0.0, -2.0, 4.0), 2.0);
  EXPECT_EQ(descending_root(0.0, 2.0, 4.0), kNever);
  // Tangency is not a crossing.
  EXPECT_EQ(descending_root(1.0, -2.0, 1.0), kNever);
}

// ---------------------------------------------------------------------------------------------
// disk_disk_time

TEST(DiskDisk, HeadOn) {
  // Centres 3 apart, closing at 2, sigma 1: contact after (3 - 1)/2 = 1.
  EXPECT_DOUBLE_EQ(disk_disk_time(Vec2(3.0, 0.0), Vec2(-2.0, 0.0), 1.0), 1.0);
}

TEST(DiskDisk, Glancing) {
  // dr = (x0, b) moving along -x: contact when x = sqrt(sigma^2 - b^2).
  const double sigma = 1.0, b = 0.6, x0 = 5.0, u = 2.0;
  const double expected = (x0 - std::sqrt(sigma * sigma - b * b)) / u;
  EXPECT_NEAR(disk_disk_time(Vec2(x0, b), Vec2(-u, 0.0), sigma), expected, 1e-15);
}

TEST(DiskDisk, GrazingJustMissingJustTouchingAndTangent) {
  // Impact parameter 1 with sigma 1 +- 1e-9; exactly 1 is a tangency (G' = 0 at the touch).
  const Vec2 dr(-5.0, 1.0), dv(1.0, 0.0);
  EXPECT_EQ(disk_disk_time(dr, dv, 1.0 - 1e-9), kNever);
  EXPECT_EQ(disk_disk_time(dr, dv, 1.0), kNever);
  const double t = disk_disk_time(dr, dv, 1.0 + 1e-9);
  // x at contact: sqrt(sigma^2 - 1) ~ sqrt(2e-9) ~ 4.5e-5, so t ~ 5 - 4.5e-5.
  EXPECT_NEAR(t, 5.0 - std::sqrt(2e-9 + 1e-18), 1e-9);
}

TEST(DiskDisk, OverlappingApproachingIsNowRecedingIsNever) {
  EXPECT_EQ(disk_disk_time(Vec2(0.9, 0.0), Vec2(-1.0, 0.0), 1.0), 0.0);
  EXPECT_EQ(disk_disk_time(Vec2(0.9, 0.0), Vec2(1.0, 0.0), 1.0), kNever);
  EXPECT_EQ(disk_disk_time(Vec2(1.0, 0.0), Vec2(-1.0, 0.0), 1.0), 0.0);  // exact contact
  EXPECT_EQ(disk_disk_time(Vec2(3.0, 0.0), Vec2(1.0, 0.0), 1.0), kNever);
  EXPECT_EQ(disk_disk_time(Vec2(3.0, 0.0), Vec2(0.0, 1.0), 1.0), kNever);  // dr.dv == 0
  EXPECT_EQ(disk_disk_time(Vec2(0.9, 0.0), Vec2(0.0, 1.0), 1.0),
            kNever);  // overlapping, dr.dv == 0
  EXPECT_EQ(disk_disk_time(Vec2(1.0, 0.0), Vec2(0.0, 1.0), 1.0), kNever);  // touching, dr.dv == 0
  EXPECT_EQ(disk_disk_time(Vec2(3.0, 0.0), Vec2(0.0, 0.0), 1.0), kNever);  // at rest
}

TEST(DiskDisk, AfterCollisionRepredictionIsNotZero) {
  // Random pairs put at contact (with round-off: overlap or gap of order 1e-16) and receding.
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double angle = 3.14159 * u(rng);
    const double sigma = 0.1 + 0.05 * u(rng);
    const Vec2 n(std::cos(angle), std::sin(angle));
    const Vec2 dr = sigma * n;
    Vec2 dv(u(rng), u(rng));
    if (dv.dot(n) < 0.0) dv -= 2.0 * dv.dot(n) * n;  // make it receding
    if (dv.dot(n) == 0.0) continue;
    EXPECT_EQ(disk_disk_time(dr, dv, sigma), kNever) << "case " << i;
  }
}

TEST(DiskDisk, NeverNegativeNeverNaN) {
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 10000; ++i) {
    const double t = disk_disk_time(Vec2(u(rng), u(rng)), Vec2(u(rng), u(rng)), 0.5 + 0.4 * u(rng));
    EXPECT_FALSE(std::isnan(t));
    EXPECT_GE(t, 0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// disk_segment_time

const Segment kFloor{Vec2(-1.0, 0.0), Vec2(1.0, 0.0)};

TEST(DiskSegment, FallingOntoFloor) {
  // Centre at h, radius r: h - r = g t^2 / 2.
  const double h = 0.5, r = 0.065;
  const double expected = std::sqrt(2.0 * (h - r) / kG);
  EXPECT_NEAR(disk_segment_time(Vec2(0.2, h), Vec2::Zero(), kGravity, r, kFloor), expected, 1e-14);
  // The segment's orientation (a->b or b->a) does not matter.
  const Segment reversed{kFloor.b, kFloor.a};
  EXPECT_NEAR(disk_segment_time(Vec2(0.2, h), Vec2::Zero(), kGravity, r, reversed), expected,
              1e-14);
}

TEST(DiskSegment, ThrownUpComesBackDown) {
  // Starting at contact height + 0.1 with upward speed u: 0.1 + u t - g t^2/2 = 0.
  const double r = 0.065, u = 2.0;
  const double expected = (u + std::sqrt(u * u + 2.0 * kG * 0.1)) / kG;
  EXPECT_NEAR(disk_segment_time(Vec2(0.0, r + 0.1), Vec2(0.3, u), kGravity, r, kFloor), expected,
              1e-14);
}

TEST(DiskSegment, AfterBounceReturnsTheNextApproachNotZero) {
  // At contact (and overlapping or apart by round-off), moving up at u: back at t = 2u/g.
  const double r = 0.065, u = 0.5;
  for (const double dy : {-1e-16, 0.0, 1e-16}) {
    const double t = disk_segment_time(Vec2(0.0, r + dy), Vec2(0.0, u), kGravity, r, kFloor);
    EXPECT_NEAR(t, 2.0 * u / kG, 1e-12) << "dy " << dy;
  }
  // Receding without gravity: never.
  EXPECT_EQ(disk_segment_time(Vec2(0.0, r), Vec2(0.0, u), Vec2::Zero(), r, kFloor), kNever);
}

TEST(DiskSegment, AtRestOnFloorIsNow) {
  const double r = 0.065;
  EXPECT_EQ(disk_segment_time(Vec2(0.0, r), Vec2::Zero(), kGravity, r, kFloor), 0.0);
  EXPECT_EQ(disk_segment_time(Vec2(0.0, r - 1e-16), Vec2::Zero(), kGravity, r, kFloor), 0.0);
  // At rest, no gravity: nothing happens.
  EXPECT_EQ(disk_segment_time(Vec2(0.0, r), Vec2::Zero(), Vec2::Zero(), r, kFloor), kNever);
}

TEST(DiskSegment, OverlappingApproachingAndReceding) {
  const double r = 0.065;
  EXPECT_EQ(disk_segment_time(Vec2(0.0, 0.06), Vec2(0.0, -0.1), kGravity, r, kFloor), 0.0);
  EXPECT_EQ(disk_segment_time(Vec2(0.0, 0.06), Vec2(0.0, 0.1), Vec2::Zero(), r, kFloor), kNever);
}

TEST(DiskSegment, OverlappingMovingOutButPulledBackBeforeLeaving) {
  // Overlap 1e-3, moving up at 1e-3: gravity stops it at 5e-8 above, still overlapping. The event
  // is the instant the normal velocity turns towards the wall: t = u / g.
  const double r = 0.065, u = 1e-3;
  EXPECT_NEAR(disk_segment_time(Vec2(0.0, r - 1e-3), Vec2(0.0, u), kGravity, r, kFloor), u / kG,
              1e-15);
}

TEST(DiskSegment, Incline) {
  // A 30 degree incline through the origin; the disk's centre at distance d from its line, at rest.
  // Normal acceleration g cos(30): d - r = g cos(30) t^2 / 2. The foot slides down the incline.
  const double angle = 30.0 * 3.14159265358979323846 / 180.0;
  const Vec2 dir(std::cos(angle), std::sin(angle));
  const Segment incline{-2.0 * dir, 2.0 * dir};
  const Vec2 normal = perp(dir);  // points up-left, away from the slope's underside
  const double r = 0.065, d = 0.3;
  const Vec2 p = 0.5 * dir + d * normal;
  const double expected = std::sqrt(2.0 * (d - r) / (kG * std::cos(angle)));
  EXPECT_NEAR(disk_segment_time(p, Vec2::Zero(), kGravity, r, incline), expected, 1e-13);
}

TEST(DiskSegment, FootOutsideTheSegmentIsNever) {
  const double r = 0.065;
  // Falling straight down beside the segment's end.
  EXPECT_EQ(disk_segment_time(Vec2(1.05, 0.5), Vec2::Zero(), kGravity, r, kFloor), kNever);
  // Thrown sideways: above the segment at t = 0, beyond its end at the time of contact.
  EXPECT_EQ(disk_segment_time(Vec2(0.9, 0.5), Vec2(2.0, 0.0), kGravity, r, kFloor), kNever);
  // The same throw, slower, lands inside: it falls 0.5 - r in sqrt(2 (0.5 - r) / g) = 0.298 s,
  // at x = 0.9 + 0.3 t = 0.989 < 1.
  EXPECT_NEAR(disk_segment_time(Vec2(0.9, 0.5), Vec2(0.3, 0.0), kGravity, r, kFloor),
              std::sqrt(2.0 * (0.5 - r) / kG), 1e-14);
}

TEST(DiskSegment, FromBelowTheLineHitsTheUnderside) {
  // A disk below a ceiling segment, thrown up: contact when its top reaches the line.
  const double r = 0.065, u = 3.0, h = 0.2;  // centre h below the line
  // (h - r) = u t - g t^2/2, the smaller root.
  const double expected = (u - std::sqrt(u * u - 2.0 * kG * (h - r))) / kG;
  EXPECT_NEAR(disk_segment_time(Vec2(0.0, -h), Vec2(0.0, u), kGravity, r, kFloor), expected, 1e-14);
}

// ---------------------------------------------------------------------------------------------
// disk_point_time

TEST(DiskPoint, FallingStraightOntoPoint) {
  // h - r = g t^2 / 2.
  const double h = 0.7, r = 0.065;
  const Vec2 c(0.3, -0.2);
  const double expected = std::sqrt(2.0 * (h - r) / kG);
  EXPECT_NEAR(disk_point_time(c + Vec2(0.0, h), Vec2::Zero(), kGravity, r, c), expected, 1e-13);
}

TEST(DiskPoint, FallingOffCentreOntoPoint) {
  // Offset b sideways: contact when the height above the point is sqrt(r^2 - b^2).
  const double h = 0.7, r = 0.065, b = 0.04;
  const double expected = std::sqrt(2.0 * (h - std::sqrt(r * r - b * b)) / kG);
  EXPECT_NEAR(disk_point_time(Vec2(b, h), Vec2::Zero(), kGravity, r, Vec2::Zero()), expected,
              1e-13);
}

TEST(DiskPoint, ThrownUpComesBackOntoPoint) {
  // Starting 0.1 above contact, thrown up at u (vertical line through the corner).
  const double r = 0.065, u = 2.0;
  const double expected = (u + std::sqrt(u * u + 2.0 * kG * 0.1)) / kG;
  EXPECT_NEAR(disk_point_time(Vec2(0.0, r + 0.1), Vec2(0.0, u), kGravity, r, Vec2::Zero()),
              expected, 1e-12);
}

TEST(DiskPoint, ParabolaThatMissesTheCorner) {
  // Thrown sideways fast: lands far beyond the corner.
  EXPECT_EQ(disk_point_time(Vec2(0.0, 0.5), Vec2(5.0, 0.0), kGravity, 0.065, Vec2(0.1, 0.0)),
            kNever);
  // Moving away from a corner below it, upward and sideways.
  EXPECT_EQ(disk_point_time(Vec2(0.0, 0.5), Vec2(1.0, 1.0), kGravity, 0.065, Vec2(-0.5, 0.0)),
            kNever);
}

TEST(DiskPoint, AtRestOnCornerAndOverlapping) {
  const double r = 0.065;
  EXPECT_EQ(disk_point_time(Vec2(0.0, r), Vec2::Zero(), kGravity, r, Vec2::Zero()), 0.0);
  EXPECT_EQ(disk_point_time(Vec2(0.0, 0.06), Vec2(0.0, -0.1), kGravity, r, Vec2::Zero()), 0.0);
  // Overlapping and receding in free space: never.
  EXPECT_EQ(disk_point_time(Vec2(0.0, 0.06), Vec2(0.0, 0.1), Vec2::Zero(), r, Vec2::Zero()),
            kNever);
}

TEST(DiskPoint, AfterBounceReturnsTheNextApproachNotZero) {
  const double r = 0.065, u = 0.5;
  for (const double dy : {-1e-16, 0.0, 1e-16}) {
    const double t = disk_point_time(Vec2(0.0, r + dy), Vec2(0.0, u), kGravity, r, Vec2::Zero());
    EXPECT_NEAR(t, 2.0 * u / kG, 1e-9) << "dy " << dy;
  }
  // Bouncing off at an angle: leaves the corner's reach sideways, never comes back.
  const Vec2 n = Vec2(1.0, 1.0).normalized();
  EXPECT_EQ(disk_point_time(r * n, 1.0 * n, kGravity, r, Vec2::Zero()), kNever);
}

TEST(DiskPoint, ZeroGravityIsTheDiskDiskQuadratic) {
  EXPECT_DOUBLE_EQ(
      disk_point_time(Vec2(3.0, 0.0), Vec2(-2.0, 0.0), Vec2::Zero(), 1.0, Vec2::Zero()), 1.0);
}

// Brute force: the first sample interval on which f = |q|^2 - r^2 goes from > 0 to <= 0, refined
// by plain bisection. Only used for cases that start apart (f(0) > 0).
double brute_force_point_time(const Vec2& p, const Vec2& v, const Vec2& g, double r, const Vec2& c,
                              double t_max, int samples) {
  const auto f = [&](double t) { return (p - c + v * t + 0.5 * t * t * g).squaredNorm() - r * r; };
  double t_prev = 0.0;
  double f_prev = f(0.0);
  for (int i = 1; i <= samples; ++i) {
    const double t = t_max * i / samples;
    const double ft = f(t);
    if (f_prev > 0.0 && ft <= 0.0) {
      double lo = t_prev, hi = t;
      for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) > 0.0 ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    t_prev = t;
    f_prev = ft;
  }
  return kNever;
}

TEST(DiskPoint, RandomizedAgainstBruteForce) {
  // Random throws near a corner under random gravity (the hopper's scale: 0.1 m, 1 m/s, 10 m/s^2).
  // Tolerance 1e-9 s on the time; sampling step 1e-5 s over 2 s. Near-grazing cases, where the
  // sampling could miss a dip between two samples, are skipped (depth of the dip checked).
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double t_max = 2.0;
  int hits = 0, misses = 0;
  for (int i = 0; i < 600; ++i) {
    const Vec2 c(0.1 * u(rng), 0.1 * u(rng));
    const Vec2 p(0.3 * u(rng), 0.3 * u(rng));
    Vec2 v(1.5 * u(rng), 1.5 * u(rng));
    if (i % 2 == 1) v = 4.0 * (c - p) + 0.2 * v;  // half the throws aimed roughly at the corner
    const double ga = 3.14159265358979 * u(rng);
    const Vec2 g = (5.0 + 5.0 * u(rng)) * Vec2(std::cos(ga), std::sin(ga));
    const double r = 0.03 + 0.03 * (1.0 + u(rng));
    if ((p - c).norm() <= r * 1.001) continue;  // start apart
    const double t_kernel = disk_point_time(p, v, g, r, c);
    const double t_brute = brute_force_point_time(p, v, g, r, c, t_max, 200000);
    if (t_brute == kNever) {
      if (t_kernel <= t_max) {
        // Allowed only for a grazing dip the sampling stepped over: f stays within a hair of 0.
        const Vec2 q = p - c + v * t_kernel + 0.5 * t_kernel * t_kernel * g;
        EXPECT_NEAR(q.norm(), r, 1e-9) << "case " << i;
        const Vec2 qd = v + g * t_kernel;
        EXPECT_LT(q.dot(qd), 0.0) << "case " << i;
      }
      ++misses;
    } else {
      EXPECT_NEAR(t_kernel, t_brute, 1e-9) << "case " << i;
      ++hits;
    }
  }
  // Both outcomes must be exercised for the test to mean anything.
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
  std::printf("brute-force cross-check: %d hits, %d misses\n", hits, misses);
}

TEST(DiskPoint, RandomizedAtContactRecedingIsNotZero) {
  // Put a disk exactly at contact (with round-off) moving away from the corner: the kernel must not
  // report ~0, and whatever it reports must be a genuine approach (gap derivative < 0).
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = 3.14159265358979 * u(rng);
    const Vec2 n(std::cos(a), std::sin(a));
    const double r = 0.065;
    const Vec2 c(u(rng), u(rng));
    const Vec2 p = c + r * n;
    Vec2 v(u(rng), u(rng));
    if (v.dot(n) < 0.0) v -= 2.0 * v.dot(n) * n;
    if (v.dot(n) < 1e-3) continue;
    const double t = disk_point_time(p, v, kGravity, r, c);
    EXPECT_GT(t, 1e-6) << "case " << i;
    if (t != kNever) {
      const Vec2 q = p - c + v * t + 0.5 * t * t * kGravity;
      EXPECT_NEAR(q.norm(), r, 1e-10) << "case " << i;
      EXPECT_LT(q.dot(v + kGravity * t), 0.0) << "case " << i;
    }
  }
}

TEST(DiskPoint, HorizonSkipsOnlyWhatCannotHappenBeforeIt) {
  // The engine keeps the earliest candidate, so a horizon may turn a later event into kNever but
  // must return every event at or before it bit for bit, and must skip some. Horizons are drawn
  // around each case's own event time (0.5 to 1.5 of it, and exactly it), in a resting packing's
  // scale (gaps 0 to 2 cm, speeds to 0.1 m/s) and a falling disk's (0.3 m, 1.5 m/s).
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int events = 0, skipped = 0, kept_beyond = 0;
  for (int i = 0; i < 4000; ++i) {
    const double r = 0.065 + 0.03 * u(rng);
    const bool packing = i % 2 == 0;
    const double a = 3.14159265358979 * u(rng);
    const Vec2 n(std::cos(a), std::sin(a));
    const Vec2 c(u(rng), u(rng));
    const Vec2 p = c + (r + (packing ? 0.01 * (1.0 + u(rng)) : 0.3 * std::abs(u(rng)))) * n;
    const Vec2 v = (packing ? 0.1 : 1.5) * Vec2(u(rng), u(rng));
    const double full = disk_point_time(p, v, kGravity, r, c);
    if (full == kNever) continue;
    ++events;
    for (const double f : {0.5, 0.9, 0.999999, 1.0, 1.000001, 1.1, 1.5}) {
      const double h = f * full;
      const double t = disk_point_time(p, v, kGravity, r, c, h);
      if (full <= h) {
        EXPECT_EQ(t, full) << "case " << i << " horizon " << f;
      } else if (t == kNever) {
        ++skipped;
      } else {
        EXPECT_EQ(t, full) << "case " << i << " horizon " << f;
        ++kept_beyond;
      }
    }
    EXPECT_EQ(disk_point_time(p, v, kGravity, r, c, kNever), full);
  }
  EXPECT_GT(events, 500);
  EXPECT_GT(skipped, events);  // most horizons before the event are skipped...
  EXPECT_GT(kept_beyond, 0);   // ...but not those it cannot rule out (near the event)
}

// ---------------------------------------------------------------------------------------------
// crossing_time

TEST(CrossingTime, LinearAndQuadratic) {
  EXPECT_DOUBLE_EQ(crossing_time(0.0, 2.0, 0.0, 1.0), 0.5);
  EXPECT_EQ(crossing_time(0.0, -2.0, 0.0, 1.0), kNever);
  EXPECT_EQ(crossing_time(0.0, 0.0, 0.0, 1.0), kNever);
  // Falling from 1 to 0: t = sqrt(2/g).
  EXPECT_NEAR(crossing_time(1.0, 0.0, -kG, 0.0), std::sqrt(2.0 / kG), 1e-15);
  // Thrown up from below a line it never reaches: never; one it does reach: the first crossing.
  EXPECT_EQ(crossing_time(0.0, 1.0, -kG, 1.0), kNever);
  EXPECT_NEAR(crossing_time(0.0, 5.0, -kG, 1.0), (5.0 - std::sqrt(25.0 - 2.0 * kG)) / kG, 1e-15);
}

TEST(CrossingTime, OnTheLineMovingAwayGivesTheReturnNotZero) {
  // x0 == x_line, moving up at 1 under -g: back at 2/g.
  EXPECT_NEAR(crossing_time(0.5, 1.0, -kG, 0.5), 2.0 / kG, 1e-15);
  // Moving away and never coming back.
  EXPECT_EQ(crossing_time(0.5, 1.0, 0.0, 0.5), kNever);
  EXPECT_EQ(crossing_time(0.5, 1.0, kG, 0.5), kNever);
  // On the line at rest, accelerating away.
  EXPECT_EQ(crossing_time(0.5, 0.0, kG, 0.5), kNever);
}

TEST(CrossingTime, TangencyIsNotACrossing) {
  // Apex exactly on the line: x = 1 - (t - 1)^2 with v = 2, a = -2 from x0 = 0.
  EXPECT_EQ(crossing_time(0.0, 2.0, -2.0, 1.0), kNever);
}

TEST(CrossingTime, DirectedIgnoresTheCrossingJustMade) {
  // Just crossed x = 1 upwards, but round-off left x0 one ulp below the line. The undirected
  // kernel sees that crossing again a moment later; asking for a downward crossing gives the
  // return.
  const double x0 = std::nextafter(1.0, 0.0);
  EXPECT_LT(crossing_time(x0, 1.0, -kG, 1.0), 1e-15);
  EXPECT_NEAR(crossing_time_directed(x0, 1.0, -kG, 1.0, -1), 2.0 / kG, 1e-12);
  EXPECT_NEAR(crossing_time_directed(std::nextafter(1.0, 2.0), 1.0, -kG, 1.0, -1), 2.0 / kG, 1e-12);
  EXPECT_EQ(crossing_time_directed(x0, 1.0, 0.0, 1.0, -1), kNever);
  EXPECT_EQ(crossing_time_directed(0.0, 1.0, 0.0, 1.0, 0), kNever);
}

TEST(CrossingTime, DirectedLeavesNowFromTheLineOrBeyondIt) {
  // On the line, or an ulp beyond it (a crossing's round-off), moving or falling further: now.
  const double below = std::nextafter(1.0, 0.0);
  EXPECT_EQ(crossing_time_directed(1.0, -1.0, 0.0, 1.0, -1), 0.0);
  EXPECT_EQ(crossing_time_directed(1.0, 0.0, -kG, 1.0, -1), 0.0);  // at rest on it, falling
  EXPECT_EQ(crossing_time_directed(below, -1.0, -kG, 1.0, -1), 0.0);
  EXPECT_EQ(crossing_time_directed(std::nextafter(1.0, 2.0), 1.0, 0.0, 1.0, +1), 0.0);
  // Beyond it, moving back but turned by gravity before it is back: at the vertex.
  EXPECT_NEAR(crossing_time_directed(1.0 - 1e-9, 1e-6, -kG, 1.0, -1), 1e-6 / kG, 1e-20);
  // On it at rest, or accelerated back in: never (no ping-pong between the two cells).
  EXPECT_EQ(crossing_time_directed(1.0, 0.0, 0.0, 1.0, -1), kNever);
  EXPECT_EQ(crossing_time_directed(1.0, 0.0, 0.0, 1.0, +1), kNever);
  EXPECT_EQ(crossing_time_directed(1.0, 0.0, -kG, 1.0, +1), kNever);
  // The undirected kernel keeps counting only crossings strictly after t = 0.
  EXPECT_EQ(crossing_time(1.0, 0.0, -kG, 1.0), kNever);
}

}  // namespace
}  // namespace clogsim::geometry
