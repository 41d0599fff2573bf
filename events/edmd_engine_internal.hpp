// What the event-driven engine's source files share (not part of its interface): the loop over a
// cell's 3x3 neighbourhood, the contacts sleeping counts, a prefetch hint and the 17-digit format
// of its error messages.
// Included by events/edmd_*.cpp only.
#pragma once

#include <algorithm>
#include <array>
#include <sstream>
#include <string>

#include "events/edmd_engine.hpp"
#include "geometry/segment.hpp"

namespace clogsim {
namespace edmd_detail {

// A collision is executed only if the pair's gap is below this fraction of the smaller radius
// (edmd_engine.cpp, "Round-off"); the stall guard names a disk too fast for it.
inline constexpr double kRecheckGap = 1e-8;

// Every digit of x, so that a message names the exact time or position.
inline std::string fmt(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

// A hint to start loading p's cache line (no effect on results).
inline void prefetch(const void* p) {
#if defined(__GNUC__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

}  // namespace edmd_detail

// The disks of the 3x3 cells around c, row by row and each cell's list in order (the order
// decides ties between equal event times, so it is part of the results). This is the engine's
// hot loop, and memory-bound: the first disk of every non-empty cell is prefetched before any is
// visited, so that their cache misses overlap instead of following one another (at the gas's
// density most cells hold 0 or 1 disk). Periodic indices wrap by one comparison, not a division.
template <class F>
void EdmdEngine::for_neighbour_disks(int c, F&& f) const {
  const int cx = c % nx_, cy = c / nx_;
  std::array<int, 9> first{};
  int n = 0;
  for (int dy = -1; dy <= 1; ++dy) {
    int iy = cy + dy;
    if (iy < 0 || iy >= ny_) {
      if (!periodic_) continue;
      iy += iy < 0 ? ny_ : -ny_;
    }
    for (int dx = -1; dx <= 1; ++dx) {
      int ix = cx + dx;
      if (ix < 0 || ix >= nx_) {
        if (!periodic_) continue;
        ix += ix < 0 ? nx_ : -nx_;
      }
      const int head = heads_[cell_index(ix, iy)];
      if (head < 0) continue;
      edmd_detail::prefetch(&disks_[head]);
      first[n++] = head;
    }
  }
  for (int k = 0; k < n; ++k)
    for (int j = first[k]; j >= 0; j = disks_[j].next) f(j);
}

// The contacts of disk i, at position p, that sleeping counts (the support test, the joint test,
// the pile check): f(-1, n) for each live wall closer than contact_gap R, f(j, n) for each other
// disk j that counts(j) accepts closer than contact_gap min(R_i, R_j); n is the unit vector from
// the contact to i's centre. Walls first, then the disks in for_neighbour_disks's order.
template <class Counts, class F>
void EdmdEngine::for_each_contact(int i, const Vec2& p, Counts&& counts, F&& f) const {
  const Disk& d = disks_[i];
  for (int w : cells_[d.cell].walls) {
    if (!wall_live_[w]) continue;
    const Vec2 dr = p - closest_point(walls_[w].segment, p);
    const double dist = dr.norm();
    if (dist > 0.0 && dist - d.radius < settings_.contact_gap * d.radius) f(-1, dr / dist);
  }
  for_neighbour_disks(d.cell, [&](int j) {
    if (j == i || !counts(j)) return;
    const Disk& o = disks_[j];
    const Vec2 dr = min_image(p - position_at(o, time_));
    const double dist = dr.norm();
    if (dist > 0.0 &&
        dist - (d.radius + o.radius) < settings_.contact_gap * std::min(d.radius, o.radius))
      f(j, dr / dist);
  });
}

}  // namespace clogsim
