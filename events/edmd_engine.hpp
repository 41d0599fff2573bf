// The event-driven engine: hard, inelastic, frictional disks under gravity, exact free flight
// between collisions. See the essay at the top of edmd_engine.cpp for how inelastic collapse is
// handled (sleeping disks, the TC model, a lift for resting contacts, a stall guard).
#pragma once

#include <algorithm>
#include <array>
#include <boost/container/small_vector.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "events/edmd_settings.hpp"
#include "events/event.hpp"
#include "events/event_queue.hpp"

namespace clogsim {

class EdmdEngine final : public Engine {
 public:
  /// Throws std::invalid_argument for an invalid scene (sizes, non-positive radius, mass or
  /// inertia, non-finite numbers, overlaps, a disk outside a periodic box, a periodic box narrower
  /// than three cells) and SettingsError for invalid settings.
  EdmdEngine(const Scene& scene, const EdmdSettings& settings);

  std::string name() const override { return "edmd"; }
  double time() const override { return time_; }
  std::vector<int> advance(double t_end) override;
  void apply_impulses(const std::vector<Vec2>& impulses) override;
  void place_disk(int id, const Vec2& position) override;
  DiskState state(int id) const override;
  void remove_wall(int index) override;
  nlohmann::json settings() const override;
  /// The "edmd" settings at their defaults, in the form settings() writes them (without the
  /// material and gravity, which every saved state holds).
  static nlohmann::json default_settings();
  nlohmann::json counters() const override;
  void set_stop_flag(const std::atomic<bool>* stop) override { stop_ = stop; }

  /// Extra (EDMD only): whether disk `id` is asleep (frozen, see edmd_engine.cpp).
  bool asleep(int id) const { return disks_.at(id).asleep; }
  /// The engine's whole state between two calls of advance() (every disk with
  /// its own update time, the cell lists, the pending events, the counters), enough to continue
  /// bit for bit in another process (events/edmd_checkpoint.cpp). Doubles are JSON numbers, the
  /// infinite time of an empty queue slot is null; store it with nlohmann::json::to_cbor (exact
  /// doubles) rather than as JSON text.
  nlohmann::json save_state() const override;
  /// Replace this engine's state by `state` from save_state() of an engine built from the same
  /// scene with the same settings; throws std::invalid_argument naming what does not match (a
  /// refused state leaves the engine as it was).
  void restore_state(const nlohmann::json& state) override;
  /// Extra (EDMD only): kinetic + gravitational potential energy of all disks at time() [J],
  /// potential measured from y = 0 along -gravity.
  double energy() const;

 private:
  // The fields read for every neighbour in predict() (position, velocity, time, radius, counter,
  // cell list, asleep) come first and fill one aligned cache line; the rest (collisions only) is
  // on the next.
  struct alignas(64) Disk {
    Vec2 pos = Vec2::Zero();  // state at time t
    Vec2 vel = Vec2::Zero();
    double t = 0.0;
    double radius = 0.0;
    std::uint64_t count = 0;  // bumped whenever the disk's trajectory changes
    int next = -1;            // intrusive doubly linked list of the disks in a cell
    bool asleep = false;
    bool reported = false;  // exit already reported (until place_disk)
    int cell = -1;
    int prev = -1;
    int instant_hits = 0;  // collisions within instant_time of the previous one
    double angle = 0.0;
    double omega = 0.0;
    double mass = 0.0;
    double inv_mass = 0.0;
    double inv_inertia = 0.0;
    double last_collision = -1e300;
    double last_lift = -1e300;
  };
  struct Cell {
    std::vector<int> walls;    // walls that a disk centred in this cell can touch
    std::vector<int> corners;  // likewise corners
  };
  struct Corner {
    Vec2 p;
    int live_walls = 0;  // walls not removed that end here
  };

