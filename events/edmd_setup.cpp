// The event-driven engine's construction: the scene's checks, walls and their corners, the disks,
// and the cell grid with the walls and corners each cell's disks can reach. The engine itself is
// described at the top of edmd_engine.cpp.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/scene_io.hpp"
#include "events/edmd_engine.hpp"
#include "events/edmd_engine_internal.hpp"

namespace clogsim {

using edmd_detail::fmt;

namespace {

constexpr double kHuge = 1e300;  // stands for infinity in cell bounds

// Does segment s come within the axis-aligned box [lo, hi] (bounds may be +-kHuge)? Liang-Barsky
// clipping of the segment against the box.
bool segment_meets_box(const Segment& s, const Vec2& lo, const Vec2& hi) {
  double t0 = 0.0, t1 = 1.0;
  const Vec2 d = s.b - s.a;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (s.a[k] < lo[k] || s.a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - s.a[k]) / d[k], tb = (hi[k] - s.a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

EdmdEngine::EdmdEngine(const Scene& scene, const EdmdSettings& settings)
    : settings_(settings), gravity_(scene.gravity), material_(scene.material) {
  settings_.validate_settings();
  cos_support_angle_ = std::cos(settings_.support_angle);
  // The scene's own checks (core/scene_io.hpp) are the engine's: finite gravity, the material's
  // ranges, the box, radii, masses, finite states, no overlaps beyond 1e-9 of the smaller radius.
  try {
    validate_scene(scene, "EdmdEngine");
  } catch (const SettingsError& e) {
    throw std::invalid_argument(e.what());
  }
  const int n = static_cast<int>(scene.disks.size());
  if (scene.periodic) {
    periodic_ = true;
    box_ = *scene.periodic;
    quarter_box_ = 0.25 * box_;
  }
  if (scene.exit_line) {
    has_exit_ = true;
    exit_y_ = *scene.exit_line;
  }

  walls_ = scene.walls;
  wall_live_.assign(walls_.size(), true);
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    std::array<int, 2> ends{};
    const Vec2 pts[2] = {walls_[w].segment.a, walls_[w].segment.b};
    for (int e = 0; e < 2; ++e) {
      int found = -1;
      for (std::size_t c = 0; c < corners_.size(); ++c)
        if (corners_[c].p == pts[e]) found = static_cast<int>(c);
      if (found < 0) {
        corners_.push_back({pts[e], 0});
        found = static_cast<int>(corners_.size()) - 1;
      }
      if (e == 1 && found == ends[0]) {  // zero-length wall: one corner, counted once
        ends[1] = -1;
        continue;
      }
      ends[e] = found;
      ++corners_[found].live_walls;
    }
    wall_corners_.push_back(ends);
  }

  disks_.resize(n);
  mark_.assign(n, 0);
  forced_since_.assign(n, -1.0);
  unbalanced_since_.assign(n, -1.0);
  unbalanced_class_.assign(n, -1);
  retry_at_.assign(n, 0.0);
  pile_wait_until_.assign(n, 0.0);
  if (settings_.pile_check > 0.0) next_pile_check_ = settings_.pile_check;
  for (int i = 0; i < n; ++i) {
    const DiskProperties& p = scene.disks[i];
    const DiskState& s = scene.initial[i];
    Disk& d = disks_[i];
    d.pos = s.position;
    d.vel = s.velocity;
    d.angle = s.angle;
    d.omega = s.omega;
    d.radius = p.radius;
    d.mass = p.mass;
    d.inv_mass = 1.0 / p.mass;
    d.inv_inertia = 1.0 / p.inertia;
    max_radius_ = std::max(max_radius_, p.radius);
  }
  // No disk, no size: cells of 1 m, or for a periodic box one seventh of its shorter side (it
  // needs 3 cells a side; an empty box was refused as "too small for cells of 2 m").
  if (n == 0) max_radius_ = periodic_ ? box_.minCoeff() / (7.0 * settings_.cell_factor) : 1.0;

  build_grid();

  queue_ = EventQueue(n);
  for (int i = 0; i < n; ++i) predict(i);
}

void EdmdEngine::build_grid() {
  const double side = settings_.cell_factor * 2.0 * max_radius_ * (1.0 + 1e-6);
  if (periodic_) {
    grid_origin_ = Vec2::Zero();
    nx_ = static_cast<int>(std::floor(box_.x() / side));
    ny_ = static_cast<int>(std::floor(box_.y() / side));
    if (nx_ < 3 || ny_ < 3)
      throw std::invalid_argument("EdmdEngine: the periodic box " + fmt(box_.x()) + " x " +
                                  fmt(box_.y()) +
                                  " is too small: each side must hold at least 3 cells of " +
                                  fmt(side) + " m (cell_factor times the largest diameter).");
    cell_size_ = Vec2(box_.x() / nx_, box_.y() / ny_);
  } else {
    Vec2 lo = Vec2::Constant(kHuge), hi = Vec2::Constant(-kHuge);
    auto grow = [&](const Vec2& p) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    };
    for (const Wall& w : walls_) {
      grow(w.segment.a);
      grow(w.segment.b);
    }
    for (const Disk& d : disks_) grow(d.pos);
    if (walls_.empty() && disks_.empty()) {
      lo = Vec2::Zero();
      hi = Vec2::Ones();
    }
    lo.array() -= side;
    hi.array() += side;
    const long long max_cells = 1 << 22;
    double s = side;
    for (;;) {
      nx_ = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / s)));
      ny_ = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / s)));
      if (static_cast<long long>(nx_) * ny_ <= max_cells) break;
      s *= 2.0;
    }
    grid_origin_ = lo;
    cell_size_ = Vec2(s, s);
  }
  cells_.assign(static_cast<std::size_t>(nx_) * ny_, Cell{});
  heads_.assign(cells_.size(), -1);
  // Walls and corners that a disk centred in each cell can touch: within max_radius of the cell
  // (boundary cells of a non-periodic grid extend to infinity outward).
  const double reach = max_radius_ * (1.0 + 1e-6) + 1e-12;
  for (int iy = 0; iy < ny_; ++iy)
    for (int ix = 0; ix < nx_; ++ix) {
      Vec2 lo(grid_origin_.x() + ix * cell_size_.x(), grid_origin_.y() + iy * cell_size_.y());
      Vec2 hi = lo + cell_size_;
      if (!periodic_) {
        if (ix == 0) lo.x() = -kHuge;
        if (iy == 0) lo.y() = -kHuge;
        if (ix == nx_ - 1) hi.x() = kHuge;
        if (iy == ny_ - 1) hi.y() = kHuge;
      }
      lo.array() -= reach;
      hi.array() += reach;
      Cell& c = cells_[cell_index(ix, iy)];
      for (std::size_t w = 0; w < walls_.size(); ++w)
        if (segment_meets_box(walls_[w].segment, lo, hi)) c.walls.push_back(static_cast<int>(w));
      for (std::size_t k = 0; k < corners_.size(); ++k) {
        const Vec2& p = corners_[k].p;
        if (p.x() >= lo.x() && p.x() <= hi.x() && p.y() >= lo.y() && p.y() <= hi.y())
          c.corners.push_back(static_cast<int>(k));
      }
    }
  for (std::size_t i = 0; i < disks_.size(); ++i) link(static_cast<int>(i), cell_of(disks_[i].pos));
}

}  // namespace clogsim
