// edmd.pile_check: the whole sleeping pile tested for static equilibrium at regular times.
//
// Sleeping (edmd_sleep.cpp) tests one disk, or one group of slow disks, at the moment it stops,
// and the crash barrier forces jammed disks asleep with no test at all. A pile built so can be
// frozen in a state no set of contact forces holds: measured on the clogged pure system, none of
// 50 frozen piles stands as it sleeps (validation/paper/edmd-sweep-v2/README.md, "How far from
// standing"). The joint test at sleep time (edmd.group_balance) is sound on small scenes but its
// cost grows with the pile at every slow collision. The pile check asks the same question of the
// whole pile, once every pile_check seconds, and only if the pile has changed: one linear
// program over every sleeper, its contacts with walls and other sleepers (awake disks touching
// it are left out, with their weight: they are moving, and answer for themselves in the
// dynamics), with a residual force allowed on every disk and the total residual minimised
// (group_statics.hpp, pile_imbalance). The sleepers left with a residual above a hundred-thousandth
// of their weight (plus ten times the simplex's tolerance) cannot stand where they are: they and
// the sleepers they touch wake (with the wake cascade: whatever rested only on them), and for
// pile_check_wait they neither start nor join a sleep group, so that they move under gravity for
// that long instead of stopping again at their first slow collision (a forced sleep still may
// stop them). A pile that stands is left alone, and is not tested again until a disk falls asleep
// or wakes.
//
// What it does not do: a disk woken from rest and stopped again after pile_check_wait has moved
// at most g w^2 / 2 (5e-6 m for w = 1 ms), so a pile that should collapse creeps down by such
// steps, one per check, rather than falling; a longer wait lets it fall, at the cost of every
// woken disk's collisions in the pile for that long (measured in
// validation/paper/edmd-sweep-v2/README.md, "The pile check").
#include <vector>

#include "events/edmd_engine.hpp"
#include "events/edmd_engine_internal.hpp"
#include "events/group_statics.hpp"

namespace clogsim {

void EdmdEngine::check_pile() {
  next_pile_check_ = time_ + settings_.pile_check;
  if (!pile_changed_) return;
  std::vector<int> sleepers;
  std::vector<int> slot(disks_.size(), -1);
  for (std::size_t k = 0; k < disks_.size(); ++k)
    if (disks_[k].asleep) {
      slot[k] = static_cast<int>(sleepers.size());
      sleepers.push_back(static_cast<int>(k));
    }
  pile_changed_ = false;
  if (sleepers.empty()) return;
  ++pile_checks_;
  // The contacts supported() sees, each pair of sleepers once.
  std::vector<StaticContact> contacts;
  std::vector<double> weight;
  for (std::size_t k = 0; k < sleepers.size(); ++k) {
    const int ia = static_cast<int>(k);
    const Disk& d = disks_[sleepers[k]];
    weight.push_back(d.mass);
    for_each_contact(
        sleepers[k], d.pos,
        [&](int j) { return slot[j] > ia; },  // not awake, itself, or counted from j
        [&](int j, const Vec2& n) {
          contacts.push_back({ia, j < 0 ? -1 : slot[j], n});
        });
  }
  double heaviest = 0.0;
  for (double w : weight) heaviest = std::max(heaviest, w);
  const std::vector<double> residual =
      pile_imbalance(contacts, weight, -gravity_.normalized(), material_.friction, balance_tilt());
  std::vector<char> wakes(sleepers.size(), 0);
  bool any = false;
  for (std::size_t k = 0; k < sleepers.size(); ++k)
    if (residual[k] > 1e-5 * weight[k] + 1e-6 * heaviest) {
      ++pile_unbalanced_;
      wakes[k] = 1;
      any = true;
    }
  if (!any) return;  // it stands: pile_changed_ stays false until a disk sleeps or wakes
  // The sleepers touching an unbalanced one wake with it: the residual sits where the least of it
  // does, which need not be the disk that has to move first (the leaning pair's).
  // (1: unbalanced; 2: touches one; the layer is taken from the unbalanced ones only.)
  for (const StaticContact& c : contacts)
    if (c.b >= 0 && (wakes[c.a] == 1 || wakes[c.b] == 1)) {
      if (wakes[c.a] == 0) wakes[c.a] = 2;
      if (wakes[c.b] == 0) wakes[c.b] = 2;
    }
  std::vector<int> sources;
  for (std::size_t k = 0; k < sleepers.size(); ++k)
    if (wakes[k] != 0) {
      sources.push_back(sleepers[k]);
      pile_wait_until_[sleepers[k]] = time_ + settings_.pile_check_wait;
    }
  pile_woken_ += static_cast<long long>(sources.size());
  wake_cascade(sources);
}

}  // namespace clogsim