  // state along the parabola (inline: called for every neighbour of every prediction)
  Vec2 position_at(const Disk& d, double t) const {
    if (d.asleep) return d.pos;
    const double dt = t - d.t;
    return d.pos + d.vel * dt + 0.5 * dt * dt * gravity_;
  }
  Vec2 velocity_at(const Disk& d, double t) const {
    if (d.asleep) return Vec2::Zero();
    return d.vel + (t - d.t) * gravity_;
  }
  // Disk a (at position pa, time_) and disk b touch: their gap is below contact_gap times the
  // smaller radius (sleeping, its groups and the wake cascade).
  bool touching(const Disk& a, const Vec2& pa, const Disk& b) const {
    return min_image(pa - position_at(b, time_)).norm() - (a.radius + b.radius) <
           settings_.contact_gap * std::min(a.radius, b.radius);
  }
  void update(int i);  // store disk i's state at time_
  double flight_kinetic_integral(const Disk& d, double dt) const;
  // (Built from two scalars rather than assigned component-wise: that made GCC store the two
  // halves separately and reload them as one vector, a store-forwarding stall in the hot loop.)
  Vec2 min_image(const Vec2& dr) const {
    if (!periodic_) return dr;
    return Vec2(image(dr.x(), box_.x(), quarter_box_.x()),
                image(dr.y(), box_.y(), quarter_box_.y()));
  }
  // x - L round(x / L), the component of the minimum image. Below L/4 in magnitude the rounding
  // is 0 and the result x + 0.0, bit for bit (-0 becomes +0 as in the formula), without the libm
  // call; in a box of at least 8 cells per side that is every neighbour pair but round-off cases.
  static double image(double x, double L, double quarter) {
    if (std::abs(x) < quarter) return x + 0.0;
    return x - L * std::round(x / L);
  }
  Vec2 wrap(Vec2 p) const;

  // cell grid
  void build_grid();
  int cell_index(int ix, int iy) const { return iy * nx_ + ix; }
  int cell_of(const Vec2& p) const;
  void link(int i, int c);
  void unlink(int i);
  template <class F>
  void for_neighbour_disks(int c, F&& f) const;
  template <class Counts, class F>
  void for_each_contact(int i, const Vec2& p, Counts&& counts, F&& f) const;

  // events
  void predict(int i);
  double contact_dt(int i, EventKind kind, int other) const;
  double disk_disk_dt(const Disk& d, const Disk& o) const;
  bool contact_now(int i, EventKind kind, int other, double gap, double min_r, const Vec2& n,
                   const Vec2& dv, double inv_rho) const;
  void ensure_separation(int i, EventKind kind, int other, const Vec2& n);
  bool stale(const Event& ev) const;
  void execute(const Event& ev, std::vector<int>& exits);
  void collide_disks(int i, int j);
  void collide_wall(int i, EventKind kind, int index);
  double lift_min_speed(const Vec2& n) const;
  double lifted_restitution(int i, const Vec2& n, double approach) const;
  void record_lift(int i, const Vec2& n, double approach, double e);
  void finish_immovable_contact(int i, const Vec2& n);
  void audit_energy(int i, int j, double restitution, double approach, double inv_mass,
                    double before, double after);
  void audit_jam(int i, int j, double before, double after);
  void flag_energy_gain(int i, int j, double gain, double before, double after,
                        const std::string& what);
  double kinetic_energy_of(const Disk& d) const;
  bool jammed(Disk& d);
  void fall_asleep(int i);
  void force_sleep(int i);
  bool sleeping_on() const;
  bool slow(const Disk& d) const;
  void try_sleep(int i);
  bool supported(int i) const;
  enum class Balance { kStands, kFalling, kOverloads, kCarriersFall };
  Balance balance_of(const boost::container::small_vector<int, 256>& members,
                     const boost::container::small_vector<int, 16>& riders,
                     std::vector<int>& carriers, double tilt) const;
  double balance_tilt() const;
  int rolling_class(const boost::container::small_vector<int, 256>& members,
                    const boost::container::small_vector<int, 16>& riders) const;
  void check_pile();
  void wake_cascade(std::vector<int> sources);
  void wake(int i, std::vector<int>& woken);
  void stall_guard(const Event& ev);
  void check_overlaps(const Event& ev) const;
  // The first overlap deeper than `tolerance` times the smaller radius, described ("" if none):
  // among the disks that can have moved since the last check, or among all of them.
  std::string first_overlap(bool every_disk, double tolerance) const;
  std::string describe_event(const Event& ev) const;

  EdmdSettings settings_;
  double cos_support_angle_ = 1.0;  // cos(settings_.support_angle), for supported()
  Vec2 gravity_;
  Material material_;
  std::vector<Wall> walls_;
  std::vector<bool> wall_live_;
  std::vector<std::array<int, 2>> wall_corners_;
  std::vector<Corner> corners_;
  std::vector<Disk> disks_;
  bool periodic_ = false;
  Vec2 box_ = Vec2::Zero();
  Vec2 quarter_box_ = Vec2::Zero();  // box_ / 4
  bool has_exit_ = false;
  double exit_y_ = 0.0;
  double max_radius_ = 0.0;

  Vec2 grid_origin_ = Vec2::Zero();
  Vec2 cell_size_ = Vec2::Ones();
  int nx_ = 1, ny_ = 1;
  std::vector<Cell> cells_;
  std::vector<int> heads_;  // first disk of each cell's list (-1: empty); apart from cells_, dense

