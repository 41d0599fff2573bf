#include "core/scene_io.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <tuple>

#include "core/settings.hpp"

namespace clogsim {
namespace {

using nlohmann::json;

// Relative tolerance of the overlap tests: the EDMD engine's own (events/edmd_engine.cpp), so that
// a scene read here is never refused by the engine for a round-off overlap, and vice versa.
constexpr double kOverlapTolerance = 1e-9;

std::string fmt(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

/// A computed length for a message (an overlap, a distance): six significant digits.
std::string approx(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string element(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

/// "a string (\"abc\")": what was found where something else belongs, shortened.
std::string describe(const json& j) {
  if (j.is_null()) return "null";
  std::string text = j.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  const std::string type = j.type_name();
  const std::string article = (type == "array" || type == "object") ? "an " : "a ";
  return article + type + " (" + text + ")";
}

/// Reads the JSON tree, naming every refusal by its path ("disks[3].radius").
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& msg) const {
    throw SettingsError(source_ + ": " + msg);
  }

  /// Refuse keys of `obj` that are neither in `known` nor in `ignored`.
  void check_keys(const json& obj, const std::string& path, const std::vector<std::string>& known,
                  const std::vector<std::string>& ignored = {}) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      const std::string& key = it.key();
      if (std::find(known.begin(), known.end(), key) != known.end() ||
          std::find(ignored.begin(), ignored.end(), key) != ignored.end())
        continue;
      std::string best;
      std::size_t best_d = std::string::npos;
      for (const auto& k : known) {
        const std::size_t d = edit_distance(key, k);
        if (d < best_d) best_d = d, best = k;
      }
      std::string msg = "unknown key '" + join(path, key) + "'";
      if (!best.empty()) msg += " (did you mean '" + best + "'?)";
      fail(msg);
    }
  }

  const json& object(const json& j, const std::string& path) const {
    if (!j.is_object())
      fail((path.empty() ? "the scene" : path) + " must be a JSON object, got " + describe(j));
    return j;
  }

  const json& array(const json& j, const std::string& path) const {
    if (!j.is_array()) fail(path + " must be an array, got " + describe(j));
    return j;
  }

  const json& required(const json& obj, const std::string& path, const std::string& key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail("missing key '" + join(path, key) + "'");
    return *it;
  }

  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path + " must be a number, got " + describe(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path + " = " + fmt(v) + " is not a finite number");
    return v;
  }

  double number(const json& obj, const std::string& path, const std::string& key) const {
    return number(required(obj, path, key), join(path, key));
  }

  double number_or(const json& obj, const std::string& path, const std::string& key,
                   double fallback) const {
    const auto it = obj.find(key);
    return it == obj.end() ? fallback : number(*it, join(path, key));
  }

  Vec2 pair(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 2)
      fail(path + " must be an array of two numbers [x, y], got " + describe(j));
    return Vec2(number(j[0], element(path, 0)), number(j[1], element(path, 1)));
  }

 private:
  std::string source_;
};

const std::vector<std::string> kDiskKeys = {"x",     "y",     "vx",     "vy",
                                            "omega", "angle", "radius", "mass"};

// The keys that a result file adds to the schema (scene_result_json); reading ignores them.
const std::vector<std::string> kResultKeys = {"time",           "engine",         "engine_settings",
                                              "events",         "kinetic_energy", "pressure",
                                              "pressure_terms", "notes"};

