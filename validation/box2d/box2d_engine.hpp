// The Box2D engine: the paper's own method (a time-stepped, iterative constraint solver), used as
// the reference the event-driven engine is checked against. Built on Debian's libbox2d 2.4.1.
//
// Box2D 2.4.1 fixes some constants at compile time that matter at these sizes; they cannot be
// changed and are recorded in settings(): disks keep up to b2_linearSlop = 5 mm of overlap at
// rest, and edges have a skin of b2_polygonRadius = 1 cm (here settable per edge through
// box2d.edge_radius, because the skin narrows the aperture by 2 cm). What can be set is a
// setting below, with the value the paper's authors most likely had as default (README.md).
#pragma once

#include <memory>

#include "core/engine.hpp"
#include "core/settings.hpp"

class b2World;
class b2Body;
class b2Fixture;

namespace clogsim {

struct Box2DSettings {
  double time_step = 1e-3;             ///< [s]; the paper: 1 ms
  int velocity_iterations = 8;         ///< Box2D's testbed default
  int position_iterations = 3;         ///< Box2D's testbed default
  double restitution_threshold = 1.0;  ///< [m/s]; impacts slower than this are perfectly inelastic
  bool allow_sleep = true;             ///< bodies sleep after 0.5 s below 1 cm/s (b2_timeToSleep)
  bool kick_wakes = true;  ///< kicks wake sleeping bodies (otherwise a sleeper ignores them)
  bool continuous = true;  ///< continuous collision detection
  bool warm_starting = true;
  double edge_radius = 0.01;  ///< [m] skin of the wall edges; Box2D's b2_polygonRadius is 0.01

  void describe(SettingsRegistry& r);
};

class Box2DEngine final : public Engine {
 public:
  Box2DEngine(const Scene& scene, const Box2DSettings& settings);
  ~Box2DEngine() override;

  std::string name() const override { return "box2d"; }
  double time() const override { return time_; }
  std::vector<int> advance(double t_end) override;
  void apply_impulses(const std::vector<Vec2>& impulses) override;
  void place_disk(int id, const Vec2& position) override;
  DiskState state(int id) const override;
  void remove_wall(int index) override;
  nlohmann::json settings() const override;
  double wall_skin() const override { return settings_.edge_radius; }
  nlohmann::json counters() const override;

 private:
  Box2DSettings settings_;
  std::optional<double> exit_line_;
  std::unique_ptr<b2World> world_;
  b2Body* ground_ = nullptr;
  std::vector<b2Fixture*> walls_;
  std::vector<b2Body*> disks_;
  std::vector<bool> below_;  // reported as an exit, not yet placed again
  long long steps_ = 0;
  long long capped_ = 0;  // (disk, step) pairs moved at Box2D's b2_maxTranslation or b2_maxRotation
  double time_ = 0.0;
};

}  // namespace clogsim
