// The engine interface: what the experiment needs from a contact-mechanics engine, and no more.
//
// Both engines (Box2D in validation/box2d, the event-driven engine in events/) implement it. The
// interface speaks of times, not steps: `advance(t_end)` moves the system to t_end, or stops
// earlier at the instant a disk's centre first goes below the exit line, so that an event-driven
// engine can return the exact crossing time and a time-stepped one the end of the step in which
// it saw the crossing. Everything else (kicks, re-injection, the clog rule) is done by the
// experiment through impulses and placements at the engine's current time.
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry/segment.hpp"
#include "geometry/vec.hpp"

namespace clogsim {

/// Engine::restore_state's refusal of an intact state that belongs to another version of the
/// engine, to other settings or to another scene (not a damaged one): the run it comes from must
/// not be redone.
class StateMismatch : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Contact law shared by disk-disk and disk-wall contacts.
struct Material {
  double restitution = 0.1;             ///< normal restitution e, in [0, 1]
  double friction = 0.5;                ///< Coulomb coefficient mu (static = dynamic), >= 0
  double tangential_restitution = 0.0;  ///< Walton's beta_0 in [-1, 1] (event-driven engine only)
};

/// Constant properties of one disk.
struct DiskProperties {
  double radius = 0.0;  ///< [m]
  double mass = 0.0;    ///< [kg]
  /// Moment of inertia about the centre [kg m^2]; m r^2 / 2 for a uniform disk.
  double inertia = 0.0;
};

/// The kinematic state of one disk.
struct DiskState {
  Vec2 position = Vec2::Zero();  ///< centre [m]
  Vec2 velocity = Vec2::Zero();  ///< [m/s]
  double angle = 0.0;            ///< [rad]
  double omega = 0.0;            ///< angular velocity [rad/s], counter-clockwise positive
};

/// A wall of the scene. A removable wall (the lid that closes the aperture while the silo is
/// filled) can be taken out later with Engine::remove_wall.
struct Wall {
  Segment segment;
  bool removable = false;
};

/// Everything an engine is built from.
struct Scene {
  Vec2 gravity = Vec2(0.0, -9.8);     ///< [m/s^2]
  Material material;                  ///< one material for every contact
  std::vector<Wall> walls;            ///< static segments; their end points are corners
  std::vector<DiskProperties> disks;  ///< disk i has id i
  std::vector<DiskState> initial;     ///< same size as disks
  std::optional<double> exit_line;    ///< a centre below this y is an exit (Engine::advance stops)
  std::optional<Vec2> periodic;       ///< box [0, Lx) x [0, Ly) with periodic images (EDMD only)
};

class Engine {
 public:
  virtual ~Engine() = default;

  /// "box2d" or "edmd".
  virtual std::string name() const = 0;

  /// The engine's current time [s]; 0 when built.
  virtual double time() const = 0;

  /// Advance to t_end >= time(). If the scene has an exit line, stop at the first instant at which
  /// one or more disk centres are below it and return those disks (time() is then that instant,
  /// at most t_end). A disk that stays below the line is reported once, until it is placed again.
  virtual std::vector<int> advance(double t_end) = 0;

  /// Add impulse [N s] to the linear momentum of each disk at time(); size == number of disks.
  virtual void apply_impulses(const std::vector<Vec2>& impulses) = 0;

  /// Move disk `id` to `position`, at rest (velocity and spin zero), at time(). The caller
  /// guarantees that the disk overlaps nothing there.
  virtual void place_disk(int id, const Vec2& position) = 0;

  /// The state of disk `id` at time().
  virtual DiskState state(int id) const = 0;

  /// Take out wall `index` of the scene (it must be removable).
  virtual void remove_wall(int index) = 0;

  /// Every setting of the engine that changes the physics, with the value in use.
  virtual nlohmann::json settings() const = 0;

  /// How far beyond its geometric segment a wall acts [m]: Box2D gives its edges a skin, so its
  /// disks rest that far from the segment. Geometric contact tests (the arch finder) add it.
  virtual double wall_skin() const { return 0.0; }

  /// Work counters (steps, events by kind, ...), for summaries and benchmarks.
  virtual nlohmann::json counters() const = 0;

  /// A flag the engine may poll during a long advance(): once it is true, advance() may return
  /// before t_end with no exits (time() is where it stopped, a consistent state). Engines whose
  /// advance() is always short may ignore it.
  virtual void set_stop_flag(const std::atomic<bool>* stop) { (void)stop; }

  /// The engine's whole state between two advances, to continue later in another process with
  /// the same results (restore_state); null if this engine cannot do that.
  virtual nlohmann::json save_state() const { return nullptr; }
  /// Replace the state by one from save_state() of an engine built from the same scene and
  /// settings; throws StateMismatch for a state of another version of the engine, other settings
  /// or another scene, std::invalid_argument for a malformed one or if the engine cannot restore.
  virtual void restore_state(const nlohmann::json& /*state*/) {
    throw std::invalid_argument("the " + name() + " engine cannot continue a saved run");
  }
};

}  // namespace clogsim
