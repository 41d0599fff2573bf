// The initial deposit and re-injection: never an overlap, always inside the silo.
#include <gtest/gtest.h>

#include "core/deposit.hpp"
#include "core/reinjection.hpp"

namespace clogsim {
namespace {

double min_wall_gap(const SiloShape& silo, const Vec2& p, double r, bool lid) {
  double g = 1e9;
  const auto w = silo.walls();
  for (int i = 0; i < (lid ? 5 : 4); ++i) g = std::min(g, distance(w[i], p) - r);
  return g;
}

void expect_no_overlap(const std::vector<Vec2>& p, const std::vector<double>& r, double tol) {
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      ASSERT_GE((p[i] - p[j]).norm() - r[i] - r[j], tol) << i << " " << j;
}

TEST(Deposit, DisksFitWithoutOverlapAndWithTheRightSpecies) {
  for (double ratio : {1.0, 0.4, 0.05}) {
    ExperimentSettings s;
    s.size_ratio = ratio;
    const DiskSet d = make_disks(s);
    EXPECT_EQ(s.n_added(), 100);
    EXPECT_EQ(std::count(d.species.begin(), d.species.end(), Species::kAdded), 100);
    EXPECT_DOUBLE_EQ(d.properties.back().radius, ratio * 0.065);
    EXPECT_DOUBLE_EQ(d.properties[0].mass, M_PI * 0.065 * 0.065);
    EXPECT_DOUBLE_EQ(d.properties[0].inertia, 0.5 * d.properties[0].mass * 0.065 * 0.065);
    const auto at = deposit(s, d, 3).positions;
    std::vector<double> r;
    for (const auto& p : d.properties) r.push_back(p.radius);
    expect_no_overlap(at, r, 0.0);
    for (std::size_t i = 0; i < at.size(); ++i) {
      // Inside the container, not beside the hopper under its sloping walls.
      EXPECT_LT(std::abs(at[i].x()), s.silo.half_width_at(at[i].y())) << i;
      EXPECT_GE(min_wall_gap(s.silo, at[i], r[i], true), 0.0);
      EXPECT_LE(at[i].y() + r[i], s.silo.total_height);
    }
    EXPECT_NE(at, deposit(s, d, 4).positions);
    EXPECT_EQ(at, deposit(s, d, 3).positions);
    // Speeds as set, and the speed setting moves no disk.
    ExperimentSettings slow = s;
    slow.deposit_speed = 0.0;
    EXPECT_EQ(at, deposit(slow, d, 3).positions);
    for (const Vec2& v : deposit(s, d, 3).velocities) EXPECT_NEAR(v.norm(), s.deposit_speed, 1e-12);
  }
}

TEST(Deposit, TooManyDisksAreRefused) {
  ExperimentSettings s;
  s.n_disks = 400;
  const DiskSet d = make_disks(s);
  try {
    deposit(s, d, 1);
    FAIL();
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("experiment.n_disks = 400"), std::string::npos);
  }
}

TEST(Reinjection, ManyPlacementsNeverOverlapAndStayInside) {
  ExperimentSettings s;
  s.size_ratio = 0.3;
  s.n_disks = 150;
  const DiskSet d = make_disks(s);
  std::vector<Vec2> at = deposit(s, d, 8).positions;
  std::vector<double> r;
  for (const auto& p : d.properties) r.push_back(p.radius);
  // Re-inject 60 disks in turn (more than a burst after an arch removal), with no settling in
  // between: the loose column they build on top of a 3.9 m lattice still stays inside.
  RandomStream rng(8, Stream::kReinjection);
  for (int id = 0; id < 60; ++id) {
    PlacementWorld w{&s.silo, &at, &r, false};
    at[id] = reinjection_position(w, id, 1e-4, 64, rng);
    for (std::size_t j = 0; j < at.size(); ++j) {
      if (static_cast<int>(j) == id) continue;
      ASSERT_GE((at[id] - at[j]).norm() - r[id] - r[j], 0.0) << id << " vs " << j;
    }
    ASSERT_GE(min_wall_gap(s.silo, at[id], r[id], false), 0.0) << id;
    ASSERT_LE(at[id].y() + r[id], s.silo.total_height) << id;
    ASSERT_GT(at[id].y(), 0.0);
    // It rests the gap (1e-4 m) above what it landed on: 0.1 % less lower it touches nothing,
    // 0.1 % more it overlaps a disk or a wall.
    auto clearance = [&](double drop) {
      const Vec2 p = at[id] - Vec2(0.0, drop);
      double c = min_wall_gap(s.silo, p, r[id], false);
      for (std::size_t j = 0; j < at.size(); ++j)
        if (static_cast<int>(j) != id) c = std::min(c, (p - at[j]).norm() - r[id] - r[j]);
      return c;
    };
    EXPECT_GE(clearance(0.999e-4), 0.0) << id;
    EXPECT_LT(clearance(1.001e-4), 0.0) << id;
  }
}

TEST(Reinjection, LandsOnTheColumnRatherThanAboveTheHighestDisk) {
  // Two disks: a tall stack on the left, nothing on the right; a disk dropped on the right
  // must land on the hopper wall, far below the stack's top.
  ExperimentSettings s;
  std::vector<Vec2> at = {Vec2(-0.4, 5.0), Vec2(0.0, 6.0)};
  std::vector<double> r = {0.065, 0.065};
  PlacementWorld w{&s.silo, &at, &r, false};
  RandomStream rng(1, Stream::kReinjection);
  int low = 0;
  for (int k = 0; k < 50; ++k) low += reinjection_position(w, 1, 1e-4, 64, rng).y() < 2.0;
  EXPECT_GT(low, 35);  // most abscissae miss the stack's footprint
}

TEST(Reinjection, AFullSiloIsAnError) {
  SiloShape silo;
  silo.total_height = 1.40;  // barely above the hopper
  std::vector<Vec2> at;
  std::vector<double> r;
  for (int k = 0; k < 7; ++k) at.push_back(Vec2(-0.39 + 0.13 * k, 1.36)), r.push_back(0.065);
  at.push_back(Vec2(0.0, 0.0));
  r.push_back(0.065);
  PlacementWorld w{&silo, &at, &r, false};
  RandomStream rng(1, Stream::kReinjection);
  EXPECT_THROW(reinjection_position(w, 7, 1e-4, 32, rng), std::runtime_error);
}

TEST(Reinjection, TopPlacesAtTheTopClearOfEveryDiskOrNowhere) {
  SiloShape silo;
  const double r = 0.065, gap = 1e-4, y_top = silo.total_height - r - gap;
  // A disk below the exit line (waiting, or just left) blocks nothing; one near the top does.
  std::vector<Vec2> at = {Vec2(0.0, -1.0), Vec2(0.2, y_top - 0.05), Vec2(0.0, 3.0)};
  std::vector<double> radii = {r, r, r};
  PlacementWorld w{&silo, &at, &radii, false};
  RandomStream rng(1, Stream::kReinjection);
  int placed = 0;
  for (int k = 0; k < 200; ++k) {
    const auto p = top_position(w, 2, gap, 1, rng);  // one abscissa per call
    if (!p) continue;
    ++placed;
    EXPECT_EQ(p->y(), y_top);
    EXPECT_LE(std::abs(p->x()), 0.5 * silo.width - r - gap);
    EXPECT_GE((*p - at[1]).norm(), 2 * r + gap);
  }
  // The disk near the top blocks abscissae within sqrt((2r + gap)^2 - 0.05^2) = 0.12 m of 0.2:
  // 0.24 m of the 0.87 m drawn from, so about 72 % of single draws are free.
  EXPECT_GT(placed, 120);
  EXPECT_LT(placed, 170);
  // A row of disks across the top: no place, and no exception (the disk waits).
  std::vector<Vec2> row;
  std::vector<double> row_r;
  for (int k = 0; k < 7; ++k) row.push_back(Vec2(-0.39 + 0.13 * k, y_top)), row_r.push_back(r);
  row.push_back(Vec2(0.0, 2.0));
  row_r.push_back(r);
  PlacementWorld full{&silo, &row, &row_r, false};
  EXPECT_FALSE(top_position(full, 7, gap, 64, rng).has_value());
}

}  // namespace
}  // namespace clogsim