  std::vector<std::uint64_t> mark_;  // scratch marks for sleep groups (== stamp_: marked)
  // when each disk was forced asleep where the support test would not hold it (-1: it was not,
  // or it has woken since): for the counters of how long such disks stay frozen
  std::vector<double> forced_since_;
  std::uint64_t stamp_ = 0;
  int lift_disk_ = -1;  // the disk lifted by the collision being executed, and by how much
  Vec2 lift_delta_ = Vec2::Zero();

  EventQueue queue_;
  double time_ = 0.0;
  const std::atomic<bool>* stop_ = nullptr;  // see set_stop_flag

  // stall guard
  double stall_mark_ = 0.0;
  long long stall_count_ = 0;
  static constexpr int kRecentEvents = 16;
  std::array<Event, kRecentEvents> recent_{};  // ring buffer: the last events executed
  long long recent_count_ = 0;                 // events ever put in it
  void read_state(const nlohmann::json& s);    // restore_state but the overlap check
  void check_indices(const std::vector<Disk>& disks, const std::vector<int>& heads,
                     const std::vector<int>& corner_live, const EventQueue& queue,
                     const std::array<Event, kRecentEvents>& recent, int lift_disk,
                     double time) const;  // of a state to restore (edmd_checkpoint.cpp)

  // pressure (counters "virial": sum over disk-disk collisions of r_ij . J_i, with r_ij from
  // j to i and J_i the impulse on i; "kinetic_time_integral": translational kinetic energy
  // integrated over [0, time()])
  double virial_ = 0.0;
  double kinetic_integral_ = 0.0;

  // counters
  std::array<long long, kNumEventKinds> executed_{};
  long long stale_ = 0, rejected_ = 0, predictions_ = 0, sleeps_ = 0, wakes_ = 0, lifts_ = 0,
            elastic_tc_ = 0, kicks_ = 0, nudges_ = 0, jams_ = 0, forced_sleeps_ = 0,
            forced_unsupported_ = 0;  // forced sleeps of disks the support test would not hold
  // of those forced sleepers: disk-seconds asleep until woken, and the longest such sleep; how many
  // slept until a kick woke them, and how many of these the support test would still not hold at
  // the kick
  double forced_unsupported_seconds_ = 0.0, forced_unsupported_longest_ = 0.0;
  long long forced_until_kick_ = 0, forced_unsupported_at_kick_ = 0;
  // edmd.group_balance: sleep groups kept awake because they could not stand as a whole, and
  // because the sleeping pile under them could not take their load (their carriers, the
  // sleepers they touch, woke)
  long long unbalanced_groups_ = 0, overloaded_carriers_ = 0;
  // edmd.audit_balance: groups that fell asleep though group_balance's test would refuse them,
  // by reason (cannot stand as a whole / overload the sleeping pile under them / rest on a pile
  // that cannot stand even without them), their members, and the disk-seconds those members slept
  // until woken (unbalanced_since_: when each fell asleep so, -1 if not)
  long long audit_falling_ = 0, audit_overloading_ = 0, audit_carriers_fall_ = 0, audit_disks_ = 0;
  double audit_seconds_ = 0.0;
  std::vector<double> unbalanced_since_;
  // and the same refused groups and disk-seconds by the rolling resistance the group would need to
  // stand (rolling_class: at most 1e-3, 1e-2, 1e-1, more), with each sleeper's class (-1: none,
  // or asleep since a checkpoint from before the classes)
  static constexpr int kRollingClasses = 4;
  std::array<long long, kRollingClasses> audit_rolling_groups_{};
  std::array<double, kRollingClasses> audit_rolling_seconds_{};
  std::vector<int> unbalanced_class_;
  // edmd.sleep_retry: the time before which each disk does not try to sleep again (a group it was
  // in was refused by group_balance; 0 if none)
  std::vector<double> retry_at_;
  // edmd.pile_check: the time of the next check (+inf: off); whether a disk fell asleep or woke
  // since a check found the pile standing; checks solved, sleepers found needing a residual, and
  // the disks woken for it (they and the sleepers they touch)
  double next_pile_check_ = std::numeric_limits<double>::infinity();
  std::vector<double> pile_wait_until_;  // edmd.pile_check_wait: no sleep group before this time
  bool pile_changed_ = false;
  long long pile_checks_ = 0, pile_unbalanced_ = 0, pile_woken_ = 0;
  long long energy_gains_ = 0;        // collisions the energy audit flagged (audit_energy)
  double largest_energy_gain_ = 0.0;  // their largest gain beyond the allowance [J]
};

}  // namespace clogsim
