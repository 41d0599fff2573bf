// `clogsim simulate SCENE.json --until T`: one scene (core/scene_io.hpp) run on one engine from
// t = 0 to T, its final state written as a scene with the run's counters, energies and (periodic
// scenes) pressure. For testing collision kernels and users' own setups, apart from the hopper.
// Every bad input (options, settings, the scene, a scene the engine cannot run) is a
// SettingsError, exit status 2, raised before the run starts.
#include <unistd.h>

#include <boost/program_options.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "core/run_output.hpp"
#include "core/scene_io.hpp"
#include "tools/command_line.hpp"
#include "tools/commands.hpp"
#include "tools/configuration.hpp"

namespace po = boost::program_options;

namespace clogsim {
namespace {

double parse_until(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  // (ERANGE with a tiny result is an underflow: a finite time, left to the check below)
  if (text.empty() || end != text.c_str() + text.size() || (errno == ERANGE && std::abs(v) > 1.0) ||
      !std::isfinite(v))
    throw SettingsError("--until = '" + text + "' is not a finite number of seconds");
  if (!(v > 0.0)) throw SettingsError("--until = " + text + " must be a time > 0 s");
  return v;
}

/// Refuse an output file that cannot be written before the run rather than after it.
void check_output_file(const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path parent = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  if (fs::is_directory(out, ec))
    throw SettingsError("--out '" + out.string() + "' is a folder; give a file name");
  // The file is replaced by a rename, which would put a regular file in place of a device or a
  // pipe (as root, /dev/null itself): only a regular file is replaced.
  const fs::file_status status = fs::symlink_status(out, ec);
  if (fs::exists(status) && !fs::is_regular_file(status))
    throw SettingsError("--out '" + out.string() +
                        "' exists and is not a regular file (a device, a pipe or a link), which "
                        "the output would replace; give the name of a new or a regular file, or "
                        "leave --out out to print to stdout");
  if (!fs::is_directory(parent, ec))
    throw SettingsError("--out '" + out.string() + "' cannot be written: the folder '" +
                        parent.string() + "' " +
                        (fs::exists(parent, ec) ? "is not a folder" : "does not exist"));
  if (::access(parent.c_str(), W_OK) != 0)
    throw SettingsError("--out '" + out.string() + "' cannot be written: the folder '" +
                        parent.string() + "' is not writable");
}

}  // namespace

int simulate_command(const std::vector<std::string>& args) {
  Configuration config;
  po::options_description opts(
      "clogsim simulate SCENE.json --until T [options]\n\n"
      "Runs the scene in SCENE.json (gravity, material, walls or a periodic box, disks) from t = 0 "
      "to T\non one engine and writes its state at T as a scene, with the engine's counters, the "
      "kinetic\nenergy and, for periodic scenes, the pressure (README.md, \"Scenes\"). Options");
  std::vector<std::string> sets;
  opts.add_options()("help,h", "this help")("until", po::value<std::string>(),
                                            "end time T [s], > 0 (required)")(
      "engine", po::value<std::string>(), "edmd or box2d (run.engine; default edmd)")(
      "out", po::value<std::string>(), "output JSON file, replaced atomically (default: stdout)")(
      "set", po::value<std::vector<std::string>>(&sets)->composing(),
      "box2d.key=value or edmd.key=value, an engine setting (see `clogsim config`), or "
      "run.engine=...; repeatable. The scene file holds gravity and material");
  const po::variables_map vm = parse_arguments(args, opts, "scene", "scene file");
  if (vm.count("help")) {
    std::cout << opts;
    return 0;
  }
  if (!vm.count("scene"))
    throw SettingsError("simulate needs a scene file: clogsim simulate SCENE.json --until T");
  if (!vm.count("until")) throw SettingsError("simulate needs --until T, the end time in seconds");
  const double until = parse_until(vm["until"].as<std::string>());
  if (vm.count("engine")) config.registry.set("run.engine", vm["engine"].as<std::string>());
  for (const auto& s : sets) config.registry.set_assignment(s);
  // (after the registry, which names an unknown setting or a bad value first)
  if (const auto ignored = non_engine_assignments(sets); !ignored.empty())
    throw SettingsError("--set " + ignored.front() +
                        " does nothing on a scene: its gravity, material, walls and disks come "
                        "from the scene file, and it runs no experiment; simulate takes box2d.*, "
                        "edmd.* and run.engine");
  for (const auto& s : other_engine_assignments(sets, config.run.engine))
    std::fprintf(stderr, "clogsim simulate: warning: --set %s has no effect on the %s engine\n",
                 s.c_str(), config.run.engine.c_str());
  const std::string out = vm.count("out") ? vm["out"].as<std::string>() : "";
  if (!out.empty()) check_output_file(out);

  const std::string file = vm["scene"].as<std::string>();
  const Scene scene = read_scene(file);
  const std::string& name = config.run.engine;
  if (scene.periodic && name == "box2d")
    throw SettingsError(file +
                        ": a periodic scene needs --engine edmd (the Box2D engine has no "
                        "periodic boxes)");
  // Box2D's state lives on its step grid: at a T between two grid points it would be the state of
  // the nearest one, reported as T's.
  if (name == "box2d") {
    const double dt = config.box2d.time_step, steps = until / dt;
    std::ostringstream os;
    os << "--until = " << vm["until"].as<std::string>() << " s is ";
    if (!(steps < 9e15)) {
      os << "beyond 9e15 steps of box2d.time_step = " << dt << " s";
      throw SettingsError(os.str());
    }
    if (std::abs(steps - std::round(steps)) > 1e-9 * steps) {
      os << "not a whole number of Box2D steps (box2d.time_step = " << dt
         << " s): its state would be that of t = " << std::round(steps) * dt
         << " s; give a multiple of the step";
      throw SettingsError(os.str());
    }
  }
  if (name == "box2d" && scene.material.tangential_restitution != 0.0)
    std::fprintf(stderr,
                 "clogsim simulate: warning: material.tangential_restitution = %g has no effect "
                 "on the box2d engine (Walton's beta_0 is the event-driven engine's)\n",
                 scene.material.tangential_restitution);
  std::unique_ptr<Engine> engine;
  try {
    engine = make_engine(name, config, scene);
  } catch (const std::invalid_argument& e) {
    throw SettingsError(file + ": the " + name + " engine cannot run this scene: " + e.what());
  }

  // No exit line: the advances reach T, in 100 stretches for the progress line (on a terminal).
  // Neither engine's events depend on where advance() stops (EDMD streams lazily, Box2D keeps its
  // step grid); the inner loop only guards against an engine that stops early.
  const bool progress = isatty(STDERR_FILENO);
  constexpr int kStretches = 100;
  for (int k = 1; k <= kStretches; ++k) {
    // (divided first: until * k overflowed to infinity for --until 1e307)
    const double target = k == kStretches ? until : until / kStretches * k;
    while (engine->time() < target) {
      const double before = engine->time();
      engine->advance(target);
      if (!(engine->time() > before))
        throw std::runtime_error("the " + name +
                                 " engine made no progress at t = " + shortest_text(before) + " s");
    }
    if (progress) std::fprintf(stderr, "\rclogsim simulate: t = %g of %g s ", target, until);
  }
  if (progress) std::fprintf(stderr, "\n");

  // A state beyond the range of doubles (a disk in free fall for 1e160 s) is not a result.
  for (int i = 0; i < static_cast<int>(scene.disks.size()); ++i) {
    const DiskState d = engine->state(i);
    if (!(std::isfinite(d.position.x()) && std::isfinite(d.position.y()) &&
          std::isfinite(d.velocity.x()) && std::isfinite(d.velocity.y()) &&
          std::isfinite(d.angle) && std::isfinite(d.omega)))
      throw std::runtime_error(
          "clogsim simulate: disk " + std::to_string(i) +
          " has left the range of floating-point numbers by t = " + shortest_text(engine->time()) +
          " s (a non-finite position, velocity, angle or spin); nothing was written");
  }
  if (const auto c = engine->counters(); c.contains("capped") && c["capped"].get<long long>() > 0)
    std::fprintf(stderr,
                 "clogsim simulate: warning: Box2D capped a disk's motion at b2_maxTranslation or "
                 "b2_maxRotation per step %lld times (counters \"capped\"): those disks moved "
                 "slower than the physics says; a shorter box2d.time_step raises the caps\n",
                 c["capped"].get<long long>());
  const nlohmann::json result = scene_result_json(scene, *engine);
  if (result.contains("notes"))
    for (const auto& note : result["notes"])
      std::fprintf(stderr, "clogsim simulate: note: %s\n", note.get<std::string>().c_str());
  const std::string text = result.dump(2) + "\n";
  if (out.empty()) {
    std::cout << text << std::flush;
  } else {
    write_file_atomically(out, text);
    std::cout << name << ": " << scene.disks.size() << " disks to t = " << engine->time()
              << " s, kinetic energy " << result["kinetic_energy"]["total"].get<double>()
              << " J -> " << out << "\n";
  }
  return 0;
}

}  // namespace clogsim
