// Scene files and `clogsim simulate`: a scene survives read -> write -> read; every invalid scene
// is refused with a sentence that names the key or the disks; Box2D's free fall and rest on a
// floor agree with what its integrator and its contact skin predict; the output holds every key.
#include <box2d/box2d.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/scene_io.hpp"
#include "core/settings.hpp"
#include "events/edmd_engine.hpp"
#include "tests/support/files.hpp"
#include "tools/commands.hpp"
#include "validation/box2d/box2d_engine.hpp"

namespace clogsim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// Three disks at rest on a floor wall, apart from each other.
json base_scene() {
  return json::parse(R"({
    "gravity": [0, -9.8],
    "material": {"restitution": 0.1, "friction": 0.5, "tangential_restitution": 0.0},
    "walls": [{"a": [-2, 0], "b": [2, 0]}],
    "disks": [{"x": 0, "y": 0.2, "radius": 0.065},
              {"x": 0.5, "y": 0.3, "vx": 1, "vy": -0.5, "omega": 3, "angle": 0.25, "radius": 0.026,
               "mass": 0.01},
              {"x": -0.5, "y": 0.4, "radius": 0.065}]
  })");
}

std::string refusal_of_text(const std::string& text) {
  try {
    parse_scene(text, "s.json");
  } catch (const SettingsError& e) {
    return e.what();
  }
  return "ACCEPTED";
}

std::string refusal_of(const json& j) {
  return refusal_of_text(j.dump());
}

#define EXPECT_REFUSED(what, words)                                                              \
  do {                                                                                           \
    const std::string e_ = (what);                                                               \
    EXPECT_NE(e_.find(words), std::string::npos) << "expected '" << (words) << "', got: " << e_; \
  } while (0)

fs::path temp_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

using test_support::slurp;

void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.gravity, b.gravity);
  EXPECT_EQ(a.material.restitution, b.material.restitution);
  EXPECT_EQ(a.material.friction, b.material.friction);
  EXPECT_EQ(a.material.tangential_restitution, b.material.tangential_restitution);
  EXPECT_EQ(a.periodic.has_value(), b.periodic.has_value());
  if (a.periodic && b.periodic) {
    EXPECT_EQ(*a.periodic, *b.periodic);
  }
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t w = 0; w < a.walls.size(); ++w) {
    EXPECT_EQ(a.walls[w].segment.a, b.walls[w].segment.a);
    EXPECT_EQ(a.walls[w].segment.b, b.walls[w].segment.b);
  }
  ASSERT_EQ(a.disks.size(), b.disks.size());
  ASSERT_EQ(a.initial.size(), b.initial.size());
  for (std::size_t i = 0; i < a.disks.size(); ++i) {
    EXPECT_EQ(a.disks[i].radius, b.disks[i].radius) << i;
    EXPECT_EQ(a.disks[i].mass, b.disks[i].mass) << i;
    EXPECT_EQ(a.disks[i].inertia, b.disks[i].inertia) << i;
    EXPECT_EQ(a.initial[i].position, b.initial[i].position) << i;
    EXPECT_EQ(a.initial[i].velocity, b.initial[i].velocity) << i;
    EXPECT_EQ(a.initial[i].angle, b.initial[i].angle) << i;
    EXPECT_EQ(a.initial[i].omega, b.initial[i].omega) << i;
  }
}

// ------------------------------------------------------------------------------------------------
// Reading and writing

TEST(SceneRead, DefaultsMassIsPiRSquaredAndInertiaHalfMRSquared) {
  const Scene s = parse_scene(base_scene().dump());
  ASSERT_EQ(s.disks.size(), 3u);
  const double r = 0.065;
  EXPECT_DOUBLE_EQ(s.disks[0].mass, M_PI * r * r);  // areal density 1 kg/m^2
  EXPECT_DOUBLE_EQ(s.disks[0].inertia, 0.5 * M_PI * r * r * r * r);
  EXPECT_EQ(s.disks[1].mass, 0.01);
  EXPECT_DOUBLE_EQ(s.disks[1].inertia, 0.5 * 0.01 * 0.026 * 0.026);
  EXPECT_EQ(s.initial[0].velocity, Vec2::Zero());
  EXPECT_EQ(s.initial[0].omega, 0.0);
  EXPECT_EQ(s.initial[0].angle, 0.0);
  EXPECT_EQ(s.initial[1].velocity, Vec2(1.0, -0.5));
  EXPECT_EQ(s.initial[1].omega, 3.0);
  EXPECT_EQ(s.initial[1].angle, 0.25);
  EXPECT_FALSE(s.periodic);
  EXPECT_FALSE(s.exit_line);
  EXPECT_EQ(s.walls.size(), 1u);
}

TEST(SceneRead, OptionalKeysDefault) {
  json j = base_scene();
  j.erase("walls");
  j["material"].erase("tangential_restitution");
  const Scene s = parse_scene(j.dump());
  EXPECT_TRUE(s.walls.empty());
  EXPECT_EQ(s.material.tangential_restitution, 0.0);
}

TEST(SceneRoundTrip, ReadWriteReadIsExact) {
  json j = base_scene();
  j["disks"][0]["x"] = 0.1 + 0.2;  // a value with a long decimal expansion
  const Scene a = parse_scene(j.dump());
  const Scene b = parse_scene(scene_to_json(a).dump(2));
  expect_same_scene(a, b);

  json p = json::parse(R"({"gravity": [0, 0], "material": {"restitution": 1, "friction": 0},
                           "periodic": [2, 1.5], "disks": [{"x": 0.3, "y": 1.2, "radius": 0.1}]})");
  const Scene c = parse_scene(p.dump());
  expect_same_scene(c, parse_scene(scene_to_json(c).dump()));
}

