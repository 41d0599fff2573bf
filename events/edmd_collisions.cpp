// The event-driven engine's collisions: Walton's rule between two disks and against walls and
// corners, with the TC model, the crash barrier's jams and the lift off immovable bodies (what
// each remedy does and why: the essay at the top of edmd_engine.cpp). After each collision the
// pair is rechecked to separate, may fall asleep, and predicts its next events.
#include <algorithm>
#include <cmath>

#include "events/collision_rule.hpp"
#include "events/edmd_engine.hpp"
#include "events/edmd_engine_internal.hpp"

namespace clogsim {

void EdmdEngine::collide_disks(int i, int j) {
  update(i);
  update(j);
  Disk& a = disks_[i];
  Disk& b = disks_[j];
  const Vec2 dr = min_image(a.pos - b.pos);
  const double dist = dr.norm();
  const double min_r = std::min(a.radius, b.radius);
  const Vec2 n = dr / dist;
  const double u = (a.vel - b.vel).dot(n);  // < 0: approaching
  if (!contact_now(i, EventKind::kDiskDisk, j, dist - (a.radius + b.radius), min_r, n,
                   a.vel - b.vel, 1.0 / (a.radius + b.radius))) {
    ++rejected_;
    predict(i);
    if (!b.asleep) predict(j);
    return;
  }
  bool wake_b = false;
  if (b.asleep && -u > settings_.wake_speed) wake_b = true;
  if (wake_b) wake_cascade({j});  // b is now awake, at rest, with its counter bumped
  const bool immovable = b.asleep;

  // TC only between two awake disks: against an immovable body there is no finite-time collapse
  // except under gravity (handled by sleeping and the lift), and a TC-elastic rattler caged by
  // sleepers and walls would never cool.
  const bool elastic =
      settings_.tc > 0.0 && !immovable &&
      (time_ - a.last_collision < settings_.tc || time_ - b.last_collision < settings_.tc) &&
      (settings_.tc_speed <= 0.0 || -u < settings_.tc_speed);
  if (elastic) ++elastic_tc_;
  const Vec2 momentum_before = a.mass * a.vel;
  const bool jam_a = jammed(a), jam_b = !immovable && jammed(b);
  if (jam_a || jam_b) {
    // Crash barrier (see the top of the file): a perfectly plastic merge of the linear
    // velocities: the pair moves on together (momentum kept), or the disk stops.
    ++jams_;
    auto pair_energy = [&] {
      return kinetic_energy_of(a) + (immovable ? 0.0 : kinetic_energy_of(b));
    };
    const double before = pair_energy();
    if (immovable) {
      a.vel = Vec2::Zero();
      a.last_lift = time_;  // and hop off vertically (the pocket lift), if gravity pushes in
      finish_immovable_contact(i, n);
    } else if (std::max(a.instant_hits, b.instant_hits) <= 2 * settings_.instant_collisions) {
      const Vec2 vc = (a.mass * a.vel + b.mass * b.vel) / (a.mass + b.mass);
      a.vel = b.vel = vc;
    } else {  // still jammed (a chain pressed against a wall halves forever): both stop
      a.vel = b.vel = Vec2::Zero();
    }
    audit_jam(i, immovable ? -1 : j, before, pair_energy());
    if (immovable && a.instant_hits > 2 * settings_.instant_collisions) force_sleep(i);
  } else {
    const double e = elastic     ? 1.0
                     : immovable ? lifted_restitution(i, n, -u)
                                 : material_.restitution;
    const CollisionRule rule{e, material_.friction, material_.tangential_restitution};
    Body b1{a.vel, a.omega, a.inv_mass, a.inv_inertia, a.radius};
    Body b2{immovable ? Vec2::Zero() : b.vel, immovable ? 0.0 : b.omega,
            immovable ? 0.0 : b.inv_mass, immovable ? 0.0 : b.inv_inertia, b.radius};
    const double before = kinetic_energy(b1) + kinetic_energy(b2);
    collide(rule, n, b1, b2);
    audit_energy(i, immovable ? -1 : j, e, -u, b1.inv_mass + b2.inv_mass, before,
                 kinetic_energy(b1) + kinetic_energy(b2));
    a.vel = b1.velocity;
    a.omega = b1.omega;
    if (!immovable) {
      b.vel = b2.velocity;
      b.omega = b2.omega;
    }
    if (immovable) record_lift(i, n, -u, e);
  }
  virial_ += dr.dot(a.mass * a.vel - momentum_before);
  a.last_collision = time_;
  ++a.count;
  if (!immovable) {
    b.last_collision = time_;
    ++b.count;
  }
  ensure_separation(i, EventKind::kDiskDisk, j, n);
  try_sleep(i);
  if (!immovable) try_sleep(j);
  predict(i);
  if (!immovable) predict(j);
}

void EdmdEngine::collide_wall(int i, EventKind kind, int index) {
  update(i);
  Disk& a = disks_[i];
  const Vec2 foot = kind == EventKind::kDiskWall ? closest_point(walls_[index].segment, a.pos)
                                                 : corners_[index].p;
  const Vec2 dr = a.pos - foot;
  const double dist = dr.norm();
  const Vec2 n = dr / dist;
  if (!(dist > 0.0) || !contact_now(i, kind, index, dist - a.radius, a.radius, n, a.vel,
                                    kind == EventKind::kDiskCorner ? 1.0 / a.radius : 0.0)) {
    ++rejected_;
    predict(i);
    return;
  }
  // No TC against walls and corners: see collide_disks.
  if (jammed(a)) {
    ++jams_;
    const double before = kinetic_energy_of(a);
    a.vel = Vec2::Zero();
    a.last_lift = time_;  // and hop off vertically (the pocket lift), if gravity pushes in
    finish_immovable_contact(i, n);
    audit_jam(i, -1, before, kinetic_energy_of(a));
    if (a.instant_hits > 2 * settings_.instant_collisions) force_sleep(i);
  } else {
    const double approach = -a.vel.dot(n);
    const double e = lifted_restitution(i, n, approach);
    const CollisionRule rule{e, material_.friction, material_.tangential_restitution};
    Body b1{a.vel, a.omega, a.inv_mass, a.inv_inertia, a.radius};
    Body wall{Vec2::Zero(), 0.0, 0.0, 0.0, 0.0};
    const double before = kinetic_energy(b1);
    collide(rule, n, b1, wall);
    audit_energy(i, -1, e, approach, b1.inv_mass, before, kinetic_energy(b1));
    a.vel = b1.velocity;
    a.omega = b1.omega;
    record_lift(i, n, approach, e);
  }
  a.last_collision = time_;
  ++a.count;
  ensure_separation(i, kind, index, n);
  try_sleep(i);
  predict(i);
}

// Counts the collisions of d within edmd.instant_time of each other; true beyond
// edmd.instant_collisions.
bool EdmdEngine::jammed(Disk& d) {
  if (time_ - d.last_collision <= settings_.instant_time)
    ++d.instant_hits;
  else
    d.instant_hits = 0;
  return d.instant_hits > settings_.instant_collisions;
}

// The lift (see the top of the file): against an immovable body that gravity pushes the disk
// into, leave with a normal speed of at least lift_speed |g.n| / |g|, added along n (so that the
// mean motion down a slope is right). A second lift of the same disk at the same instant means a
// pocket of two such contacts: that one is added vertically, so the disk hops off both instead
// of being lifted from one into the other forever.
double EdmdEngine::lift_min_speed(const Vec2& n) const {
  const double push = -gravity_.dot(n);  // = g (n.up)
  if (settings_.lift_speed <= 0.0 || push <= 0.0) return 0.0;
  return settings_.lift_speed * push / gravity_.norm();
}

// The restitution of a collision of disk i with an immovable body (normal n, approach speed
// `approach` > 0): the material's, or, for the first lift at this instant, the one that makes the
// disk leave with the lift's normal speed. Putting the lift inside Walton's rule makes its normal
// impulse count in the Coulomb limit, so that a disk chattering on a floor feels the friction
// mu m g on average (a lift added after the rule would give only (1 + e) / 2 of it).
double EdmdEngine::lifted_restitution(int i, const Vec2& n, double approach) const {
  const double e = material_.restitution;
  const double v_min = lift_min_speed(n);
  if (v_min <= 0.0 || disks_[i].last_lift == time_ || !(approach > 0.0) || e * approach >= v_min)
    return e;
  // Below ~5e-312 m/s of approach the quotient overflows to infinity (and the rule would give NaN
  // velocities): keep the material's e, and finish_immovable_contact adds the lift instead.
  const double lifted = v_min / approach;
  return std::isfinite(lifted) ? lifted : e;
}

// After a collision of disk i with an immovable body: a lift made by the rule (e above the
// material's) is recorded for the sleep test; otherwise the disk may still need one (a pocket).
void EdmdEngine::record_lift(int i, const Vec2& n, double approach, double e) {
  if (e <= material_.restitution) {
    finish_immovable_contact(i, n);
    return;
  }
  Disk& a = disks_[i];
  lift_disk_ = i;
  lift_delta_ = (e - material_.restitution) * approach * n;
  a.last_lift = time_;
  ++lifts_;
}

void EdmdEngine::finish_immovable_contact(int i, const Vec2& n) {
  Disk& a = disks_[i];
  const double g = gravity_.norm();
  const double push = -gravity_.dot(n);  // = g (n.up)
  const double v_min = lift_min_speed(n);
  if (v_min <= 0.0) return;
  const double u = a.vel.dot(n);
  if (u < v_min) {
    lift_disk_ = i;
    if (a.last_lift == time_) {  // second lift at this instant: a pocket, hop off vertically
      const Vec2 up = -gravity_ / g;
      lift_delta_ = std::min((v_min - u) / (push / g), 2.0 * settings_.lift_speed) * up;
    } else {
      lift_delta_ = (v_min - u) * n;
    }
    a.last_lift = time_;
    a.vel += lift_delta_;
    ++lifts_;
  }
}

}  // namespace clogsim