/// A SAX pass over valid JSON text that throws SettingsError naming the path of the first key
/// that occurs twice in one object (the DOM parser silently keeps the last). A separate pass,
/// because nlohmann's parser callback makes parsing some 30 times slower.
class DuplicateKeyCheck final : public json::json_sax_t {
 public:
  explicit DuplicateKeyCheck(std::string source) : source_(std::move(source)) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(json::number_integer_t) override { return value(); }
  bool number_unsigned(json::number_unsigned_t) override { return value(); }
  bool number_float(json::number_float_t, const json::string_t&) override { return value(); }
  bool string(json::string_t&) override { return value(); }
  bool binary(json::binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool key(json::string_t& key) override {
    Frame& f = frames_[depth_ - 1];
    if (std::find(f.seen.begin(), f.seen.end(), key) != f.seen.end()) {
      f.key = key;
      throw SettingsError(source_ + ": duplicate key '" + path() + "' (remove one of them)");
    }
    f.seen.push_back(key);
    f.key = key;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;  // the DOM parse, which runs first, has reported it
  }

 private:
  struct Frame {
    bool is_array;
    std::size_t index;  // arrays: the element being read
    std::string key;    // objects: the key being read
    std::vector<std::string> seen;
  };
  bool value() {
    if (depth_ > 0 && frames_[depth_ - 1].is_array) ++frames_[depth_ - 1].index;
    return true;
  }
  bool open(bool is_array) {
    if (depth_ == frames_.size()) frames_.emplace_back();
    Frame& f = frames_[depth_++];
    f.is_array = is_array;
    f.index = 0;
    f.seen.clear();  // keeps its capacity: no allocation per object
    return true;
  }
  bool close() {
    --depth_;
    if (depth_ > 0 && frames_[depth_ - 1].is_array) ++frames_[depth_ - 1].index;
    return true;
  }
  std::string path() const {
    std::string p;
    for (std::size_t d = 0; d < depth_; ++d)
      p = frames_[d].is_array ? element(p, frames_[d].index) : join(p, frames_[d].key);
    return p;
  }
  std::string source_;
  std::vector<Frame> frames_;  // frames_[0, depth_) are open; the rest are kept for reuse
  std::size_t depth_ = 0;
};

// ------------------------------------------------------------------------------------------------
// Overlaps: a grid of square cells one largest diameter wide, so that two overlapping disks are
// in the same or in adjacent cells. The cells are kept as a sorted list of (cell, disk), so an
// empty region costs nothing and a sparse scene spread over kilometres is as cheap as a dense one.
// Cell indices are clamped to +-2^50: clamping is monotonic and never separates adjacent cells, so
// far-away disks only share a cell (slower), they are never missed.

class CellGrid {
 public:
  using Cell = std::pair<std::int64_t, std::int64_t>;

  CellGrid(const Scene& scene, double side) : periodic_(scene.periodic.has_value()), side_(side) {
    const std::size_t n = scene.initial.size();
    origin_ = Vec2::Zero();
    if (periodic_) {
      box_ = *scene.periodic;
      for (int k = 0; k < 2; ++k) {
        const double cells = std::floor(std::min(box_[k] / side_, 1e12));
        count_[k] = std::max<std::int64_t>(1, static_cast<std::int64_t>(cells));
      }
    } else if (n > 0) {
      origin_ = scene.initial[0].position;
      for (const DiskState& s : scene.initial) origin_ = origin_.cwiseMin(s.position);
    }
    entries_.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
      entries_.push_back({cell_of(scene.initial[i].position), static_cast<int>(i)});
    std::sort(entries_.begin(), entries_.end());
  }

  Cell cell_of(const Vec2& p) const {
    if (periodic_) {
      Cell c;
      for (int k = 0; k < 2; ++k) {
        const double width = box_[k] / static_cast<double>(count_[k]);
        auto v = static_cast<std::int64_t>(std::floor(p[k] / width));
        (k == 0 ? c.first : c.second) = std::clamp<std::int64_t>(v, 0, count_[k] - 1);
      }
      return c;
    }
    return {index((p.x() - origin_.x()) / side_), index((p.y() - origin_.y()) / side_)};
  }

  /// The cells at most one step from c (with periodic wrap-around), each once.
  std::vector<Cell> neighbourhood(const Cell& c) const {
    std::vector<Cell> cells;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        Cell d{c.first + dx, c.second + dy};
        if (periodic_) {
          d.first = (d.first % count_[0] + count_[0]) % count_[0];
          d.second = (d.second % count_[1] + count_[1]) % count_[1];
        }
        if (std::find(cells.begin(), cells.end(), d) == cells.end()) cells.push_back(d);
      }
    return cells;
  }

  /// Call f(disk) for every disk in cell c.
  template <class F>
  void for_disks_in(const Cell& c, F&& f) const {
    auto it = std::lower_bound(entries_.begin(), entries_.end(), std::make_pair(c, -1));
    for (; it != entries_.end() && it->first == c; ++it) f(it->second);
  }

 private:
  static std::int64_t index(double u) {
    constexpr double kLimit = 1125899906842624.0;  // 2^50
    return static_cast<std::int64_t>(std::floor(std::clamp(u, -kLimit, kLimit)));
  }
  bool periodic_;
  double side_;
  Vec2 origin_;
  Vec2 box_ = Vec2::Zero();
  std::array<std::int64_t, 2> count_{1, 1};
  std::vector<std::pair<Cell, int>> entries_;
};

Vec2 min_image(Vec2 d, const std::optional<Vec2>& box) {
  if (box)
    for (int k = 0; k < 2; ++k) d[k] -= (*box)[k] * std::round(d[k] / (*box)[k]);
  return d;
}