TEST(SceneRoundTrip, ResultOfABox2DRunReadsBackAsTheEnginesState) {
  const Scene a = parse_scene(base_scene().dump());
  Box2DEngine engine(a, Box2DSettings{});
  engine.advance(0.05);
  const json out = scene_result_json(a, engine);
  const Scene b = parse_scene(out.dump(2));  // the run keys are accepted and ignored
  ASSERT_EQ(b.disks.size(), a.disks.size());
  for (std::size_t i = 0; i < a.disks.size(); ++i) {
    const DiskState s = engine.state(static_cast<int>(i));
    EXPECT_EQ(b.initial[i].position, s.position);
    EXPECT_EQ(b.initial[i].velocity, s.velocity);
    EXPECT_EQ(b.initial[i].angle, s.angle);
    EXPECT_EQ(b.initial[i].omega, s.omega);
    EXPECT_EQ(b.disks[i].radius, a.disks[i].radius);
    EXPECT_EQ(b.disks[i].mass, a.disks[i].mass);
  }
  // Written again from the scene read back: the same text.
  EXPECT_EQ(scene_to_json(b).dump(), scene_to_json(parse_scene(scene_to_json(b).dump())).dump());
}

// ------------------------------------------------------------------------------------------------
// Refusals

TEST(SceneRefused, UnknownKeysAtEveryLevelNameThePathAndTheNearestKey) {
  json j = base_scene();
  j["gravty"] = {0, -9.8};
  EXPECT_REFUSED(refusal_of(j), "s.json: unknown key 'gravty' (did you mean 'gravity'?)");
  j = base_scene();
  j["material"]["fricton"] = 0.5;
  EXPECT_REFUSED(refusal_of(j), "unknown key 'material.fricton' (did you mean 'friction'?)");
  j = base_scene();
  j["walls"][0]["c"] = {1, 1};
  EXPECT_REFUSED(refusal_of(j), "unknown key 'walls[0].c'");
  j = base_scene();
  j["disks"][2]["radus"] = 0.1;
  EXPECT_REFUSED(refusal_of(j), "unknown key 'disks[2].radus' (did you mean 'radius'?)");
}

TEST(SceneRefused, DuplicateAndMissingKeys) {
  EXPECT_REFUSED(refusal_of_text(R"({"gravity": [0, -9.8], "material": {"restitution": 0.1,
      "friction": 0.5}, "disks": [{"x": 0, "x": 1, "y": 0, "radius": 0.1}]})"),
                 "s.json: duplicate key 'disks[0].x'");
  json j = base_scene();
  j.erase("material");
  EXPECT_REFUSED(refusal_of(j), "s.json: missing key 'material'");
  j = base_scene();
  j["disks"][1].erase("radius");
  EXPECT_REFUSED(refusal_of(j), "missing key 'disks[1].radius'");
  j = base_scene();
  j.erase("disks");
  EXPECT_REFUSED(refusal_of(j), "missing key 'disks'");
}

TEST(SceneRefused, WrongTypes) {
  json j = base_scene();
  j["disks"][0]["x"] = "0.1";
  EXPECT_REFUSED(refusal_of(j), "disks[0].x must be a number, got a string (\"0.1\")");
  j = base_scene();
  j["disks"][0]["vx"] = true;
  EXPECT_REFUSED(refusal_of(j), "disks[0].vx must be a number, got a boolean");
  j = base_scene();
  j["material"]["restitution"] = nullptr;
  EXPECT_REFUSED(refusal_of(j), "material.restitution must be a number, got null");
  j = base_scene();
  j["gravity"] = {0, -9.8, 0};
  EXPECT_REFUSED(refusal_of(j), "gravity must be an array of two numbers [x, y]");
  j = base_scene();
  j["walls"][0]["a"][1] = "zero";
  EXPECT_REFUSED(refusal_of(j), "walls[0].a[1] must be a number");
  j = base_scene();
  j["disks"] = json::object();
  EXPECT_REFUSED(refusal_of(j), "disks must be an array, got an object");
  EXPECT_REFUSED(refusal_of_text("[1, 2]"), "the scene must be a JSON object, got an array");
}

TEST(SceneRefused, NonFiniteNumbers) {
  json j = base_scene();
  j["disks"][1]["y"] = std::nan("");
  try {
    scene_from_json(j, "s.json");
    ADD_FAILURE() << "accepted a NaN";
  } catch (const SettingsError& e) {
    EXPECT_REFUSED(std::string(e.what()), "s.json: disks[1].y = nan is not a finite number");
  }
  j = base_scene();
  j["gravity"][1] = -INFINITY;
  try {
    scene_from_json(j, "s.json");
    ADD_FAILURE() << "accepted an infinity";
  } catch (const SettingsError& e) {
    EXPECT_REFUSED(std::string(e.what()), "gravity[1] = -inf is not a finite number");
  }
  // In JSON text an infinity can only be an overflowing literal, which the parser refuses.
  std::string text = base_scene().dump();
  text.replace(text.find("0.065"), 5, "1e400");
  EXPECT_REFUSED(refusal_of_text(text), "s.json: invalid JSON: number overflow parsing '1e400'");
}

