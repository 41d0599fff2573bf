// Parameter sweeps: many realizations of the experiment over engines x size ratios x mixing
// ratios, each in its own run folder, resumable, shardable over nodes and (optionally) spread by
// MPI. The plan is a pure function of the sweep config: the same realization is the same run on
// any machine, in any order, under any number of jobs, shards or ranks.
//
//   DIR/sweep.ini                          the sweep's resolved config (a re-run must match it)
//   DIR/runs/<engine>_r<r>_chi<chi>_<i>/   one realization (config.ini, egress.csv, ... ; see
//                                          tools/realization.hpp)
//   DIR/results.csv                        one row per complete realization, canonical order,
//                                          rebuilt from the run folders
//
// Realization i of every (engine, r, chi) has seed RandomStream(base_seed, kSweep, i).bits(), so
// both engines and every mixture see the same seeds. chi = 0 (no added disks) does not depend on
// r: it is run once per engine, with r recorded as the first listed size ratio.
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "tools/configuration.hpp"

namespace clogsim {

/// The whole content of file p ("" if it cannot be opened).
std::string read_text_file(const std::filesystem::path& p);

/// The summary.json of run `name` in sweep folder `dir` (rewritten every simulated second of the
/// discharge); throws if it does not exist yet or cannot be parsed.
nlohmann::json run_summary(const std::filesystem::path& dir, const std::string& name);

/// The engine's event count (edmd: "events_total") or step count (box2d: "steps") from the
/// "counters" of a run's summary.json; -1 if it has none.
long long event_count(const nlohmann::json& summary);

/// The [sweep] section of a sweep config.
struct SweepSettings {
  std::string engines = "edmd";          ///< comma list of engines
  std::string size_ratios = "0.4";       ///< comma list of r
  std::string mixing_ratios = "0, 0.4";  ///< comma list of chi
  int realizations = 1;                  ///< realizations per (engine, r, chi)
  std::uint64_t base_seed = 1;           ///< seeds: RandomStream(base_seed, kSweep, i).bits()
  void describe(SettingsRegistry& r);
};

/// One realization of the sweep.
struct SweepItem {
  std::string engine;
  double r = 0.0;
  double chi = 0.0;
  int realization = 0;
  std::uint64_t seed = 0;
  std::string name;  ///< run folder name: <engine>_r<r>_chi<chi>_<i>
};

/// The work list of a sweep config, in canonical order (engine, r, chi, realization; each in the
/// order listed in the config).
class SweepPlan {
 public:
  /// Reads and validates a sweep config; throws SettingsError with one sentence.
  static std::unique_ptr<SweepPlan> load(const std::filesystem::path& file);

