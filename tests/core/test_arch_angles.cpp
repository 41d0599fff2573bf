// Branch-vector angles on staged arches: straight, bowed upward, a disk hanging below its
// neighbours, and the ends' wall contacts, against analytic values; and RunWriter's arches.jsonl.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/arch_angles.hpp"
#include "core/run_output.hpp"

namespace clogsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-12;  // degrees
constexpr double kR = 0.065;
const SiloShape kSilo;

double deg(double rad) {
  return rad * 180.0 / kPi;
}

/// Five touching disks centred on a horizontal line at height y, spaced 2 kR, centred on x = 0.
std::vector<Vec2> straight(double y) {
  std::vector<Vec2> c;
  for (int k = -2; k <= 2; ++k) c.emplace_back(2 * kR * k, y);
  return c;
}

TEST(BranchAngle, BasicDirections) {
  EXPECT_NEAR(branch_angle_deg(Vec2(-1, 0), Vec2(1, 0)), 180.0, kTol);
  EXPECT_NEAR(branch_angle_deg(Vec2(-1, 0), Vec2(0, -1)), 90.0, kTol);  // left, then down
  EXPECT_NEAR(branch_angle_deg(Vec2(0, -1), Vec2(-1, 0)), 270.0, kTol);
  EXPECT_NEAR(branch_angle_deg(Vec2(-2, 0), Vec2(-1, 0)), 0.0, kTol);
  EXPECT_THROW(branch_angle_deg(Vec2(0, 0), Vec2(1, 0)), std::invalid_argument);
}

TEST(ArchAngles, StraightHorizontalArchIs180AtEveryInnerDisk) {
  const ArchAngles a = arch_angles(kSilo, straight(0.05));
  ASSERT_EQ(a.angles_deg.size(), 5u);
  for (int k = 1; k <= 3; ++k) EXPECT_NEAR(a.angles_deg[k], 180.0, kTol) << k;
  ASSERT_TRUE(a.max_inner_deg.has_value());
  EXPECT_NEAR(*a.max_inner_deg, 180.0, kTol);
}

TEST(ArchAngles, SymmetricArchBowedUpwardIsBelow180) {
  // Three disks; the middle one sits h above the two others, which are 2 d apart.
  const double d = 0.11, h = 0.06;
  const std::vector<Vec2> c = {Vec2(-d, 0.05), Vec2(0.0, 0.05 + h), Vec2(d, 0.05)};
  const ArchAngles a = arch_angles(kSilo, c);
  const double expected = 180.0 - 2.0 * deg(std::atan2(h, d));
  EXPECT_NEAR(a.angles_deg[1], expected, kTol);
  EXPECT_LT(a.angles_deg[1], 180.0);
  EXPECT_NEAR(*a.max_inner_deg, expected, kTol);
  EXPECT_FALSE(a.weak);
}

TEST(ArchAngles, ADiskHangingBelowItsNeighboursIsAbove180AndMakesTheArchWeak) {
  // A bowed four-disk arch in which disk 2 hangs h below its two neighbours, which are at the
  // same height, 2 d apart; disk 1 is lifted so the rest is a regular upward arch.
  const double d = 0.1, h = 0.04;
  const Vec2 p1(-d, 0.10), p2(0.0, 0.10 - h), p3(d, 0.10), p0(-2 * d, 0.03);
  const std::vector<Vec2> c = {p0, p1, p2, p3, Vec2(2 * d, 0.03)};
  const ArchAngles a = arch_angles(kSilo, c);
  const double hanging = 180.0 + 2.0 * deg(std::atan2(h, d));
  EXPECT_NEAR(a.angles_deg[2], hanging, kTol);
  // Disk 1: towards p0 (down-left) counter-clockwise to p2 (down-right).
  const double a_left = deg(std::atan2(0.10 - 0.03, d));  // below the horizontal, to the left
  const double a_right = deg(std::atan2(h, d));           // below the horizontal, to the right
  EXPECT_NEAR(a.angles_deg[1], 180.0 - a_left - a_right, kTol);
  EXPECT_NEAR(*a.max_inner_deg, hanging, kTol);
  EXPECT_TRUE(a.weak);
}

