// `clogsim run`: the paper's experiment on one engine, with its output folder.
#include <unistd.h>

#include <atomic>
#include <boost/program_options.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>

#include "core/run_output.hpp"
#include "core/version.hpp"
#include "tools/command_line.hpp"
#include "tools/commands.hpp"
#include "tools/configuration.hpp"
#include "tools/realization.hpp"

namespace po = boost::program_options;

namespace clogsim {

namespace fs = std::filesystem;
namespace {

// Overlaps deeper than this fraction of the smaller radius are reported on stderr (Box2D's
// contacts rest at a few mm of overlap, its linear slop, by design).
constexpr double kOverlapWarning = 0.25;

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop = true;
}

}  // namespace

const std::atomic<bool>* stop_on_signals() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return &g_stop;
}

namespace {

std::string default_out(std::uint64_t seed) {
  char buf[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", std::localtime(&now));
  return std::string("runs/") + buf + "-" + std::to_string(seed);
}

// Holds the lock of the run folder `dir` (the one a sweep's realization holds, runs/<name>.lock)
// while this process resumes it, or refuses: a second process resuming the same folder would cut
// back the files this one writes, and its summary would describe neither run.
std::unique_ptr<RunLock> lock_run_folder(const fs::path& dir) {
  const fs::path file = run_lock_file(fs::canonical(dir));  // the same file by any path to it
  auto lock = std::make_unique<RunLock>(file);
  if (!lock->held())
    throw SettingsError("--resume " + dir.string() + ": another process is running it (it holds " +
                        file.string() + "): resume it once that one has ended");
  return lock;
}

}  // namespace

int run_command(const std::vector<std::string>& args) {
  Configuration config;
  po::options_description opts(
      "clogsim run [CONFIG] [options]\n\n"
      "Runs the paper's experiment (silo + hopper, kicks, re-injection, "
      "clog rule) on one engine.\nWith no config file: the paper's case "
      "r = 0.4, chi = 0.4, 150 s. Options");
  std::vector<std::string> sets;
  opts.add_options()("help,h", "this help")("engine", po::value<std::string>(),
                                            "edmd (the default) or box2d (run.engine)")(
      "r", po::value<std::string>(), "size ratio r_a/r_o in (0, 1] (experiment.size_ratio)")(
      "chi", po::value<std::string>(), "mixing ratio N_a/N in [0, 1) (experiment.mixing_ratio)")(
      "duration", po::value<std::string>(), "discharge time [s] (run.duration)")(
      "seed", po::value<std::string>(), "random seed (run.seed)")(
      "frames", po::value<std::string>(),
      "write the state of every disk to OUT/trajectory.xyz every DT seconds of simulated time "
      "(run.frames)")("out", po::value<std::string>(), "output folder (run.out)")(
      "set", po::value<std::vector<std::string>>(&sets)->composing(),
      "section.key=value, any setting (see `clogsim config`); repeatable")(
      "resume", po::value<std::string>(),
      "continue the stopped run in folder DIR from its last checkpoint (DIR/checkpoint.cbor, "
      "written every simulated second on the edmd engine), with DIR/config.ini; no other "
      "settings")("quiet,q", "no progress bar");
  const po::variables_map vm = parse_arguments(args, opts, "config", "config file");
  if (vm.count("help")) {
    std::cout
        << opts
        << "\nOutput folder: config.ini, egress.csv, arches.jsonl, summary.json, and with --frames "
           "trajectory.xyz (extended XYZ).\n";
    return 0;
  }
  const std::pair<const char*, const char*> flags[] = {{"engine", "run.engine"},
                                                       {"r", "experiment.size_ratio"},
                                                       {"chi", "experiment.mixing_ratio"},
                                                       {"duration", "run.duration"},
                                                       {"seed", "run.seed"},
                                                       {"frames", "run.frames"},
                                                       {"out", "run.out"}};
  fs::path resume;
  std::unique_ptr<RunLock> lock;  // of the folder resumed, until the run ends
  if (vm.count("resume")) {
    const std::string refused = "--resume takes every setting from DIR/config.ini: drop ";
    if (vm.count("config")) throw SettingsError(refused + "the config file");
    for (const auto& [flag, key] : flags)
      if (vm.count(flag)) throw SettingsError(refused + "--" + flag);
    if (!sets.empty()) throw SettingsError(refused + "--set");
    resume = vm["resume"].as<std::string>();
    if (!path_exists(resume / "config.ini", "--resume " + resume.string()))
      throw SettingsError("--resume " + resume.string() +
                          ": no config.ini there (not a run folder)");
    lock = lock_run_folder(resume);
    config.registry.load_ini(resume / "config.ini");
  }
  if (vm.count("config")) config.registry.load_ini(vm["config"].as<std::string>());
  for (const auto& [flag, key] : flags)
    if (vm.count(flag)) config.registry.set(key, vm[flag].as<std::string>());
  for (const auto& s : sets) config.registry.set_assignment(s);
  config.validate();
  if (const std::string w = sleep_outruns_kicks_warning(config); !w.empty())
    std::fprintf(stderr, "clogsim run: warning: %s\n", w.c_str());
  for (const auto& s : other_engine_assignments(sets, config.run.engine))
    std::fprintf(stderr,
                 "clogsim run: warning: --set %s has no effect: this run uses the %s engine\n",
                 s.c_str(), config.run.engine.c_str());

  if (config.run.out.empty()) config.run.out = default_out(config.run.seed);
  const fs::path out = resume.empty() ? fs::path(config.run.out) : resume;
  // A new run into the folder of another would replace its files (hours of an edmd run) and
  // leave those it does not write (a trajectory.xyz from a run with frames) beside its own.
  // Continuing it is offered only where there is something to continue from (an edmd checkpoint).
  if (resume.empty()) {
    // (made first, so that a name the file system refuses, too long say, is named as run.out's)
    prepare_output_folder(out, "run.out");
    for (const char* f : {"config.ini", "summary.json", "egress.csv"})
      if (fs::exists(out / f))
        throw SettingsError(
            "the output folder " + out.string() + " (run.out) already holds a run (" + f +
            "): give another folder or remove this one" +
            (fs::exists(out / kCheckpointFile)
                 ? ", or continue it from its checkpoint with --resume " + out.string()
                 : std::string()));
  }
  RealizationOptions options;
  options.progress_bar = !vm.count("quiet") && isatty(STDERR_FILENO);
  options.stop = stop_on_signals();
  options.resume = !resume.empty();
  const nlohmann::json s = run_realization(config, out, options);
  // Stopped before the discharge began (in the deposit or its settling): Q would be 0 / 0.
  if (s["interrupted"].get<bool>() && s["duration"].get<double>() == 0.0) {
    std::printf(
        "%s r=%g chi=%g seed=%llu: interrupted before the discharge began (deposit or settling): "
        "nothing measured, no checkpoint to continue from (remove %s to run it again)  "
        "wall=%.1f s\n",
        s["engine"].get<std::string>().c_str(), s["r"].get<double>(), s["chi"].get<double>(),
        static_cast<unsigned long long>(config.run.seed), out.c_str(),
        s["wall_seconds"].get<double>());
    return 130;
  }
  std::printf(
      "%s r=%g chi=%g seed=%llu: Q=%.4f /s  Q_tilde=%.4f /s  arches=%ld  exits=%ld+%ld  "
      "simulated=%.1f s  wall=%.1f s  -> %s\n",
      s["engine"].get<std::string>().c_str(), s["r"].get<double>(), s["chi"].get<double>(),
      static_cast<unsigned long long>(config.run.seed), s["Q"].get<double>(),
      s["Q_tilde"].get<double>(), s["arches_removed"].get<long>(), s["exits_original"].get<long>(),
      s["exits_added"].get<long>(), s["duration"].get<double>(), s["wall_seconds"].get<double>(),
      out.c_str());
  const auto& integrity = s["integrity"];
  if (integrity["escapes"].get<long>() > 0 || integrity["max_outside"].get<int>() > 0 ||
      integrity["max_overlap"].get<double>() > kOverlapWarning)
    std::fprintf(stderr,
                 "clogsim run: warning: the %s engine let disks through walls or into each other: "
                 "%ld escapes (not counted as exits), up to %d disks outside the container, "
                 "deepest overlap %.3g of the smaller radius (summary.json \"integrity\")\n",
                 s["engine"].get<std::string>().c_str(), integrity["escapes"].get<long>(),
                 integrity["max_outside"].get<int>(), integrity["max_overlap"].get<double>());
  const auto& counters = s["counters"];
  if (counters.contains("energy_gains") && counters["energy_gains"].get<long long>() > 0)
    std::fprintf(stderr,
                 "clogsim run: warning: the collision rule added kinetic energy beyond its "
                 "restitution in %lld collisions (largest %.3g J; summary.json counters "
                 "\"energy_gains\"): a defect of the engine, please report it\n",
                 counters["energy_gains"].get<long long>(),
                 counters["largest_energy_gain"].get<double>());
  return s["interrupted"].get<bool>() ? 130 : 0;
}

}  // namespace clogsim