json disk_json(const DiskProperties& p, const DiskState& s) {
  return {{"x", s.position.x()},  {"y", s.position.y()}, {"vx", s.velocity.x()},
          {"vy", s.velocity.y()}, {"omega", s.omega},    {"angle", s.angle},
          {"radius", p.radius},   {"mass", p.mass}};
}

/// The scene's constant part with the disks in `states`.
json scene_json(const Scene& scene, const std::vector<DiskState>& states) {
  json j;
  j["gravity"] = {scene.gravity.x(), scene.gravity.y()};
  j["material"] = {{"restitution", scene.material.restitution},
                   {"friction", scene.material.friction},
                   {"tangential_restitution", scene.material.tangential_restitution}};
  if (scene.periodic) j["periodic"] = {scene.periodic->x(), scene.periodic->y()};
  json walls = json::array();
  for (const Wall& w : scene.walls)
    walls.push_back(
        {{"a", {w.segment.a.x(), w.segment.a.y()}}, {"b", {w.segment.b.x(), w.segment.b.y()}}});
  j["walls"] = std::move(walls);
  json disks = json::array();
  for (std::size_t i = 0; i < scene.disks.size(); ++i)
    disks.push_back(disk_json(scene.disks[i], states[i]));
  j["disks"] = std::move(disks);
  return j;
}

/// x wrapped into [0, L) (a value that rounds up to L becomes 0).
double wrap(double x, double length) {
  double w = x - length * std::floor(x / length);
  if (w >= length || w < 0.0) w = 0.0;
  return w;
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Reading

Scene scene_from_json(const json& j, const std::string& source) {
  const Reader r(source);
  r.object(j, "");
  r.check_keys(j, "", {"gravity", "material", "periodic", "walls", "disks"}, kResultKeys);

  Scene scene;
  scene.gravity = r.pair(r.required(j, "", "gravity"), "gravity");

  const json& m = r.object(r.required(j, "", "material"), "material");
  r.check_keys(m, "material", {"restitution", "friction", "tangential_restitution"});
  scene.material.restitution = r.number(m, "material", "restitution");
  scene.material.friction = r.number(m, "material", "friction");
  scene.material.tangential_restitution = r.number_or(m, "material", "tangential_restitution", 0.0);

  if (j.contains("periodic")) scene.periodic = r.pair(j["periodic"], "periodic");

  if (j.contains("walls")) {
    const json& walls = r.array(j["walls"], "walls");
    for (std::size_t w = 0; w < walls.size(); ++w) {
      const std::string path = element("walls", w);
      const json& wj = r.object(walls[w], path);
      r.check_keys(wj, path, {"a", "b"});
      Wall wall;
      wall.segment.a = r.pair(r.required(wj, path, "a"), join(path, "a"));
      wall.segment.b = r.pair(r.required(wj, path, "b"), join(path, "b"));
      scene.walls.push_back(wall);
    }
  }

  const json& disks = r.array(r.required(j, "", "disks"), "disks");
  scene.disks.reserve(disks.size());
  scene.initial.reserve(disks.size());
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const std::string path = element("disks", i);
    const json& d = r.object(disks[i], path);
    r.check_keys(d, path, kDiskKeys);
    DiskProperties p;
    DiskState s;
    s.position = Vec2(r.number(d, path, "x"), r.number(d, path, "y"));
    s.velocity = Vec2(r.number_or(d, path, "vx", 0.0), r.number_or(d, path, "vy", 0.0));
    s.omega = r.number_or(d, path, "omega", 0.0);
    s.angle = r.number_or(d, path, "angle", 0.0);
    p.radius = r.number(d, path, "radius");
    if (!(p.radius > 0.0))
      r.fail(join(path, "radius") + " = " + fmt(p.radius) + " must be positive");
    // Areal density 1 kg/m^2 unless the mass is given.
    p.mass = r.number_or(d, path, "mass", M_PI * p.radius * p.radius);
    if (!(p.mass > 0.0)) r.fail(join(path, "mass") + " = " + fmt(p.mass) + " must be positive");
    p.inertia = 0.5 * p.mass * p.radius * p.radius;
    scene.disks.push_back(p);
    scene.initial.push_back(s);
  }

  validate_scene(scene, source);
  return scene;
}