// States beyond what the arithmetic can resolve: faster than light (a disk at 1e200 m/s fell
// through a floor unseen), or farther than 1e6 smallest radii from the origin (a wall from
// x = -1e200 to 1e200 let a disk fall through it).
TEST(SceneRefused, FasterThanLightOrTooFarFromTheOrigin) {
  json j = base_scene();
  j["disks"][1]["vx"] = 0;
  j["disks"][1]["vy"] = -3e8;
  EXPECT_REFUSED(refusal_of(j), "s.json: disk 1 moves at 3e+08 m/s");
  EXPECT_REFUSED(refusal_of(j), "faster than light");
  j["disks"][1]["vy"] = -2.9e8;  // slower than light: accepted
  EXPECT_EQ(refusal_of(j), "ACCEPTED");
  j = base_scene();
  j["disks"][0]["omega"] = 5e9;  // rim speed 3.25e8 m/s
  EXPECT_REFUSED(refusal_of(j), "faster than light");
  // The smallest radius is 0.026 m: 26 km is the reach.
  j = base_scene();
  j["walls"][0]["a"] = {-1e200, 0};
  EXPECT_REFUSED(refusal_of(j),
                 "s.json: an end of wall 0 lies more than 26000 m (1e6 times the "
                 "smallest radius) from the origin");
  j["walls"][0]["a"] = {-25999, 0};
  EXPECT_EQ(refusal_of(j), "ACCEPTED");
  j = base_scene();
  j["disks"][2]["y"] = 26001;
  EXPECT_REFUSED(refusal_of(j), "s.json: disk 2 lies more than 26000 m");
}

TEST(SceneRefused, NonPositiveRadiusOrMass) {
  json j = base_scene();
  j["disks"][0]["radius"] = 0;
  EXPECT_REFUSED(refusal_of(j), "disks[0].radius = 0 must be positive");
  j["disks"][0]["radius"] = -0.1;
  EXPECT_REFUSED(refusal_of(j), "disks[0].radius = -0.1 must be positive");
  j = base_scene();
  j["disks"][2]["mass"] = 0;
  EXPECT_REFUSED(refusal_of(j), "disks[2].mass = 0 must be positive");
  j["disks"][2]["mass"] = -2;
  EXPECT_REFUSED(refusal_of(j), "disks[2].mass = -2 must be positive");
  // Finite, but its energy at 1 km/s (5e313 J) was not: the output's kinetic energy was null.
  j["disks"][2]["mass"] = 1e308;
  EXPECT_REFUSED(refusal_of(j), "disk 2 has mass 1e+308 kg (moment of inertia");
  EXPECT_REFUSED(refusal_of(j), "its energy near light speed would leave the range of doubles");
  j["disks"][2]["mass"] = 1e280;
  EXPECT_EQ(refusal_of(j), "ACCEPTED");
}

TEST(SceneRefused, OverlappingDisksNameBothAndTheOverlap) {
  // Dyadic numbers, so that the distances in the message are exact.
  json j = base_scene();
  j["disks"][0]["radius"] = 0.0625;
  j["disks"][2]["radius"] = 0.0625;
  j["disks"][2]["x"] = 0.09375;
  j["disks"][2]["y"] = 0.2;
  EXPECT_REFUSED(refusal_of(j),
                 "s.json: disks 0 and 2 overlap by 0.03125 m (centres 0.09375 m apart, radii "
                 "0.0625 + 0.0625)");
  j["disks"][2]["x"] = 0.125;  // exactly touching is not an overlap
  EXPECT_EQ(refusal_of(j), "ACCEPTED");
  j["disks"][2]["x"] = 0.125 * (1.0 - 1e-12);  // nor is a round-off overlap
  EXPECT_EQ(refusal_of(j), "ACCEPTED");
}

TEST(SceneRefused, DiskOverlappingAWall) {
  json j = base_scene();
  j["disks"][1]["radius"] = 0.03125;
  j["disks"][1]["y"] = 0.015625;  // above the floor y = 0
  EXPECT_REFUSED(refusal_of(j),
                 "s.json: disk 1 overlaps wall 0 by 0.015625 m (its centre is 0.015625 m from the "
                 "wall, radius 0.03125)");
  j["disks"][1]["y"] = 0.03125;  // touching
  EXPECT_EQ(refusal_of(j), "ACCEPTED");
  // Past the wall's end, the corner is what counts.
  j["disks"][1]["x"] = 2.02;
  j["disks"][1]["y"] = 0.01;
  EXPECT_REFUSED(refusal_of(j), "disk 1 overlaps wall 0");
  j["disks"][1]["x"] = 2.04;
  EXPECT_EQ(refusal_of(j), "ACCEPTED");
}

json periodic_scene() {
  return json::parse(R"({"gravity": [0, 0], "material": {"restitution": 1, "friction": 0},
                         "periodic": [1, 1],
                         "disks": [{"x": 0.5, "y": 0.5, "radius": 0.05},
                                   {"x": 0.2, "y": 0.5, "radius": 0.05}]})");
}

TEST(SceneRefused, PeriodicBox) {
  EXPECT_EQ(refusal_of(periodic_scene()), "ACCEPTED");
  json j = periodic_scene();
  j["disks"][0]["x"] = 1.5;
  EXPECT_REFUSED(refusal_of(j),
                 "s.json: disk 0 at (1.5, 0.5) is outside the periodic box [0, 1) x [0, 1)");
  j["disks"][0]["x"] = 1.0;  // the box is half-open
  EXPECT_REFUSED(refusal_of(j), "is outside the periodic box");
  j = periodic_scene();
  j["walls"] = json::parse(R"([{"a": [0, 0], "b": [1, 0]}])");
  EXPECT_REFUSED(refusal_of(j), "'walls' and 'periodic' cannot be combined");
  j = periodic_scene();
  j["periodic"] = {1, 0};
  EXPECT_REFUSED(refusal_of(j), "the box sides must be positive and finite");
  j = periodic_scene();
  j["disks"][0]["radius"] = 0.6;
  EXPECT_REFUSED(refusal_of(j), "disk 0 of radius 0.6 is wider than the periodic box");
  // Overlap through the boundary (minimum image): 0.0625 apart across x = 0.
  j = periodic_scene();
  j["disks"][0]["radius"] = 0.0625;
  j["disks"][1]["radius"] = 0.0625;
  j["disks"][0]["x"] = 0.96875;
  j["disks"][1]["x"] = 0.03125;
  EXPECT_REFUSED(refusal_of(j), "disks 0 and 1 overlap by 0.0625 m");
}

