// The event-driven engine (EDMD) for hard, inelastic, frictional disks under gravity.
//
// Scheduling. Each disk stores its state at its own last update time t_i and moves on the parabola
// p + v (t - t_i) + g (t - t_i)^2 / 2 until its next event (lazy streaming). Each disk owns one
// slot of the event queue (events/event_queue.hpp): its earliest predicted event among collisions
// with the disks of the 3x3 neighbouring cells, the walls and corners a centre in its cell can
// reach, the crossing of its cell's boundary, and the exit line. Executing an event bumps the
// collision counters of the disks whose trajectory changed; an event of another disk that
// involves one of them is then stale and is re-predicted when it reaches the top, at its own
// time (nothing can happen to that disk before: its other candidates were later, and any partner
// whose trajectory changed predicted its own events, including the one with this disk).
//
// Round-off. The contact-time kernels (geometry/contact_time.hpp) never return negative times
// and return 0 for an overlapping, approaching pair. Before a collision is executed it is
// rechecked at the current positions: the gap must be below 1e-8 of the smaller radius and the
// kernel, evaluated again, must find the approaching contact now (the gap it still has to close,
// measured along the normal, below that same 1e-8; see contact_now); otherwise the event is
// rejected (counted) and the disks re-predicted. After a collision the pair must separate in the
// kernel's own arithmetic (ensure_separation nudges it by a few ulps if round-off ate the impulse).
// Cell crossings are directed (leave the cell through a boundary), so the crossing just executed
// cannot come back 1 ulp later. Every time entering the queue is checked (NaN and -inf refused).
//
// Inelastic collapse. With e = 0.1 under gravity a disk resting on something collides infinitely
// often in finite time, and a disk at rest on a floor predicts contact at t = 0 forever. Remedies
// (defaults in events/edmd_settings.hpp; each was chosen by measuring the kicked packing of
// tests/events/test_edmd_packing.cpp, and none has yet been shown to leave the experiment's
// statistics unchanged):
//  * SLEEPING (edmd.sleep_speed, contact_gap, support_angle, wake_speed, sleep_group). Right after
//    a collision, a disk whose speed and rim speed |omega| R are below sleep_speed (not counting
//    this collision's lift) may fall asleep: velocity and spin set to 0, no gravity, no events.
//    It sleeps as one of a GROUP: the slow awake disks touching it, and those touching them (at
//    most sleep_group), minus, until nothing changes, every member that is not statically
//    supported by walls, corners, sleepers and the remaining members; if the disk survives, the
//    whole remaining group falls asleep at once, so no sleeper rests on an awake disk that could
//    leave. "Touching" is a gap below contact_gap * the smaller radius. "Statically supported":
//    the contacts admit forces inside the Coulomb cones that balance the weight with zero torque:
//    one contact whose normal is within support_angle of the vertical, or a pair with
//    N1 n1 + N2 n2 + T (t1 - t2) = m g_up (zero torque makes the two tangential forces opposite)
//    and N_i >= |T| / mu for some T (a closed-form interval intersection, in supported()). A pair
//    whose friction cones hold opposite directions (normals at least pi - 2 atan mu apart) can
//    balance any weight by a squeeze, even a disk hanging between two contacts above its centre;
//    between two immovable bodies, edmd.wedge_friction = false asks it to hold the disk without
//    friction (N1 n1 + N2 n2 = m g_up, N_i >= 0: the disk cannot move down without pressing into
//    one of the two); the default, true, keeps the frictional test (the sweeps' engine). The test
//    ignores loads from above, and a group's members are tested one by one (each may lean on
//    another with forces of its own choosing: over half of the groups that sleep could not stand
//    as a whole, validation/paper/edmd-sweep-v2/README.md, "The wedge rule"). edmd.group_balance
//    = true (default false, the sweeps' engine) adds the joint test: the group sleeps only if one
//    set of forces holds all its members at once under the weight of the awake disks touching
//    it, and the sleeping pile under it can take that load (else the sleepers it touches wake, or
//    the pile's unsupported forced sleepers if it does not stand even without the group);
//    linear feasibility problems solved by GLPK (group_statics.hpp). edmd.pile_check (default 0:
//    off) instead tests the whole sleeping pile every pile_check seconds (when it has changed):
//    the sleepers that need a residual force to stand, and those they touch, wake and may not
//    sleep in a group for pile_check_wait (edmd_pile_check.cpp). An awake disk hitting
//    a sleeper with normal speed below wake_speed sees an immovable body (inv_mass = inv_inertia =
//    0); above it the sleeper wakes and the collision is ordinary. When a disk wakes or is moved by
//    place_disk, every sleeper touching it that is no longer statically supported by walls, corners
//    and the other sleepers wakes, and so on (the wake cascade: what rested on it wakes, what it
//    rested on sleeps on, so a sleeper is always supported by immovable things); a removed wall
//    wakes every sleeper touching it, with its cascade. Kicks wake their disks (and the cascade).
//    (Measured on the 250-disk deposit, seed 1: waking every touching sleeper instead woke most of
//    the pile at every impact of a late faller, and the deposit was not asleep after 2 s; with the
//    support test it is asleep (but for 2 disks) at 1.35 s, after 6.4e7 events.)
//  * TC MODEL (edmd.tc; Luding & McNamara 1998): a collision between two AWAKE disks is elastic
//    (e = 1, friction kept) if either collided less than tc ago. It stops the finite-time collapse
//    of awake clusters (simultaneous multi-contact impacts). Not against immovable bodies: there
//    collapse needs gravity (handled by the lift and sleeping), and a rattler caged by sleepers
//    would bounce elastically forever (measured: it did). 1e-6 s is the default (1e-7 s until
//    2026-12-24): times from 1e-6 s to 1e-4 s make most of a dense pile's collisions elastic
//    and cost 0.4 of 1e-7 s's events (validation/gas/README.md, TC table), and 1e-7, 1e-6 and
//    1e-5 s gave clog statistics that 8 paired realizations cannot tell apart
//    (validation/paper/edmd-sweep-v2/README.md, "The TC time x 10" and "x 100");
//    tc = 0 locks the deposit's first landing into a cycle (a disk in the pocket of two awake disks
//    hitting them alternately at one instant: 3.8e10 events per simulated second).
//    edmd.tc_speed (default 0: off) restricts it to collisions whose normal approach speed is
//    below tc_speed (an elastic speed threshold combined with tc, as in DynamO).
//  * LIFT (edmd.lift_speed): a disk at rest on an immovable body (wall, corner, sleeper) and
//    pushed in by gravity would collide at t = 0 forever with zero impulse. After any collision
//    with an immovable body the normal separation speed is raised to at least
//    lift_speed |g.n| / |g| (along n; vertically, at most 2 lift_speed, for a second lift at the
//    same instant, i.e. in a pocket): the disk hops (period
//    ~2 lift_speed / g = 2e-4 s, height 5e-8 m) and rolls or slides down a slope with the right
//    mean acceleration until it is supported and sleeps. The first lift of an instant is made by
//    Walton's rule itself (its restitution raised to lift / approach speed), so that its normal
//    impulse counts in the Coulomb limit: a disk sliding on a floor decelerates at mu g on
//    average (found by validation/mechanics/sliding_to_rolling, which measured (1 + e)/2 of it
//    when the lift was added after the rule). The lift of a collision is ignored when deciding
//    whether the disk sleeps. It adds at most m (2 lift_speed)^2 / 2 per lift.
//  * CRASH BARRIER (edmd.instant_collisions): a disk caged with zero clearance (a jammed row, a
//    pocket next to an awake neighbour) can collide any number of times within the same instant
//    (Newton's cradle with e < 1, lifts from one contact into the other). Beyond
//    instant_collisions collisions of one disk within instant_time (1e-12 s), its next collision is
//    perfectly plastic on the whole linear velocity: the two disks share their centre-of-mass
//    velocity (momentum kept; beyond twice the limit both stop, as a chain pressed against a wall
//    would otherwise halve its speed forever), or the disk stops against an immovable body and hops
//    off it vertically by the lift if gravity pushes it in (it may also sleep); still jammed after
//    twice the limit, it is locked in its cage and falls asleep without the support test
//    ("forced_sleeps"; needs sleeping on and gravity). Counted as "jams": ~20 per kick in the
//    250-disk test. Its cage may hold awake disks, which can move away: a forced sleeper that the
//    support test (walls, corners, sleepers) would not hold is counted
//    ("forced_sleeps_unsupported"); it stays where it is until something wakes it (a kick, an
//    impact above wake_speed, a wake cascade). How long such disks stay frozen is counted too:
//    "forced_sleeps_unsupported_seconds" (disk-seconds), "_longest", "_until_kick" (woken by a
//    kick) and "_at_kick" (of those, still not held by walls, corners and sleepers at the kick).
//  * STALL GUARD (edmd.stall_events, edmd.stall_time): more than stall_events events while time
//    advances by less than stall_time throws std::runtime_error naming the last events.
// Without gravity nothing sleeps (nothing needs support).
//
// Pressure: counters() reports "virial", the sum over disk-disk collisions of r_ij . J_i (r_ij
// from j to i, minimum image; J_i the impulse on i), and "kinetic_time_integral", the
// translational kinetic energy integrated exactly along every flight over [0, time()], so that
// P A = <KE> + virial / (2 T) in 2D (core/scene_io.cpp).
//
// Validate mode (edmd.validate) scans for overlaps after every event (see check_overlaps) and
// makes the energy audit of every collision fatal (see audit_energy and audit_jam; counted in
// any mode).
// Periodic boxes wrap disks at cell crossings and use the minimum image; walls are not imaged.
//
// Files: this one holds prediction and the event loop; edmd_collisions.cpp the collisions, the
// lift and the crash barrier; edmd_guards.cpp the energy audit, the stall guard and the validate
// mode's overlap scan; edmd_setup.cpp the construction and the cell grid; edmd_sleep.cpp sleeping
// and waking;
// edmd_interface.cpp what the experiment calls between advances; edmd_checkpoint.cpp the saved
// state; edmd_engine_internal.hpp the neighbour loop they share.
#include "events/edmd_engine.hpp"

