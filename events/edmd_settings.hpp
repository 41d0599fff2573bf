// Settings of the event-driven engine (EdmdEngine): the collapse remedy (sleeping, the TC model),
// the cell grid, the stall guard and the validate switch. Plain fields with their defaults and
// units; describe() registers them as "edmd.<name>" so that config files and --set reach them;
// validate() checks what depends on several fields. The physics of each parameter is explained at
// the top of events/edmd_engine.cpp.
#pragma once

#include "core/settings.hpp"

namespace clogsim {

/// Builds with AddressSanitizer and UBSan (cmake -DCLOGSIM_SANITIZE=ON: `tools/test.sh --sanitize`,
/// CI) validate by default, so that the event-driven runs of their test suite are checked (two
/// opt out: gas_haff, and the stall test of a disk too fast for the clock).
#ifdef CLOGSIM_SANITIZE_BUILD
inline constexpr bool kValidateByDefault = true;
#else
inline constexpr bool kValidateByDefault = false;
#endif

struct EdmdSettings {
  /// After every event, scan for overlaps (disk-disk, disk-wall) beyond 1e-9 of the smaller radius
  /// and throw std::logic_error naming the event that broke it; also makes the energy audit of
  /// every collision fatal. Slow: for tests and debugging (on by default in sanitizer builds).
  bool validate = kValidateByDefault;

  /// [m/s] A disk whose speed and rim speed |omega| R are both below this right after a collision,
  /// and that is statically supported by walls, corners and sleeping disks, falls asleep. 0 turns
  /// sleeping off.
  double sleep_speed = 1e-3;

  /// [m/s] A sleeping disk struck with a normal impact speed above this wakes (and the collision is
  /// an ordinary one); below it the sleeper acts as an immovable body. Keep it above
  /// sqrt(2 |g| contact_gap R), the speed of a fall through the largest gap still called contact,
  /// or a woken packing re-settling on itself wakes itself again.
  double wake_speed = 1e-2;

  /// [1, relative to the smaller radius] Two bodies whose gap is below contact_gap * min(R1, R2)
  /// touch: they support each other (sleeping) and wake each other (the wake cascade).
  double contact_gap = 1e-6;

  /// [rad] A single contact supports a disk if its normal is within this angle of the vertical.
  double support_angle = 1e-4;

  /// A pair of immovable contacts (walls, corners, sleepers) whose friction cones hold opposite
  /// directions (normals at least pi - 2 atan mu apart) can balance any weight by a squeeze.
  /// true: such a wedge supports whenever forces inside the cones balance the weight (so a disk
  /// hanging between two contacts above its centre passes); false: it supports only as it would
  /// without friction (the disk cannot move down without pressing into one of the two). Pairs
  /// with a member of the sleep group keep the frictional test either way.
  bool wedge_friction = true;

  /// false: a sleep group falls asleep when each member, tested on its own, is supported by walls,
  /// corners, sleepers and the other members (each free to lean on another with forces of its own
  /// choosing), and a sleeper carries any load. true, two more conditions (edmd_sleep.cpp,
  /// balance_of): the group, with the weight of every awake disk touching it (its riders), stands
  /// as a whole, one set of contact forces inside the Coulomb cones balancing every body's weight
  /// and torque at once (group_statics.hpp, a linear feasibility problem); and the sleeping pile
  /// it would join (the sleepers it touches and every sleeper connected to them) still stands
  /// under that load (if not, the sleepers it touches wake; if the pile does not stand even
  /// without the group, its unsupported forced sleepers wake, or all of it). Refused groups wait
  /// sleep_retry.
  /// Sound on small scenes; its cost and what it leaves are measured in
  /// validation/paper/edmd-sweep-v2/README.md, "The joint test".
  bool group_balance = false;

  /// With group_balance = false: give every group that falls asleep group_balance's two static
  /// tests (does it stand as a whole with its riders; does the sleeping pile under it take the
  /// load) without acting on them, and count the groups that fail and the disk-seconds their
  /// members sleep until woken (counters "balance_audit_*"). The events are the same as without
  /// it; the cost is not (a linear program of the whole sleeping pile at every group sleep: about
  /// 7 times the CPU time on `clogsim run --chi 0 --duration 0.5 --seed 4`).
  bool audit_balance = false;

  /// [1] The joint test of group_balance and audit_balance holds a disk's torques to
  /// |sum T| <= tol sum N over its contacts, tol = max(tan(support_angle), balance_rolling): a
  /// rolling resistance of up to balance_rolling R N granted to a group while it falls asleep (not
  /// to the dynamics). 0: the support_angle tolerance only, as for a single contact.
  double balance_rolling = 0.0;