TEST(SceneRefused, MaterialOutOfRange) {
  json j = base_scene();
  j["material"]["restitution"] = 1.2;
  EXPECT_REFUSED(refusal_of(j), "material.restitution = 1.2 is outside the allowed range [0, 1]");
  j["material"]["restitution"] = -0.1;
  EXPECT_REFUSED(refusal_of(j), "material.restitution = -0.1 is outside");
  j = base_scene();
  j["material"]["friction"] = -0.5;
  EXPECT_REFUSED(refusal_of(j), "material.friction = -0.5 is outside the allowed range [0, inf)");
  j = base_scene();
  j["material"]["tangential_restitution"] = 1.5;
  EXPECT_REFUSED(refusal_of(j),
                 "material.tangential_restitution = 1.5 is outside the allowed range [-1, 1]");
}

TEST(SceneRefused, InvalidJsonAndUnreadableFiles) {
  EXPECT_REFUSED(refusal_of_text("{\"gravity\": [0, -9.8],\n \"disks\": [\n  {\"x\": 1,}]}"),
                 "s.json: invalid JSON: parse error at line 3, column");
  EXPECT_REFUSED(refusal_of_text(""), "s.json: invalid JSON:");
  // A file that is no text: refused at its first NUL byte (simulate /dev/zero read until memory
  // ran out).
  const fs::path binary = fs::temp_directory_path() / "clogsim_scene_binary.json";
  test_support::write(binary, std::string("{\"gravity\": [0, -9.8]\0}", 23));
  try {
    read_scene(binary);
    ADD_FAILURE() << "read a binary file";
  } catch (const SettingsError& e) {
    EXPECT_REFUSED(std::string(e.what()), "holds a NUL byte: not a text file");
  }
  fs::remove(binary);
  // Nesting far deeper than a scene's: refused as it is read (a value 1e5 levels deep, described
  // in the refusal, overflowed the stack).
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_REFUSED(refusal_of_text(deep), "s.json: the JSON is nested more than 64 levels deep");
  EXPECT_REFUSED(refusal_of_text("{\"gravity\": " + deep + "}"), "nested more than 64 levels");
  try {
    read_scene("/nonexistent/scene.json");
    ADD_FAILURE() << "read a missing file";
  } catch (const SettingsError& e) {
    EXPECT_REFUSED(std::string(e.what()), "cannot read scene file '/nonexistent/scene.json'");
  }
  try {
    read_scene(fs::temp_directory_path());
    ADD_FAILURE() << "read a folder";
  } catch (const SettingsError& e) {
    EXPECT_REFUSED(std::string(e.what()), "is a folder, not a file");
  }
  const fs::path bad = temp_file("clogsim_scene_bad.json", "{\"gravity\": [0, -9.8]");
  try {
    read_scene(bad);
    ADD_FAILURE() << "read truncated JSON";
  } catch (const SettingsError& e) {
    EXPECT_REFUSED(std::string(e.what()), bad.string() + ": invalid JSON: parse error at line 1");
  }
}

TEST(SceneRefused, OverlapCheckOfAHundredThousandDisks) {
  // A 317 x 317 lattice (pitch 2.1 r, touching nothing) on a floor it touches, then one more disk
  // onto a site and one more wall under the first row: each overlap is found and named. (The
  // check goes through a cell grid, and the floor is tested through the grid, not against every
  // disk, because its box covers fewer cells than there are disks: an O(N^2) scan would take
  // minutes and meet the test's timeout. How long it takes is printed, not asserted: speed is for
  // benchmarks, not unit tests.)
  Scene s;
  const double r = 0.01, pitch = 2.1 * r;
  const int side = 317;
  for (int i = 0; i < side; ++i)
    for (int k = 0; k < side; ++k) {
      s.disks.push_back({r, M_PI * r * r, 0.5 * M_PI * r * r * r * r});
      DiskState st;
      st.position = Vec2(i * pitch, k * pitch);
      s.initial.push_back(st);
    }
  s.walls.push_back({{Vec2(-1.0, -r), Vec2(side * pitch, -r)}, false});
  ASSERT_GT(s.disks.size(), 100000u);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_NO_THROW(validate_scene(s, "big"));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("the overlap check of %zu disks took %.3f s\n", s.disks.size(), seconds);

  Scene extra_disk = s;
  extra_disk.disks.push_back(s.disks.back());
  DiskState st;
  st.position = s.initial[5].position + Vec2(0.015, 0.0);
  extra_disk.initial.push_back(st);
  try {
    validate_scene(extra_disk, "big");
    ADD_FAILURE() << "missed an overlap";
  } catch (const SettingsError& e) {
    EXPECT_REFUSED(std::string(e.what()),
                   "disks 5 and " + std::to_string(s.disks.size()) + " overlap by ");
  }
  Scene extra_wall = s;
  extra_wall.walls.push_back({{Vec2(-1.0, -0.5 * r), Vec2(side * pitch, -0.5 * r)}, false});
  try {
    validate_scene(extra_wall, "big");
    ADD_FAILURE() << "missed a wall overlap";
  } catch (const SettingsError& e) {
    EXPECT_REFUSED(std::string(e.what()), "big: disk 0 overlaps wall 1 by 0.005");
  }
}

// ------------------------------------------------------------------------------------------------
// Physics on Box2D