  const std::vector<SweepItem>& items() const { return items_; }
  /// The resolved sweep config as an INI file (what DIR/sweep.ini holds).
  std::string resolved_ini() const;
  /// Every setting of the sweep as JSON, for comparing two sweeps (without the sections of
  /// engines the sweep does not run).
  nlohmann::json settings_json() const;
  /// The configuration of one realization, writing into `run_dir`.
  void configure(const SweepItem& item, Configuration& config,
                 const std::filesystem::path& run_dir) const;
  /// Warnings about settings that are allowed but defeat the experiment
  /// (sleep_outruns_kicks_warning), each distinct text once; the commands that run the sweep
  /// print them.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  SweepPlan() = default;
  Configuration base_;
  SweepSettings sweep_;
  std::vector<std::pair<std::string, std::string>> assignments_;  // every non-sweep setting
  std::vector<SweepItem> items_;
  std::vector<std::string> warnings_;
};

/// The state of one realization's run folder.
enum class RunState { kMissing, kIncomplete, kMismatch, kComplete };
/// `why` receives a sentence for kMismatch and kIncomplete.
RunState run_state(const SweepPlan& plan, const SweepItem& item, const std::filesystem::path& dir,
                   std::string* why = nullptr);

/// Creates DIR/sweep.ini if absent (atomically, so concurrent shards agree), else checks that it
/// holds the same sweep; throws SettingsError if not.
void claim_sweep_dir(const SweepPlan& plan, const std::filesystem::path& dir);

/// Rewrites DIR/results.csv (atomically) from the complete run folders; returns the names of the
/// realizations that are not complete. With `strict`, a folder whose config differs from the
/// sweep's (or a folder that is not part of the sweep) is refused with SettingsError.
std::vector<std::string> write_results(const SweepPlan& plan, const std::filesystem::path& dir,
                                       bool strict);

/// The indices (into plan.items()) of the realizations of shard K/N (all if N = 0) that are not
/// complete in DIR; `slice_size` receives the number of realizations of the shard.
std::vector<std::size_t> pending_items(const SweepPlan& plan, const std::filesystem::path& dir,
                                       int shard_k, int shard_n, std::size_t* slice_size);

/// The status of a realization that another process holds the lock of (it is running it): left
/// to that one, neither done nor failed. A sweep that left some and had no failure exits with it
/// (sysexits' EX_TEMPFAIL: run it again once the other has ended).
constexpr int kLeftToAnotherProcess = 75;

/// Runs one realization in this process: 0 done, 130 interrupted, kLeftToAnotherProcess, or 1
/// failed (message on stderr).
int run_sweep_item(const SweepPlan& plan, const SweepItem& item, const std::filesystem::path& dir,
                   const std::atomic<bool>* stop);

/// How far a realization's run folder has got (`clogsim sweep --status`).
enum class Progress {
  kDone,              ///< complete, with the sweep's settings
  kPartialResumable,  ///< a summary short of the duration and an edmd checkpoint to continue from
  kPartialRedo,       ///< a summary short of the duration, no checkpoint: the sweep redoes it
  kStarting,          ///< a folder without a readable summary yet (deposit or settling)
  kNotStarted,        ///< no folder
  kOtherSettings,     ///< its config.ini is not the sweep's: the sweep would refuse it
  kUnreadable,        ///< a summary.json that cannot be read (damaged), named in `why`
};
const char* to_string(Progress p);

/// One row of `clogsim sweep --status DIR` (tools/sweep_status.cpp). NaN / -1: not known (no
/// summary.json yet).
struct RealizationStatus {
  std::string name;
  Progress progress = Progress::kNotStarted;
  std::string why;  ///< for kOtherSettings: the first differing setting; kUnreadable: the error
  double reached = std::nan("");   ///< simulated seconds of discharge in its summary.json
  double duration = std::nan("");  ///< the sweep's run.duration [s]
  long exits_original = -1, exits_added = -1, arches = -1;
  double q = std::nan(""), q_tilde = std::nan(""), wall = std::nan(""), events = std::nan("");
  /// The event-driven engine's energy audit so far (summary.json counters "energy_gains"):
  /// collisions that added energy; -1 where the summary has none (Box2D, or older binaries).
  long long energy_gains = -1;
  /// The builds of clogsim that ran it, in order (summary.json "builds"); empty where the summary
  /// has none (older binaries).
  std::vector<std::string> builds;
};
/// Every realization of the plan, in canonical order, as its folder in DIR stands. Reads only.
std::vector<RealizationStatus> sweep_status(const SweepPlan& plan,
                                            const std::filesystem::path& dir);
/// Core-seconds the unfinished realizations still need at the pace so far (wall / reached, the
/// settling included) of their cell (engine, r, chi): the mean over its finished realizations, or
/// if none has finished over its partial ones, or for a cell with neither the whole sweep's pace
/// found the same way; a partial, resumable realization for the discharge left, any other for
/// the whole duration. NaN if no realization has reached t > 0.
double remaining_core_seconds(const std::vector<RealizationStatus>& rows);
/// The rows as a Markdown table, then one line: done / total, wall seconds spent, core-hours left.
std::string status_table(const std::vector<RealizationStatus>& rows);

/// One reading of a running realization's summary.json: `t` simulated seconds of discharge after
/// `wall` seconds of wall time (the settling included, over every process that has run it).
struct SummaryReading {
  double t = 0.0, wall = 0.0;
};

/// The pace of the discharge [wall s per simulated s] between two readings of one realization:
/// (now.wall - first.wall) / (now.t - first.t); NaN if it has not advanced since `first`. Not
/// wall / t: that counts the settling (and any earlier process's lost work), which can dwarf the
/// first seconds of discharge and make the first estimates of what is left many times too long.
double discharge_pace(const SummaryReading& first, const SummaryReading& now);

/// A running realization: `t` simulated seconds of discharge reached, and its discharge pace
/// (NaN while not yet measured: still settling, or not advanced since first read).
struct RunningPace {
  double t = 0.0, pace = std::numeric_limits<double>::quiet_NaN();
};

/// Wall seconds until a sweep is done (its terminal line's ETA), from the pace of
/// the running realizations (`running`, the jobs at work) on `duration` seconds of discharge each:
/// each running one with a pace needs pace * (duration - t); each running one without, and each
/// of the `waiting` ones, the mean pace of those with one for what it has left; all of it shared
/// by as many jobs as are running (the settling of those not yet begun is not counted). NaN if no
/// running one has a pace yet.
double eta_from_running(const std::vector<RunningPace>& running, std::size_t waiting,
                        double duration);

/// A progress line on stderr (redrawn on a terminal, one line per finished realization
/// otherwise).
class SweepProgress {
 public:
  /// `log_every` [s]: off a terminal (logs, batch jobs), also print a line every this many
  /// seconds with the simulated time each running realization has reached (0: never), out of
  /// `duration` [s] of discharge, and the wall time it needs for the rest at its pace so far.
  SweepProgress(std::size_t total, std::size_t already_done, std::size_t to_run,
                const std::filesystem::path& dir, double log_every, double duration);
  void started(const SweepItem& item);
  void finished(const SweepItem& item, int status);
  /// Called often: redraws the terminal line, or prints the periodic log line when it is due.
  void redraw();
  void end();

 private:
  void log_running();
  std::vector<RunningPace> running_paces();
  // The realization's progress in `summary` and its pace since this process first read it.
  RunningPace pace_of(const std::string& name, const SummaryReading& now);
  std::size_t total_, done_, to_run_, ran_ = 0, failed_ = 0, left_ = 0;
  std::filesystem::path dir_;
  double log_every_, duration_;
  bool tty_;
  double start_, last_log_;
  double last_eta_read_ = -1e300, eta_ = 0.0;  // the terminal line's ETA, re-read every 5 s
  std::set<std::string> running_;              // names of the realizations in flight
  std::map<std::string, SummaryReading> first_reading_;  // of each, by this process
};

/// SIGINT/SIGTERM set the flag returned by sweep_stop_flag() while a SweepSignals lives.
class SweepSignals {
 public:
  SweepSignals();
  ~SweepSignals();

 private:
  struct Saved;
  std::unique_ptr<Saved> saved_;
};
std::atomic<bool>& sweep_stop_flag();

/// `clogsim sweep` under mpirun (tools/sweep_mpi.cpp, built with -DCLOGSIM_MPI=ON): every rank
/// reads the config; rank 0 hands out the pending realizations of shard K/N (all if N = 0) one at
/// a time, runs some itself, and writes results.csv. Returns the exit status.
int sweep_mpi(const std::filesystem::path& config, const std::filesystem::path& dir, int shard_k,
              int shard_n, double log_every);

}  // namespace clogsim
