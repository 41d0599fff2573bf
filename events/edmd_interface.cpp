// What the experiment layer calls on the event-driven engine between two advances: kicks
// (apply_impulses), re-injection (place_disk), opening the lid (remove_wall), and reading states,
// energy, settings and counters. Checkpoints are in edmd_checkpoint.cpp.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/settings.hpp"
#include "events/edmd_engine.hpp"

namespace clogsim {

void EdmdEngine::apply_impulses(const std::vector<Vec2>& impulses) {
  if (impulses.size() != disks_.size())
    throw std::invalid_argument("EdmdEngine::apply_impulses: got " +
                                std::to_string(impulses.size()) + " impulses for " +
                                std::to_string(disks_.size()) + " disks.");
  ++kicks_;
  std::vector<int> kicked;
  for (std::size_t k = 0; k < disks_.size(); ++k) {
    const int i = static_cast<int>(k);
    if (!impulses[k].allFinite())
      throw std::invalid_argument("EdmdEngine::apply_impulses: impulse " + std::to_string(i) +
                                  " is not finite.");
    update(i);
    if (impulses[k].squaredNorm() > 0.0) kicked.push_back(i);
  }
  // The unsupported forced sleepers this kick wakes (counted after the cascade: a kick may leave
  // some asleep, e.g. with zero impulses), and whether they are supported now, before it.
  ++stamp_;  // supported(): walls, corners and sleepers only
  std::vector<std::pair<int, bool>> frozen;
  for (std::size_t k = 0; k < disks_.size(); ++k)
    if (disks_[k].asleep && forced_since_[k] >= 0.0)
      frozen.emplace_back(static_cast<int>(k), supported(static_cast<int>(k)));
  wake_cascade(kicked);
  for (const auto& [k, held] : frozen)
    if (!disks_[k].asleep) {
      ++forced_until_kick_;
      if (!held) ++forced_unsupported_at_kick_;
    }
  for (int i : kicked) {
    disks_[i].vel += impulses[i] * disks_[i].inv_mass;
    ++disks_[i].count;
  }
  for (std::size_t k = 0; k < disks_.size(); ++k) predict(static_cast<int>(k));
}

void EdmdEngine::place_disk(int id, const Vec2& position) {
  if (id < 0 || id >= static_cast<int>(disks_.size()))
    throw std::invalid_argument("EdmdEngine::place_disk: no disk " + std::to_string(id) + ".");
  if (!position.allFinite())
    throw std::invalid_argument("EdmdEngine::place_disk: the position is not finite.");
  update(id);
  wake_cascade({id});  // sleepers that leaned on it at its old place
  Disk& d = disks_[id];
  d.pos = wrap(position);
  d.vel = Vec2::Zero();
  d.omega = 0.0;
  d.reported = false;
  d.last_collision = -1e300;
  retry_at_[id] = 0.0;  // waits of edmd.sleep_retry and pile_check_wait belonged to its old place
  pile_wait_until_[id] = 0.0;
  ++d.count;
  unlink(id);
  link(id, cell_of(d.pos));
  predict(id);
}

DiskState EdmdEngine::state(int id) const {
  const Disk& d = disks_.at(id);
  DiskState s;
  s.position = wrap(position_at(d, time_));
  s.velocity = velocity_at(d, time_);
  s.angle = d.asleep ? d.angle : d.angle + d.omega * (time_ - d.t);
  s.omega = d.omega;
  return s;
}

void EdmdEngine::remove_wall(int index) {
  if (index < 0 || index >= static_cast<int>(walls_.size()))
    throw std::invalid_argument("EdmdEngine::remove_wall: no wall " + std::to_string(index) + ".");
  if (!walls_[index].removable)
    throw std::invalid_argument("EdmdEngine::remove_wall: wall " + std::to_string(index) +
                                " is not removable.");
  if (!wall_live_[index]) return;
  // Sleepers touching the wall (its interior or its ends) wake, with their cascade.
  std::vector<int> touching;
  for (std::size_t k = 0; k < disks_.size(); ++k) {
    const Disk& d = disks_[k];
    if (d.asleep &&
        distance(walls_[index].segment, d.pos) - d.radius < settings_.contact_gap * d.radius)
      touching.push_back(static_cast<int>(k));
  }
  wall_live_[index] = false;
  for (int c : wall_corners_[index])
    if (c >= 0) --corners_[c].live_walls;
  wake_cascade(touching);
  for (std::size_t k = 0; k < disks_.size(); ++k) predict(static_cast<int>(k));
}

double EdmdEngine::energy() const {
  double e = 0.0;
  for (const Disk& d : disks_) {
    const Vec2 p = position_at(d, time_), v = velocity_at(d, time_);
    e += 0.5 * d.mass * v.squaredNorm() + 0.5 * d.omega * d.omega / d.inv_inertia -
         d.mass * gravity_.dot(p);
  }
  return e;
}

nlohmann::json EdmdEngine::settings() const {
  EdmdSettings copy = settings_;
  SettingsRegistry r;
  copy.describe(r);
  nlohmann::json j = r.to_json();
  j["edmd"]["material"] = {{"restitution", material_.restitution},
                           {"friction", material_.friction},
                           {"tangential_restitution", material_.tangential_restitution}};
  j["edmd"]["gravity"] = {gravity_.x(), gravity_.y()};
  return j;
}

nlohmann::json EdmdEngine::default_settings() {
  EdmdSettings defaults;
  SettingsRegistry r;
  defaults.describe(r);
  return r.to_json();
}

nlohmann::json EdmdEngine::counters() const {
  nlohmann::json events;
  long long total = 0;
  for (int k = 1; k < kNumEventKinds; ++k) {
    events[to_string(static_cast<EventKind>(k))] = executed_[k];
    total += executed_[k];
  }
  long long asleep = 0, forced_asleep = 0;
  double kinetic_integral = kinetic_integral_;  // plus the flights not yet streamed to time()
  double forced_seconds = forced_unsupported_seconds_;  // plus those still asleep
  double forced_longest = forced_unsupported_longest_;
  double audit_seconds = audit_seconds_;  // plus those still asleep
  std::array<double, kRollingClasses> rolling_seconds = audit_rolling_seconds_;
  for (std::size_t k = 0; k < disks_.size(); ++k) {
    if (unbalanced_since_[k] >= 0.0) audit_seconds += time_ - unbalanced_since_[k];
    if (unbalanced_class_[k] >= 0 && unbalanced_since_[k] >= 0.0)
      rolling_seconds[unbalanced_class_[k]] += time_ - unbalanced_since_[k];
    const Disk& d = disks_[k];
    asleep += d.asleep ? 1 : 0;
    if (!d.asleep) kinetic_integral += flight_kinetic_integral(d, time_ - d.t);
    if (forced_since_[k] >= 0.0) {
      ++forced_asleep;
      forced_seconds += time_ - forced_since_[k];
      forced_longest = std::max(forced_longest, time_ - forced_since_[k]);
    }
  }
  return {{"events", events},
          {"events_total", total},
          {"stale", stale_},
          {"rejected", rejected_},
          {"predictions", predictions_},
          {"sleeps", sleeps_},
          {"wakes", wakes_},
          {"lifts", lifts_},
          {"elastic_tc", elastic_tc_},
          {"kicks", kicks_},
          {"nudges", nudges_},
          {"jams", jams_},
          {"forced_sleeps", forced_sleeps_},
          {"forced_sleeps_unsupported", forced_unsupported_},
          {"forced_sleeps_unsupported_seconds", forced_seconds},
          {"forced_sleeps_unsupported_asleep_now", forced_asleep},
          {"forced_sleeps_unsupported_longest", forced_longest},
          {"forced_sleeps_unsupported_until_kick", forced_until_kick_},
          {"forced_sleeps_unsupported_at_kick", forced_unsupported_at_kick_},
          {"unbalanced_groups", unbalanced_groups_},
          {"overloaded_carriers", overloaded_carriers_},
          {"balance_audit_falling_groups", audit_falling_},
          {"balance_audit_overloading_groups", audit_overloading_},
          {"balance_audit_on_falling_carriers_groups", audit_carriers_fall_},
          {"balance_audit_disks", audit_disks_},
          {"balance_audit_seconds", audit_seconds},
          {"balance_audit_rolling_groups", audit_rolling_groups_},
          {"balance_audit_rolling_seconds", rolling_seconds},
          {"pile_checks", pile_checks_},
          {"pile_check_unbalanced", pile_unbalanced_},
          {"pile_check_woken", pile_woken_},
          {"energy_gains", energy_gains_},
          {"largest_energy_gain", largest_energy_gain_},
          {"asleep_now", asleep},
          {"virial", virial_},
          {"kinetic_time_integral", kinetic_integral}};
}

}  // namespace clogsim