TEST(SceneBox2D, FreeFallFollowsSymplecticEuler) {
  // Symplectic Euler (v += g dt, then y += v dt) from rest gives y_n = y0 - g dt^2 n (n + 1) / 2:
  // that is compared exactly, up to float rounding (Box2D computes in float: each of the n steps
  // rounds y and v relative 2^-24, so |error| <= c n 2^-24 (|y0| + g T^2), c = 4 for the
  // products inside a step). The analytic parabola y0 - g T^2 / 2 differs from it by
  // g dt^2 n / 2 = g T dt / 2, so the bound there is g T dt.
  const double y0 = 1.5, g = 9.8, T = 0.5, dt = 1e-3;
  Scene s = parse_scene(R"({"gravity": [0, -9.8], "material": {"restitution": 0.1, "friction": 0.5},
                            "disks": [{"x": 0, "y": 1.5, "radius": 0.065}]})");
  Box2DEngine engine(s, Box2DSettings{});
  engine.advance(T);
  const double n = std::round(T / dt);
  const double y = engine.state(0).position.y();
  const double euler = y0 - g * dt * dt * n * (n + 1.0) / 2.0;
  const double float_bound = 4.0 * n * std::ldexp(1.0, -24) * (y0 + g * T * T);
  EXPECT_NEAR(y, euler, float_bound);
  EXPECT_NEAR(y, y0 - g * T * T / 2.0, g * T * dt);
  EXPECT_GT(std::abs(y - (y0 - g * T * T / 2.0)), float_bound) << "the test cannot tell them apart";
  EXPECT_NEAR(engine.state(0).velocity.y(), -g * T, 4.0 * n * std::ldexp(1.0, -24) * g * T);
  EXPECT_EQ(engine.state(0).position.x(), 0.0);
}

fs::path scene_file(const std::string& name, const json& j) {
  return temp_file(name, j.dump(2));
}

json run_cli(std::vector<std::string> args, const std::string& tag) {
  const fs::path out = fs::temp_directory_path() / ("clogsim_scene_out_" + tag + ".json");
  fs::remove(out);
  args.push_back("--out");
  args.push_back(out.string());
  testing::internal::CaptureStdout();
  const int status = simulate_command(args);
  const std::string printed = testing::internal::GetCapturedStdout();
  EXPECT_EQ(status, 0);
  EXPECT_NE(printed.find(out.string()), std::string::npos) << printed;
  EXPECT_FALSE(fs::exists(out.string() + ".tmp"));
  return json::parse(slurp(out));
}

json floor_scene() {
  return json::parse(R"({"gravity": [0, -9.8], "material": {"restitution": 0.1, "friction": 0.5},
                         "walls": [{"a": [-1, 0], "b": [1, 0]}],
                         "disks": [{"x": 0.1, "y": 0.3, "radius": 0.065}]})");
}

TEST(SceneBox2D, ADiskDroppedOnAFloorRestsOnTheEdgeSkin) {
  // Box2D keeps a disk resting on an edge at radius + edge skin from the segment, less at most
  // b2_linearSlop of tolerated overlap (its position solver stops correcting there).
  const fs::path in = scene_file("clogsim_scene_floor.json", floor_scene());
  const double r = 0.065;
  for (const double skin : {0.01, 0.0}) {
    const json out = run_cli({in.string(), "--until", "2", "--engine", "box2d", "--set",
                              "box2d.edge_radius=" + std::to_string(skin)},
                             "floor");
    EXPECT_EQ(out["engine_settings"]["edge_radius"].get<double>(), skin);
    const double y = out["disks"][0]["y"].get<double>();
    EXPECT_NEAR(y, r + skin, b2_linearSlop + 1e-6) << "skin " << skin;
    EXPECT_LE(y, r + skin + 1e-4);
    EXPECT_LT(std::abs(out["disks"][0]["vy"].get<double>()), 1e-3);
    EXPECT_EQ(out["time"].get<double>(), 2.0);
    EXPECT_EQ(out["events"]["steps"].get<long>(), 2000);
  }
}

TEST(SceneCli, OutputHoldsEveryKey) {
  const fs::path in = scene_file("clogsim_scene_keys.json", base_scene());
  const json out = run_cli({in.string(), "--until", "0.1", "--engine", "box2d"}, "keys");
  for (const char* k : {"gravity", "material", "walls", "disks", "time", "events", "kinetic_energy",
                        "engine", "engine_settings"})
    EXPECT_TRUE(out.contains(k)) << k;
  EXPECT_FALSE(out.contains("periodic"));
  EXPECT_FALSE(out.contains("pressure"));
  EXPECT_EQ(out["engine"], "box2d");
  EXPECT_EQ(out["time"].get<double>(), 0.1);
  EXPECT_EQ(out["events"]["steps"].get<long>(), 100);
  for (const char* k : {"restitution", "friction", "tangential_restitution"})
    EXPECT_TRUE(out["material"].contains(k)) << k;
  for (const char* k : {"translational", "rotational", "total"})
    EXPECT_TRUE(out["kinetic_energy"][k].is_number()) << k;
  ASSERT_EQ(out["disks"].size(), 3u);
  for (const auto& d : out["disks"])
    for (const char* k : {"x", "y", "vx", "vy", "omega", "angle", "radius", "mass"})
      EXPECT_TRUE(d[k].is_number()) << k;
  // The energies are those of the written state.
  double kt = 0, kr = 0;
  for (const auto& d : out["disks"]) {
    const double m = d["mass"], rr = d["radius"], vx = d["vx"], vy = d["vy"], w = d["omega"];
    kt += 0.5 * m * (vx * vx + vy * vy);
    kr += 0.25 * m * rr * rr * w * w;
  }
  EXPECT_NEAR(out["kinetic_energy"]["translational"].get<double>(), kt, 1e-12);
  EXPECT_NEAR(out["kinetic_energy"]["rotational"].get<double>(), kr, 1e-12);
  EXPECT_NEAR(out["kinetic_energy"]["total"].get<double>(), kt + kr, 1e-12);
}

