#include "events/edmd_settings.hpp"

#include <cmath>
#include <limits>

#include "core/scene_io.hpp"

namespace clogsim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

void EdmdSettings::describe(SettingsRegistry& r) {
  r.add("edmd.validate", &validate,
        "after every event, check that nothing overlaps by more than 1e-9 of the smaller radius "
        "(slow; on by default in sanitizer builds)");
  r.add("edmd.sleep_speed", &sleep_speed, "m/s",
        "a slow, statically supported disk falls asleep after a collision below this speed "
        "(0: never)",
        {0.0, kInf, false, true});
  r.add("edmd.wake_speed", &wake_speed, "m/s",
        "a sleeper struck faster than this (normal speed) wakes; slower, it is immovable",
        {0.0, kInf, false, true});
  r.add("edmd.contact_gap", &contact_gap, "1",
        "gap, relative to the smaller radius, below which two bodies touch (support, wake cascade)",
        {0.0, 1.0, false, false});
  r.add("edmd.support_angle", &support_angle, "rad",
        "a single contact supports a disk if its normal is within this angle of the vertical",
        {0.0, 1.0, false, false});
  r.add("edmd.wedge_friction", &wedge_friction,
        "a disk wedged between two immovable contacts with opposite friction cones counts as "
        "supported by friction (any squeeze; true) or only if it cannot move down without pressing "
        "into one of them (false)");
  r.add("edmd.group_balance", &group_balance,
        "a sleep group falls asleep only if one set of contact forces holds all its members at "
        "once (true), or when each member is supported on its own (false)");
  r.add("edmd.audit_balance", &audit_balance,
        "count the sleep groups that group_balance's test would refuse, without acting on it");
  r.add("edmd.balance_rolling", &balance_rolling, "1",
        "rolling resistance (torque / (R N)) the joint test of group_balance and audit_balance "
        "grants a sleep group (0: the support_angle tolerance only)",
        {0.0, 1.0, false, false});
  r.add("edmd.sleep_retry", &sleep_retry, "s",
        "with group_balance: the members of a refused group do not start a group again for this "
        "long (0: at every slow collision)",
        {0.0, kInf, false, true});
  r.add("edmd.pile_check", &pile_check, "s",
        "every this many seconds, test the whole sleeping pile for static equilibrium; the "
        "sleepers it cannot hold and those they touch wake (0: off)",
        {0.0, kInf, false, true});
  r.add("edmd.pile_check_wait", &pile_check_wait, "s",
        "the disks a pile check wakes neither start nor join a sleep group for this long",
        {0.0, kInf, false, true});
  r.add("edmd.tc", &tc, "s",
        "TC model: a collision is elastic if either disk collided less than tc ago (0: off)",
        {0.0, kInf, false, true});
  r.add("edmd.tc_speed", &tc_speed, "m/s",
        "the TC model applies only below this normal approach speed (0: at any speed)",
        {0.0, kInf, false, true});
  r.add("edmd.lift_speed", &lift_speed, "m/s",
        "least normal speed after a collision with an immovable body that gravity pushes into "
        "(0: off)",
        {0.0, kSpeedOfLight, false, true});
  r.add("edmd.instant_collisions", &instant_collisions,
        "crash barrier: beyond this many collisions of one disk, each within instant_time of "
        "the one before, the next is perfectly plastic",
        1, std::numeric_limits<int>::max());
  r.add("edmd.instant_time", &instant_time, "s",
        "crash barrier: collisions of one disk closer than this count as the same instant",
        {0.0, 1.0, false, true});
  r.add("edmd.sleep_group", &sleep_group, "largest number of slow disks that fall asleep together",
        1, 1000000);
  r.add("edmd.cell_factor", &cell_factor, "1", "cell side in units of the largest disk diameter",
        {1.0, 1e6, false, false});
  r.add("edmd.stall_events", &stall_events,
        "stall guard: at most this many events while time advances by less than stall_time", 1,
        std::numeric_limits<int>::max());
  r.add("edmd.stall_time", &stall_time, "s", "stall guard: see stall_events",
        {0.0, kInf, false, true});
}

void EdmdSettings::validate_settings() const {
  auto finite = [](double x, const char* name) {
    if (!std::isfinite(x))
      throw SettingsError(std::string("edmd.") + name + " must be a finite number.");
  };
  finite(sleep_speed, "sleep_speed");
  finite(wake_speed, "wake_speed");
  finite(contact_gap, "contact_gap");
  finite(support_angle, "support_angle");
  finite(tc, "tc");
  finite(balance_rolling, "balance_rolling");
  finite(sleep_retry, "sleep_retry");
  finite(pile_check, "pile_check");
  finite(pile_check_wait, "pile_check_wait");
  finite(tc_speed, "tc_speed");
  finite(lift_speed, "lift_speed");
  finite(cell_factor, "cell_factor");
  finite(stall_time, "stall_time");
  finite(instant_time, "instant_time");
  if (sleep_speed < 0 || wake_speed < 0 || contact_gap < 0 || support_angle < 0 || tc < 0 ||
      tc_speed < 0 || lift_speed < 0 || stall_time < 0 || instant_time < 0)
    throw SettingsError(
        "edmd settings sleep_speed, wake_speed, contact_gap, support_angle, tc, "
        "tc_speed, lift_speed, stall_time and instant_time must not be negative.");
  if (cell_factor < 1.0)
    throw SettingsError("edmd.cell_factor = " + shortest_text(cell_factor) +
                        " is below 1: cells must be at least one disk diameter wide.");
  if (stall_events < 1) throw SettingsError("edmd.stall_events must be at least 1.");
  if (instant_collisions < 1) throw SettingsError("edmd.instant_collisions must be at least 1.");
  if (sleep_group < 1) throw SettingsError("edmd.sleep_group must be at least 1.");
  // A shorter interval would add nothing to the clock at late times (t + pile_check == t): the
  // event loop would check the pile at one instant for ever.
  if (pile_check != 0.0 && pile_check < 1e-6)
    throw SettingsError("edmd.pile_check = " + shortest_text(pile_check) +
                        " s: give 0 (off) or at least 1e-6 s.");
  // A disk lifted off a sleeper lands back on it at up to lift_speed: faster than wake_speed,
  // every hop would wake its support, and the lift would undo the sleeping it serves.
  if (sleep_speed > 0 && lift_speed > wake_speed)
    throw SettingsError("edmd.lift_speed = " + shortest_text(lift_speed) +
                        " is above edmd.wake_speed = " + shortest_text(wake_speed) +
                        ": a disk lifted off a sleeper would wake it when it lands again.");
  if (sleep_speed > 0 && wake_speed < sleep_speed)
    throw SettingsError("edmd.wake_speed = " + shortest_text(wake_speed) +
                        " is below edmd.sleep_speed = " + shortest_text(sleep_speed) +
                        ": a disk that just fell asleep would be woken by its own speed.");
}

}  // namespace clogsim
