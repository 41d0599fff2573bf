// The files of a run, written so that an interrupted run leaves no corrupt file:
//   config.ini    the resolved configuration (written once, atomically: temp file + rename)
//   egress.csv    t,id,species for every exit (one complete line per write, flushed)
//   arches.jsonl  one JSON object per removed arch (one complete line per write, flushed)
//   summary.json  rewritten atomically every simulated second with "complete": false, and a
//                 last time when the process ends with "complete": true and "interrupted": true
//                 or false. "complete" says the summary is final for this process, not that the
//                 run reached its duration: a finished run is complete and not interrupted (as
//                 sweeps and the analysis read it), a stopped one complete and interrupted.
#pragma once

#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "core/experiment.hpp"

namespace clogsim {

/// Write `text` to `path` atomically (a temp file in the same folder, then rename).
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

/// Append one complete line to `f` in one write and flush it, so that a kill leaves only complete
/// lines behind; throws std::runtime_error naming `where` on a write error.
void append_line(std::FILE* f, const std::string& line, const std::string& where);

/// A FILE closed when it goes out of scope, also when an exception leaves the scope.
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using UniqueFile = std::unique_ptr<std::FILE, FileCloser>;

/// Whether `path` exists. Where the system cannot look it up (a name too long, a folder on the way
/// without search permission), throws SettingsError: `what`, then the system's reason, instead of
/// std::filesystem::exists's raw filesystem_error.
bool path_exists(const std::filesystem::path& path, const std::string& what);

/// Create `dir` (and parents) and check it can be written; throws SettingsError naming `key`.
void prepare_output_folder(const std::filesystem::path& dir, const std::string& key);

class RunWriter final : public ExperimentObserver {
 public:
  /// `summary` is called for each summary rewrite and returns the current summary object.
  /// `append`: continue the files of a resumed run (no new header).
  RunWriter(const std::filesystem::path& dir, const Experiment& experiment,
            std::function<nlohmann::json()> summary, bool append = false);
  ~RunWriter() override;

  void on_exit(const ExitRecord& e) override;
  void on_arch(const ArchRecord& a) override;
  void on_progress(const ExperimentProgress& p) override;
  void write_summary();

 private:
  void append(std::FILE* f, const char* name, const std::string& line) {
    append_line(f, line, (dir_ / name).string());
  }
  std::filesystem::path dir_;
  const Experiment& experiment_;
  std::function<nlohmann::json()> summary_;
  std::FILE* egress_ = nullptr;
  std::FILE* arches_ = nullptr;
};

}  // namespace clogsim