Scene parse_scene(const std::string& text, const std::string& source) {
  // A scene is 3 levels deep (disks[i].x). Far deeper nesting is refused as it is read: a value
  // 1e5 levels deep parses, but describing it in a refusal (json::dump recurses) overflowed the
  // stack (found by a read-only audit).
  constexpr int kMaxDepth = 64;
  auto shallow = [&](int depth, json::parse_event_t, json&) {
    if (depth > kMaxDepth)
      throw SettingsError(source + ": the JSON is nested more than " + std::to_string(kMaxDepth) +
                          " levels deep; a scene is 3 levels deep (disks[i].x)");
    return true;
  };
  json j;
  try {
    j = json::parse(text, shallow);
  } catch (const json::exception& e) {
    // nlohmann's messages start with "[json.exception.parse_error.101] "; keep the sentence.
    std::string what = e.what();
    const auto close = what.find("] ");
    if (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos)
      what = what.substr(close + 2);
    throw SettingsError(source + ": invalid JSON: " + what);
  }
  DuplicateKeyCheck duplicates(source);
  json::sax_parse(text, &duplicates);
  return scene_from_json(j, source);
}

Scene read_scene(const std::filesystem::path& file) {
  // (some 100 bytes per disk: 4 GiB is tens of millions of disks)
  return parse_scene(read_text_input(file, "scene file", std::size_t{4} << 30), file.string());
}

