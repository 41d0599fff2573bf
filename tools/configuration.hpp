// The whole configuration of a clogsim run: the run itself ([run]), the experiment ([experiment],
// [silo], [material]) and both engines ([box2d], [edmd]), all registered in one SettingsRegistry.
// Precedence: defaults < config file < command-line flags < --set.
#pragma once

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "core/experiment_settings.hpp"
#include "core/settings.hpp"
#include "events/edmd_settings.hpp"
#include "validation/box2d/box2d_engine.hpp"

namespace clogsim {

struct RunSettings {
  std::string engine = "edmd";  ///< edmd (the default) or box2d
  double duration = 150.0;      ///< discharge time after the opening [s]
  std::uint64_t seed = 1;       ///< base of every random stream
  std::string out;              ///< output folder; empty: runs/<timestamp>-<seed>
  double frames = 0.0;          ///< simulated time between trajectory frames [s]; 0: none
  void describe(SettingsRegistry& r);
};

struct Configuration {
  RunSettings run;
  ExperimentSettings experiment;
  Box2DSettings box2d;
  EdmdSettings edmd;
  SettingsRegistry registry;

  Configuration();
  Configuration(const Configuration&) = delete;
  Configuration& operator=(const Configuration&) = delete;

  /// Every check that needs more than one setting; throws SettingsError.
  void validate() const;
};

/// The `--set section.key=value` assignments among `sets` that name the settings of an engine
/// other than `engine` (box2d.* on an edmd run, edmd.* on a box2d run): they have no effect on a
/// run of `engine`, so the commands that run one engine warn about them.
std::vector<std::string> other_engine_assignments(const std::vector<std::string>& sets,
                                                  const std::string& engine);

/// The assignments among `sets` that are not the engines' settings: every one but box2d.*,
/// edmd.* and run.engine. The commands that take only those refuse the rest: a scene run
/// (`clogsim simulate`) brings its own gravity, material, walls and disks and runs no experiment;
/// `clogsim clog-survival` replays a run's clogged states in that run's silo, with its disks and
/// kicks (a --set silo.width=0.5 put a clog of a 1 m silo into a 0.5 m one, and it "held").
std::vector<std::string> non_engine_assignments(const std::vector<std::string>& sets);

/// The first setting in which two settings trees of SettingsRegistry::to_json() differ, as
/// "section.key = A in a_name, B in b_name" (a missing key reads "(absent)"); "" if none.
std::string first_difference(const nlohmann::json& a, const nlohmann::json& b,
                             const std::string& a_name, const std::string& b_name);

/// `j`, a settings tree of SettingsRegistry::to_json(), without the sections of the engines not in
/// `used`: a default changed in an engine that a sweep (or a realization) does not run must not
/// make it look like another sweep, nor its checkpoints like another run's.
nlohmann::json without_other_engines(nlohmann::json j, const std::set<std::string>& used);

/// "" or a warning that the event-driven engine's sleeping outruns the kicks: when
/// edmd.sleep_speed is not below the largest velocity change the kicks (individual plus global)
/// can give an original disk, a kicked original disk can fall asleep again at its first supported
/// collision, and the kicks can hardly break a clog of original disks (at sleep_speed x 10 the
/// whole pure-system pile froze for 100 s, validation/paper/edmd-sweep-v2/README.md). Only for
/// edmd runs that sleep (sleep_speed > 0, gravity > 0) and are kicked (kick_max_impulse > 0).
/// The smaller added disks get more from the same impulse, so in a mixture they may still move.
std::string sleep_outruns_kicks_warning(const Configuration& config);

/// How far beyond their segments the configured engine's walls act [m], as its Engine::wall_skin()
/// would say, without building one: Box2D's box2d.edge_radius, 0 for the event-driven engine.
double wall_skin_of(const Configuration& config);

/// An engine of the configured kind built from `scene`.
std::unique_ptr<Engine> make_engine(const std::string& name, const Configuration& config,
                                    const Scene& scene);

}  // namespace clogsim