// simulate advances in 100 stretches (for its progress line): the same events, and the same
// state at T, as one advance to T.
TEST(SceneCli, TheProgressStretchesLeaveTheRunAlone) {
  const json j = base_scene();
  const fs::path in = scene_file("clogsim_scene_stretches.json", j);
  const json out = run_cli({in.string(), "--until", "0.7"}, "stretches");
  const Scene s = parse_scene(j.dump());
  EdmdEngine engine(s, EdmdSettings{});
  engine.advance(0.7);
  const json direct = scene_result_json(s, engine);
  EXPECT_GT(direct["events"]["events"]["disk-wall"].get<long>(), 10) << direct["events"];
  for (const char* k : {"disks", "events", "kinetic_energy", "time"})
    EXPECT_EQ(out[k], direct[k]) << k;
}

TEST(SceneCli, WithoutOutTheJsonGoesToStdout) {
  const fs::path in = scene_file("clogsim_scene_stdout.json", floor_scene());
  testing::internal::CaptureStdout();
  EXPECT_EQ(simulate_command({in.string(), "--until", "0.01"}), 0);
  const json out = json::parse(testing::internal::GetCapturedStdout());
  // Without --engine: the event-driven engine, the default. The disk falls 0.3 - r = 0.235 m,
  // which takes 0.219 s, so by 0.01 s nothing has happened: no collision, only its flight.
  EXPECT_EQ(out["engine"], "edmd");
  EXPECT_EQ(out["events"]["events_total"].get<long>(), 0);
  EXPECT_NEAR(out["disks"][0]["y"].get<double>(), 0.3 - 0.5 * 9.8 * 0.01 * 0.01, 1e-15);
}

std::string cli_refusal(const std::vector<std::string>& args) {
  try {
    testing::internal::CaptureStdout();
    simulate_command(args);
    testing::internal::GetCapturedStdout();
  } catch (const SettingsError& e) {
    testing::internal::GetCapturedStdout();
    return e.what();
  }
  return "ACCEPTED";
}

TEST(SceneCli, BadInputIsRefused) {
  const std::string in = scene_file("clogsim_scene_cli.json", floor_scene()).string();
  EXPECT_REFUSED(cli_refusal({in, "--until", "0"}), "--until = 0 must be a time > 0 s");
  EXPECT_REFUSED(cli_refusal({in, "--until", "-1"}), "--until = -1 must be a time > 0 s");
  EXPECT_REFUSED(cli_refusal({in, "--until", "soon"}), "--until = 'soon' is not a finite number");
  EXPECT_REFUSED(cli_refusal({in, "--until", "inf"}), "--until = 'inf' is not a finite number");
  EXPECT_REFUSED(cli_refusal({in}), "simulate needs --until T");
  EXPECT_REFUSED(cli_refusal({"--until", "1"}), "simulate needs a scene file");
  EXPECT_REFUSED(cli_refusal({"/nonexistent/s.json", "--until", "1"}),
                 "cannot read scene file '/nonexistent/s.json'");
  EXPECT_REFUSED(cli_refusal({in, "--until", "1", "--engine", "lammps"}),
                 "run.engine = 'lammps' is not allowed");
  EXPECT_REFUSED(cli_refusal({in, "--until", "1", "--set", "box2d.time_stepp=0.01"}),
                 "unknown setting 'box2d.time_stepp' (did you mean 'box2d.time_step'?)");
  EXPECT_REFUSED(cli_refusal({in, "--until", "1", "--out", "/nonexistent/dir/o.json"}),
                 "--out '/nonexistent/dir/o.json' cannot be written");
  const std::string periodic = scene_file("clogsim_scene_cli_p.json", periodic_scene()).string();
  EXPECT_REFUSED(cli_refusal({periodic, "--until", "1", "--engine", "box2d"}),
                 "a periodic scene needs --engine edmd");
  // An empty periodic box was refused as "too small for cells of 2 m" (no disk, no size): it
  // runs, as an empty scene with walls does.
  json empty = periodic_scene();
  empty["disks"] = json::array();
  EXPECT_EQ(cli_refusal({scene_file("clogsim_scene_cli_e.json", empty).string(), "--until", "1"}),
            "ACCEPTED");
  // A tiny time is a number (strtod's ERANGE on underflow was read as "not finite").
  EXPECT_EQ(cli_refusal({in, "--until", "1e-320"}), "ACCEPTED");
  // An output below a file: the folder exists, as a file.
  const std::string file = scene_file("clogsim_scene_cli_f.json", floor_scene()).string();
  EXPECT_REFUSED(cli_refusal({in, "--until", "1", "--out", file + "/o.json"}),
                 "cannot be written: the folder '" + file + "' is not a folder");
  // The output replaces a regular file only: run as root with --out /dev/null, the rename put a
  // regular file in place of the device (found by a read-only audit). A pipe and a link stand in
  // for it here, so that a regression cannot touch /dev.
  const fs::path pipe = fs::temp_directory_path() / "clogsim_scene_cli_pipe";
  const fs::path link = fs::temp_directory_path() / "clogsim_scene_cli_link";
  fs::remove(pipe);
  fs::remove(link);
  ASSERT_EQ(::mkfifo(pipe.c_str(), 0600), 0);
  fs::create_symlink(file, link);
  for (const fs::path& special : {pipe, link})
    EXPECT_REFUSED(cli_refusal({in, "--until", "1", "--out", special.string()}),
                   "exists and is not a regular file");
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(pipe)));
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(link)));
  fs::remove(pipe);
  fs::remove(link);
  EXPECT_EQ(cli_refusal({in, "--until", "1", "--out", file}), "ACCEPTED");  // a regular file
}