void validate_scene(const Scene& scene, const std::string& source) {
  auto fail = [&](const std::string& msg) { throw SettingsError(source + ": " + msg); };
  auto finite = [](const Vec2& v) { return std::isfinite(v.x()) && std::isfinite(v.y()); };
  const std::size_t n = scene.disks.size();
  if (scene.initial.size() != n)
    fail(std::to_string(n) + " disks but " + std::to_string(scene.initial.size()) +
         " initial states");
  if (!finite(scene.gravity)) fail("gravity is not finite");

  const Material& m = scene.material;
  if (!(m.restitution >= 0.0 && m.restitution <= 1.0))
    fail("material.restitution = " + fmt(m.restitution) + " is outside the allowed range [0, 1]");
  if (!(m.friction >= 0.0 && std::isfinite(m.friction)))
    fail("material.friction = " + fmt(m.friction) + " is outside the allowed range [0, inf)");
  if (!(m.tangential_restitution >= -1.0 && m.tangential_restitution <= 1.0))
    fail("material.tangential_restitution = " + fmt(m.tangential_restitution) +
         " is outside the allowed range [-1, 1]");

  if (scene.periodic) {
    const Vec2 box = *scene.periodic;
    if (!(box.x() > 0.0 && box.y() > 0.0) || !finite(box))
      fail("periodic = [" + fmt(box.x()) + ", " + fmt(box.y()) +
           "]: the box sides must be positive and finite");
    if (!scene.walls.empty())
      fail("'walls' and 'periodic' cannot be combined: a periodic box has no walls (" +
           std::to_string(scene.walls.size()) + " given)");
    if (scene.exit_line) fail("a periodic box cannot have an exit line");
  }
  if (scene.exit_line && !std::isfinite(*scene.exit_line)) fail("the exit line is not finite");
  for (std::size_t w = 0; w < scene.walls.size(); ++w)
    if (!finite(scene.walls[w].segment.a) || !finite(scene.walls[w].segment.b))
      fail("wall " + std::to_string(w) + " has a non-finite end point");

  double max_radius = 0.0, min_radius = INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const DiskProperties& p = scene.disks[i];
    const DiskState& s = scene.initial[i];
    const std::string who = "disk " + std::to_string(i);
    if (!(p.radius > 0.0) || !std::isfinite(p.radius))
      fail(who + " has radius " + fmt(p.radius) + "; it must be positive and finite");
    if (!(p.mass > 0.0) || !std::isfinite(p.mass))
      fail(who + " has mass " + fmt(p.mass) + "; it must be positive and finite");
    if (!(p.inertia > 0.0) || !std::isfinite(p.inertia))
      fail(who + " has moment of inertia " + fmt(p.inertia) + "; it must be positive and finite");
    // Speeds stay below light's, so a disk's energy stays below m c^2 (and I (c/r)^2): beyond
    // 1e300 J the sums and products of energies overflow (a mass of 1e308 kg at 1 km/s wrote a
    // kinetic energy of null).
    constexpr double kMaxEnergy = 1e300;
    const double c2 = kSpeedOfLight * kSpeedOfLight;
    if (!(p.mass * c2 < kMaxEnergy) || !(p.inertia * c2 / (p.radius * p.radius) < kMaxEnergy))
      fail(who + " has mass " + fmt(p.mass) + " kg (moment of inertia " + fmt(p.inertia) +
           " kg m^2): its energy near light speed would leave the range of doubles; masses must "
           "be below " +
           fmt(kMaxEnergy / c2) + " kg");
    if (!finite(s.position) || !finite(s.velocity) || !std::isfinite(s.angle) ||
        !std::isfinite(s.omega))
      fail(who + " has a non-finite position, velocity, angle or omega");
    // Beyond the speed of light a state is not physical, and the squares of such speeds come
    // near the range of doubles, where contact times overflow and disks pass through walls.
    if (s.velocity.norm() >= kSpeedOfLight || std::abs(s.omega) * p.radius >= kSpeedOfLight)
      fail(who + " moves at " + fmt(s.velocity.norm()) + " m/s with a rim speed of " +
           fmt(std::abs(s.omega) * p.radius) + " m/s: faster than light");
    if (scene.periodic) {
      const Vec2 box = *scene.periodic;
      if (!(s.position.x() >= 0.0 && s.position.x() < box.x() && s.position.y() >= 0.0 &&
            s.position.y() < box.y()))
        fail(who + " at (" + fmt(s.position.x()) + ", " + fmt(s.position.y()) +
             ") is outside the periodic box [0, " + fmt(box.x()) + ") x [0, " + fmt(box.y()) + ")");
      if (2.0 * p.radius > box.minCoeff())
        fail(who + " of radius " + fmt(p.radius) + " is wider than the periodic box " +
             fmt(box.x()) + " x " + fmt(box.y()) + " and would overlap its own image");
    }
    max_radius = std::max(max_radius, p.radius);
    min_radius = std::min(min_radius, p.radius);
  }
  if (n == 0) return;

  // Beyond kReachInSmallestRadii from the origin the geometry is no longer exact to the contact
  // tolerance; far enough out the squares overflow (a wall from x = -1e200 to 1e200 let a disk
  // fall through it).
  const double reach = kReachInSmallestRadii * min_radius;
  const auto refuse_far = [&](const Vec2& v, const std::string& what) {
    if (std::abs(v.x()) <= reach && std::abs(v.y()) <= reach) return;
    fail(what + " lies more than " + fmt(reach) +
         " m (1e6 times the smallest radius) from the origin, beyond the range in which contacts "
         "are resolved to round-off; move the origin or rescale the scene");
  };
  for (std::size_t w = 0; w < scene.walls.size(); ++w) {
    refuse_far(scene.walls[w].segment.a, "an end of wall " + std::to_string(w));
    refuse_far(scene.walls[w].segment.b, "an end of wall " + std::to_string(w));
  }
  for (std::size_t i = 0; i < n; ++i)
    refuse_far(scene.initial[i].position, "disk " + std::to_string(i));
  if (scene.periodic) refuse_far(*scene.periodic, "a corner of the periodic box");

  const CellGrid grid(scene, 2.0 * max_radius * (1.0 + 1e-9));
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& pi = scene.initial[i].position;
    const double ri = scene.disks[i].radius;
    for (const auto& cell : grid.neighbourhood(grid.cell_of(pi))) {
      grid.for_disks_in(cell, [&](int jj) {
        const auto j = static_cast<std::size_t>(jj);
        if (j <= i) return;
        const double rj = scene.disks[j].radius;
        const double dist = min_image(pi - scene.initial[j].position, scene.periodic).norm();
        if (dist < (ri + rj) - kOverlapTolerance * std::min(ri, rj))
          fail("disks " + std::to_string(i) + " and " + std::to_string(j) + " overlap by " +
               approx(ri + rj - dist) + " m (centres " + approx(dist) + " m apart, radii " +
               fmt(ri) + " + " + fmt(rj) + ")");
      });
    }
  }

  // Disk-wall: the cells of each wall's bounding box grown by the largest radius; a wall whose box
  // covers more cells than there are disks is tested against every disk instead.
  for (std::size_t w = 0; w < scene.walls.size(); ++w) {
    const Segment& seg = scene.walls[w].segment;
    auto check = [&](std::size_t i) {
      const double r = scene.disks[i].radius;
      const double dist = distance(seg, scene.initial[i].position);
      if (dist < r * (1.0 - kOverlapTolerance))
        fail("disk " + std::to_string(i) + " overlaps wall " + std::to_string(w) + " by " +
             approx(r - dist) + " m (its centre is " + approx(dist) + " m from the wall, radius " +
             fmt(r) + ")");
    };
    const Vec2 grow = Vec2::Constant(max_radius);
    const auto lo = grid.cell_of(seg.a.cwiseMin(seg.b) - grow);
    const auto hi = grid.cell_of(seg.a.cwiseMax(seg.b) + grow);
    const double cells = (static_cast<double>(hi.first - lo.first) + 1.0) *
                         (static_cast<double>(hi.second - lo.second) + 1.0);
    if (cells > static_cast<double>(n)) {
      for (std::size_t i = 0; i < n; ++i) check(i);
      continue;
    }
    for (auto cx = lo.first; cx <= hi.first; ++cx)
      for (auto cy = lo.second; cy <= hi.second; ++cy)
        grid.for_disks_in({cx, cy}, [&](int i) { check(static_cast<std::size_t>(i)); });
  }
}

