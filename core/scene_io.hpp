// Scenes as JSON files: a user's own setup (or a test of a collision kernel) read into a Scene,
// run on either engine by `clogsim simulate`, and its state at time T written back.
//
// The schema (SI units; keys marked * are optional, with the default in brackets):
//
//   { "gravity": [gx, gy],
//     "material": {"restitution": e, "friction": mu, "tangential_restitution"*: beta0 [0]},
//     "periodic"*: [Lx, Ly],        the box [0, Lx) x [0, Ly) with periodic images (EDMD only)
//     "walls"*: [{"a": [x, y], "b": [x, y]}, ...]    [none]; not allowed with "periodic"
//     "disks": [{"x", "y", "vx"* [0], "vy"* [0], "omega"* [0], "angle"* [0], "radius",
//                "mass"* [pi r^2: areal density 1 kg/m^2]}, ...] }
//
// The moment of inertia is always that of a uniform disk, m r^2 / 2. Reading is the door at which
// bad input is refused, with a one-line SettingsError naming the file, the key and its path
// ("disks[3].radius"): unknown or duplicate keys (with the nearest known key suggested), missing
// keys, wrong types, non-finite numbers, radius or mass <= 0, material values out of range,
// overlapping disks, disks overlapping walls, disks outside the periodic box (or wider than it),
// walls together with a periodic box, an unreadable file, invalid JSON (with the parser's line and
// column). Two disks touch, rather than overlap, when their gap is at least -1e-9 of the smaller
// radius, the EDMD engine's own tolerance (a disk and a wall likewise, relative to its radius).
// The overlap test bins the disks in a grid of cells one largest diameter wide, so it costs
// O(N) for N disks, not O(N^2).
//
// The output of a run (scene_result_json) is the same schema at time T, plus keys that describe
// the run; reading ignores those, so an output is a valid scene again (its time restarts at 0):
//
//   "time"            T [s] (engine.time())
//   "engine"          "box2d" or "edmd"
//   "engine_settings" engine.settings()
//   "events"          engine.counters(): events by kind for EDMD, steps for Box2D
//   "kinetic_energy"  {"translational": sum m v^2 / 2, "rotational": sum I omega^2 / 2, "total"} at
//   T [J] "pressure"        periodic scenes only: the total pressure [N/m] averaged over [0, T],
//                       P = (K + V / (2 T)) / (Lx Ly)
//                     with V = counters()["virial"], the sum over all disk-disk collisions in
//                     [0, T] of r_ij . J_i (r_ij = r_i - r_j, the minimum image at contact; J_i the
//                     impulse on i, so V > 0 for repulsion), and K the kinetic term N k T, which in
//                     2D is the translational kinetic energy (box frame, centre-of-mass motion
//                     included; rotation does not enter): its time average
//                     counters()["kinetic_time_integral"] / T if the engine reports that integral,
//                     else the translational kinetic energy at T (a "notes" entry says so). Without
//                     counters()["virial"] "pressure" is omitted and "notes" says why.
//   "pressure_terms"  {"kinetic": K / A, "collisional": V / (2 T A), "kinetic_term": "time average"
//                     or "final"} alongside "pressure"
//   "notes"           (only if there is something to say) a list of sentences
//
// In periodic scenes the positions are written wrapped into [0, Lx) x [0, Ly).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "core/engine.hpp"

namespace clogsim {

/// The scene described by `j`; `source` (the file name) starts every error message. Checks the
/// keys and types, then validate_scene. Throws SettingsError.
Scene scene_from_json(const nlohmann::json& j, const std::string& source = "scene");

/// The scene in JSON text; invalid JSON is refused with the parser's line and column.
Scene parse_scene(const std::string& text, const std::string& source = "scene");

/// The scene in `file`; an unreadable file is refused.
Scene read_scene(const std::filesystem::path& file);

/// How far from the origin, in units of the smallest radius, a scene may reach: contacts are
/// resolved to 1e-9 of the smaller radius and a coordinate x carries a round-off of ~1e-16 x.
inline constexpr double kReachInSmallestRadii = 1e6;

/// [m/s] No speed of a scene's disk, nor an engine's speed setting, may reach light's: beyond it a
/// state is not physical, and the squares of such speeds come near the range of doubles.
inline constexpr double kSpeedOfLight = 299792458.0;

/// The checks that do not depend on the file format: sizes, finite numbers, radius and mass > 0,
/// speeds below light's, coordinates within kReachInSmallestRadii, the material's ranges, the
/// periodic box, overlaps (disk-disk, disk-wall). Throws SettingsError whose message starts with
/// `source`.
void validate_scene(const Scene& scene, const std::string& source = "scene");

/// `scene` in the schema above, at its initial state (no run keys).
nlohmann::json scene_to_json(const Scene& scene);

/// The state of `engine` (built from `scene`) at engine.time() in the schema above, with the run
/// keys ("time", "engine", "events", "kinetic_energy", "pressure", ...).
nlohmann::json scene_result_json(const Scene& scene, const Engine& engine);

}  // namespace clogsim