// A scene has its own gravity and material and runs no experiment: --set material.friction=0.2
// ran with the file's 0.5, without a word (found by a read-only check of the README). Only the
// engines' settings and run.engine apply; the rest is refused, after the registry's own checks.
TEST(SceneCli, SettingsThatASceneIgnoresAreRefused) {
  const std::string in = scene_file("clogsim_scene_cli_ignored.json", floor_scene()).string();
  for (const std::string s : {"material.friction=0.2", "silo.width=2", "experiment.gravity=1",
                              "run.seed=3", "run.duration=2"})
    EXPECT_REFUSED(cli_refusal({in, "--until", "0.01", "--set", s}),
                   "--set " + s + " does nothing on a scene");
  EXPECT_REFUSED(cli_refusal({in, "--until", "0.01", "--set", "material.frictio=0.2"}),
                 "unknown setting 'material.frictio'");
  for (const std::string s : {"edmd.tc=1e-6", "box2d.time_step=1e-4", "run.engine=box2d"})
    EXPECT_EQ(cli_refusal({in, "--until", "0.01", "--set", s}), "ACCEPTED") << s;
}

// Box2D computes in single precision and caps a body's motion per step; it states its time on its
// step grid. What it would run as something else is refused (it used to run a 1e-46 kg disk as
// 1 kg, a disk at 3000 m/s at its cap of 2000, and to label the state of t = 1 ms as 1.4 ms).
TEST(SceneCli, WhatBox2DWouldRunAsSomethingElseIsRefused) {
  auto refused = [](json j, std::vector<std::string> more, const std::string& words) {
    const std::string in = scene_file("clogsim_scene_b2_refused.json", j).string();
    std::vector<std::string> args{in, "--engine", "box2d"};
    args.insert(args.end(), more.begin(), more.end());
    if (std::find(args.begin(), args.end(), "--until") == args.end())
      args.insert(args.end(), {"--until", "0.01"});
    EXPECT_REFUSED(cli_refusal(args), words);
    // The event-driven engine runs the same scene (in double precision, with no step).
    args[2] = "edmd";
    EXPECT_EQ(cli_refusal(args), "ACCEPTED");
  };
  json tiny = floor_scene();
  tiny["disks"][0]["mass"] = 1e-46;
  refused(tiny, {},
          "disk 0 mass = 1e-46 is beyond the single precision of the Box2D engine (as a float it "
          "would be 0)");
  json rough = floor_scene();
  rough["material"]["friction"] = 1e39;
  refused(rough, {}, "material.friction = 1e+39 is beyond the single precision");
  json fast = floor_scene();
  fast["disks"][0]["vx"] = 3000.0;
  refused(fast, {},
          "disk 0 starts at 3000 m/s and 0 rad/s: Box2D moves a body by at most "
          "b2_maxTranslation = 2 m");
  json spin = floor_scene();
  spin["disks"][0]["omega"] = 3000.0;
  refused(spin, {}, "per step of box2d.time_step = 0.001 s, and caps it there");
  refused(floor_scene(), {"--until", "0.0014"},
          "--until = 0.0014 s is not a whole number of Box2D steps (box2d.time_step = 0.001 s): "
          "its state would be that of t = 0.001 s");
  refused(floor_scene(), {"--until", "1e300"}, "--until = 1e300 s is beyond 9e15 steps");
}

// Walton's beta_0 is the event-driven engine's: on Box2D it does nothing, and the command says so.
TEST(SceneCli, Box2DWarnsThatItHasNoTangentialRestitution) {
  json j = floor_scene();
  j["material"]["tangential_restitution"] = 0.4;
  const std::string in = scene_file("clogsim_scene_b2_beta.json", j).string();
  for (const std::string engine : {"box2d", "edmd"}) {
    testing::internal::CaptureStderr();
    run_cli({in, "--until", "0.01", "--engine", engine}, "beta_" + engine);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(err.find("tangential_restitution = 0.4 has no effect on the box2d engine") !=
                  std::string::npos,
              engine == "box2d")
        << engine << ": " << err;
  }
}

// A disk that Box2D's per-step cap slows down is counted, and the command warns.
TEST(SceneCli, Box2DsSpeedCapIsCountedAndReported) {
  json j = floor_scene();
  j["walls"] = json::array();
  j["gravity"] = {0.0, -1e5};  // 2000 m/s, the cap at 1 ms, after 20 ms of fall
  const std::string in = scene_file("clogsim_scene_b2_cap.json", j).string();
  testing::internal::CaptureStderr();
  const json out = run_cli({in, "--until", "0.05", "--engine", "box2d"}, "cap");
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_GT(out["events"]["capped"].get<long long>(), 25);
  EXPECT_NEAR(out["disks"][0]["vy"].get<double>(), -2000.0, 1.0);  // not the 5000 m/s of physics
  EXPECT_NE(err.find("Box2D capped a disk's motion"), std::string::npos) << err;
}

// A disk in free fall (no floor under it) for 1e160 s falls 5e320 m, beyond the doubles: the
// command fails and writes nothing, rather than a state of nulls.
TEST(SceneCli, AStateBeyondTheRangeOfDoublesIsNotWritten) {
  json j = floor_scene();
  j["walls"] = json::array();
  const std::string in = scene_file("clogsim_scene_overflow.json", j).string();
  const fs::path out = fs::temp_directory_path() / "clogsim_scene_overflow_out.json";
  fs::remove(out);
  // Near the largest double (1e307) the stretches of the advance overflowed first (until * k =
  // inf, an engine's refusal of t_end = inf); the command says what happened to the disk instead.
  for (const char* until : {"1e160", "1e307"}) {
    testing::internal::CaptureStdout();
    try {
      simulate_command({in, "--until", until, "--out", out.string()});
      ADD_FAILURE() << "wrote an overflowed state at " << until;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("disk 0 has left the range of floating-point numbers"),
                std::string::npos)
          << e.what();
    }
    testing::internal::GetCapturedStdout();
    EXPECT_FALSE(fs::exists(out)) << until;
  }
}