TEST(ArchAngles, EndDisksUseTheirWallContactButDoNotCountForTheMaximum) {
  // A straight arch touching the hopper walls on their flat part: the left end's wall branch
  // vector is the wall's outward normal, 14.45 deg below the horizontal, pointing left.
  const double alpha = kSilo.hopper_wall_angle();
  const double y = 0.2;
  const double x_end = kSilo.half_width_at(y) - kR / std::cos(alpha);
  const std::vector<Vec2> c = {Vec2(-x_end, y), Vec2(0.0, y), Vec2(x_end, y)};
  const ArchAngles a = arch_angles(kSilo, c);
  // From the wall normal (180 + alpha) counter-clockwise to the right (360): 180 - alpha.
  EXPECT_NEAR(a.angles_deg[0], 180.0 - deg(alpha), kTol);
  EXPECT_NEAR(a.angles_deg[2], 180.0 - deg(alpha), kTol);
  EXPECT_NEAR((a.left_wall_contact - c[0]).norm(), kR, 1e-12);
  EXPECT_NEAR(a.right_wall_contact.x(), kSilo.half_width_at(a.right_wall_contact.y()), 1e-12);
  EXPECT_NEAR(*a.max_inner_deg, 180.0, kTol);
  EXPECT_FALSE(a.weak);

  // An end disk with its neighbour above it: its own angle exceeds 180, the arch is not weak.
  const std::vector<Vec2> up = {Vec2(-x_end, y), Vec2(0.0, y + 0.1), Vec2(x_end, y)};
  const ArchAngles b = arch_angles(kSilo, up);
  EXPECT_NEAR(b.angles_deg[0], 180.0 - deg(alpha) + deg(std::atan2(0.1, x_end)), kTol);
  EXPECT_GT(b.angles_deg[0], 180.0);
  EXPECT_FALSE(b.weak);
}