  /// [s] With group_balance: the members of a group it refuses do not start a group again for
  /// this long (otherwise each of their slow collisions rebuilds and retests the same group: the
  /// cost of the joint test on a pile). 0: no wait. Only delays sleep. (Making every disk the
  /// refused group's search reached wait too was measured worse: 5.7 times the events to
  /// t = 4 s on validation/paper/edmd-sweep-v2/pile-120.json.)
  double sleep_retry = 1e-3;

  /// [s] Pile check: every pile_check seconds the whole sleeping pile is tested for static
  /// equilibrium at once (one set of contact forces inside the Coulomb cones balancing every
  /// sleeper's weight and torque; group_statics.hpp, pile_imbalance). The sleepers that need a
  /// residual force to stand, and the sleepers they touch, wake, and may not fall asleep as a
  /// group for pile_check_wait (a forced sleep still may). Skipped when nothing fell asleep or
  /// woke since a check found the pile standing. 0: off (edmd_pile_check.cpp).
  double pile_check = 0.0;

  /// [s] How long the disks a pile check wakes neither start nor join a sleep group. Stopped again
  /// sooner, a pile that should fall creeps instead: the leaning pair of test_edmd_support.cpp
  /// comes apart with 2e-3 s or more, and moves 0.07 mm in 1 s with 1e-3 s.
  double pile_check_wait = 3e-3;

  /// [s] TC model (Luding & McNamara 1998): a collision between two awake disks is elastic
  /// (e = 1) if either disk collided less than tc ago. 0 turns it off. The default, 1e-6 s, costs
  /// about half the events of 1e-7 s; 1e-7, 1e-6 and 1e-5 s gave clog statistics that 8 paired
  /// pure-system realizations each cannot tell apart (validation/paper/edmd-sweep-v2/README.md,
  /// "The TC time x 10" and "x 100"). Collisions with walls, corners and sleepers are never made
  /// elastic. (This note used to ask for tc well below the ~1e-6 s between collisions in a kicked
  /// packing, lest the packing not cool: at 1e-6 and 1e-5 s the piles clog, and the kicks break
  /// their clogs, as at 1e-7 s.)
  double tc = 1e-6;

  /// [m/s] The TC model applies only to collisions whose normal approach speed is below this
  /// (an elastic speed threshold combined with tc, as in DynamO): the finite-time collapse of a
  /// cluster has ever slower collisions, while a dense pile ringing faster still dissipates.
  /// 0: no speed condition (every collision within tc is elastic).
  double tc_speed = 0.0;

  /// [m/s] Lift: after a collision with an immovable body (wall, corner, sleeper) that gravity
  /// pushes the disk into, the disk leaves with a normal speed of at least lift_speed times
  /// |g.n| / |g|, so that a disk at rest on a slope it cannot sleep on chatters down it instead of
  /// colliding at t = 0 forever: period 2 lift_speed / |g| (2e-4 s, 5000 events/s per rolling
  /// contact), height lift_speed^2 / 2|g| (5.1e-8 m: 0.8 contact_gap R for the paper's original
  /// disks, 2 contact_gap R for its small ones at r = 0.4). The lift is ignored when deciding
  /// whether the disk sleeps. 0 turns it off. At most wake_speed when sleeping is on (a disk
  /// lifted off a sleeper lands on it again at lift_speed), and below the speed of light.
  double lift_speed = 1e-3;

  /// Crash barrier: beyond this many collisions of one disk, each within instant_time of the one
  /// before, its next collision is perfectly plastic (edmd_engine.cpp).
  int instant_collisions = 32;

  /// [s] Crash barrier: collisions of one disk closer than this count as "the same instant".
  double instant_time = 1e-12;

  /// Largest number of slow disks that fall asleep together (group sleeping, edmd_sleep.cpp):
  /// a bound on the cost of one attempt. The default exceeds the paper's 250 disks, so that a
  /// slow pile can fall asleep as a whole (measured with 64 and tc = 1e-6: a slow awake pile
  /// larger than the cap failed ~4e4 group attempts per wall second, cut off from its supports).
  int sleep_group = 256;

  /// [1] Cell side = cell_factor * the largest disk diameter (>= 1).
  double cell_factor = 1.0;

  /// Stall guard: if more than stall_events events happen while simulated time advances by less
  /// than stall_time, throw std::runtime_error instead of hanging.
  int stall_events = 1000000;

  /// [s] See stall_events.
  double stall_time = 1e-9;

  /// Register every field as "edmd.<name>".
  void describe(SettingsRegistry& r);

  /// Throws SettingsError for values that do not fit together.
  void validate_settings() const;
};

}  // namespace clogsim
