// One realization of the experiment into an output folder: the engine, the observers that write
// the files, the progress bar and the summary. Used by `clogsim run` and by sweeps.
#include "tools/realization.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <boost/crc.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/build_id.hpp"
#include "core/experiment.hpp"
#include "core/run_output.hpp"
#include "core/trajectory.hpp"
#include "core/version.hpp"

namespace clogsim {
namespace {

/// A progress bar on stderr, redrawn at most a few times a second.
class ProgressBar final : public ExperimentObserver {
 public:
  /// `from`: the simulated time [s since the opening] this process starts at (a resumed run's).
  ProgressBar(ExperimentObserver& next, double from)
      : next_(next), start_(Clock::now()), from_(from) {}
  void on_exit(const ExitRecord& e) override { next_.on_exit(e); }
  void on_arch(const ArchRecord& a) override { next_.on_arch(a); }
  void on_frame(double t, const std::vector<DiskState>& d) override { next_.on_frame(t, d); }
  void on_checkpoint(const ExperimentState& s) override { next_.on_checkpoint(s); }
  void on_settling(double t, double settle_time) override {
    next_.on_settling(t, settle_time);
    const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = t > 0 ? wall * (settle_time - t) / t : 0.0;
    std::fprintf(stderr, "\rsettling the deposit (aperture closed): t %6.1f/%.1f s  ETA %4.0f s ",
                 t, settle_time, eta);
    std::fflush(stderr);
  }
  void on_progress(const ExperimentProgress& p) override {
    next_.on_progress(p);
    const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
    const double frac = p.duration > 0 ? p.time / p.duration : 1.0;
    const double done = p.time - from_;  // simulated by this process, in `wall`
    const double eta = done > 0 ? wall * (p.duration - p.time) / done : 0.0;
    const int width = 30, filled = static_cast<int>(frac * width + 0.5);
    std::fprintf(
        stderr, "\r[%-*s] t %6.1f/%.0f s  exits %ld (orig %ld, added %ld)  clogs %ld  ETA %4.0f s ",
        width, std::string(filled, '#').c_str(), p.time, p.duration,
        p.exits_original + p.exits_added, p.exits_original, p.exits_added, p.arches_removed, eta);
    std::fflush(stderr);
  }