// ------------------------------------------------------------------------------------------------
// Pressure (periodic scenes): checked on a stand-in engine that reports chosen counters.

class FakeEngine final : public Engine {
 public:
  FakeEngine(std::vector<DiskState> states, nlohmann::json counters, double t)
      : states_(std::move(states)), counters_(std::move(counters)), t_(t) {}
  std::string name() const override { return "fake"; }
  double time() const override { return t_; }
  std::vector<int> advance(double t_end) override {
    t_ = t_end;
    return {};
  }
  void apply_impulses(const std::vector<Vec2>&) override {}
  void place_disk(int, const Vec2&) override {}
  DiskState state(int id) const override { return states_.at(id); }
  void remove_wall(int) override {}
  nlohmann::json settings() const override { return {{"fake", true}}; }
  nlohmann::json counters() const override { return counters_; }

 private:
  std::vector<DiskState> states_;
  nlohmann::json counters_;
  double t_;
};

TEST(ScenePressure, KineticPlusVirialOverTwoTOverTheArea) {
  json j = periodic_scene();
  j["periodic"] = {2.0, 0.75};
  const Scene s = parse_scene(j.dump());
  std::vector<DiskState> st = s.initial;
  st[0].velocity = Vec2(3.0, 4.0);  // KE_t = m 25 / 2
  st[1].velocity = Vec2(0.0, -1.0);
  st[1].omega = 2.0;
  const double m = M_PI * 0.05 * 0.05, area = 1.5, T = 4.0;
  const double ke_final = 0.5 * m * 26.0;
  const double virial = 0.8, integral = 10.0;

  FakeEngine full(st, {{"virial", virial}, {"kinetic_time_integral", integral}}, T);
  const json a = scene_result_json(s, full);
  EXPECT_DOUBLE_EQ(a["pressure"].get<double>(), (integral / T + virial / (2.0 * T)) / area);
  EXPECT_DOUBLE_EQ(a["pressure_terms"]["kinetic"].get<double>(), integral / T / area);
  EXPECT_DOUBLE_EQ(a["pressure_terms"]["collisional"].get<double>(), virial / (2.0 * T) / area);
  EXPECT_EQ(a["pressure_terms"]["kinetic_term"], "time average");
  EXPECT_FALSE(a.contains("notes"));
  EXPECT_EQ(a["periodic"], json({2.0, 0.75}));
  EXPECT_EQ(a["events"]["virial"].get<double>(), virial);

  FakeEngine no_integral(st, {{"virial", virial}}, T);
  const json b = scene_result_json(s, no_integral);
  EXPECT_DOUBLE_EQ(b["pressure"].get<double>(), (ke_final + virial / (2.0 * T)) / area);
  EXPECT_EQ(b["pressure_terms"]["kinetic_term"], "final");
  ASSERT_TRUE(b.contains("notes"));
  EXPECT_NE(b["notes"].dump().find("kinetic_time_integral"), std::string::npos);

  FakeEngine no_virial(st, {{"events_total", 7}}, T);
  const json c = scene_result_json(s, no_virial);
  EXPECT_FALSE(c.contains("pressure"));
  EXPECT_FALSE(c.contains("pressure_terms"));
  ASSERT_TRUE(c.contains("notes"));
  EXPECT_NE(c["notes"].dump().find("pressure omitted"), std::string::npos);
  EXPECT_NE(c["notes"].dump().find("virial"), std::string::npos);
}

// A disk carried beyond 1e6 smallest radii from the origin (vx = 1e8 m/s for 0.1 s put one at
// x = 1e7 m): the output says it would not read back, and indeed it does not.
TEST(SceneOutput, ADiskBeyondTheReachIsNotedAsNotReadableBack) {
  const Scene s = parse_scene(base_scene().dump());
  std::vector<DiskState> st = s.initial;
  FakeEngine near(st, json::object(), 1.0);
  EXPECT_FALSE(scene_result_json(s, near).contains("notes"));
  // the smallest radius is 0.026 m: the reach is 26000 m
  st[2].position = Vec2(-26001.0, 0.4);
  FakeEngine far(st, json::object(), 1.0);
  const json out = scene_result_json(s, far);
  ASSERT_TRUE(out.contains("notes"));
  EXPECT_NE(out["notes"].dump().find("1 disk lies more than 26000 m"), std::string::npos)
      << out["notes"].dump();
  EXPECT_NE(out["notes"].dump().find("(the first: disk 2)"), std::string::npos);
  EXPECT_NE(refusal_of_text(out.dump()).find("disk 2 lies more than 26000 m"), std::string::npos)
      << refusal_of_text(out.dump());
}

TEST(ScenePressure, PeriodicPositionsAreWrittenInsideTheBox) {
  const Scene s = parse_scene(periodic_scene().dump());
  std::vector<DiskState> st = s.initial;
  st[0].position = Vec2(1.25, -0.25);
  st[1].position = Vec2(-3.0, 0.5);
  FakeEngine e(st, json::object(), 1.0);
  const json out = scene_result_json(s, e);
  EXPECT_DOUBLE_EQ(out["disks"][0]["x"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(out["disks"][0]["y"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(out["disks"][1]["x"].get<double>(), 0.0);
  EXPECT_NO_THROW(parse_scene(out.dump()));
}

}  // namespace
}  // namespace clogsim