// ------------------------------------------------------------------------------------------------
// Writing

nlohmann::json scene_to_json(const Scene& scene) {
  return scene_json(scene, scene.initial);
}

nlohmann::json scene_result_json(const Scene& scene, const Engine& engine) {
  const double t = engine.time();
  double translational = 0.0, rotational = 0.0;
  std::vector<DiskState> states(scene.disks.size());
  for (std::size_t i = 0; i < scene.disks.size(); ++i) {
    const DiskProperties& p = scene.disks[i];
    DiskState& s = states[i];
    s = engine.state(static_cast<int>(i));
    if (scene.periodic)
      s.position = Vec2(wrap(s.position.x(), scene.periodic->x()),
                        wrap(s.position.y(), scene.periodic->y()));
    translational += 0.5 * p.mass * s.velocity.squaredNorm();
    rotational += 0.5 * p.inertia * s.omega * s.omega;
  }
  json j = scene_json(scene, states);
  j["time"] = t;
  j["engine"] = engine.name();
  j["engine_settings"] = engine.settings();
  const json counters = engine.counters();
  j["events"] = counters;
  j["kinetic_energy"] = {{"translational", translational},
                         {"rotational", rotational},
                         {"total", translational + rotational}};

  json notes = json::array();
  if (scene.periodic) {
    const double area = scene.periodic->x() * scene.periodic->y();
    const auto virial = counters.find("virial");
    const auto integral = counters.find("kinetic_time_integral");
    if (!(t > 0.0)) {
      notes.push_back("pressure omitted: it is an average over [0, T] and T = 0");
    } else if (virial == counters.end() || !virial->is_number()) {
      notes.push_back("pressure omitted: the " + engine.name() +
                      " engine does not report counters()[\"virial\"], the sum over disk-disk "
                      "collisions of r_ij . J_i");
    } else {
      // P A = N k T + (1 / (2 T)) sum r_ij . J_i; in 2D N k T is the translational kinetic energy.
      double kinetic = translational;
      std::string kinetic_term = "final";
      if (integral != counters.end() && integral->is_number()) {
        kinetic = integral->get<double>() / t;
        kinetic_term = "time average";
      } else {
        notes.push_back(
            "the kinetic term of the pressure is the translational kinetic energy at "
            "T, not its average over [0, T]: the engine does not report "
            "counters()[\"kinetic_time_integral\"]");
      }
      const double collisional = virial->get<double>() / (2.0 * t);
      j["pressure"] = (kinetic + collisional) / area;
      j["pressure_terms"] = {{"kinetic", kinetic / area},
                             {"collisional", collisional / area},
                             {"kinetic_term", kinetic_term}};
    }
  }
  // A disk carried beyond the reach that read_scene allows: say so, since the README promises
  // that an output reads back as a scene.
  if (!scene.disks.empty()) {
    double min_radius = scene.disks[0].radius;
    for (const DiskProperties& p : scene.disks) min_radius = std::min(min_radius, p.radius);
    const double reach = kReachInSmallestRadii * min_radius;
    int far = 0, first = -1;
    for (std::size_t i = 0; i < states.size(); ++i)
      if (std::abs(states[i].position.x()) > reach || std::abs(states[i].position.y()) > reach) {
        if (far++ == 0) first = static_cast<int>(i);
      }
    if (far > 0)
      notes.push_back(std::to_string(far) + " disk" + (far > 1 ? "s lie" : " lies") +
                      " more than " + fmt(reach) + " m (1e6 times the smallest radius) from the " +
                      "origin (the first: disk " + std::to_string(first) +
                      "): read back as a scene, this output would be refused");
  }
  if (!notes.empty()) j["notes"] = notes;
  return j;
}

}  // namespace clogsim