 private:
  using Clock = std::chrono::steady_clock;
  ExperimentObserver& next_;
  Clock::time_point start_;
  double from_;
};

namespace fs = std::filesystem;
constexpr int kCheckpointVersion = 1;

std::uint32_t crc32(const std::vector<std::uint8_t>& bytes) {
  boost::crc_32_type crc;
  crc.process_bytes(bytes.data(), bytes.size());
  return crc.checksum();
}

nlohmann::json read_checkpoint(const fs::path& dir) {
  const fs::path path = dir / kCheckpointFile;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw SettingsError(path.string() +
                        " cannot be read: nothing to resume from (an edmd run writes it every "
                        "simulated second of the discharge and removes it when complete; a box2d "
                        "run has none)");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return checkpoint_from_bytes(bytes, path.string());
}

// The builds a checkpoint lists. One written before builds were recorded has none; a list that is
// not one of strings is said and taken as unrecorded: the record must not cost the run.
std::vector<std::string> recorded_builds(const nlohmann::json& cp, const std::string& where) {
  if (!cp.contains("builds")) return {kBuildUnrecorded};
  const nlohmann::json& b = cp["builds"];
  bool strings = b.is_array() && !b.empty();
  for (const auto& x : b) strings = strings && x.is_string();
  if (strings) return b.get<std::vector<std::string>>();
  std::fprintf(stderr, "clogsim: %s lists its builds as %s, not as a list of names: taken as %s\n",
               where.c_str(), b.dump().c_str(), kBuildUnrecorded);
  return {kBuildUnrecorded};
}

/// The output files of a run and their lengths at its checkpoint.
using FileLengths = std::vector<std::pair<fs::path, std::uintmax_t>>;

// Set the engine back to the checkpoint of `dir` and check that the files are at least as long as
// it says, into `lengths` (cut_to_checkpoint cuts them); returns the experiment's state.
ExperimentState restore_checkpoint(const fs::path& dir, const nlohmann::json& settings,
                                   Engine& engine, double& wall_before, FileLengths& lengths,
                                   std::vector<std::string>& builds) {
  const nlohmann::json cp = read_checkpoint(dir);
  const std::string where = (dir / kCheckpointFile).string();
  try {
    if (cp.at("version").get<int>() != kCheckpointVersion)
      throw CheckpointMismatch(where + " has version " + cp.at("version").dump() +
                               ", this clogsim reads " + std::to_string(kCheckpointVersion) +
                               ": continue it with the clogsim that wrote it, or remove the "
                               "folder to redo the run");
    nlohmann::json recorded = Configuration().registry.to_json();  // see CheckpointMismatch
    recorded["run"].erase("out");
    recorded.merge_patch(cp.at("settings"));
    // The other engine's settings do not act on this run (nor do they in run_state).
    const std::set<std::string> used{settings["run"]["engine"].get<std::string>()};
    const std::string diff = first_difference(
        without_other_engines(recorded, used), without_other_engines(settings, used),
        "the checkpoint", "the configuration it is resumed with");
    if (!diff.empty())
      throw CheckpointMismatch(where + " was written with other settings (" + diff +
                               "): continue it with the configuration and the clogsim that "
                               "wrote it, or remove the folder to redo the run");
    const ExperimentState state = experiment_state_from_json(cp.at("experiment"));
    engine.restore_state(cp.at("engine"));
    wall_before = cp.at("wall_seconds").get<double>();
    builds = recorded_builds(cp, where);
    lengths.clear();  // all checked before any is cut
    for (const auto& [name, size] : cp.at("files").items()) {
      lengths.emplace_back(dir / name, size.get<std::uintmax_t>());
      std::error_code ec;
      const auto have = fs::file_size(lengths.back().first, ec);
      if (ec || have < lengths.back().second)
        throw CheckpointDamaged(lengths.back().first.string() +
                                " is shorter than at the checkpoint: cannot resume");
    }
    return state;
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointDamaged(where + " is incomplete: " + e.what());
  } catch (const StateMismatch& e) {
    throw CheckpointMismatch(where + ": " + e.what() +
                             ": continue it with the clogsim that wrote it, or remove the folder "
                             "to redo the run");
  } catch (const std::invalid_argument& e) {
    throw CheckpointDamaged(where + ": " + e.what());
  }
}

// What was written after the checkpoint is redone.
void cut_to_checkpoint(const FileLengths& lengths) {
  for (const auto& [file, size] : lengths) fs::resize_file(file, size);
}

// The report that the checkpoint of `state` was taken at (report next_report - 1, i.e. that many
// seconds after the opening), as the run reported it then.
ExperimentProgress progress_at(const ExperimentState& state, double duration) {
  return {state.next_report - 1.0, duration, state.result.exits_original, state.result.exits_added,
          state.result.arches_removed};
}

}  // namespace

RunLock::RunLock(const fs::path& path, bool wait)
    : fd_(open(path.c_str(), O_RDWR | O_CREAT, 0644)) {
  if (fd_ < 0)
    throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  // A stop signal (its handler is installed without SA_RESTART) interrupts a blocking wait:
  // wait on, since the write it guards is short and the stop is honoured right after it.
  do held_ = flock(fd_, wait ? LOCK_EX : LOCK_EX | LOCK_NB) == 0;
  while (!held_ && errno == EINTR);
  if (!held_ && errno != EWOULDBLOCK) {  // not "held by another": no locks here at all
    const std::string why = std::strerror(errno);
    close(fd_);
    throw std::runtime_error("cannot lock " + path.string() + ": " + why +
                             " (run and sweep folders must be on a file system with flock, e.g. "
                             "Lustre mounted with -o flock)");
  }
}

RunLock::~RunLock() {
  close(fd_);
}

fs::path run_lock_file(const fs::path& run_dir) {
  return run_dir.parent_path() / (run_dir.filename().string() + ".lock");
}

nlohmann::json run_realization(const Configuration& config, const std::filesystem::path& dir,
                               const RealizationOptions& options) {
  Experiment experiment(config.experiment, config.run.seed);
  prepare_output_folder(dir, "run.out");
  auto engine = make_engine(config.run.engine, config, experiment.scene());
  const std::string ini = config.registry.to_ini();
  // The settings a checkpoint belongs to: all but run.out, so that a folder can be moved.
  nlohmann::json settings = config.registry.to_json();
  settings["run"].erase("out");
  ExperimentState resume_from;
  double wall_before = 0.0;  // of the process(es) before a resume
  FileLengths checkpoint_lengths;
  // The builds of clogsim that ran this realization, in order (one, unless it was continued by
  // another binary: then it is reproducible only by running the same builds over the same spans).
  std::vector<std::string> builds;
  if (options.resume)
    resume_from =
        restore_checkpoint(dir, settings, *engine, wall_before, checkpoint_lengths, builds);
  else
    write_file_atomically(dir / "config.ini", "# clogsim " + std::string(kVersion) + " (build " +
                                                  build_id() + ") resolved configuration\n" + ini);
  if (builds.empty() || builds.back() != build_id()) {
    if (!builds.empty()) {
      const std::string before = builds.back() == kBuildUnrecorded
                                     ? std::string("an earlier build (not recorded)")
                                     : "build " + builds.back();
      std::fprintf(stderr,
                   "clogsim: %s was run by %s and is continued by build %s: its summary lists "
                   "both (\"builds\")\n",
                   dir.string().c_str(), before.c_str(), build_id());
    }
    builds.emplace_back(build_id());
  }

  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] {
    return wall_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  ExperimentResult result;
  bool complete = false;
  ExperimentProgress last{0.0, config.run.duration, 0, 0, 0};
  const auto& ex = config.experiment;
  auto summary = [&]() {
    const double d = complete ? result.duration : last.time;
    const long eo = complete ? result.exits_original : last.exits_original;
    const long ea = complete ? result.exits_added : last.exits_added;
    const long na = complete ? result.arches_removed : last.arches_removed;
    nlohmann::json j = {{"clogsim_version", kVersion},
                        {"clogsim_build", build_id()},
                        {"builds", builds},
                        {"complete", complete},
                        {"engine", engine->name()},
                        {"seed", config.run.seed},
                        {"r", ex.size_ratio},
                        {"chi", ex.mixing_ratio},
                        {"n_original", ex.n_original()},
                        {"n_added", ex.n_added()},
                        {"duration", d},
                        {"exits_original", eo},
                        {"exits_added", ea},
                        {"Q", d > 0 ? (eo + ea) / d : 0.0},
                        {"Q_tilde", d > 0 ? eo / d : 0.0},
                        {"arches_removed", na},
                        {"added_per_arch", nullptr},
                        {"wall_seconds", wall()},
                        {"hopper_wall_angle_deg", ex.silo.hopper_wall_angle() * 180.0 / M_PI},
                        {"counters", engine->counters()},
                        {"engine_settings", engine->settings()}};
    if (complete) {
      if (na > 0) j["added_per_arch"] = double(result.added_in_arches) / na;
      j["arches_not_found"] = result.arches_not_found;
      j["kicks"] = result.kicks;
      j["kinetic_energy_at_opening"] = result.kinetic_energy_at_opening;
      j["interrupted"] = result.interrupted;
      if (ex.reinjection == "top") j["max_waiting"] = result.max_waiting;
      j["integrity"] = {{"escapes", result.escapes},
                        {"max_overlap", result.max_overlap},
                        {"max_outside", result.max_outside}};
    }
    return j;
  };
  if (options.resume) {
    // The summary goes back to the checkpoint before the files do: the one there may say
    // "complete" (a run killed between its last summary and the removal of its checkpoint, or
    // resumed by mistake), and a kill before this process's first report would leave it beside
    // the cut files, where a sweep would take the run for done. (Written as RunWriter does.)
    last = progress_at(resume_from, config.run.duration);
    write_file_atomically(dir / "summary.json", summary().dump(2) + "\n");
    cut_to_checkpoint(checkpoint_lengths);
  }
  struct Tracker final : ExperimentObserver {
    RunWriter& w;
    ExperimentProgress& last;
    std::function<void(const ExperimentState&)> checkpoint;
    Tracker(RunWriter& w, ExperimentProgress& l) : w(w), last(l) {}
    void on_checkpoint(const ExperimentState& s) override { checkpoint(s); }
    void on_exit(const ExitRecord& e) override { w.on_exit(e); }
    void on_arch(const ArchRecord& a) override { w.on_arch(a); }
    void on_progress(const ExperimentProgress& p) override {
      last = p;
      w.on_progress(p);
    }
    void on_frame(double t, const std::vector<DiskState>& d) override {
      if (trajectory) trajectory->on_frame(t, d);
      if (extra) extra->on_frame(t, d);
    }
    ExperimentObserver* trajectory = nullptr;
    ExperimentObserver* extra = nullptr;
  };
  RunWriter writer(dir, experiment, summary, options.resume);
  Tracker tracker(writer, last);
  tracker.extra = options.frames;
  std::unique_ptr<TrajectoryWriter> trajectory;  // RUN_DIR/trajectory.xyz, if frames are asked for
  if (config.run.frames > 0.0) {
    trajectory =
        std::make_unique<TrajectoryWriter>(dir / kTrajectoryFile, experiment, options.resume);
    tracker.trajectory = trajectory.get();
  }
  // Every simulated second, if the engine can save its state: the engine, the experiment's
  // clocks, how long each output file is then, and the configuration it belongs to.
  tracker.checkpoint = [&](const ExperimentState& s) {
    nlohmann::json engine_state = engine->save_state();
    if (engine_state.is_null()) return;
    nlohmann::json files = {{"egress.csv", fs::file_size(dir / "egress.csv")},
                            {"arches.jsonl", fs::file_size(dir / "arches.jsonl")}};
    if (trajectory) files[kTrajectoryFile] = fs::file_size(dir / kTrajectoryFile);
    const nlohmann::json cp = {{"version", kCheckpointVersion},
                               {"settings", settings},
                               {"experiment", to_json(s)},
                               {"engine", std::move(engine_state)},
                               {"files", files},
                               {"wall_seconds", wall()},
                               {"builds", builds}};
    write_file_atomically(dir / kCheckpointFile, checkpoint_bytes(cp));
  };
  // (a checkpoint is taken at report next_report - 1, i.e. that many seconds after the opening)
  ProgressBar bar(tracker, options.resume ? resume_from.next_report - 1.0 : 0.0);
  const bool show = options.progress_bar;
  ExperimentObserver& observer = show ? static_cast<ExperimentObserver&>(bar) : tracker;
  result = options.resume ? experiment.resume(*engine, resume_from, config.run.duration, observer,
                                              options.stop, config.run.frames)
                          : experiment.run(*engine, config.run.duration, observer, options.stop,
                                           config.run.frames);
  if (show) std::fprintf(stderr, "\n");
  complete = true;
  writer.write_summary();
  if (!result.interrupted) {
    std::error_code ec;
    fs::remove(dir / kCheckpointFile, ec);  // a complete run needs none
  }
  return summary();
}

std::string checkpoint_bytes(const nlohmann::json& checkpoint) {
  nlohmann::json::binary_t cbor(nlohmann::json::to_cbor(checkpoint));
  const std::uint32_t crc = crc32(cbor);
  const std::vector<std::uint8_t> bytes =
      nlohmann::json::to_cbor({{"cbor", std::move(cbor)}, {"crc32", crc}});
  return std::string(bytes.begin(), bytes.end());
}

nlohmann::json checkpoint_from_bytes(const std::string& bytes, const std::string& where) {
  try {
    nlohmann::json file = nlohmann::json::from_cbor(bytes);
    if (!file.is_object() || !file.contains("cbor")) return file;  // (from before the checksums)
    const nlohmann::json::binary_t& cbor = file.at("cbor").get_binary();
    const auto crc = file.at("crc32").get<std::uint32_t>();
    if (crc32(cbor) != crc)
      throw CheckpointDamaged(where + " is damaged: its checksum does not match its content");
    return nlohmann::json::from_cbor(cbor);
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointDamaged(where + " is damaged: " + e.what());
  }
}

}  // namespace clogsim
