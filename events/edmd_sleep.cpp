// Sleeping disks, the event-driven engine's remedy for resting contacts under gravity (see the
// SLEEPING and CRASH BARRIER paragraphs at the top of edmd_engine.cpp): group sleeping with the
// static support test, the forced sleep of a jammed disk, and the wake cascade.
#include <algorithm>
#include <boost/container/small_vector.hpp>
#include <cmath>
#include <vector>

#include "events/edmd_engine.hpp"
#include "events/edmd_engine_internal.hpp"
#include "events/group_statics.hpp"
#include "geometry/contact_time.hpp"

namespace clogsim {

// Disk i stops at time_ (velocity and spin 0, no gravity) and leaves the queue.
void EdmdEngine::fall_asleep(int i) {
  update(i);
  Disk& d = disks_[i];
  d.asleep = true;
  d.vel = Vec2::Zero();
  d.omega = 0.0;
  ++d.count;
  ++sleeps_;
  pile_changed_ = true;
  queue_.clear(i);
}

// A disk still jammed against immovable bodies after the plastic stop and the pocket lift is
// locked in its cage at this instant: it falls asleep without the support test.
void EdmdEngine::force_sleep(int i) {
  Disk& d = disks_[i];
  // Without gravity nothing sleeps: a jammed disk has stopped (the plastic jam) and stays awake.
  if (d.asleep || !sleeping_on()) return;
  ++forced_sleeps_;
  ++stamp_;  // no sleep group: the support of walls, corners and sleepers only
  if (!supported(i)) {
    ++forced_unsupported_;
    forced_since_[i] = time_;
  }
  fall_asleep(i);
  for_neighbour_disks(d.cell, [&](int j) {
    if (j != i && !disks_[j].asleep) predict(j);
  });
}

// Sleeping needs edmd.sleep_speed > 0 and a weight to support.
bool EdmdEngine::sleeping_on() const {
  return settings_.sleep_speed > 0.0 && gravity_.squaredNorm() > 0.0;
}

bool EdmdEngine::slow(const Disk& d) const {
  const double s = settings_.sleep_speed;
  return velocity_at(d, time_).norm() < s && std::abs(d.omega) * d.radius < s;
}

// Group sleeping. Right after a collision of a slow disk i: collect the slow awake disks touching
// i, and those touching them, up to edmd.sleep_group disks (breadth first from i). Then remove,
// until nothing changes, every member that is not statically supported by walls, corners,
// sleepers and the remaining members. If i survives, the whole remaining group falls asleep at
// once: each member rests on things that no longer move, so nothing is left floating when an
// awake slow support would otherwise have left.
void EdmdEngine::try_sleep(int i) {
  Disk& d0 = disks_[i];
  // The lift of this very collision does not count against sleeping (it only exists to keep an
  // unsupported resting disk from colliding at t = 0 forever). Taken here, before any return: a
  // lift left over (by a disk the collision forced asleep) would be taken off the velocity of
  // that disk's next collision.
  const bool lifted = lift_disk_ == i;
  lift_disk_ = -1;
  if (d0.asleep || !sleeping_on()) return;
  if (time_ < retry_at_[i]) return;         // (edmd.sleep_retry, after a refusal by group_balance)
  if (time_ < pile_wait_until_[i]) return;  // (edmd.pile_check_wait)
  const Vec2 own = lifted ? velocity_at(d0, time_) - lift_delta_ : velocity_at(d0, time_);
  if (!(own.norm() < settings_.sleep_speed &&
        std::abs(d0.omega) * d0.radius < settings_.sleep_speed))
    return;
  ++stamp_;
  boost::container::small_vector<int, 256> group{i};  // (no allocation up to 256 disks)
  mark_[i] = stamp_;
  for (std::size_t k = 0; k < group.size(); ++k) {
    // Once i's own neighbours are in, i can be tested: it is supported by exactly the members it
    // touches, all of which are in (the ones further out only matter to them), and the pruning
    // below would test it first. So an unsupported i fails here, before the group is built.
    if (k == 1 && !supported(i)) return;
    const Disk& d = disks_[group[k]];
    const Vec2 p = position_at(d, time_);
    for_neighbour_disks(d.cell, [&](int j) {
      const Disk& o = disks_[j];
      if (static_cast<int>(group.size()) >= settings_.sleep_group) return;
      // (i itself is marked; a disk a pile check woke joins no group for a while)
      if (mark_[j] == stamp_ || o.asleep || !slow(o) || time_ < pile_wait_until_[j]) return;
      if (touching(d, p, o)) {
        mark_[j] = stamp_;
        group.push_back(j);
      }
    });
  }
  // Iterated removal of the unsupported members. Support only shrinks as members leave, so what
  // remains does not depend on the order: each member is tested once, and again only when a
  // member touching it has left.
  boost::container::small_vector<int, 256> untested(group.rbegin(), group.rend());
  while (!untested.empty()) {
    const int j = untested.back();
    untested.pop_back();
    if (mark_[j] != stamp_ || supported(j)) continue;
    mark_[j] = 0;  // out of the group
    if (j == i) return;
    const Disk& d = disks_[j];
    const Vec2 p = position_at(d, time_);
    for (int k : group)
      if (mark_[k] == stamp_ && touching(d, p, disks_[k])) untested.push_back(k);
  }
  boost::container::small_vector<int, 256> members;
  for (int j : group)
    if (mark_[j] == stamp_) members.push_back(j);
  // The joint test: acted on (group_balance: the group stays awake, overloaded carriers wake),
  // or only counted (audit_balance: the group sleeps as without it).
  if (settings_.group_balance || settings_.audit_balance) {
    // Every awake disk touching a member rests its weight on the group in the test (its riders):
    // one left out for not being slow may be resting on it between two hops, one pruned above for
    // not being supported still presses on it.
    boost::container::small_vector<int, 16> riders;
    for (int j : members) {
      const Disk& d = disks_[j];
      const Vec2 p = position_at(d, time_);
      for_neighbour_disks(d.cell, [&](int k) {
        if (mark_[k] != stamp_ && !disks_[k].asleep && touching(d, p, disks_[k]) &&
            std::find(riders.begin(), riders.end(), k) == riders.end())
          riders.push_back(k);
      });
    }
    std::vector<int> carriers;
    const Balance b = balance_of(members, riders, carriers, balance_tilt());
    if (b != Balance::kStands && settings_.group_balance) {
      for (int j : members) retry_at_[j] = time_ + settings_.sleep_retry;
      if (b == Balance::kFalling) {
        ++unbalanced_groups_;
      } else {
        ++overloaded_carriers_;
        wake_cascade(carriers);
      }
      return;
    }
    if (b != Balance::kStands) {
      ++(b == Balance::kFalling     ? audit_falling_
         : b == Balance::kOverloads ? audit_overloading_
                                    : audit_carriers_fall_);
      audit_disks_ += static_cast<long long>(members.size());
      const int rolling = rolling_class(members, riders);
      ++audit_rolling_groups_[rolling];
      for (int j : members) {
        unbalanced_since_[j] = time_;
        unbalanced_class_[j] = rolling;
      }
    }
  }
  for (int j : members) fall_asleep(j);
  // A sleeper has no events of its own: the awake neighbours predicted their contacts with it as
  // with a falling disk, so they predict again, now against an immovable one.
  ++stamp_;
  for (int j : members)
    for_neighbour_disks(disks_[j].cell, [&](int k) {
      if (!disks_[k].asleep && mark_[k] != stamp_) {
        mark_[k] = stamp_;
        predict(k);
      }
    });
}

// Static support (see SLEEPING at the top of edmd_engine.cpp), by walls, corners, sleepers and the
// members of the current sleep group (mark_ == stamp_). Contact normals point from the contact to
// the centre; forces are scaled by m |g|, so the weight to balance is up = -g / |g|.
bool EdmdEngine::supported(int i) const {
  if (gravity_.squaredNorm() == 0.0) return false;  // no weight: nothing to support
  const Disk& d = disks_[i];
  const Vec2 p = position_at(d, time_);
  boost::container::small_vector<Vec2, 16> normals;  // no allocation for up to 16 contacts
  boost::container::small_vector<bool, 16> fixed;    // the contact is immovable (not a member)
  for_each_contact(
      i, p, [&](int j) { return disks_[j].asleep || mark_[j] == stamp_; },
      [&](int j, const Vec2& n) {
        normals.push_back(n);
        fixed.push_back(j < 0 || disks_[j].asleep);
      });
  const Vec2 up = -gravity_.normalized();
  for (const Vec2& n : normals)
    if (n.dot(up) >= cos_support_angle_) return true;
  const double mu = material_.friction;
  // Two contacts whose friction cones hold opposite directions (normals at least pi - 2 atan mu
  // apart) can carry any squeeze between them, and with a squeeze large enough friction balances
  // any weight: a disk hanging between two contacts above its centre passes. Between two
  // immovable bodies nothing makes that squeeze; with edmd.wedge_friction = false such a pair
  // holds the disk only as it would without friction: the weight inside the cone of the two
  // normals, i.e. (Farkas) the disk cannot move down without pressing into one of them. A member
  // of the sleep group may squeeze (an arch's neighbours lean on its keystone): a pair with a
  // member keeps the frictional test.
  const double self_locking = -(1.0 - mu * mu) / (1.0 + mu * mu);  // cos(pi - 2 atan mu)
  for (std::size_t a = 0; a < normals.size(); ++a)
    for (std::size_t b = a + 1; b < normals.size(); ++b) {
      const Vec2& na = normals[a];
      const Vec2& nb = normals[b];
      const double det = cross(na, nb);
      if (std::abs(det) < 1e-12) continue;  // parallel contacts: the single test covers them
      // N_a na + N_b nb = up - T (ta - tb): Cramer's rule gives N_k(T) = c_k - T e_k.
      const Vec2 dt = perp(na) - perp(nb);
      const double ca = cross(up, nb) / det, cb = cross(na, up) / det;
      const double ea = cross(dt, nb) / det, eb = cross(na, dt) / det;
      if (mu == 0.0 ||
          (!settings_.wedge_friction && fixed[a] && fixed[b] && na.dot(nb) <= self_locking)) {
        if (ca >= 0.0 && cb >= 0.0) return true;
        continue;
      }
      // N_k(T) >= |T| / mu  <=>  T (e_k + 1/mu) <= c_k  and  T (e_k - 1/mu) <= c_k
      double lo = -geometry::kNever, hi = geometry::kNever;
      bool ok = true;
      auto bound = [&](double coef, double rhs) {
        if (coef > 0.0)
          hi = std::min(hi, rhs / coef);
        else if (coef < 0.0)
          lo = std::max(lo, rhs / coef);
        else if (rhs < 0.0)
          ok = false;
      };
      bound(ea + 1.0 / mu, ca);
      bound(ea - 1.0 / mu, ca);
      bound(eb + 1.0 / mu, cb);
      bound(eb - 1.0 / mu, cb);
      if (ok && lo <= hi) return true;
    }
  return false;
}

// edmd.group_balance: do the members and their riders (the awake disks
// touching them) stand on walls, corners, sleepers and each other, and can the sleepers under
// them take their load? Contacts are those supported() sees, each pair once; a rider's contact
// with an awake disk outside the group counts as immovable (that disk carries its own share: the
// group answers for what rests on it, not for its neighbours). First test: every sleeper
// immovable (as it is to an awake disk); if the bodies cannot stand so, they are falling. Second
// test: the sleepers they touch (the carriers) and every sleeper connected to those by contacts
// (the sleeping pile they would join) movable too, on walls and corners: if the whole cannot
// stand, the load would move it (kOverloads), unless that pile cannot stand even without the
// group (kCarriersFall: a forced sleeper, say); either way the disks to wake are in `carriers`
// (for kCarriersFall the pile's unsupported forced sleepers, or the whole pile if none), and
// group_balance wakes them. So a group sleeps only onto a pile that stands with it and the loads
// of the awake disks resting on it (forced sleeps and the wake cascade, which tests one sleeper at
// a time, are not held to this). The tolerance of the single-contact test
// (support_angle) holds at any load and friction (group_statics.hpp), so a lone member that
// passed supported() and carries nothing passes the first test.
EdmdEngine::Balance EdmdEngine::balance_of(const boost::container::small_vector<int, 256>& members,
                                           const boost::container::small_vector<int, 16>& riders,
                                           std::vector<int>& carriers, double tilt) const {
  carriers.clear();
  // Bodies 0 .. m - 1: the members, then the riders; then the carriers, then the rest of the
  // sleeping pile (`held`, carriers first). slot[id]: the index of disk id, -1 if none yet.
  std::vector<int> slot(disks_.size(), -1);
  std::vector<int> bodies(members.begin(), members.end());
  bodies.insert(bodies.end(), riders.begin(), riders.end());
  const int m = static_cast<int>(bodies.size());
  for (int a = 0; a < m; ++a) slot[bodies[a]] = a;
  std::vector<int> held;
  auto held_index = [&](int id) {
    if (slot[id] < 0) {
      slot[id] = m + static_cast<int>(held.size());
      held.push_back(id);
    }
    return slot[id];
  };
  // Contacts of disk `a` (index ia) with walls and with the disks `other` accepts, which returns
  // the partner's index (-1: immovable) or skips it (-2).
  std::vector<StaticContact> contacts;
  auto contacts_of = [&](int a, int ia, auto other) {
    for_each_contact(
        a, position_at(disks_[a], time_), [](int) { return true; },
        [&](int j, const Vec2& n) {
          const int ib = j < 0 ? -1 : other(j);
          if (ib != -2) contacts.push_back({ia, ib, n});
        });
  };
  for (int a = 0; a < m; ++a)
    contacts_of(bodies[a], a, [&](int j) {
      if (disks_[j].asleep) return held_index(j);
      if (slot[j] < 0) return -1;         // an awake disk outside the group
      return slot[j] > a ? slot[j] : -2;  // each pair once
    });
  carriers = held;
  std::vector<double> weight(m);
  for (int a = 0; a < m; ++a) weight[a] = disks_[bodies[a]].mass;
  const Vec2 up = -gravity_.normalized();
  const double mu = material_.friction;
  // The first test: the bodies' contacts, every sleeper immovable.
  std::vector<StaticContact> on_fixed = contacts;
  for (StaticContact& c : on_fixed)
    if (c.b >= m) c.b = -1;
  if (!group_in_balance(on_fixed, weight, up, mu, tilt)) return Balance::kFalling;
  if (held.empty()) return Balance::kStands;
  // The sleeping pile under them, breadth first from the carriers (held grows as it goes).
  const std::size_t first_pile_contact = contacts.size();
  for (std::size_t k = 0; k < held.size(); ++k) {
    const int id = held[k];
    const int ik = m + static_cast<int>(k);
    contacts_of(id, ik, [&](int j) {
      if (!disks_[j].asleep) return -2;  // the bodies: counted above; other awake disks: no load
      const int ib = held_index(j);
      return ib > ik ? ib : -2;  // each pair once (the earlier one has pushed it)
    });
  }
  for (int id : held) weight.push_back(disks_[id].mass);
  if (group_in_balance(contacts, weight, up, mu, tilt)) return Balance::kStands;
  // Refused: by the load, or would the pile not stand even without it? The pile alone, renumbered
  // from 0.
  std::vector<StaticContact> pile_only;
  for (std::size_t c = first_pile_contact; c < contacts.size(); ++c)
    pile_only.push_back(
        {contacts[c].a - m, contacts[c].b < 0 ? -1 : contacts[c].b - m, contacts[c].normal});
  const std::vector<double> pile_weight(weight.begin() + m, weight.end());
  if (group_in_balance(pile_only, pile_weight, up, mu, tilt)) return Balance::kOverloads;
  // The pile does not stand even without the group: what should move in it is not the layer the
  // group touches. Its forced sleepers that no support test passed (the crash barrier's) are to
  // wake if it has any, else the whole pile.
  carriers.clear();
  for (int id : held)
    if (forced_since_[id] >= 0.0) carriers.push_back(id);
  if (carriers.empty()) carriers = held;
  return Balance::kCarriersFall;
}

// The torque tolerance of the joint test (edmd.balance_rolling).
double EdmdEngine::balance_tilt() const {
  return std::max(std::tan(settings_.support_angle), settings_.balance_rolling);
}

// edmd.audit_balance: how far from standing is a group the joint test refuses? The relaxed torque
// balance |sum T| <= tilt sum N of each disk is a rolling resistance: torques up to tilt R N. The
// class is the first of 1e-3, 1e-2, 1e-1 at which the group and the pile under it would stand with
// that tilt (0, 1, 2), or 3 if none. (Standing only grows with tilt, and below mu = tan of the
// friction angle the cones are unchanged; a tilt at most tan(support_angle) was refused already.)
int EdmdEngine::rolling_class(const boost::container::small_vector<int, 256>& members,
                              const boost::container::small_vector<int, 16>& riders) const {
  std::vector<int> carriers;
  double tilt = 1e-3;
  for (int k = 0; k + 1 < kRollingClasses; ++k, tilt *= 10.0)
    if (tilt > balance_tilt() && balance_of(members, riders, carriers, tilt) == Balance::kStands)
      return k;
  return kRollingClasses - 1;
}

void EdmdEngine::wake(int i, std::vector<int>& woken) {
  Disk& d = disks_[i];
  if (!d.asleep) return;
  d.asleep = false;
  d.t = time_;
  d.vel = Vec2::Zero();
  d.omega = 0.0;
  ++d.count;
  ++wakes_;
  pile_changed_ = true;
  if (forced_since_[i] >= 0.0) {
    forced_unsupported_seconds_ += time_ - forced_since_[i];
    forced_unsupported_longest_ = std::max(forced_unsupported_longest_, time_ - forced_since_[i]);
    forced_since_[i] = -1.0;
  }
  if (unbalanced_since_[i] >= 0.0) {
    audit_seconds_ += time_ - unbalanced_since_[i];
    if (unbalanced_class_[i] >= 0)
      audit_rolling_seconds_[unbalanced_class_[i]] += time_ - unbalanced_since_[i];
    unbalanced_since_[i] = -1.0;
    unbalanced_class_[i] = -1;
  }
  woken.push_back(i);
}

// Wake `sources` (if asleep) and, transitively, every sleeper touching a disk of the cascade
// that is no longer statically supported by walls, corners and the remaining sleepers (the same
// test as for falling asleep, so that a sleeper is always supported by immovable things): the
// sleepers resting on a woken disk wake, those it rests on stay asleep. The sources themselves are
// included even if awake (place_disk uses that). Every disk woken here is re-predicted.
void EdmdEngine::wake_cascade(std::vector<int> sources) {
  ++stamp_;  // no sleep group: supported() counts walls, corners and sleepers only
  std::vector<int> woken;
  std::vector<int> todo;
  for (int s : sources) {
    wake(s, woken);
    todo.push_back(s);
  }
  while (!todo.empty()) {
    const int i = todo.back();
    todo.pop_back();
    const Disk& d = disks_[i];
    const Vec2 p = position_at(d, time_);
    for_neighbour_disks(d.cell, [&](int j) {
      if (j == i || !disks_[j].asleep) return;
      if (touching(d, p, disks_[j]) && !supported(j)) {
        wake(j, woken);
        todo.push_back(j);
      }
    });
  }
  for (int i : woken) predict(i);
}

}  // namespace clogsim
