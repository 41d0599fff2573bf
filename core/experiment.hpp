// The paper's protocol, written once for every engine (README, "The experiment (core/)"):
//
//   deposit (aperture closed) -> settle for settle_time -> open the aperture at t = 0 ->
//   discharge for `duration`, with kicks every kick_period, re-injection of every disk whose
//   centre goes below the aperture line, and the clog rule: after clog_time without an exit the
//   blocking arch is found, its disks are re-injected at the top, and the clock restarts.
//
// Times given to observers are measured from the opening. The engine is only asked to advance to
// the next scheduled instant (a kick, a clog deadline, a progress report or the end); it stops
// early at exits. Simultaneous instants are taken in a fixed order (exits, kick, clog check).
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/deposit.hpp"
#include "core/engine.hpp"
#include "core/experiment_settings.hpp"

namespace clogsim {

struct ExitRecord {
  double time;  ///< since the opening [s]
  int id;
  Species species;
};

struct ArchRecord {
  int index;                   ///< 0, 1, ... in order of removal
  double time;                 ///< since the opening [s]
  std::vector<int> disks;      ///< the arch, from the left wall to the right; empty if none found
  std::vector<DiskState> all;  ///< every disk at that instant
};

struct ExperimentProgress {
  double time;      ///< since the opening [s]
  double duration;  ///< of the discharge [s]
  long exits_original;
  long exits_added;
  long arches_removed;
};

struct ExperimentState;

class ExperimentObserver {
 public:
  virtual ~ExperimentObserver() = default;
  virtual void on_exit(const ExitRecord&) {}
  virtual void on_arch(const ArchRecord&) {}
  /// Called every 0.1 s of simulated settling (the aperture still closed) and at its end, with
  /// the simulated time since the deposit and the settle_time it runs to.
  virtual void on_settling(double /*time*/, double /*settle_time*/) {}
  /// Called every simulated second of the discharge and at the end.
  virtual void on_progress(const ExperimentProgress&) {}
  /// Called at the opening and every frame interval after it (if frames are asked for), with the
  /// state of every disk at that instant.
  virtual void on_frame(double /*time*/, const std::vector<DiskState>& /*disks*/) {}
  /// Called every simulated second of the discharge, after on_progress, between two engine
  /// advances: `state` and the engine's own state there are what Experiment::resume needs.
  virtual void on_checkpoint(const ExperimentState& /*state*/) {}
};

struct ExperimentResult {
  double duration = 0.0;  ///< discharge time actually simulated [s]
  long exits_original = 0;
  long exits_added = 0;
  long arches_removed = 0;    ///< clogs broken by removing an arch
  long arches_not_found = 0;  ///< clogs at which no wall-to-wall chain was found (clock restarted)
  long added_in_arches = 0;   ///< added disks in all removed arches
  long kicks = 0;
  double kinetic_energy_at_opening = 0.0;  ///< [J], how well the deposit had settled
  /// Integrity (core/integrity.hpp): disks that crossed the exit line outside the aperture (not
  /// counted as exits; re-injected), and, over the checks made every second and at every clog,
  /// the deepest disk-disk overlap (relative to the smaller radius) and the most disks found
  /// outside the container at once.
  long escapes = 0;
  double max_overlap = 0.0;
  int max_outside = 0;
  /// experiment.reinjection = top: the longest queue of disks waiting for room at the top.
  long max_waiting = 0;
  bool interrupted = false;
};

/// The protocol's own state between two engine advances of the discharge (the clocks of the
/// kicks, reports, frames and clogs, the re-injection counter, the result so far). With the
/// engine's state (EdmdEngine::save_state) it is all that a run needs to continue.
struct ExperimentState {
  double t0 = 0.0;           ///< engine time of the opening [s]
  long next_kick = 1;        ///< the next kick is at t0 + next_kick * kick_period
  long next_report = 1;      ///< the next report at t0 + next_report seconds
  long next_frame = 1;       ///< the next frame at t0 + next_frame * frame interval
  double last_exit = 0.0;    ///< engine time the clog clock runs from [s]
  long reinjections = 0;     ///< disks re-injected so far (index of the re-injection stream)
  std::vector<int> waiting;  ///< disks waiting for room at the top, first in first out
  ExperimentResult result;
};

nlohmann::json to_json(const ExperimentState& s);
/// Throws std::invalid_argument naming a missing or malformed field.
ExperimentState experiment_state_from_json(const nlohmann::json& j);

class Experiment {
 public:
  /// Throws SettingsError if the settings are inconsistent or the disks do not fit.
  Experiment(const ExperimentSettings& settings, std::uint64_t seed);

  const ExperimentSettings& settings() const { return settings_; }
  const DiskSet& disks() const { return disks_; }
  /// The scene to build the engine from (the deposit, the lid closed).
  const Scene& scene() const { return scene_; }

  /// Runs the protocol on `engine`, which must have been built from scene() and not advanced.
  /// Stops early (result.interrupted) when *stop becomes true. With frame_interval > 0 the
  /// observer gets a frame at the opening and every frame_interval of simulated time.
  ExperimentResult run(Engine& engine, double duration, ExperimentObserver& observer,
                       const std::atomic<bool>* stop = nullptr, double frame_interval = 0.0);

  /// Continues a run from `state` (from ExperimentObserver::on_checkpoint) on `engine`, built
  /// from scene() and restored to the engine state saved at the same instant; `duration` is the
  /// whole discharge, as given to run(). The same exits, arches, frames and result follow as in
  /// the run that was not stopped.
  ExperimentResult resume(Engine& engine, const ExperimentState& state, double duration,
                          ExperimentObserver& observer, const std::atomic<bool>* stop = nullptr,
                          double frame_interval = 0.0);

  /// The impulses of kick number k (k = 1, 2, ...): one per disk, individual plus global.
  std::vector<Vec2> kick_impulses(long k) const;

 private:
  std::vector<Vec2> positions(const Engine& engine) const;
  std::vector<DiskState> states(const Engine& engine) const;
  void reinject(Engine& engine, int id, ExperimentResult& res);
  void release_waiting(Engine& engine);
  ExperimentResult discharge(Engine& engine, ExperimentState state, double duration,
                             ExperimentObserver& observer, const std::atomic<bool>* stop,
                             double frame_interval);

  ExperimentSettings settings_;
  std::uint64_t seed_;
  DiskSet disks_;
  Scene scene_;
  std::vector<double> radii_;
  long reinjections_ = 0;
  std::vector<int> waiting_;  // see ExperimentState::waiting
};

}  // namespace clogsim
