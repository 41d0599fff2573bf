// `clogsim clog-survival RUN_DIR`: do the clogs of a run survive the kicks, on either engine?
//
// Every removed arch in RUN_DIR/arches.jsonl comes with the position of every disk at the
// instant of its removal: a clogged state that had survived clog_time of kicks on the engine that
// made it. Each such state is set up again, at rest, in the open silo of the run's configuration,
// on the engine asked for, and kicked as in the paper (kicks every kick_period, from a kick stream
// of its own) for up to --for seconds, or until the first disk leaves through the aperture: the
// clog broke. The same state and kicks on the two engines separate how the engines hold an arch
// from how they form one. One CSV row per trial, written as it ends.
#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "core/deposit.hpp"
#include "core/integrity.hpp"
#include "core/kick.hpp"
#include "core/random.hpp"
#include "core/run_output.hpp"
#include "tools/clog_states.hpp"
#include "tools/command_line.hpp"
#include "tools/commands.hpp"
#include "tools/configuration.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace clogsim {
namespace {

std::vector<int> parse_indices(const std::string& text) {
  std::vector<int> out;
  for (const std::string& item : split_list("--arches", text)) {
    std::size_t used = 0;
    int v = -1;
    try {
      v = std::stoi(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || v < 0)
      throw SettingsError("--arches '" + text + "': expected arch indices like 0,3,7");
    out.push_back(v);
  }
  return out;
}

/// Pushes overlapping disks apart, and disks out of walls, until nothing overlaps (Gauss-Seidel
/// sweeps in id order: deterministic). For the states of a time-stepped engine, whose contacts
/// rest at a few mm of overlap, on an engine of hard disks. Returns the largest displacement [m].
double separate_disks(Scene& scene) {
  const std::size_t n = scene.disks.size();
  std::vector<Vec2> start(n);
  for (std::size_t i = 0; i < n; ++i) start[i] = scene.initial[i].position;
  constexpr double kMargin = 1e-9;  // relative: a separated pair ends this far apart
  for (int sweep = 0; sweep < 100000; ++sweep) {
    bool moved = false;
    for (std::size_t i = 0; i < n; ++i) {
      Vec2& pi = scene.initial[i].position;
      const double ri = scene.disks[i].radius;
      for (std::size_t j = i + 1; j < n; ++j) {
        Vec2& pj = scene.initial[j].position;
        const double contact = ri + scene.disks[j].radius, want = contact * (1.0 + kMargin);
        const Vec2 d = pi - pj;
        const double dist = d.norm();
        if (dist >= contact) continue;  // tested against contact, so round-off cannot cycle
        const Vec2 u = dist > 0.0 ? Vec2(d / dist) : Vec2(1.0, 0.0);
        pi += 0.5 * (want - dist) * u;
        pj -= 0.5 * (want - dist) * u;
        moved = true;
      }
      for (const Wall& w : scene.walls) {
        const Vec2 c = closest_point(w.segment, pi);
        const double dist = (pi - c).norm(), want = ri * (1.0 + kMargin);
        if (dist >= ri || dist == 0.0) continue;
        pi = c + (pi - c) * (want / dist);
        moved = true;
      }
    }
    if (!moved) {
      double most = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        most = std::max(most, (scene.initial[i].position - start[i]).norm());
      return most;
    }
  }
  throw SettingsError("could not separate the overlapping disks of a clogged state");
}

struct Trial {
  /// held, broke (an exit through the aperture), escaped (through a wall) or interrupted
  std::string outcome = "held";
  double time = 0.0;  ///< of the first exit, or the end of the trial [s]
  long kicks = 0;
  double drift = 0.0;  ///< the largest displacement of an arch disk by `time` [m]
};

Trial kick_clog(Engine& engine, const ExperimentSettings& s,
                const std::vector<DiskProperties>& disks, const ClogState& c, std::uint64_t seed,
                double until, const std::atomic<bool>& stop) {
  Trial t;
  std::vector<Vec2> start;
  for (int id : c.arch) start.push_back(engine.state(id).position);
  auto drift = [&] {
    double most = 0.0;
    for (std::size_t k = 0; k < c.arch.size(); ++k)
      most = std::max(most, (engine.state(c.arch[k]).position - start[k]).norm());
    return most;
  };
  for (long k = 1;; ++k) {
    const double target = std::min(k * s.kick_period, until);
    while (engine.time() < target) {
      if (stop) {
        t.outcome = "interrupted";
        return t;
      }
      const std::vector<int> out = engine.advance(target);
      if (out.empty()) continue;
      t.time = engine.time();
      // Several disks may leave at one instant: the arch broke if any went through the aperture.
      const bool through = std::any_of(out.begin(), out.end(), [&](int id) {
        return passed_through_aperture(s.silo, engine.state(id).position);
      });
      t.outcome = through ? "broke" : "escaped";
      t.drift = drift();
      return t;
    }
    if (target >= until) break;
    engine.apply_impulses(kick_impulses(s, disks, seed, k));
    ++t.kicks;
  }
  t.time = engine.time();
  t.drift = drift();
  return t;
}

}  // namespace

int clog_survival_command(const std::vector<std::string>& args) {
  Configuration config;
  po::options_description opts(
      "clogsim clog-survival RUN_DIR [options]\n\n"
      "Sets up, at rest, every clogged state of RUN_DIR (the disks at each arch removal, from\n"
      "arches.jsonl) in the open silo of RUN_DIR/config.ini, kicks it as in the paper for up to\n"
      "--for seconds on the engine asked for, and records whether and when the first disk leaves.\n"
      "Options");
  std::vector<std::string> sets;
  opts.add_options()("help,h", "this help")("engine", po::value<std::string>(),
                                            "box2d or edmd (default: the run's engine)")(
      "for", po::value<double>(), "length of each trial [s] (default: the run's clog_time)")(
      "trials", po::value<int>()->default_value(1), "kick sequences per clogged state")(
      "arches", po::value<std::string>(), "only these arch indices, e.g. 0,3,7 (default: all)")(
      "seed", po::value<std::string>(), "base of the kick seeds (default: the run's seed)")(
      "separate",
      "push overlapping disks apart (and out of walls) before the trial: for the states of a "
      "Box2D run on the edmd engine")(
      "set", po::value<std::vector<std::string>>(&sets)->composing(),
      "section.key=value, an engine setting (see `clogsim config`); repeatable")(
      "out", po::value<std::string>(),
      "CSV file (default: RUN_DIR/clog-survival-ENGINE.csv; replaced)");
  const po::variables_map vm = parse_arguments(args, opts, "run", "run folder");
  if (vm.count("help")) {
    std::cout << opts
              << "\nCSV columns: arch (its index in arches.jsonl), trial, kick_seed, arch_disks, "
                 "n_added (added disks in the arch), weak (largest branch angle > 180 degrees), "
                 "outcome (held, broke, escaped), time [s] (of the first exit, or the trial's "
                 "end), kicks, drift [m] (the largest displacement of an arch disk by then), moved "
                 "[m] (the largest displacement by --separate), wall_seconds.\n";
    return 0;
  }
  if (!vm.count("run"))
    throw SettingsError("clog-survival needs a run folder: clogsim clog-survival RUN_DIR");
  const fs::path dir = vm["run"].as<std::string>();
  if (!path_exists(dir / "config.ini", "'" + dir.string() + "'") ||
      !fs::exists(dir / "arches.jsonl"))
    throw SettingsError("'" + dir.string() +
                        "' is not a run folder (it needs config.ini and arches.jsonl)");
  config.registry.load_ini(dir / "config.ini");
  const double run_skin = wall_skin_of(config);
  if (vm.count("engine")) config.registry.set("run.engine", vm["engine"].as<std::string>());
  for (const auto& s : sets) config.registry.set_assignment(s);
  // (after the registry, which names an unknown setting or a bad value first)
  if (const auto other = non_engine_assignments(sets); !other.empty())
    throw SettingsError("--set " + other.front() +
                        " would change the run whose clogs are replayed (its silo, disks, material "
                        "and kicks come from its config.ini); clog-survival takes box2d.*, edmd.* "
                        "and run.engine");
  config.validate();
  if (const std::string w = sleep_outruns_kicks_warning(config); !w.empty())
    std::cerr << "clogsim clog-survival: warning: " << w << "\n";
  // The run's walls held its arch from run_skin beyond their segments: on walls of another skin
  // the arch's end disks stand off them (or in them), and the trial is not of the same clog.
  if (const double trial_skin = wall_skin_of(config); trial_skin != run_skin)
    std::cerr
        << "clogsim clog-survival: warning: the run's walls acted " << run_skin
        << " m beyond their segments (box2d.edge_radius on Box2D, 0 on edmd), the trial's act "
        << trial_skin << " m: the disks of each arch that leaned on a hopper wall start up "
        << "to " << std::abs(run_skin - trial_skin) << " m off it, or in it (a Box2D run "
        << "with box2d.edge_radius = 0 has clogs that move between the engines as they are)\n";
  const ExperimentSettings& es = config.experiment;
  const double until = vm.count("for") ? vm["for"].as<double>() : es.clog_time;
  if (!(until > 0.0) || !std::isfinite(until))
    throw SettingsError("--for must be a finite time > 0 s");
  const int trials = vm["trials"].as<int>();
  if (trials < 1) throw SettingsError("--trials must be at least 1");
  std::uint64_t base = config.run.seed;
  if (vm.count("seed")) {  // read as run.seed is (program_options took -2 for 2^64 - 2)
    SettingsRegistry seed;
    seed.add("--seed", &base, "base of the kick seeds");
    seed.set("--seed", vm["seed"].as<std::string>());
  }

  const DiskSet disks = make_disks(es);
  std::vector<ClogState> clogs = read_clogs(dir / "arches.jsonl", disks, false);
  if (vm.count("arches")) {
    const std::vector<int> want = parse_indices(vm["arches"].as<std::string>());
    std::vector<ClogState> chosen;
    for (int i : want) {
      auto it =
          std::find_if(clogs.begin(), clogs.end(), [&](const auto& c) { return c.index == i; });
      if (it == clogs.end())
        throw SettingsError("--arches: " + dir.string() + " has no removed arch " +
                            std::to_string(i));
      if (std::count(want.begin(), want.end(), i) > 1)  // the same trials twice, counted twice
        throw SettingsError("--arches '" + vm["arches"].as<std::string>() + "' names arch " +
                            std::to_string(i) + " more than once");
      chosen.push_back(*it);
    }
    clogs = std::move(chosen);
  }
  if (clogs.empty()) throw SettingsError(dir.string() + "/arches.jsonl holds no removed arch");

  const std::string& engine_name = config.run.engine;
  const fs::path out_path = vm.count("out") ? fs::path(vm["out"].as<std::string>())
                                            : dir / ("clog-survival-" + engine_name + ".csv");
  const UniqueFile file(std::fopen(out_path.c_str(), "w"));
  if (!file) throw SettingsError("cannot write " + out_path.string());
  std::FILE* out = file.get();  // closed by `file` on every way out, errors included
  append_line(out,
              "arch,trial,kick_seed,arch_disks,n_added,weak,outcome,time,kicks,drift,moved,"
              "wall_seconds\n",
              out_path.string());
  const std::atomic<bool>* stop = stop_on_signals();

  int broke = 0, done = 0;
  for (const ClogState& c : clogs) {
    Deposit d;
    d.positions = c.positions;
    d.velocities.assign(c.positions.size(), Vec2::Zero());
    // The silo open: without its lid, which the disks of an arch at the aperture cross.
    Scene scene = make_scene(es, disks, d);
    static_assert(SiloShape::kLid == 4, "the lid is the last wall of the silo");
    scene.walls.resize(SiloShape::kLid);
    const double moved = vm.count("separate") ? separate_disks(scene) : 0.0;
    for (int trial = 0; trial < trials; ++trial) {
      std::unique_ptr<Engine> engine;
      try {
        engine = make_engine(engine_name, config, scene);
      } catch (const std::invalid_argument& e) {
        throw SettingsError("the " + engine_name + " engine cannot start from the clog of arch " +
                            std::to_string(c.index) + ": " + e.what() +
                            (vm.count("separate") ? "" : " (--separate pushes such disks apart)"));
      }
      engine->set_stop_flag(stop);
      const auto index = (static_cast<std::uint64_t>(c.index) << 20) + static_cast<unsigned>(trial);
      const std::uint64_t seed = RandomStream(base, Stream::kClogTrial, index).bits();
      const auto start = std::chrono::steady_clock::now();
      const Trial t = kick_clog(*engine, es, scene.disks, c, seed, until, *stop);
      if (t.outcome == "interrupted") {
        std::cerr << "clogsim clog-survival: interrupted; " << done << " trials are in "
                  << out_path.string() << "\n";
        return 130;
      }
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      char row[256];
      std::snprintf(row, sizeof row, "%d,%d,%llu,%zu,%d,%d,%s,%.17g,%ld,%.6g,%.6g,%.3f\n", c.index,
                    trial, static_cast<unsigned long long>(seed), c.arch.size(), c.n_added,
                    c.weak ? 1 : 0, t.outcome.c_str(), t.time, t.kicks, t.drift, moved, wall);
      append_line(out, row, out_path.string());
      ++done;
      broke += t.outcome == "broke";
      std::cout << engine_name << " arch " << c.index << " trial " << trial << ": " << t.outcome
                << " at t = " << t.time << " s (" << wall << " s wall)" << std::endl;
    }
  }
  std::cout << engine_name << ": " << broke << " of " << done << " clogged states broke within "
            << until << " s of kicks -> " << out_path.string() << "\n";
  return 0;
}

}  // namespace clogsim