#include <algorithm>
#include <boost/container/small_vector.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "events/edmd_engine_internal.hpp"
#include "geometry/contact_time.hpp"

namespace clogsim {

using edmd_detail::fmt;
using edmd_detail::kRecheckGap;
using edmd_detail::prefetch;

namespace {

// A contact-time kernel broke its contract (geometry/contact_time.hpp: never negative, never NaN).
// Out of line, so that the checks in predict() stay small.
[[noreturn]] void bad_kernel_time(double dt, EventKind kind, int i, int other, double now) {
  throw std::logic_error("EdmdEngine: a contact-time kernel returned " + fmt(dt) + " for a " +
                         to_string(kind) + " event of disk " + std::to_string(i) + " with " +
                         std::to_string(other) + " at t = " + fmt(now) + ".");
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// The cell lists (construction and the grid: edmd_setup.cpp)

int EdmdEngine::cell_of(const Vec2& p) const {
  int ix = static_cast<int>(std::floor((p.x() - grid_origin_.x()) / cell_size_.x()));
  int iy = static_cast<int>(std::floor((p.y() - grid_origin_.y()) / cell_size_.y()));
  // also guards against huge coordinates (a disk that has fallen for a long time)
  ix = std::clamp(ix, 0, nx_ - 1);
  iy = std::clamp(iy, 0, ny_ - 1);
  return cell_index(ix, iy);
}

void EdmdEngine::link(int i, int c) {
  Disk& d = disks_[i];
  d.cell = c;
  d.prev = -1;
  d.next = heads_[c];
  if (d.next >= 0) disks_[d.next].prev = i;
  heads_[c] = i;
}

void EdmdEngine::unlink(int i) {
  Disk& d = disks_[i];
  if (d.prev >= 0)
    disks_[d.prev].next = d.next;
  else
    heads_[d.cell] = d.next;
  if (d.next >= 0) disks_[d.next].prev = d.prev;
  d.prev = d.next = -1;
  d.cell = -1;
}

// ------------------------------------------------------------------------------------------------
// State along the parabola

void EdmdEngine::update(int i) {
  Disk& d = disks_[i];
  if (d.t == time_) return;
  if (!d.asleep) {
    const double dt = time_ - d.t;
    kinetic_integral_ += flight_kinetic_integral(d, dt);
    d.pos = position_at(d, time_);
    d.vel = velocity_at(d, time_);
    d.angle += d.omega * dt;
  }
  d.t = time_;
}

double EdmdEngine::flight_kinetic_integral(const Disk& d, double dt) const {
  // integral over [0, dt] of m |v + g s|^2 / 2 ds
  return 0.5 * d.mass *
         (d.vel.squaredNorm() * dt + d.vel.dot(gravity_) * dt * dt +
          gravity_.squaredNorm() * dt * dt * dt / 3.0);
}

Vec2 EdmdEngine::wrap(Vec2 p) const {
  if (periodic_) {
    p.x() -= box_.x() * std::floor(p.x() / box_.x());
    p.y() -= box_.y() * std::floor(p.y() / box_.y());
    if (p.x() >= box_.x()) p.x() = 0.0;  // -1e-17 wraps to exactly L
    if (p.y() >= box_.y()) p.y() = 0.0;
  }
  return p;
}

// ------------------------------------------------------------------------------------------------
// Prediction

// Time from now to the next approaching contact of disk d (updated to now) with disk o. Defined
// before predict() so that it is inlined into its neighbour loop, the hot path of the engine.
inline double EdmdEngine::disk_disk_dt(const Disk& d, const Disk& o) const {
  const Vec2 dr = min_image(d.pos - position_at(o, time_));
  const double sigma = d.radius + o.radius;
  return o.asleep ? geometry::disk_point_time(d.pos, d.vel, gravity_, sigma, d.pos - dr)
                  : geometry::disk_disk_time(dr, d.vel - velocity_at(o, time_), sigma);
}

// The earliest candidate wins; between equal times, the first in the order neighbours (cell
// order), walls, corners, cell boundaries, exit line (its rank). The quartics (a sleeping
// neighbour, a corner) are the expensive candidates: they are evaluated last, nearest first, with
// the earliest time found so far as their horizon (geometry::disk_point_time skips one that cannot
// be reached by then), and their rank keeps the tie-breaking, hence the event, what the plain
// order gives.
void EdmdEngine::predict(int i) {
  Disk& d = disks_[i];
  ++predictions_;
  if (d.asleep) {
    queue_.clear(i);
    return;
  }
  update(i);
  Event best;
  best.disk = i;
  best.disk_count = d.count;
  double best_dt = geometry::kNever;
  int best_rank = -1;
  int rank = 0;
  auto consider_ranked = [&](double dt, int r, EventKind kind, int other,
                             std::uint64_t other_count) {
    if (std::isnan(dt) || dt < 0.0) bad_kernel_time(dt, kind, i, other, time_);
    if (dt < best_dt || (dt == best_dt && r < best_rank)) {
      best_dt = dt;
      best_rank = r;
      best.kind = kind;
      best.other = other;
      best.other_count = other_count;
    }
  };
  auto consider = [&](double dt, EventKind kind, int other, std::uint64_t other_count) {
    consider_ranked(dt, rank++, kind, other, other_count);
  };
  struct Quartic {
    Vec2 point;    // the sleeper's centre (its image nearest to the disk) or the corner
    double sigma;  // contact distance
    double gap;    // centre distance minus contact distance now
    int rank;
    EventKind kind;
    int other;
  };
  boost::container::small_vector<Quartic, 32> quartics;

  const Vec2 p = d.pos, v = d.vel;
  for_neighbour_disks(d.cell, [&](int j) {
    if (j == i) return;
    const Disk& o = disks_[j];
    if (o.asleep) {
      const Vec2 dr = min_image(p - o.pos);
      const double sigma = d.radius + o.radius;
      quartics.push_back({p - dr, sigma, dr.norm() - sigma, rank++, EventKind::kDiskDisk, j});
    } else {
      consider(disk_disk_dt(d, o), EventKind::kDiskDisk, j, o.count);
    }
  });
  if (!walls_.empty()) {  // (corners are wall ends) a periodic box need not load its cell
    const Cell& c = cells_[d.cell];
    for (int w : c.walls)
      if (wall_live_[w])
        consider(contact_dt(i, EventKind::kDiskWall, w), EventKind::kDiskWall, w, 0);
    for (int k : c.corners)
      if (corners_[k].live_walls > 0)
        quartics.push_back({corners_[k].p, d.radius, (p - corners_[k].p).norm() - d.radius, rank++,
                            EventKind::kDiskCorner, k});
  }

  // Cell boundaries: leave through each (directed crossings, see contact_time.hpp).
  const int cx = d.cell % nx_, cy = d.cell / nx_;
  const double xlo = grid_origin_.x() + cx * cell_size_.x(), xhi = xlo + cell_size_.x();
  const double ylo = grid_origin_.y() + cy * cell_size_.y(), yhi = ylo + cell_size_.y();
  if (periodic_ || cx > 0)
    consider(geometry::crossing_time_directed(p.x(), v.x(), gravity_.x(), xlo, -1),
             EventKind::kCell, 0, 0);
  if (periodic_ || cx < nx_ - 1)
    consider(geometry::crossing_time_directed(p.x(), v.x(), gravity_.x(), xhi, +1),
             EventKind::kCell, 1, 0);
  if (periodic_ || cy > 0)
    consider(geometry::crossing_time_directed(p.y(), v.y(), gravity_.y(), ylo, -1),
             EventKind::kCell, 2, 0);
  if (periodic_ || cy < ny_ - 1)
    consider(geometry::crossing_time_directed(p.y(), v.y(), gravity_.y(), yhi, +1),
             EventKind::kCell, 3, 0);

  if (has_exit_ && !d.reported) {
    if (p.y() < exit_y_)
      consider(0.0, EventKind::kExit, -1, 0);
    else
      consider(geometry::crossing_time_directed(p.y(), v.y(), gravity_.y(), exit_y_, -1),
               EventKind::kExit, -1, 0);
  }

  std::sort(quartics.begin(), quartics.end(), [](const Quartic& a, const Quartic& b) {
    return a.gap < b.gap || (a.gap == b.gap && a.rank < b.rank);
  });
  for (const Quartic& q : quartics) {
    const double dt = geometry::disk_point_time(p, v, gravity_, q.sigma, q.point, best_dt);
    consider_ranked(dt, q.rank, q.kind, q.other,
                    q.kind == EventKind::kDiskDisk ? disks_[q.other].count : 0);
  }

  best.time = time_ + best_dt;  // +inf if nothing
  if (best_dt == geometry::kNever) best.kind = EventKind::kNone;
  if (std::isnan(best.time))
    throw std::logic_error("EdmdEngine: non-finite event time for disk " + std::to_string(i));
  queue_.set(i, best);
}

// Time from now to the next approaching contact of disk i (updated to now) with one partner: the
// one formula used by prediction, the recheck before execution and the separation check after.
double EdmdEngine::contact_dt(int i, EventKind kind, int other) const {
  const Disk& d = disks_[i];
  switch (kind) {
    case EventKind::kDiskDisk:
      return disk_disk_dt(d, disks_[other]);
    case EventKind::kDiskWall:
      return geometry::disk_segment_time(d.pos, d.vel, gravity_, d.radius, walls_[other].segment);
    case EventKind::kDiskCorner:
      return geometry::disk_point_time(d.pos, d.vel, gravity_, d.radius, corners_[other].p);
    default:
      return geometry::kNever;
  }
}

// Recheck before execution: in contact (gap below kRecheckGap of the smaller radius) and the
// kernel, evaluated again now, finds the approaching contact within that same distance. The
// distance is the one the gap closes in that time, not the path length: the normal approach speed
// |dv.n| dt plus the second-order terms, the curvature of the relative path around the contact
// (|dv_t|^2 dt^2 / 2 rho, rho = sigma for a disk or a corner, none for a flat wall) and gravity
// (|g| dt^2 / 2). Measuring it with the full speed |dv| made a disk sliding fast along a wall with
// a normal speed of 1e-8 m/s fail the recheck for ever (the kernel put the contact 1e-9 s ahead,
// 3e-10 m of sliding): 6e8 rejected events, one per 1e-9 s of simulated time, in the experiment.
bool EdmdEngine::contact_now(int i, EventKind kind, int other, double gap, double min_r,
                             const Vec2& n, const Vec2& dv, double inv_rho) const {
  if (!(gap <= kRecheckGap * min_r)) return false;  // an overlap (round-off) collides all the same
  const double dt = contact_dt(i, kind, other);
  if (dt == geometry::kNever) return false;
  const double un = dv.dot(n);
  const double vt2 = std::max(0.0, dv.squaredNorm() - un * un);
  const double closing = dt * (std::max(0.0, -un) + 0.5 * dt * (vt2 * inv_rho + gravity_.norm()));
  return closing <= kRecheckGap * min_r;
}

// After a collision the pair must separate in the kernel's own arithmetic, or it would collide
// again at t = 0 with an impulse lost to round-off (an approach speed of 1e-21 m/s against
// velocities of 1e-5 m/s). If it does not, add the smallest normal velocity that does it, from a
// few ulps of the speeds up, doubling (momentum-conserving for two disks). Counted as nudges.
void EdmdEngine::ensure_separation(int i, EventKind kind, int other, const Vec2& n) {
  Disk& a = disks_[i];
  if (a.asleep) return;  // frozen by the crash barrier: it predicts nothing
  Disk* b = kind == EventKind::kDiskDisk && !disks_[other].asleep ? &disks_[other] : nullptr;
  double delta =
      4.0 * std::numeric_limits<double>::epsilon() * (a.vel.norm() + (b ? b->vel.norm() : 0.0)) +
      1e-300;
  for (int k = 0; k < 64; ++k) {
    if (contact_dt(i, kind, other) > 0.0) return;
    ++nudges_;
    if (b) {
      const double wa = a.inv_mass / (a.inv_mass + b->inv_mass);
      a.vel += wa * delta * n;
      b->vel -= (1.0 - wa) * delta * n;
    } else {
      a.vel += delta * n;
    }
    delta *= 2.0;
  }
}

bool EdmdEngine::stale(const Event& ev) const {
  const Disk& d = disks_[ev.disk];
  if (d.count != ev.disk_count || d.asleep) return true;
  switch (ev.kind) {
    case EventKind::kDiskDisk:
      return disks_[ev.other].count != ev.other_count;
    case EventKind::kDiskWall:
      return !wall_live_[ev.other];
    case EventKind::kDiskCorner:
      return corners_[ev.other].live_walls == 0;
    default:
      return false;
  }
}

// ------------------------------------------------------------------------------------------------
// The event loop

std::vector<int> EdmdEngine::advance(double t_end) {
  if (!(t_end >= time_) || !std::isfinite(t_end))
    throw std::invalid_argument("EdmdEngine::advance: t_end = " + fmt(t_end) +
                                " must be finite and not before the current time " + fmt(time_) +
                                ".");
  std::vector<int> exits;
  double exit_time = geometry::kNever;
  // A stop request (set_stop_flag) is polled on entry and every 4096 events (a relaxed load,
  // nothing beside an event; at 65536, a run with edmd.group_balance, whose events are slow, took
  // seconds to stop): advance() then returns early, at the time of the last event, with every
  // disk consistent there.
  auto stop_requested = [&] { return stop_ != nullptr && stop_->load(std::memory_order_relaxed); };
  bool stopped = stop_requested();
  for (long long polled = 1; !stopped; ++polled) {
    if ((polled & 0xFFF) == 0 && stop_requested()) {
      stopped = true;
      break;
    }
    const int id = queue_.top();
    // A pile check (edmd.pile_check) before any later event; an event at its very time first.
    // Not past an exit: advance() returns there, and the next call runs it.
    if (next_pile_check_ <= t_end && exits.empty() &&
        (id < 0 || next_pile_check_ < queue_.event(id).time)) {
      time_ = std::max(time_, next_pile_check_);
      check_pile();
      continue;
    }
    if (id < 0) break;
    prefetch(&disks_[id]);  // the event's own disk (ev.disk == id): its miss overlaps the event's
    const Event ev = queue_.event(id);
    if (!(ev.time <= t_end) || ev.time > exit_time) break;
    if (!std::isfinite(ev.time))
      throw std::logic_error("EdmdEngine: non-finite event time at the top of the queue.");
    time_ = std::max(time_, ev.time);
    stall_guard(ev);
    if (stale(ev)) {
      ++stale_;
      predict(id);
      continue;
    }
    execute(ev, exits);
    if (!exits.empty()) exit_time = time_;
    if (settings_.validate) check_overlaps(ev);
  }
  if (exits.empty() && !stopped) time_ = t_end;
  return exits;
}

void EdmdEngine::execute(const Event& ev, std::vector<int>& exits) {
  ++executed_[static_cast<int>(ev.kind)];
  const int i = ev.disk;
  switch (ev.kind) {
    case EventKind::kCell: {
      update(i);
      Disk& d = disks_[i];
      int cx = d.cell % nx_, cy = d.cell / nx_;
      if (ev.other == 0) --cx;
      if (ev.other == 1) ++cx;
      if (ev.other == 2) --cy;
      if (ev.other == 3) ++cy;
      if (periodic_) {
        if (cx < 0) {
          cx += nx_;
          d.pos.x() += box_.x();
        } else if (cx >= nx_) {
          cx -= nx_;
          d.pos.x() -= box_.x();
        }
        if (cy < 0) {
          cy += ny_;
          d.pos.y() += box_.y();
        } else if (cy >= ny_) {
          cy -= ny_;
          d.pos.y() -= box_.y();
        }
      }
      unlink(i);
      link(i, cell_index(cx, cy));
      predict(i);
      break;
    }
    case EventKind::kExit:
      update(i);
      disks_[i].reported = true;
      exits.push_back(i);
      predict(i);
      break;
    case EventKind::kDiskDisk:
      collide_disks(i, ev.other);
      break;
    case EventKind::kDiskWall:
    case EventKind::kDiskCorner:
      collide_wall(i, ev.kind, ev.other);
      break;
    case EventKind::kNone:
      break;
  }
  recent_[recent_count_++ % kRecentEvents] = ev;
}

}  // namespace clogsim
