// Save and restore the event-driven engine's state (EdmdEngine::save_state, restore_state), so
// that a long run can stop and continue in another process with the same events, bit for bit.
//
// What is saved is everything the event loop reads: every disk's state at its own update time
// (lazy streaming: positions are not advanced to a common time, which would round them
// differently), its collision counter and sleep flag, the cell lists in their order (the order of
// the neighbour scan breaks ties between equal event times), the live walls and corners, the event
// of every queue slot, the stall guard, the counters and the pressure sums. The heap itself is
// rebuilt from the slots: its order is the total order (time, slot), so any heap built from the
// same events has the same top at every step. The scratch marks of the sleep groups are not
// saved: a mark only counts when it equals the current stamp, which is saved, and every use starts
// with a fresh stamp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "events/edmd_engine.hpp"
#include "events/edmd_engine_internal.hpp"
#include "geometry/contact_time.hpp"

namespace clogsim {

using edmd_detail::fmt;

namespace {

constexpr int kStateVersion = 1;

nlohmann::json vec(const Vec2& v) {
  return nlohmann::json::array({v.x(), v.y()});
}
Vec2 vec(const nlohmann::json& j) {
  return Vec2(j.at(0).get<double>(), j.at(1).get<double>());
}

nlohmann::json time_json(double t) {  // +inf (an empty slot) as null: JSON has no infinity
  return t == std::numeric_limits<double>::infinity() ? nlohmann::json() : nlohmann::json(t);
}
double time_of(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::infinity() : j.get<double>();
}

nlohmann::json event_json(const Event& e) {
  return {time_json(e.time), static_cast<int>(e.kind), e.disk, e.other, e.disk_count,
          e.other_count};
}
Event event_of(const nlohmann::json& j) {
  Event e;
  e.time = time_of(j.at(0));
  const int kind = j.at(1).get<int>();
  if (kind < 0 || kind >= kNumEventKinds)
    throw std::invalid_argument("EdmdEngine::restore_state: unknown event kind " +
                                std::to_string(kind));
  e.kind = static_cast<EventKind>(kind);
  e.disk = j.at(2).get<int>();
  e.other = j.at(3).get<int>();
  e.disk_count = j.at(4).get<std::uint64_t>();
  e.other_count = j.at(5).get<std::uint64_t>();
  return e;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

nlohmann::json EdmdEngine::save_state() const {
  nlohmann::json disks = nlohmann::json::array();
  for (const Disk& d : disks_)
    disks.push_back({{"pos", vec(d.pos)},
                     {"vel", vec(d.vel)},
                     {"t", d.t},
                     {"radius", d.radius},
                     {"mass", d.mass},
                     {"count", d.count},
                     {"next", d.next},
                     {"prev", d.prev},
                     {"cell", d.cell},
                     {"asleep", d.asleep},
                     {"reported", d.reported},
                     {"instant_hits", d.instant_hits},
                     {"angle", d.angle},
                     {"omega", d.omega},
                     {"inv_mass", d.inv_mass},
                     {"inv_inertia", d.inv_inertia},
                     {"last_collision", d.last_collision},
                     {"last_lift", d.last_lift}});
  nlohmann::json events = nlohmann::json::array();
  for (int id = 0; id < queue_.size(); ++id) events.push_back(event_json(queue_.event(id)));
  nlohmann::json recent = nlohmann::json::array();
  for (const Event& e : recent_) recent.push_back(event_json(e));
  nlohmann::json live_walls = nlohmann::json::array();
  for (bool live : wall_live_) live_walls.push_back(live);
  nlohmann::json corners = nlohmann::json::array();
  for (const Corner& c : corners_) corners.push_back(c.live_walls);
  nlohmann::json executed = nlohmann::json::array();
  for (long long n : executed_) executed.push_back(n);
  return {{"version", kStateVersion},
          {"settings", settings()},
          {"time", time_},
          {"disks", disks},
          {"heads", heads_},
          {"wall_live", live_walls},
          {"corner_live_walls", corners},
          {"events", events},
          {"stamp", stamp_},
          {"lift_disk", lift_disk_},
          {"lift_delta", vec(lift_delta_)},
          {"stall_mark", stall_mark_},
          {"stall_count", stall_count_},
          {"recent", recent},
          {"recent_count", recent_count_},
          {"virial", virial_},
          {"kinetic_integral", kinetic_integral_},
          {"executed", executed},
          {"other_counters",
           {stale_, rejected_, predictions_, sleeps_, wakes_, lifts_, elastic_tc_, kicks_, nudges_,
            jams_, forced_sleeps_}},
          {"energy_audit", {energy_gains_, largest_energy_gain_}},
          {"forced_unsupported", forced_unsupported_},
          {"unbalanced_groups", unbalanced_groups_},
          {"overloaded_carriers", overloaded_carriers_},
          {"balance_audit",
           {{"since", unbalanced_since_},
            {"falling", audit_falling_},
            {"overloading", audit_overloading_},
            {"carriers_fall", audit_carriers_fall_},
            {"disks", audit_disks_},
            {"seconds", audit_seconds_},
            {"rolling_class", unbalanced_class_},
            {"rolling_groups", audit_rolling_groups_},
            {"rolling_seconds", audit_rolling_seconds_}}},
          {"sleep_retry_at", retry_at_},
          {"pile_check",
           {{"next", next_pile_check_ == geometry::kNever ? nlohmann::json(nullptr)
                                                          : nlohmann::json(next_pile_check_)},
            {"changed", pile_changed_},
            {"wait_until", pile_wait_until_},
            {"checks", pile_checks_},
            {"unbalanced", pile_unbalanced_},
            {"woken", pile_woken_}}},
          {"forced_unsupported_frozen",
           {{"since", forced_since_},
            {"seconds", forced_unsupported_seconds_},
            {"longest", forced_unsupported_longest_},
            {"until_kick", forced_until_kick_},
            {"at_kick", forced_unsupported_at_kick_}}}};
}

// A damaged state that still parses must neither crash nor hang the engine (a cell list with a
// cycle would loop the neighbour scan for ever): every index it holds is checked against this
// scene. The cell lists are walked once: each disk must be in exactly one, its cell's, with
// back links that match. Every event must belong to its slot, name a body that exists, and not
// lie in the past. (A state with these intact can still be wrong; the checkpoint file's checksum,
// tools/realization.cpp, is what catches damage to the numbers.)
void EdmdEngine::check_indices(const std::vector<Disk>& disks, const std::vector<int>& heads,
                               const std::vector<int>& corner_live, const EventQueue& queue,
                               const std::array<Event, kRecentEvents>& recent, int lift_disk,
                               double time) const {
  auto refuse = [](const std::string& what) {
    throw std::invalid_argument("EdmdEngine::restore_state: " + what);
  };
  const int n = static_cast<int>(disks.size());
  auto disk_or_none = [&](int k) { return k >= -1 && k < n; };
  if (!(time >= 0.0) || !std::isfinite(time)) refuse("the time " + fmt(time) + " is not a time");
  std::vector<char> listed(n, 0);
  for (std::size_t c = 0; c < heads.size(); ++c) {
    if (!disk_or_none(heads[c]))
      refuse("the cell list of cell " + std::to_string(c) + " starts at disk " +
             std::to_string(heads[c]) + ", of " + std::to_string(n));
    for (int k = heads[c], prev = -1; k >= 0; prev = k, k = disks[k].next) {
      const Disk& d = disks[k];
      if (listed[k] || d.cell != static_cast<int>(c) || d.prev != prev || !disk_or_none(d.next))
        refuse("the cell list of cell " + std::to_string(c) + " is broken at disk " +
               std::to_string(k) + " (listed twice, in another cell, or with a bad link)");
      listed[k] = 1;
    }
  }
  for (int k = 0; k < n; ++k)
    if (!listed[k]) refuse("disk " + std::to_string(k) + " is in no cell list");
  // Each disk where its cell is (the overlap scan of restore_state and every prediction look
  // only at the cells around a disk's own): within round-off of the cell's bounds, except beyond
  // an outer edge of a grid without periodic images, where no crossing is predicted.
  for (int k = 0; k < n; ++k) {
    const Disk& d = disks[k];
    const Vec2 p = position_at(d, time);
    const int cx = d.cell % nx_, cy = d.cell / nx_;
    const Vec2 lo(grid_origin_.x() + cx * cell_size_.x(), grid_origin_.y() + cy * cell_size_.y());
    const Vec2 slack = 1e-9 * cell_size_;
    const bool open_lo_x = !periodic_ && cx == 0, open_hi_x = !periodic_ && cx == nx_ - 1;
    const bool open_lo_y = !periodic_ && cy == 0, open_hi_y = !periodic_ && cy == ny_ - 1;
    if ((!open_lo_x && p.x() < lo.x() - slack.x()) ||
        (!open_hi_x && p.x() > lo.x() + cell_size_.x() + slack.x()) ||
        (!open_lo_y && p.y() < lo.y() - slack.y()) ||
        (!open_hi_y && p.y() > lo.y() + cell_size_.y() + slack.y()) || !std::isfinite(p.x()) ||
        !std::isfinite(p.y()))
      refuse("disk " + std::to_string(k) + " at (" + fmt(p.x()) + ", " + fmt(p.y()) +
             ") at t = " + fmt(time) + " is not in its cell " + std::to_string(d.cell));
  }
  for (std::size_t c = 0; c < corner_live.size(); ++c)
    if (corner_live[c] < 0 || corner_live[c] > static_cast<int>(walls_.size()))
      refuse("corner " + std::to_string(c) + " has " + std::to_string(corner_live[c]) +
             " live walls");
  const int walls = static_cast<int>(walls_.size()), corners = static_cast<int>(corners_.size());
  for (int id = 0; id < queue.size(); ++id) {
    const Event& e = queue.event(id);
    bool other_ok = true;
    switch (e.kind) {
      case EventKind::kDiskDisk:
        other_ok = e.other >= 0 && e.other < n && e.other != id;
        break;
      case EventKind::kDiskWall:
        other_ok = e.other >= 0 && e.other < walls;
        break;
      case EventKind::kDiskCorner:
        other_ok = e.other >= 0 && e.other < corners;
        break;
      case EventKind::kCell:
        other_ok = e.other >= 0 && e.other < 4;
        break;
      case EventKind::kExit:
        other_ok = e.other == -1;
        break;
      case EventKind::kNone:
        other_ok = e.time == geometry::kNever;
        break;
    }
    if (e.disk != id || !other_ok || !(e.time >= time) || disks[id].t > time)
      refuse("the event of disk " + std::to_string(id) + " (" + to_string(e.kind) + " of disk " +
             std::to_string(e.disk) + " with " + std::to_string(e.other) +
             " at t = " + fmt(e.time) + ") does not fit the state at t = " + fmt(time));
  }
  for (const Event& e : recent)
    if (!disk_or_none(e.disk)) refuse("a recent event names disk " + std::to_string(e.disk));
  if (!disk_or_none(lift_disk)) refuse("the lifted disk is " + std::to_string(lift_disk));
}

// A state that passes every check of read_state can still hold disks inside one another or a
// wall (a checkpoint edited on purpose, its checksum made to match). The engine leaves overlaps
// of round-off only (at most 5.2e-10 of the smaller radius sampled in the sweeps of
// validation/paper/edmd-sweep-v2), so 1e-6 of it is damage, not physics.
void EdmdEngine::restore_state(const nlohmann::json& s) {
  constexpr double kDamagedOverlap = 1e-6;
  const nlohmann::json before = save_state();
  read_state(s);
  const std::string overlap = first_overlap(true, kDamagedOverlap);
  if (overlap.empty()) return;
  read_state(before);
  throw std::invalid_argument("EdmdEngine::restore_state: in the state, " + overlap +
                              " (more than 1e-6 of the smaller radius): not a state of this "
                              "engine");
}

void EdmdEngine::read_state(const nlohmann::json& s) {
  auto refuse = [](const std::string& what) {
    throw std::invalid_argument("EdmdEngine::restore_state: " + what);
  };
  auto mismatch = [](const std::string& what) {
    throw StateMismatch("EdmdEngine::restore_state: " + what);
  };
  auto one_per_disk = [&](const std::string& name, std::size_t entries) {
    if (entries != disks_.size())
      refuse(name + " has " + std::to_string(entries) + " entries for " +
             std::to_string(disks_.size()) + " disks");
  };
  try {
    if (s.at("version").get<int>() != kStateVersion)
      mismatch("state version " + s.at("version").dump() + ", this engine reads version " +
               std::to_string(kStateVersion));
    // A setting added after the state was saved is read at its default (which keeps the engine
    // that saved it), as restore_checkpoint does for the configuration.
    nlohmann::json saved = EdmdEngine::default_settings();
    saved.merge_patch(s.at("settings"));
    if (saved != settings())
      mismatch("the state was saved with other engine settings: " + s.at("settings").dump());
    // group_balance and audit_balance were another test before edmd.sleep_retry came with the
    // present one (2026-12-24): such a state would go on under two rules.
    const nlohmann::json& saved_edmd = s.at("settings").at("edmd");
    if ((settings_.group_balance || settings_.audit_balance) && !saved_edmd.contains("sleep_retry"))
      mismatch(
          "the state was saved by an engine whose group_balance / audit_balance test was "
          "another one (before edmd.sleep_retry)");
    const nlohmann::json& disks = s.at("disks");
    if (disks.size() != disks_.size())
      mismatch("the state has " + std::to_string(disks.size()) + " disks, the scene " +
               std::to_string(disks_.size()));
    if (s.at("heads").size() != heads_.size() || s.at("wall_live").size() != wall_live_.size() ||
        s.at("corner_live_walls").size() != corners_.size() ||
        s.at("events").size() != static_cast<std::size_t>(queue_.size()))
      mismatch("the state's cell grid, walls or corners are not this scene's");
    std::vector<Disk> restored = disks_;
    for (std::size_t i = 0; i < restored.size(); ++i) {
      const nlohmann::json& j = disks[i];
      Disk& d = restored[i];
      if (!same_bits(j.at("radius").get<double>(), d.radius) ||
          !same_bits(j.at("mass").get<double>(), d.mass))
        mismatch("disk " + std::to_string(i) + " has another radius or mass than in the scene");
      // Fixed by the scene too (edmd_setup.cpp): a state that says otherwise is damaged.
      if (!same_bits(j.at("inv_mass").get<double>(), d.inv_mass) ||
          !same_bits(j.at("inv_inertia").get<double>(), d.inv_inertia))
        refuse("disk " + std::to_string(i) +
               " has another inverse mass or inertia than 1 / its "
               "mass and inertia");
      d.pos = vec(j.at("pos"));
      d.vel = vec(j.at("vel"));
      d.t = j.at("t").get<double>();
      d.count = j.at("count").get<std::uint64_t>();
      d.next = j.at("next").get<int>();
      d.prev = j.at("prev").get<int>();
      d.cell = j.at("cell").get<int>();
      d.asleep = j.at("asleep").get<bool>();
      d.reported = j.at("reported").get<bool>();
      d.instant_hits = j.at("instant_hits").get<int>();
      d.angle = j.at("angle").get<double>();
      d.omega = j.at("omega").get<double>();
      d.last_collision = j.at("last_collision").get<double>();
      d.last_lift = j.at("last_lift").get<double>();
      if (d.cell < 0 || d.cell >= static_cast<int>(heads_.size()))
        refuse("disk " + std::to_string(i) + " is in no cell of this grid");
      for (double x : {d.pos.x(), d.pos.y(), d.vel.x(), d.vel.y(), d.t, d.angle, d.omega,
                       d.last_collision, d.last_lift})
        if (!std::isfinite(x)) refuse("disk " + std::to_string(i) + " has a non-finite state");
      if (d.instant_hits < 0) refuse("disk " + std::to_string(i) + " has negative instant_hits");
    }
    EventQueue queue(static_cast<int>(disks_.size()));
    for (int id = 0; id < queue.size(); ++id) queue.set(id, event_of(s.at("events")[id]));
    std::array<Event, kRecentEvents> recent{};
    for (int k = 0; k < kRecentEvents; ++k) recent[k] = event_of(s.at("recent").at(k));
    // How long unsupported forced sleepers stay frozen: checkpoints from before it (16d5b6e and
    // earlier) have none, and it counts from the resumption on.
    std::vector<double> since(disks_.size(), -1.0);
    double frozen_seconds = 0.0, frozen_longest = 0.0;
    long long until_kick = 0, at_kick = 0;
    if (s.contains("forced_unsupported_frozen")) {
      const nlohmann::json& f = s.at("forced_unsupported_frozen");
      since = f.at("since").get<std::vector<double>>();
      one_per_disk("forced_unsupported_frozen.since", since.size());
      frozen_seconds = f.at("seconds").get<double>();
      frozen_longest = f.at("longest").get<double>();
      until_kick = f.at("until_kick").get<long long>();
      at_kick = f.at("at_kick").get<long long>();
    }

    const auto heads = s.at("heads").get<std::vector<int>>();
    const auto wall_live = s.at("wall_live").get<std::vector<bool>>();
    const auto corner_live = s.at("corner_live_walls").get<std::vector<int>>();
    const double time = s.at("time").get<double>();
    const auto stamp = s.at("stamp").get<std::uint64_t>();
    const int lift_disk = s.at("lift_disk").get<int>();
    check_indices(restored, heads, corner_live, queue, recent, lift_disk, time);
    const Vec2 lift_delta = vec(s.at("lift_delta"));
    const double stall_mark = s.at("stall_mark").get<double>();
    const auto stall_count = s.at("stall_count").get<long long>();
    const auto recent_count = s.at("recent_count").get<long long>();
    const double virial = s.at("virial").get<double>();
    const double kinetic_integral = s.at("kinetic_integral").get<double>();
    decltype(executed_) executed{};
    for (int k = 0; k < kNumEventKinds; ++k) executed[k] = s.at("executed").at(k).get<long long>();
    long long* counters[] = {&stale_,  &rejected_, &predictions_,  &sleeps_,
                             &wakes_,  &lifts_,    &elastic_tc_,   &kicks_,
                             &nudges_, &jams_,     &forced_sleeps_};
    std::array<long long, std::size(counters)> counter_values{};
    for (std::size_t k = 0; k < std::size(counters); ++k)
      counter_values[k] = s.at("other_counters").at(k).get<long long>();
    // Checkpoints from before the energy audit (1fad59e and earlier) have none, nor those from
    // before this counter (0e266f1 and earlier): they count from the resumption on.
    long long energy_gains = 0;
    double largest_energy_gain = 0.0;
    if (s.contains("energy_audit")) {
      energy_gains = s.at("energy_audit").at(0).get<long long>();
      largest_energy_gain = s.at("energy_audit").at(1).get<double>();
    }
    const long long forced_unsupported = s.value("forced_unsupported", 0LL);
    // (none before 2026-12-24)
    const long long unbalanced_groups = s.value("unbalanced_groups", 0LL);
    const long long overloaded_carriers = s.value("overloaded_carriers", 0LL);
    std::vector<double> audit_since(disks_.size(), -1.0);
    long long audit_falling = 0, audit_overloading = 0, audit_carriers_fall = 0, audit_disks = 0;
    double audit_seconds = 0.0;
    std::vector<int> audit_class(disks_.size(), -1);
    // (none before edmd.sleep_retry: no wait pending)
    std::vector<double> retry_at(disks_.size(), 0.0);
    if (s.contains("sleep_retry_at")) {
      retry_at = s.at("sleep_retry_at").get<std::vector<double>>();
      one_per_disk("sleep_retry_at", retry_at.size());
      for (double t : retry_at)  // (a wait starts at most now and lasts sleep_retry)
        if (!(t >= 0.0 && t <= time + settings_.sleep_retry))
          refuse("sleep_retry_at holds " + std::to_string(t) + " at t = " + std::to_string(time));
    }
    // edmd.pile_check (none before 2026-12-24's third session: off, as its default)
    double pile_next = settings_.pile_check > 0.0 ? time + settings_.pile_check : geometry::kNever;
    bool pile_changed = false;
    long long pile_checks = 0, pile_unbalanced = 0, pile_woken = 0;
    std::vector<double> pile_wait(disks_.size(), 0.0);
    if (s.contains("pile_check")) {
      const nlohmann::json& p = s.at("pile_check");
      pile_wait = p.at("wait_until").get<std::vector<double>>();
      one_per_disk("pile_check.wait_until", pile_wait.size());
      for (double t : pile_wait)  // (a wait starts at most now and lasts pile_check_wait)
        if (!(t >= 0.0 && t <= time + settings_.pile_check_wait))
          refuse("pile_check.wait_until holds " + std::to_string(t) +
                 " at t = " + std::to_string(time));
      pile_next = p.at("next").is_null() ? geometry::kNever : p.at("next").get<double>();
      pile_changed = p.at("changed").get<bool>();
      pile_checks = p.at("checks").get<long long>();
      pile_unbalanced = p.at("unbalanced").get<long long>();
      pile_woken = p.at("woken").get<long long>();
      const bool on = settings_.pile_check > 0.0;
      if (on ? !(pile_next >= time && pile_next <= time + settings_.pile_check)
             : pile_next != geometry::kNever)
        refuse("pile_check.next is " + std::to_string(pile_next) +
               " at t = " + std::to_string(time) +
               " with edmd.pile_check = " + std::to_string(settings_.pile_check));
    } else if (settings_.pile_check > 0.0) {
      mismatch("the state was saved by an engine without edmd.pile_check");
    }
    std::array<long long, kRollingClasses> rolling_groups{};
    std::array<double, kRollingClasses> rolling_seconds{};
    if (s.contains("balance_audit")) {
      const nlohmann::json& a = s.at("balance_audit");
      audit_since = a.at("since").get<std::vector<double>>();
      one_per_disk("balance_audit.since", audit_since.size());
      audit_falling = a.at("falling").get<long long>();
      audit_overloading = a.at("overloading").get<long long>();
      audit_carriers_fall = a.at("carriers_fall").get<long long>();
      audit_disks = a.at("disks").get<long long>();
      audit_seconds = a.at("seconds").get<double>();
      // (no rolling classes before 2026-12-24's second session: counted from the resumption on)
      if (a.contains("rolling_class")) {
        audit_class = a.at("rolling_class").get<std::vector<int>>();
        rolling_groups = a.at("rolling_groups").get<std::array<long long, kRollingClasses>>();
        rolling_seconds = a.at("rolling_seconds").get<std::array<double, kRollingClasses>>();
        if (audit_class.size() != disks_.size() ||
            a.at("rolling_groups").size() != kRollingClasses ||
            a.at("rolling_seconds").size() != kRollingClasses)
          refuse("balance_audit.rolling_class, _groups or _seconds has the wrong length");
        for (std::size_t k = 0; k < audit_class.size(); ++k)
          if (audit_class[k] < -1 || audit_class[k] >= kRollingClasses ||
              (audit_class[k] >= 0 && audit_since[k] < 0.0))
            refuse("balance_audit.rolling_class holds " + std::to_string(audit_class[k]) +
                   " for disk " + std::to_string(k) + ", asleep since " +
                   std::to_string(audit_since[k]));
      }
    }

    // Everything read (a state refused above leaves the engine as it was): now replace it.
    disks_ = std::move(restored);
    heads_ = heads;
    for (std::size_t w = 0; w < wall_live_.size(); ++w) wall_live_[w] = wall_live[w];
    for (std::size_t c = 0; c < corners_.size(); ++c) corners_[c].live_walls = corner_live[c];
    queue_ = std::move(queue);
    time_ = time;
    std::fill(mark_.begin(), mark_.end(), 0);
    stamp_ = stamp;
    lift_disk_ = lift_disk;
    lift_delta_ = lift_delta;
    stall_mark_ = stall_mark;
    stall_count_ = stall_count;
    recent_ = recent;
    recent_count_ = recent_count;
    virial_ = virial;
    kinetic_integral_ = kinetic_integral;
    executed_ = executed;
    for (std::size_t k = 0; k < std::size(counters); ++k) *counters[k] = counter_values[k];
    energy_gains_ = energy_gains;
    largest_energy_gain_ = largest_energy_gain;
    forced_unsupported_ = forced_unsupported;
    unbalanced_groups_ = unbalanced_groups;
    overloaded_carriers_ = overloaded_carriers;
    unbalanced_since_ = std::move(audit_since);
    audit_falling_ = audit_falling;
    audit_overloading_ = audit_overloading;
    audit_carriers_fall_ = audit_carriers_fall;
    audit_disks_ = audit_disks;
    audit_seconds_ = audit_seconds;
    unbalanced_class_ = std::move(audit_class);
    retry_at_ = std::move(retry_at);
    next_pile_check_ = pile_next;
    pile_changed_ = pile_changed;
    pile_wait_until_ = std::move(pile_wait);
    pile_checks_ = pile_checks;
    pile_unbalanced_ = pile_unbalanced;
    pile_woken_ = pile_woken;
    audit_rolling_groups_ = rolling_groups;
    audit_rolling_seconds_ = rolling_seconds;
    forced_since_ = std::move(since);
    forced_unsupported_seconds_ = frozen_seconds;
    forced_unsupported_longest_ = frozen_longest;
    forced_until_kick_ = until_kick;
    forced_unsupported_at_kick_ = at_kick;
  } catch (const nlohmann::json::exception& e) {
    refuse(std::string("the state is incomplete or malformed: ") + e.what());
  }
}

}  // namespace clogsim