TEST(ArchAngles, AnEndDiskOnTheApertureCornerPointsToTheCorner) {
  // Resting on the corner, its centre seen from the corner 10 deg above the horizontal (below
  // the wall's normal through the corner, 14.45 deg, so the corner is the closest wall point).
  const double R = kSilo.aperture_half_width;
  const double phi = 10.0 * kPi / 180.0;
  const Vec2 left = Vec2(-R, 0.0) + kR * Vec2(std::cos(phi), std::sin(phi));
  const std::vector<Vec2> c = {left, Vec2(-left.x(), left.y())};
  const ArchAngles a = arch_angles(kSilo, c);
  EXPECT_NEAR((a.left_wall_contact - Vec2(-R, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((a.right_wall_contact - Vec2(R, 0.0)).norm(), 0.0, 1e-15);
  // From the corner (180 + phi) counter-clockwise to the right neighbour (360).
  EXPECT_NEAR(a.angles_deg[0], 170.0, kTol);
  EXPECT_NEAR(a.angles_deg[1], 170.0, kTol);
  EXPECT_FALSE(a.max_inner_deg.has_value());  // two disks: no inner disk
  EXPECT_FALSE(a.weak);
}

TEST(ArchAngles, EmptyArchIsRefused) {
  EXPECT_THROW(arch_angles(kSilo, {}), std::invalid_argument);
}

TEST(ArchAngles, RunWriterRecordsTheAnglesAndEveryDisk) {
  ExperimentSettings settings;
  settings.n_disks = 10;
  settings.mixing_ratio = 0.2;  // disks 8 and 9, or whichever make_disks picks, are added
  settings.settle_time = 0.0;
  Experiment ex(settings, 1);
  const double y = 0.05, h = 0.03;
  const double x = kSilo.half_width_at(y) - kR / std::cos(kSilo.hopper_wall_angle());
  ArchRecord rec;
  rec.index = 0;
  rec.time = 5.0;
  rec.disks = {0, 1, 2};
  rec.all.resize(10);
  rec.all[0].position = Vec2(-x, y);
  rec.all[1].position = Vec2(0.0, y + h);
  rec.all[2].position = Vec2(x, y);
  for (int k = 3; k < 10; ++k) rec.all[k].position = Vec2(0.1 * k - 0.6, 2.0);
  for (int k = 0; k < 10; ++k) {  // distinct velocities and spins, each component its own
    rec.all[k].velocity = Vec2(0.01 * k + 0.001, -0.02 * k - 0.003);
    rec.all[k].omega = 0.5 * k - 1.7;
  }
  ArchRecord none;
  none.index = 1;
  none.time = 10.0;
  none.all = rec.all;

  const auto dir = std::filesystem::temp_directory_path() /
                   ("clogsim-test-arch-angles-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    RunWriter w(dir, ex, [] { return nlohmann::json::object(); });
    w.on_arch(rec);
    w.on_arch(none);
  }
  std::ifstream in(dir / "arches.jsonl");
  std::string line1, line2;
  ASSERT_TRUE(std::getline(in, line1));
  ASSERT_TRUE(std::getline(in, line2));
  std::filesystem::remove_all(dir);
  const auto j = nlohmann::json::parse(line1);
  EXPECT_TRUE(j["found"].get<bool>());
  ASSERT_EQ(j["branch_angles_deg"].size(), 3u);
  const double expected = 180.0 - 2.0 * deg(std::atan2(h, x));
  EXPECT_NEAR(j["branch_angles_deg"][1].get<double>(), expected, kTol);
  EXPECT_NEAR(j["max_angle_deg"].get<double>(), expected, kTol);
  EXPECT_FALSE(j["weak"].get<bool>());
  ASSERT_EQ(j["wall_contacts"].size(), 2u);
  EXPECT_NEAR(j["wall_contacts"][1][1].get<double>(),
              closest_point(kSilo.walls()[SiloShape::kRightHopper], rec.all[2].position).y(),
              1e-15);
  ASSERT_EQ(j["all"].size(), 10u);
  for (int id = 0; id < 10; ++id) {
    const auto& d = j["all"][id];
    EXPECT_EQ(d["id"].get<int>(), id);
    EXPECT_EQ(d["species"].get<std::string>(), species_name(ex.disks().species[id]));
    EXPECT_EQ(d["radius"].get<double>(), ex.disks().properties[id].radius);
    EXPECT_EQ(d["x"].get<double>(), rec.all[id].position.x());
    EXPECT_EQ(d["y"].get<double>(), rec.all[id].position.y());
    EXPECT_EQ(d["vx"].get<double>(), rec.all[id].velocity.x());
    EXPECT_EQ(d["vy"].get<double>(), rec.all[id].velocity.y());
    EXPECT_EQ(d["omega"].get<double>(), rec.all[id].omega);
  }
  EXPECT_EQ(j["disks"].size(), 3u);

  const auto k = nlohmann::json::parse(line2);
  EXPECT_FALSE(k["found"].get<bool>());
  EXPECT_TRUE(k["max_angle_deg"].is_null());
  EXPECT_TRUE(k["branch_angles_deg"].empty());
  EXPECT_FALSE(k["weak"].get<bool>());
  EXPECT_EQ(k["all"].size(), 10u);

  // A full disk: the error names the file, not only its folder ("write error in DIR").
  if (::access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no /dev/full here";
  std::filesystem::create_directories(dir);
  std::filesystem::create_symlink("/dev/full", dir / "arches.jsonl");
  try {
    RunWriter w(dir, ex, [] { return nlohmann::json::object(); });
    w.on_arch(rec);
    ADD_FAILURE() << "an arch written to /dev/full";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("write error in " + (dir / "arches.jsonl").string()),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace clogsim
