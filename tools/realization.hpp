// One realization of the experiment, written to a folder (config.ini, egress.csv, arches.jsonl,
// summary.json; see core/run_output.hpp). Returns the final summary.
#pragma once

#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/experiment.hpp"
#include "tools/configuration.hpp"

namespace clogsim {

struct RealizationOptions {
  bool progress_bar = false;                ///< draw a progress bar on stderr
  const std::atomic<bool>* stop = nullptr;  ///< stop cleanly when this becomes true
  ExperimentObserver* frames = nullptr;     ///< receives the frames if run.frames > 0
  /// Continue the run in the folder from its checkpoint.cbor (written every simulated second by
  /// engines that can save their state, i.e. edmd) instead of starting it: the files are cut
  /// back to that instant and continued, with the same results as a run that was not stopped.
  bool resume = false;
};

/// The first of the "builds" of a realization continued from a checkpoint written before builds
/// were recorded (core/build_id.hpp).
inline constexpr const char* kBuildUnrecorded = "unrecorded";

/// The file a run's checkpoint is kept in, inside its folder (removed when the run completes).
inline constexpr const char* kCheckpointFile = "checkpoint.cbor";

/// The bytes of a checkpoint file: the checkpoint as CBOR, wrapped with the CRC-32 of those bytes
/// in a CBOR object {"cbor": bytes, "crc32": n}. Damage to the numbers can leave a state that
/// parses and fits the scene, and a resumed run would go on from it without a word; the checksum
/// finds it.
std::string checkpoint_bytes(const nlohmann::json& checkpoint);
/// The checkpoint in the bytes of a checkpoint file `where`: CheckpointDamaged if they do not
/// parse or the checksum does not match. A file from before the checksums (2026-12-25), the
/// checkpoint itself as CBOR, is read as it is.
nlohmann::json checkpoint_from_bytes(const std::string& bytes, const std::string& where);

/// The checkpoint of a run folder belongs to other settings than the run's, or to another version
/// of clogsim's checkpoint or of the engine's state: resuming would mix two runs, and redoing the
/// run would discard the other one (a sweep keeps the folder as it is). (A setting that the
/// checkpoint does not name, one added to clogsim since it was written, counts as its default, as
/// in a config.ini that does not name it: a new setting's default is the behaviour from before it
/// existed.)
class CheckpointMismatch : public SettingsError {
 public:
  using SettingsError::SettingsError;
};

/// The checkpoint of a run folder is damaged (not CBOR, incomplete, malformed, or the files it
/// names are shorter than it says): the only refusal after which a sweep redoes the run from
/// scratch. Any other (a mismatch, a file that cannot be opened, a folder that cannot be
/// written) leaves the folder as it is.
class CheckpointDamaged : public SettingsError {
 public:
  using SettingsError::SettingsError;
};

/// One process per run folder: two processes that resume the same folder (a `clogsim run
/// --resume` beside a sweep, or the same command started twice) would cut each other's files back
/// to the checkpoint and interleave their lines. An flock, released when the process ends however
/// it ends (on a shared file system, as far as it supports locks: NFS does, through fcntl locks).
/// Also guards the moment a sweep scans its folders and writes results.csv.
class RunLock {
 public:
  /// `wait`: block until the lock is free (for the short write of results.csv), instead of
  /// returning at once with held() false. Throws std::runtime_error if the file cannot be opened
  /// or its file system has no locks.
  explicit RunLock(const std::filesystem::path& path, bool wait = false);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  bool held() const { return held_; }

 private:
  int fd_;
  bool held_ = false;
};

/// The lock file of the run in folder `run_dir` (given without a trailing slash): <run_dir>.lock
/// beside it, i.e. runs/<name>.lock in a sweep, so that a sweep and `clogsim run --resume` of one
/// of its folders exclude each other. (Not inside the folder: a sweep removes a folder it redoes.)
std::filesystem::path run_lock_file(const std::filesystem::path& run_dir);

/// Throws SettingsError for bad settings (before anything is written but the folder), and with
/// `resume` for a checkpoint that is missing or cannot be read; CheckpointDamaged for a damaged
/// one, CheckpointMismatch for one of another configuration.
nlohmann::json run_realization(const Configuration& config, const std::filesystem::path& dir,
                               const RealizationOptions& options);

}  // namespace clogsim
