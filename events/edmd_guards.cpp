// The event-driven engine's guards: the energy audit of every collision, the stall guard, the
// description of an event for error messages, and the validate mode's overlap scan (edmd.validate).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "events/collision_rule.hpp"
#include "events/edmd_engine.hpp"
#include "events/edmd_engine_internal.hpp"
#include "geometry/contact_time.hpp"

namespace clogsim {

using edmd_detail::fmt;
using edmd_detail::kRecheckGap;

namespace {

constexpr double kOverlapTolerance = 1e-9;  // validate mode / smaller radius
constexpr double kEnergyTolerance = 1e-9;   // energy audit / energies of the collision

}  // namespace

// The energy audit of one application of Walton's rule (disk i with disk j, or with an immovable
// body for j = -1; restitution e, normal approach speed `approach`, inv_mass = 1/m_1 + 1/m_2;
// kinetic energies `before` and `after`). A gain beyond what e allows
// (energy_gain_beyond_restitution) by more than kEnergyTolerance of the energies involved means
// the rule launched the disks, as the lift's defect repaired at 88d95df did (up to 129 m/s into a
// disk at rest): it is counted ("energy_gains", "largest_energy_gain" in counters()) and, in
// validate mode, fatal. A non-finite energy after it is fatal in any mode.
void EdmdEngine::audit_energy(int i, int j, double restitution, double approach, double inv_mass,
                              double before, double after) {
  const double gain =
      energy_gain_beyond_restitution(restitution, approach, inv_mass, before, after);
  if (std::isfinite(after) && gain <= kEnergyTolerance * std::max(before, after)) return;
  flag_energy_gain(
      i, j, gain, before, after,
      "Walton's rule (restitution " + fmt(restitution) + ", approach " + fmt(approach) + " m/s)");
}

// The audit of a jam (the crash barrier): merging or stopping the linear velocities cannot add
// kinetic energy, and the lift off an immovable body adds at most m (2 lift_speed)^2 / 2.
void EdmdEngine::audit_jam(int i, int j, double before, double after) {
  const double lift = 2.0 * settings_.lift_speed;
  const double gain = after - before - (j < 0 ? 0.5 * disks_[i].mass * lift * lift : 0.0);
  if (std::isfinite(after) && gain <= kEnergyTolerance * std::max(before, after)) return;
  flag_energy_gain(i, j, gain, before, after, "the crash barrier's plastic jam");
}

// A collision the audit flagged: counted, and fatal in validate mode. A non-finite velocity
// cannot be continued (the disk would drop out of every prediction unseen): fatal in any mode.
void EdmdEngine::flag_energy_gain(int i, int j, double gain, double before, double after,
                                  const std::string& what) {
  ++energy_gains_;
  if (std::isfinite(gain)) largest_energy_gain_ = std::max(largest_energy_gain_, gain);
  if (!settings_.validate && std::isfinite(after)) return;
  const std::string collision =
      "the collision of disk " + std::to_string(i) +
      (j >= 0 ? " with disk " + std::to_string(j) : std::string(" with an immovable body")) +
      " at t = " + fmt(time_);
  if (!std::isfinite(after))
    throw std::logic_error("EdmdEngine: " + what + " left a non-finite velocity in " + collision +
                           " (kinetic energy before: " + fmt(before) + " J).");
  throw std::logic_error("EdmdEngine (validate): " + what + " added " + fmt(gain) +
                         " J of kinetic energy beyond what it allows (before: " + fmt(before) +
                         " J, after: " + fmt(after) + " J) in " + collision + ".");
}

double EdmdEngine::kinetic_energy_of(const Disk& d) const {
  return kinetic_energy(Body{d.vel, d.omega, d.inv_mass, d.inv_inertia, d.radius});
}

void EdmdEngine::stall_guard(const Event& ev) {
  if (ev.time > stall_mark_ + settings_.stall_time) {
    stall_mark_ = ev.time;
    stall_count_ = 0;
    return;
  }
  if (++stall_count_ <= settings_.stall_events) return;
  // Which cause: a disk of the last events so fast that one ulp of the clock moves it beyond a
  // tenth of the gap the recheck accepts (kRecheckGap of its radius) cannot have its contacts
  // timed; otherwise the collapse remedies did not stop a collapse.
  const double ulp = std::nextafter(time_, geometry::kNever) - time_;
  double fastest = 0.0;  // the largest |v| ulp / R among the disks of the last events
  int fast_disk = -1;
  for (long long k = std::max(0LL, recent_count_ - kRecentEvents); k < recent_count_; ++k) {
    const int i = recent_[k % kRecentEvents].disk;
    if (i < 0) continue;
    const double moved = velocity_at(disks_[i], time_).norm() * ulp / disks_[i].radius;
    if (moved > fastest) {
      fastest = moved;
      fast_disk = i;
    }
  }
  std::ostringstream s;
  s << "EdmdEngine: stalled: " << stall_count_ << " events while time advanced by less than "
    << settings_.stall_time << " s (from t = " << fmt(stall_mark_) << "); ";
  if (fastest > 0.1 * kRecheckGap)
    s << "disk " << fast_disk << " moves " << fmt(velocity_at(disks_[fast_disk], time_).norm())
      << " m/s, " << fmt(fastest) << " of its radius in one step of the clock at this time ("
      << fmt(ulp) << " s): too fast for its contacts to be timed (a contact is accepted within "
      << kRecheckGap << " of the radius). Last events:";
  else
    s << "inelastic collapse that sleeping and the TC model (edmd.tc) did not stop. Last events:";
  for (long long k = std::max(0LL, recent_count_ - kRecentEvents); k < recent_count_; ++k)
    s << "\n  " << describe_event(recent_[k % kRecentEvents]);
  s << "\nCounters: " << counters().dump();
  throw std::runtime_error(s.str());
}

std::string EdmdEngine::describe_event(const Event& ev) const {
  std::ostringstream s;
  s << to_string(ev.kind) << " at t = " << fmt(ev.time) << ", disk " << ev.disk;
  if (ev.kind == EventKind::kDiskDisk) s << " with disk " << ev.other;
  if (ev.kind == EventKind::kDiskWall) s << " with wall " << ev.other;
  if (ev.kind == EventKind::kDiskCorner) s << " with corner " << ev.other;
  if (ev.kind == EventKind::kCell) s << " through cell side " << ev.other;
  if (ev.disk >= 0) {
    const Disk& d = disks_[ev.disk];
    const Vec2 p = position_at(d, time_), v = velocity_at(d, time_);
    s << " (at (" << fmt(p.x()) << ", " << fmt(p.y()) << "), v = (" << fmt(v.x()) << ", "
      << fmt(v.y()) << ")" << (d.asleep ? ", asleep" : "") << ")";
  }
  return s.str();
}

// Every pair and every disk-wall contact that can have changed since the last check: two sleepers
// that fell asleep before now (t < time_) do not move, and were checked after the event at which
// the later of them fell asleep (its t was time_ then), as was a sleeper against its walls. So
// only the "moving" disks (awake, or asleep since this instant) are scanned, each against every
// neighbour and its walls: the cost follows the awake disks, not all of them.
void EdmdEngine::check_overlaps(const Event& ev) const {
  const std::string overlap = first_overlap(false, kOverlapTolerance);
  if (!overlap.empty())
    throw std::logic_error("EdmdEngine (validate): " + overlap + " after " + describe_event(ev) +
                           ".");
}

std::string EdmdEngine::first_overlap(bool every_disk, double tolerance) const {
  const int n = static_cast<int>(disks_.size());
  auto moving = [&](const Disk& d) { return every_disk || !d.asleep || d.t == time_; };
  std::string found;
  for (int i = 0; i < n && found.empty(); ++i) {
    const Disk& a = disks_[i];
    if (!moving(a)) continue;
    const Vec2 p = position_at(a, time_);
    for_neighbour_disks(a.cell, [&](int j) {
      if (j == i || !found.empty()) return;
      const Disk& b = disks_[j];
      if (j < i && moving(b)) return;  // checked from j
      const double dist = min_image(p - position_at(b, time_)).norm();
      const double overlap = a.radius + b.radius - dist;
      if (overlap > tolerance * std::min(a.radius, b.radius))
        found = "disks " + std::to_string(i) + " and " + std::to_string(j) + " overlap by " +
                fmt(overlap) + " m";
    });
    for (int w : cells_[a.cell].walls) {
      if (!wall_live_[w] || !found.empty()) continue;
      const double overlap = a.radius - distance(walls_[w].segment, p);
      if (overlap > tolerance * a.radius)
        found = "disk " + std::to_string(i) + " overlaps wall " + std::to_string(w) + " by " +
                fmt(overlap) + " m";
    }
  }
  return found;
}

}  // namespace clogsim
