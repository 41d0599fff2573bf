// clogsim run --resume and the sweep's resume of a realization stopped in flight: an edmd run
// stopped after its first checkpoint and continued from it leaves the same egress.csv,
// arches.jsonl, trajectory.xyz and summary (but the wall time) as a run that was not stopped;
// --resume refuses other settings, a folder without a checkpoint and a damaged checkpoint, and
// takes a setting that a checkpoint does not name at its default; a resume puts summary.json back
// to the checkpoint before it cuts the files, and refuses a folder that another process holds.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>

#include "core/build_id.hpp"
#include "core/run_output.hpp"
#include "core/settings.hpp"
#include "events/edmd_settings.hpp"
#include "tests/support/files.hpp"
#include "tools/commands.hpp"
#include "tools/realization.hpp"

namespace clogsim {
namespace {

namespace fs = std::filesystem;

using test_support::slurp;

void configure(Configuration& c, const fs::path& out) {
  for (const char* a : {"run.engine=edmd", "run.duration=2", "run.seed=5", "run.frames=0.5",
                        "experiment.n_disks=30", "experiment.mixing_ratio=0.25",
                        "experiment.settle_time=0.2", "experiment.clog_time=0.3"})
    c.registry.set_assignment(a);
  c.registry.set("run.out", out.string());
  c.validate();
}

// Stops the run (through its stop flag) at the first frame after `at` seconds.
struct StopAt final : ExperimentObserver {
  double at;
  std::atomic<bool>* flag;
  void on_frame(double t, const std::vector<DiskState>&) override {
    if (t >= at) flag->store(true);
  }
};

// Runs the configuration of configure() in `dir` and stops it at the first frame after `at`
// seconds (1.5 s: after the checkpoint at 1 s, so that the files hold more than it); returns
// its summary.
nlohmann::json run_stopped_at(const fs::path& dir, double at = 1.5) {
  Configuration config;
  configure(config, dir);
  std::atomic<bool> stop{false};
  StopAt stopper;
  stopper.at = at;
  stopper.flag = &stop;
  RealizationOptions options;
  options.stop = &stop;
  options.frames = &stopper;
  return run_realization(config, dir, options);
}

nlohmann::json summary_without_wall(const fs::path& dir) {
  nlohmann::json s = nlohmann::json::parse(slurp(dir / "summary.json"));
  s.erase("wall_seconds");
  return s;
}

TEST(RunResume, StoppedRunContinuesToTheSameFiles) {
  const fs::path base = fs::temp_directory_path() / "clogsim_run_resume";
  fs::remove_all(base);
  Configuration whole_config;
  configure(whole_config, base / "whole");
  run_realization(whole_config, base / "whole", {});
  EXPECT_FALSE(fs::exists(base / "whole" / kCheckpointFile)) << "a complete run keeps none";

  const nlohmann::json cut = run_stopped_at(base / "stopped");
  ASSERT_TRUE(cut["interrupted"].get<bool>());
  ASSERT_TRUE(fs::exists(base / "stopped" / kCheckpointFile));
  ASSERT_LT(slurp(base / "stopped" / "egress.csv").size(),
            slurp(base / "whole" / "egress.csv").size());

  // A checkpoint of other settings is refused, naming the setting, and nothing is cut. One that
  // does not name a setting (written before the setting existed) takes it at its default.
  const fs::path cp_file = base / "stopped" / kCheckpointFile;
  const std::string cp_bytes = slurp(cp_file);
  const std::string egress_cut = slurp(base / "stopped" / "egress.csv");
  auto rewrite = [&](auto change) {
    test_support::write_checkpoint_with_settings(cp_file, cp_bytes, change);
  };
  rewrite([](nlohmann::json& s) { s["edmd"]["tc"] = 3e-5; });  // not the default
  try {
    run_command({"--resume", (base / "stopped").string(), "--quiet"});
    ADD_FAILURE() << "a checkpoint with edmd.tc = 3e-5 was resumed";
  } catch (const CheckpointMismatch& e) {
    const std::string values = "edmd.tc = 3e-05 in the checkpoint, " +
                               nlohmann::json(EdmdSettings{}.tc).dump() + " in the configuration";
    EXPECT_NE(std::string(e.what()).find(values), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(base / "stopped" / "egress.csv"), egress_cut);
  // So is one whose engine state has another version (a sweep would have redone the run).
  test_support::write_changed_checkpoint(cp_file, cp_bytes,
                                         [](nlohmann::json& cp) { cp["engine"]["version"] = 99; });
  try {
    run_command({"--resume", (base / "stopped").string(), "--quiet"});
    ADD_FAILURE() << "a checkpoint of engine state version 99 was resumed";
  } catch (const CheckpointMismatch& e) {
    EXPECT_NE(std::string(e.what()).find("state version 99"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(base / "stopped" / "egress.csv"), egress_cut);
  rewrite([](nlohmann::json& s) {
    ASSERT_EQ(s["experiment"].erase("reinjection"), 1u);
    ASSERT_EQ(s["experiment"].erase("reinjection_tries"), 1u);
  });

  EXPECT_EQ(run_command({"--resume", (base / "stopped").string(), "--quiet"}), 0);
  for (const char* f : {"egress.csv", "arches.jsonl", "trajectory.xyz"})
    EXPECT_EQ(slurp(base / "stopped" / f), slurp(base / "whole" / f)) << f;
  EXPECT_EQ(summary_without_wall(base / "stopped"), summary_without_wall(base / "whole"));
  EXPECT_FALSE(fs::exists(base / "stopped" / kCheckpointFile));
  const std::string egress = slurp(base / "whole" / "egress.csv");
  EXPECT_GT(std::count(egress.begin(), egress.end(), '\n'), 10);  // exits after the stop, too
}

std::string refusal(const std::vector<std::string>& args) {
  try {
    run_command(args);
  } catch (const SettingsError& e) {
    return e.what();
  }
  return "ACCEPTED";
}

TEST(RunResume, RefusesWhatItCannotContinue) {
  const fs::path dir = fs::temp_directory_path() / "clogsim_run_resume_refused";
  fs::remove_all(dir);
  EXPECT_NE(refusal({"--resume", dir.string(), "-q"}).find("no config.ini there"),
            std::string::npos);
  Configuration config;
  configure(config, dir);
  config.registry.set("run.duration", "0.5");  // shorter than the first checkpoint
  run_realization(config, dir, {});
  EXPECT_NE(refusal({"--resume", dir.string(), "-q"}).find("nothing to resume from"),
            std::string::npos);
  EXPECT_NE(refusal({"--resume", dir.string(), "--seed", "3", "-q"}).find("drop --seed"),
            std::string::npos);
  EXPECT_NE(refusal({"--resume", dir.string(), "--set", "edmd.tc=3e-5", "-q"}).find("drop --set"),
            std::string::npos);
  std::ofstream(dir / kCheckpointFile) << "not cbor";
  EXPECT_NE(refusal({"--resume", dir.string(), "-q"}).find("is damaged"), std::string::npos);
}

// Copies the run's checkpoint to `copy` at the first frame after `at` seconds.
struct KeepCheckpoint final : ExperimentObserver {
  fs::path dir, copy;
  double at = 0.0;
  void on_frame(double t, const std::vector<DiskState>&) override {
    if (t >= at && !fs::exists(copy)) fs::copy_file(dir / kCheckpointFile, copy);
  }
};

// Throws at the first frame: as a kill of the process before its first report would.
struct Killed {};
struct KillAtFirstFrame final : ExperimentObserver {
  void on_frame(double, const std::vector<DiskState>&) override { throw Killed{}; }
};

// A complete run whose checkpoint is still there (killed between its last summary and the removal
// of the checkpoint) is resumed and killed before its first report: its summary.json said
// "complete" beside egress.csv and arches.jsonl cut back to the checkpoint, and a sweep took the
// run for done. It must say what it said at the checkpoint.
TEST(RunResume, AResumeKilledBeforeItsFirstReportLeavesNoCompleteSummary) {
  const fs::path base = fs::temp_directory_path() / "clogsim_run_resume_summary";
  const fs::path run = base / "run";
  fs::remove_all(base);
  Configuration config;
  configure(config, run);
  KeepCheckpoint keep;
  keep.dir = run;
  keep.copy = base / kCheckpointFile;
  keep.at = 1.5;  // after the checkpoint at 1 s
  RealizationOptions options;
  options.frames = &keep;
  ASSERT_FALSE(run_realization(config, run, options)["interrupted"].get<bool>());
  ASSERT_TRUE(fs::exists(keep.copy));
  fs::copy_file(keep.copy, run / kCheckpointFile);
  const std::string egress = slurp(run / "egress.csv");

  KillAtFirstFrame kill;
  RealizationOptions resume;
  resume.resume = true;
  resume.frames = &kill;
  EXPECT_THROW(run_realization(config, run, resume), Killed);
  ASSERT_LT(slurp(run / "egress.csv").size(), egress.size()) << "egress.csv was not cut back";
  const nlohmann::json s = nlohmann::json::parse(slurp(run / "summary.json"));
  EXPECT_FALSE(s.value("complete", false) && !s.value("interrupted", true))
      << "a sweep takes this run for done:\n"
      << s.dump(2);
  EXPECT_EQ(s["duration"].get<double>(), 1.0) << "not the summary of the checkpoint's instant";
  fs::remove_all(base);
}

// Two processes that resume one folder cut back each other's files: a second is refused while
// the first holds the folder's lock (the sweep's runs/<name>.lock), and the folder is untouched.
TEST(RunResume, RefusesAFolderThatAnotherProcessHolds) {
  const fs::path tmp = fs::canonical(fs::temp_directory_path());
  const fs::path dir = tmp / "clogsim_run_resume_locked";
  const fs::path lock_file = tmp / "clogsim_run_resume_locked.lock";
  fs::remove_all(dir);
  ASSERT_TRUE(run_stopped_at(dir)["interrupted"].get<bool>());
  const std::string egress = slurp(dir / "egress.csv"), summary = slurp(dir / "summary.json");

  const int fd = ::open(lock_file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);  // another process resuming it
  const std::string held = "another process is running it (it holds " + lock_file.string() + ")";
  for (const std::string& path : {dir.string(), dir.string() + "/"}) {
    const std::string said = refusal({"--resume", path, "-q"});
    EXPECT_NE(said.find(held), std::string::npos) << said;
  }
  EXPECT_EQ(slurp(dir / "egress.csv"), egress);
  EXPECT_EQ(slurp(dir / "summary.json"), summary);
  close(fd);
  EXPECT_EQ(run_command({"--resume", dir.string(), "-q"}), 0) << "once the other has ended";
  fs::remove_all(dir);
  fs::remove(lock_file);
}

// Every run names the build that ran it (core/build_id.hpp) in config.ini and summary.json; one
// continued by another build lists both, in order, and one whose checkpoint predates the record
// starts its list with "unrecorded". A resume by the same build adds nothing (the first test
// compares the resumed summary with the whole run's).
TEST(RunResume, ARunNamesTheBuildsThatRanIt) {
  const fs::path dir = fs::temp_directory_path() / "clogsim_run_resume_builds";
  fs::remove_all(dir);
  const nlohmann::json cut = run_stopped_at(dir);
  ASSERT_TRUE(cut["interrupted"].get<bool>());
  const std::string id = build_id();
  ASSERT_FALSE(id.empty());
  EXPECT_EQ(cut["clogsim_build"], id);
  EXPECT_EQ(cut["builds"], nlohmann::json::array({id}));
  const std::string ini = slurp(dir / "config.ini");
  EXPECT_NE(ini.substr(0, ini.find('\n')).find("(build " + id + ")"), std::string::npos) << ini;

  const fs::path cp_file = dir / kCheckpointFile;
  const std::string cp_bytes = slurp(cp_file);
  ASSERT_EQ(checkpoint_from_bytes(cp_bytes, "cp")["builds"], nlohmann::json::array({id}));
  // The checksum: one bit changed anywhere in the state is found (such damage can leave a state
  // that parses and fits); a file from before the checksums, the checkpoint itself as CBOR, is
  // read as it is.
  for (std::size_t at : {cp_bytes.size() / 3, cp_bytes.size() / 2, cp_bytes.size() - 8}) {
    std::string flipped = cp_bytes;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x10);
    try {
      checkpoint_from_bytes(flipped, "cp");
      ADD_FAILURE() << "a changed byte at " << at << " passed";
    } catch (const CheckpointDamaged& e) {
      EXPECT_NE(std::string(e.what()).find("cp is damaged"), std::string::npos) << e.what();
    }
  }
  const nlohmann::json plain = checkpoint_from_bytes(cp_bytes, "cp");
  const std::vector<std::uint8_t> old_file = nlohmann::json::to_cbor(plain);
  EXPECT_EQ(checkpoint_from_bytes(std::string(old_file.begin(), old_file.end()), "cp"), plain);
  const std::string egress = slurp(dir / "egress.csv"), arches = slurp(dir / "arches.jsonl"),
                    summary = slurp(dir / "summary.json");
  auto restore = [&] {  // the stopped run as it was
    test_support::write(dir / "egress.csv", egress);
    test_support::write(dir / "arches.jsonl", arches);
    test_support::write(dir / "summary.json", summary);
  };
  // (a record of builds that is not a list of names is said and taken as unrecorded: it must not
  // cost the run; null stands for a checkpoint without the record)
  const nlohmann::json unrecorded = nlohmann::json::array({kBuildUnrecorded, id});
  for (const auto& [before, expected, said] :
       {std::tuple{
            nlohmann::json::array({"0123456789ab", "ba9876543210-modified-0badc0de"}),
            nlohmann::json::array({"0123456789ab", "ba9876543210-modified-0badc0de", id}),
            "was run by build ba9876543210-modified-0badc0de and is continued by build " + id},
        std::tuple{nlohmann::json(), unrecorded,
                   "was run by an earlier build (not recorded) and is continued by build " + id},
        std::tuple{nlohmann::json(7), unrecorded, std::string("lists its builds as 7")},
        std::tuple{nlohmann::json::array(), unrecorded, std::string("lists its builds as []")},
        std::tuple{nlohmann::json::array({"a", 1}), unrecorded,
                   std::string("lists its builds as [\"a\",1]")}}) {
    restore();
    test_support::write_changed_checkpoint(cp_file, cp_bytes, [&](nlohmann::json& cp) {
      if (before.is_null())
        ASSERT_EQ(cp.erase("builds"), 1u);
      else
        cp["builds"] = before;
    });
    testing::internal::CaptureStderr();
    EXPECT_EQ(run_command({"--resume", dir.string(), "-q"}), 0);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find(said), std::string::npos) << err;
    const nlohmann::json s = nlohmann::json::parse(slurp(dir / "summary.json"));
    EXPECT_EQ(s["builds"], expected) << before;
    EXPECT_EQ(s["clogsim_build"], id);
  }
  fs::remove_all(dir);
}

}  // namespace
// A file that cannot replace its target (here a folder of that name: sweep --merge with a folder
// called results.csv) is an error that leaves no .tmp behind.
TEST(RunOutput, AFailedReplacementLeavesNoTemporaryFile) {
  const fs::path dir = fs::temp_directory_path() / "clogsim_atomic_write";
  fs::remove_all(dir);
  fs::create_directories(dir / "results.csv" / "inside");
  EXPECT_THROW(write_file_atomically(dir / "results.csv", "a,b\n"), std::runtime_error);
  EXPECT_FALSE(fs::exists(dir / "results.csv.tmp"));
  write_file_atomically(dir / "plain.csv", "a,b\n");  // and an ordinary one is written
  EXPECT_EQ(test_support::slurp(dir / "plain.csv"), "a,b\n");
  EXPECT_FALSE(fs::exists(dir / "plain.csv.tmp"));
  fs::remove_all(dir);
}

// egress.csv holds each exit time as the shortest text that reads back to the same double: times
// one ulp apart stay distinct, and none is rounded (each line read back with strtod).
TEST(RunOutput, ExitTimesReadBackToTheSameDoubles) {
  const fs::path dir = fs::temp_directory_path() / "clogsim_exit_times";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Experiment ex(ExperimentSettings{}, 1);
  const double third = 1.0 / 3.0;
  const std::vector<double> times = {third, std::nextafter(third, 1.0), 149.99999999999997, 1e-300,
                                     0.1 + 0.2};
  {
    RunWriter w(dir, ex, [] { return nlohmann::json::object(); });
    for (std::size_t k = 0; k < times.size(); ++k)
      w.on_exit({times[k], static_cast<int>(k), Species::kOriginal});
  }
  std::istringstream in(test_support::slurp(dir / "egress.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "t,id,species");
  for (const double t : times) {
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(std::strtod(line.substr(0, line.find(',')).c_str(), nullptr), t) << line;
  }
  EXPECT_FALSE(std::getline(in, line)) << "one line per exit";
  fs::remove_all(dir);
}

}  // namespace clogsim
