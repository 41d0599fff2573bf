// Sweeps: results.csv does not depend on --jobs, on sharding (or on MPI ranks), a killed sweep
// resumes to the same results, and bad sweep configs and mixed run folders are refused.
//
// The sweeps run the built clogsim binary (CLOGSIM_BIN) as a child process, as a user would;
// refusals are checked in-process through sweep_command. Every column of results.csv but the
// last (wall_seconds) must be byte-identical.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/build_id.hpp"
#include "core/settings.hpp"
#include "tests/support/files.hpp"
#include "tools/commands.hpp"
#include "tools/configuration.hpp"
#include "tools/sweep.hpp"

namespace clogsim {
namespace {

namespace fs = std::filesystem;

const char* kTiny =
    "[run]\nduration = 1\n[experiment]\nsettle_time = 0.5\n"
    "[sweep]\nengines = box2d\nsize_ratios = 0.4, 0.6\nmixing_ratios = 0, 0.4\n"
    "realizations = 2\nbase_seed = 7\n";

fs::path scratch(const std::string& name) {
  const fs::path p =
      fs::temp_directory_path() / ("clogsim_sweep_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

using test_support::write;

/// A sweep of 0.3 s realizations of 20 disks of the pure system (r = 0.4), base seed 7.
std::string pure_sweep(const std::string& engines, int realizations) {
  return "[run]\nduration = 0.3\n[experiment]\nn_disks = 20\nsettle_time = 0.3\n[sweep]\nengines "
         "= " +
         engines +
         "\nsize_ratios = 0.4\nmixing_ratios = 0\nrealizations = " + std::to_string(realizations) +
         "\nbase_seed = 7\n";
}

using test_support::slurp;

/// results.csv without its last column (wall_seconds).
std::string deterministic_part(const fs::path& csv) {
  std::istringstream in(slurp(csv));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

/// Starts `clogsim ARGS...` (or `PROGRAM ARGS...` with a leading absolute path) with its output
/// to `log` (its standard output to `out` instead, if given).
pid_t spawn(std::vector<std::string> args, const fs::path& log, const fs::path& out = {}) {
  if (args.empty() || args[0].front() != '/') args.insert(args.begin(), CLOGSIM_BIN);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    dup2(out.empty() ? fd : ::open(out.c_str(), O_WRONLY), 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

int wait_for(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

int run(const std::vector<std::string>& args, const fs::path& log) {
  return wait_for(spawn(args, log));
}

// tools/slurm-sweep.sh, the example job array, outside Slurm: its tasks, given the variables
// Slurm would set, run their shards of one sweep (the merged results are those of one process),
// and a task id outside 1..N or a run outside an array is refused with the usage (exit 2 / 1).
TEST(Sweep, TheSlurmArrayScriptRunsOneShardPerTask) {
  const fs::path dir = scratch("slurm");
  const fs::path ini = write(dir / "pure.ini", pure_sweep("box2d", 3)), log = dir / "log.txt";
  ASSERT_EQ(run({"sweep", ini, "--out", dir / "one"}, log), 0) << slurp(log);
  struct Unset {  // the variables, also when an ASSERT below ends the test early
    ~Unset() {
      for (const char* v : {"CLOGSIM", "SLURM_CPUS_PER_TASK", "SLURM_ARRAY_TASK_ID"}) unsetenv(v);
    }
  } unset;
  setenv("CLOGSIM", CLOGSIM_BIN, 1);
  setenv("SLURM_CPUS_PER_TASK", "1", 1);
  for (const char* task : {"2", "1"}) {
    setenv("SLURM_ARRAY_TASK_ID", task, 1);
    ASSERT_EQ(run({"/bin/bash", CLOGSIM_SLURM_SCRIPT, ini, dir / "array", "2"}, log), 0)
        << slurp(log);
  }
  ASSERT_EQ(run({"sweep", "--merge", dir / "array"}, log), 0) << slurp(log);
  EXPECT_EQ(deterministic_part(dir / "array" / "results.csv"),
            deterministic_part(dir / "one" / "results.csv"));
  setenv("SLURM_ARRAY_TASK_ID", "3", 1);
  fs::remove(log);
  EXPECT_EQ(run({"/bin/bash", CLOGSIM_SLURM_SCRIPT, ini, dir / "array", "2"}, log), 2);
  EXPECT_NE(slurp(log).find("task 3 of N = 2: the array ids must run from 1 to N"),
            std::string::npos)
      << slurp(log);
  unsetenv("SLURM_ARRAY_TASK_ID");
  fs::remove(log);
  EXPECT_NE(run({"/bin/bash", CLOGSIM_SLURM_SCRIPT, ini, dir / "array", "2"}, log), 0);
  EXPECT_NE(slurp(log).find("not a job array task"), std::string::npos) << slurp(log);
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(Sweep, SameResultsWithOneOrTwoJobsAndWithThreeShardsMerged) {
  const fs::path dir = scratch("jobs");
  const fs::path ini = write(dir / "tiny.ini", kTiny), log = dir / "log.txt";
  ASSERT_EQ(run({"sweep", ini, "--out", dir / "j1", "--jobs", "1"}, log), 0) << slurp(log);
  ASSERT_EQ(run({"sweep", ini, "--out", dir / "j2", "--jobs", "2"}, log), 0) << slurp(log);
  for (const char* shard : {"2/3", "3/3", "1/3"})
    ASSERT_EQ(run({"sweep", ini, "--out", dir / "sh", "--shard", shard}, log), 0) << slurp(log);
  EXPECT_FALSE(fs::exists(dir / "sh" / "results.csv")) << "shards must leave results.csv alone";
  ASSERT_EQ(run({"sweep", "--merge", dir / "sh"}, log), 0) << slurp(log);

  const std::string ref = deterministic_part(dir / "j1" / "results.csv");
  EXPECT_EQ(std::count(ref.begin(), ref.end(), '\n'), 1 + 6) << ref;  // chi = 0 once
  EXPECT_NE(ref.find("box2d,0.4,0,1,"), std::string::npos) << ref;
  EXPECT_EQ(ref.find("box2d,0.6,0,"), std::string::npos) << "chi = 0 run for each r:\n" << ref;
  EXPECT_EQ(ref, deterministic_part(dir / "j2" / "results.csv"));
  EXPECT_EQ(ref, deterministic_part(dir / "sh" / "results.csv"));
  for (const char* other : {"j2", "sh"})
    EXPECT_EQ(slurp(dir / "j1" / "runs" / "box2d_r0.6_chi0.4_1" / "egress.csv"),
              slurp(dir / other / "runs" / "box2d_r0.6_chi0.4_1" / "egress.csv"));

  // The same command again runs nothing and rewrites the same results.
  ASSERT_EQ(run({"sweep", ini, "--out", dir / "j2", "--jobs", "2"}, log), 0);
  EXPECT_NE(slurp(log).find("6 already done, 0 to run"), std::string::npos) << slurp(log);
  EXPECT_EQ(ref, deterministic_part(dir / "j2" / "results.csv"));

#ifdef CLOGSIM_TEST_MPIEXEC
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  ASSERT_EQ(run({CLOGSIM_TEST_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", "2",
                 CLOGSIM_BIN, "sweep", ini, "--out", dir / "mpi"},
                log),
            0)
      << slurp(log);
  EXPECT_EQ(ref, deterministic_part(dir / "mpi" / "results.csv"));
  // Sharded under MPI: rank 0 must leave results.csv to --merge (other shards share the folder),
  // also while its shard runs; the merged file is the same.
  for (const char* shard : {"2/3", "1/3", "3/3"}) {
    ASSERT_EQ(run({CLOGSIM_TEST_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", "2",
                   CLOGSIM_BIN, "sweep", ini, "--out", dir / "mpi_sh", "--shard", shard},
                  log),
              0)
        << slurp(log);
    EXPECT_FALSE(fs::exists(dir / "mpi_sh" / "results.csv")) << "after MPI shard " << shard;
  }
  ASSERT_EQ(run({"sweep", "--merge", dir / "mpi_sh"}, log), 0) << slurp(log);
  EXPECT_EQ(ref, deterministic_part(dir / "mpi_sh" / "results.csv"));
#endif
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(Sweep, KilledMidwayAndResumedGivesTheSameResults) {
  const fs::path dir = scratch("kill");
  const fs::path ini = write(dir / "tiny.ini", kTiny), log = dir / "log.txt";
  ASSERT_EQ(run({"sweep", ini, "--out", dir / "whole", "--jobs", "2"}, log), 0) << slurp(log);

  const pid_t pid = spawn({"sweep", ini, "--out", dir / "killed", "--jobs", "1"}, log);
  const fs::path first = dir / "killed" / "runs" / "box2d_r0.4_chi0_0" / "summary.json";
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  auto complete = [&] {
    const auto j = nlohmann::json::parse(slurp(first), nullptr, false);
    return j.is_object() && j.value("complete", false);
  };
  // The sweep rewrites results.csv as soon as it has reaped a finished realization.
  const fs::path partial = dir / "killed" / "results.csv";
  while (!(complete() && fs::exists(partial)) && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  // Killed as soon as the second realization has begun (its folder exists): a fixed wait for
  // that (300 ms, before) let the second one finish first on a fast enough machine.
  const fs::path second = dir / "killed" / "runs" / "box2d_r0.4_chi0_1";
  while (!fs::exists(second) && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const bool first_done = complete();
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_for(pid), 128 + SIGKILL);
  ASSERT_TRUE(first_done) << slurp(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // its child dies with it
  // After the kill, results.csv holds the finished realization: the header and the first row
  // of the uninterrupted sweep's file.
  ASSERT_TRUE(fs::exists(partial)) << "no results.csv after a realization finished";
  {
    std::istringstream whole(deterministic_part(dir / "whole" / "results.csv"));
    std::string header, row0;
    std::getline(whole, header);
    std::getline(whole, row0);
    EXPECT_EQ(deterministic_part(partial), header + "\n" + row0 + "\n");
  }

  std::ofstream(log, std::ios::trunc).close();
  ASSERT_EQ(run({"sweep", ini, "--out", dir / "killed", "--jobs", "2"}, log), 0) << slurp(log);
  EXPECT_EQ(slurp(log).find("0 already done"), std::string::npos)
      << "the finished realization was redone:\n"
      << slurp(log);
  EXPECT_EQ(deterministic_part(dir / "whole" / "results.csv"),
            deterministic_part(dir / "killed" / "results.csv"));
  if (!HasFailure()) fs::remove_all(dir);
}

std::string refusal(const std::vector<std::string>& args) {
  try {
    const int status = sweep_command(args);
    return "ACCEPTED with status " + std::to_string(status);
  } catch (const SettingsError& e) {
    return e.what();
  }
}

void expect_refused(const std::string& config, const std::string& words,
                    std::vector<std::string> extra = {}) {
  const fs::path dir = scratch("bad");
  std::vector<std::string> args = {write(dir / "bad.ini", config), "--out", dir / "out"};
  args.insert(args.end(), extra.begin(), extra.end());
  const std::string e = refusal(args);
  EXPECT_NE(e.find(words), std::string::npos) << "got: " << e;
  EXPECT_FALSE(fs::exists(dir / "out" / "runs" / "box2d_r0.4_chi0_0")) << "a refused sweep ran";
}

TEST(Sweep, BadSweepConfigsAreRefusedBeforeAnyRun) {
  const std::string run = "[run]\nduration = 1\n";
  auto sweep = [](const std::string& body) { return "[sweep]\n" + body; };
  expect_refused(run, "has no [sweep] section");
  expect_refused(run + "seed = 3\n" + sweep("engines = box2d\n"),
                 "run.seed is set by the sweep for each realization (from sweep.base_seed)");
  expect_refused("run.engine = box2d\n" + sweep(""), "run.engine is set by the sweep");
  expect_refused("[experiment]\nsize_ratio = 0.3\n" + sweep(""),
                 "experiment.size_ratio is set by the sweep");
  expect_refused(sweep("size_ratios = 0.4, 1.5\n"),
                 "sweep.size_ratios: experiment.size_ratio = 1.5 is outside the allowed range");
  expect_refused(sweep("mixing_ratios = 0, 1\n"), "experiment.mixing_ratio = 1 is outside");
  expect_refused(sweep("mixing_ratios = 0.2, 0.20\n"), "lists 0.20 twice");
  expect_refused(sweep("size_ratios = 0.4,,0.5\n"), "has an empty entry");
  expect_refused(sweep("engines = box2d, lammps\n"),
                 "sweep.engines: run.engine = 'lammps' is not allowed");
  expect_refused(sweep("realisations = 3\n"), "did you mean 'sweep.realizations'");
  expect_refused(sweep("realizations = 0\n"), "sweep.realizations = 0 is outside");
  expect_refused("[experiment]\nn_disks = 400\n" + sweep(""), "experiment.n_disks = 400: only");
  expect_refused(sweep(""), "--shard '0/3' is not K/N with 1 <= K <= N", {"--shard", "0/3"});
  expect_refused(sweep(""), "--shard '4/3' is not K/N", {"--shard", "4/3"});
  expect_refused(sweep(""), "--shard '2' is not K/N", {"--shard", "2"});
  // Beyond int: int(4294967297) was 1, and this ran as shard 1/2.
  expect_refused(sweep(""), "--shard '4294967297/4294967298' is not K/N",
                 {"--shard", "4294967297/4294967298"});
  expect_refused(sweep(""), "--shard '-4294967295/2' is not K/N", {"--shard", "-4294967295/2"});
  expect_refused(sweep(""), "--shard '1/-4294967294' is not K/N", {"--shard", "1/-4294967294"});
  // A folder config.ini cannot name (run.out = DIR/runs/<name>) failed every realization, after
  // the sweep had started.
  {
    const fs::path dir = scratch("hash");
    const std::string e =
        refusal({write(dir / "ok.ini", sweep("engines = box2d\n")), "--out", dir / "sw #1"});
    EXPECT_NE(e.find("cannot be written in the realizations' config.ini"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(dir / "sw #1")) << "the refused sweep made its folder";
  }
  expect_refused(sweep(""), "--jobs 0 is outside", {"--jobs", "0"});
  expect_refused(sweep(""), "--log-every -1 must be", {"--log-every", "-1"});
  EXPECT_NE(refusal({"/nonexistent/sweep.ini", "--out", "x"}).find("cannot read sweep config"),
            std::string::npos);
  EXPECT_NE(refusal({"--merge", "/nonexistent"}).find("no sweep.ini there"), std::string::npos);

  // A folder of another sweep is refused before anything runs.
  const fs::path dir = scratch("other");
  const auto plan = SweepPlan::load(write(dir / "a.ini", sweep("base_seed = 1\n")));
  claim_sweep_dir(*plan, dir / "out");
  const std::string e =
      refusal({write(dir / "b.ini", sweep("base_seed = 2\n")), "--out", dir / "out"});
  EXPECT_NE(e.find("holds another sweep (sweep.base_seed = 1 in its sweep.ini, 2 in this config)"),
            std::string::npos)
      << e;
  fs::remove_all(dir);
  fs::remove_all(scratch("bad"));
}

// A sleeping speed that outruns the kicks is allowed but warned of, once for the whole sweep:
// the warning does not depend on r or chi (sleep_outruns_kicks_warning), so four points say it
// once; Box2D points and the default sleeping speed say nothing.
TEST(Sweep, WarnsOnceOfSleepingThatOutrunsTheKicks) {
  const fs::path dir = scratch("sleep_warning");
  auto plan_of = [&](const std::string& name, const std::string& edmd_section) {
    return SweepPlan::load(write(
        dir / name, edmd_section + "[sweep]\nengines = edmd, box2d\nsize_ratios = 0.4, 0.6\n"
                                   "mixing_ratios = 0, 0.4\nrealizations = 1\nbase_seed = 1\n"));
  };
  const auto fast = plan_of("fast.ini", "[edmd]\nsleep_speed = 1e-2\n");
  ASSERT_EQ(fast->warnings().size(), 1u);
  EXPECT_NE(fast->warnings()[0].find("edmd.sleep_speed = 0.01 m/s"), std::string::npos)
      << fast->warnings()[0];
  EXPECT_TRUE(plan_of("default.ini", "")->warnings().empty());
}

// The event-driven engine runs in sweeps too (a guard once refused it), with the same seeds as
// Box2D's realizations: realization i of both engines is one paired realization.
TEST(Sweep, RunsTheEventDrivenEngineWithTheSameSeedsAsBox2d) {
  const fs::path dir = scratch("edmd");
  const fs::path ini = write(dir / "tiny.ini", pure_sweep("box2d, edmd", 2));
  const fs::path log = dir / "log.txt";
  ASSERT_EQ(run({"sweep", ini, "--out", dir / "out", "--jobs", "2"}, log), 0) << slurp(log);
  // One row per (engine, realization), realization i of both engines with the same seed; the
  // integrity columns: no escape, and the event-driven engine's overlaps at round-off level.
  std::istringstream rows(slurp(dir / "out" / "results.csv"));
  std::string header, row;
  std::getline(rows, header);
  EXPECT_EQ(header,
            "engine,r,chi,realization,seed,Q,Q_tilde,exits_original,exits_added,arches_removed,"
            "added_per_arch,events,escapes,max_overlap,max_outside,arches_not_found,wall_seconds");
  std::map<std::string, std::string> seed;  // "engine,realization" -> seed
  while (std::getline(rows, row)) {
    std::vector<std::string> cells;
    std::istringstream cs(row);
    for (std::string cell; std::getline(cs, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), 17u) << row;
    seed[cells[0] + "," + cells[3]] = cells[4];
    EXPECT_EQ(cells[12], "0") << row;
    if (cells[0] == "edmd") {
      EXPECT_LT(std::stod(cells[13]), 1e-9) << row;
    }
    // max_outside and arches_not_found, as the realization's summary.json has them
    const auto summary = nlohmann::json::parse(
        slurp(dir / "out" / "runs" / (cells[0] + "_r0.4_chi0_" + cells[3]) / "summary.json"));
    EXPECT_EQ(cells[14], std::to_string(summary["integrity"]["max_outside"].get<long>())) << row;
    EXPECT_EQ(cells[15], std::to_string(summary["arches_not_found"].get<long>())) << row;
  }
  ASSERT_EQ(seed.size(), 4u);
  for (const char* i : {"0", "1"}) {
    ASSERT_TRUE(seed.count(std::string("box2d,") + i) && seed.count(std::string("edmd,") + i));
    EXPECT_EQ(seed[std::string("box2d,") + i], seed[std::string("edmd,") + i]) << i;
  }
  const std::string summary = slurp(dir / "out" / "runs" / "edmd_r0.4_chi0_0" / "summary.json");
  EXPECT_NE(summary.find("\"engine\": \"edmd\""), std::string::npos) << summary;
  // Both new columns come from their own fields: distinct values put in a summary by hand
  // reach their own cells through --merge.
  const fs::path one = dir / "out" / "runs" / "edmd_r0.4_chi0_1" / "summary.json";
  auto edited = nlohmann::json::parse(slurp(one));
  edited["integrity"]["max_outside"] = 3;
  edited["arches_not_found"] = 2;
  std::ofstream(one) << edited.dump(2);
  ASSERT_EQ(run({"sweep", "--merge", dir / "out"}, log), 0) << slurp(log);
  const std::string table = slurp(dir / "out" / "results.csv");
  const auto at = table.find("\nedmd,0.4,0,1,");
  ASSERT_NE(at, std::string::npos) << table;
  std::vector<std::string> cells;
  std::istringstream line(table.substr(at + 1, table.find('\n', at + 1) - at - 1));
  for (std::string cell; std::getline(line, cell, ',');) cells.push_back(cell);
  ASSERT_EQ(cells.size(), 17u);
  EXPECT_EQ(cells[14], "3");
  EXPECT_EQ(cells[15], "2");
  fs::remove_all(dir);
}

// Off a terminal (the log here), --log-every prints how far each running realization has got.
// An edmd realization stopped in flight (here: the stop flag, set once its first checkpoint is
// on disk) continues from the checkpoint when the sweep runs it again, to the same files as a
// realization that was not stopped; a checkpoint of other settings is left alone (an error), one
// that differs only in the other engine's settings is continued, and a damaged one makes it start
// again from scratch.
TEST(Sweep, EventDrivenRealizationContinuesFromItsCheckpoint) {
  const fs::path dir = scratch("edmd_resume");
  const fs::path ini = write(dir / "tiny.ini",
                             "[run]\nduration = 2\n[experiment]\nn_disks = 30\nsettle_time = 0.2\n"
                             "clog_time = 0.3\n"
                             "[sweep]\nengines = edmd\nsize_ratios = 0.4\nmixing_ratios = 0.25\n"
                             "realizations = 1\nbase_seed = 7\n");
  const auto plan = SweepPlan::load(ini);
  const SweepItem& item = plan->items().at(0);
  ASSERT_EQ(run_sweep_item(*plan, item, dir / "whole", nullptr), 0);
  const fs::path run = dir / "stopped" / "runs" / item.name;
  std::atomic<bool> stop{false};
  std::thread watcher([&] {
    while (!fs::exists(run / "checkpoint.cbor"))
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    stop = true;
  });
  const int first = run_sweep_item(*plan, item, dir / "stopped", &stop);
  watcher.join();
  ASSERT_EQ(first, 130);
  auto without_wall = [](const fs::path& summary) {
    nlohmann::json j = nlohmann::json::parse(slurp(summary));
    j.erase("wall_seconds");
    return j;
  };
  const fs::path whole = dir / "whole" / "runs" / item.name;
  ASSERT_LT(slurp(run / "egress.csv").size(), slurp(whole / "egress.csv").size());

  // A checkpoint of other settings (as from another clogsim) is an error: nothing is redone or cut.
  const std::string cp_bytes = slurp(run / "checkpoint.cbor"),
                    egress_cut = slurp(run / "egress.csv");
  test_support::write_checkpoint_with_settings(run / "checkpoint.cbor", cp_bytes,
                                               [](auto& s) { s["edmd"]["sleep_speed"] = 2e-3; });
  EXPECT_EQ(run_sweep_item(*plan, item, dir / "stopped", nullptr), 1);
  EXPECT_EQ(slurp(run / "egress.csv"), egress_cut);
  // So is one whose engine state has another version or another scene (29 disks): such a sweep
  // used to delete it and redo the run.
  for (int k = 0; k < 2; ++k) {
    test_support::write_changed_checkpoint(run / "checkpoint.cbor", cp_bytes, [&](auto& cp) {
      if (k == 0)
        cp["engine"]["version"] = 99;
      else
        cp["engine"]["disks"].erase(0);
    });
    EXPECT_EQ(run_sweep_item(*plan, item, dir / "stopped", nullptr), 1) << k;
    EXPECT_EQ(slurp(run / "egress.csv"), egress_cut) << k;
    EXPECT_TRUE(fs::exists(run / "checkpoint.cbor")) << k;
  }
  // One that differs only in the other engine's settings (a Box2D default changed since it was
  // written) continues, as run_state lets the realization count as the sweep's.
  test_support::write_checkpoint_with_settings(run / "checkpoint.cbor", cp_bytes,
                                               [](auto& s) { s["box2d"]["time_step"] = 5e-4; });

  ASSERT_EQ(run_sweep_item(*plan, item, dir / "stopped", nullptr), 0);
  for (const char* f : {"egress.csv", "arches.jsonl"})
    EXPECT_EQ(slurp(run / f), slurp(whole / f)) << f;
  EXPECT_EQ(without_wall(run / "summary.json"), without_wall(whole / "summary.json"));
  EXPECT_EQ(run_state(*plan, item, dir / "stopped"), RunState::kComplete);

  // Damaged: redone from scratch, same files again.
  std::ofstream(run / "checkpoint.cbor") << "not cbor";
  ASSERT_EQ(run_sweep_item(*plan, item, dir / "stopped", nullptr), 0);
  EXPECT_EQ(slurp(run / "egress.csv"), slurp(whole / "egress.csv"));
  fs::remove_all(dir);
}

// A realization that another process is running (it holds runs/<name>.lock) is left to it, and a
// folder run with other settings is kept, complete or not: neither is cleared nor redone.
TEST(Sweep, ARunningOrForeignRealizationIsLeftAlone) {
  const fs::path dir = scratch("left_alone");
  const fs::path ini = write(dir / "tiny.ini", pure_sweep("box2d", 1));
  const auto plan = SweepPlan::load(ini);
  const SweepItem& item = plan->items().at(0);
  const fs::path out = dir / "out", run = out / "runs" / item.name;
  fs::create_directories(out / "runs");
  {
    const int fd = ::open((out / "runs" / (item.name + ".lock")).c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
    EXPECT_EQ(run_sweep_item(*plan, item, out, nullptr), kLeftToAnotherProcess);
    EXPECT_FALSE(fs::exists(run)) << "a realization held by another process was started";
    close(fd);
  }
  ASSERT_EQ(run_sweep_item(*plan, item, out, nullptr), 0);
  ASSERT_EQ(run_state(*plan, item, out), RunState::kComplete);

  // As if run under another kick period: an error, and the complete run is not redone.
  std::string config = slurp(run / "config.ini");
  const auto at = config.find("kick_period = ");
  ASSERT_NE(at, std::string::npos);
  config.replace(at, config.find('\n', at) - at, "kick_period = 0.2");
  write(run / "config.ini", config);
  const std::string summary = slurp(run / "summary.json");
  ASSERT_EQ(run_state(*plan, item, out), RunState::kMismatch);
  EXPECT_EQ(run_sweep_item(*plan, item, out, nullptr), 1);
  EXPECT_EQ(slurp(run / "summary.json"), summary);
  EXPECT_EQ(slurp(run / "config.ini"), config);
  fs::remove_all(dir);
}

// A whole sweep beside another process that runs one of its realizations: it runs the rest, says
// which it left and to whom, counts it as neither done nor failed (it used to print "FAILED: exit
// status 1" and exit 1, as if the realization had broken), and exits 75; once the other has
// ended, the same command completes the sweep and exits 0.
TEST(Sweep, ASweepBesideAnotherProcessLeavesItsRealizationAndSaysSo) {
  const fs::path dir = scratch("beside");
  const fs::path ini = write(dir / "tiny.ini", pure_sweep("box2d", 2));
  const auto plan = SweepPlan::load(ini);
  const fs::path out = dir / "out", log = dir / "log";
  fs::create_directories(out / "runs");
  const std::string held = plan->items().at(0).name, other = plan->items().at(1).name;
  const int fd =
      ::open((out / "runs" / (held + ".lock")).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ(run({"sweep", ini.string(), "--out", out.string()}, log), kLeftToAnotherProcess);
  close(fd);
  const std::string said = slurp(log);
  EXPECT_EQ(said.find("FAILED"), std::string::npos) << said;
  EXPECT_NE(said.find(held + "  left to the process running it"), std::string::npos) << said;
  EXPECT_NE(said.find("0 failed or interrupted"), std::string::npos) << said;
  EXPECT_NE(said.find("1 left to other processes"), std::string::npos) << said;
  EXPECT_EQ(run_state(*plan, plan->items().at(0), out), RunState::kMissing);
  EXPECT_EQ(run_state(*plan, plan->items().at(1), out), RunState::kComplete) << other;

  EXPECT_EQ(run({"sweep", ini.string(), "--out", out.string()}, log), 0);
  EXPECT_EQ(run_state(*plan, plan->items().at(0), out), RunState::kComplete);
  fs::remove_all(dir);
}

// A stop signal arriving while write_results waits for another sweep's lock on results.csv (the
// sweep's handlers have no SA_RESTART) made flock fail with EINTR, and the sweep threw "cannot
// lock ... file system with flock" instead of waiting on and then stopping cleanly.
extern "C" void ignore_alarm(int) {}

TEST(Sweep, TheResultsLockWaitsOnThroughASignal) {
  const fs::path dir = scratch("lock_signal");
  const auto plan = SweepPlan::load(write(dir / "tiny.ini", pure_sweep("box2d", 1)));
  const fs::path out = dir / "out";
  fs::create_directories(out / "runs");
  const int fd = ::open((out / "runs" / "results.csv.lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);  // another sweep writing results.csv
  struct sigaction on_alarm {
  }, before{};
  on_alarm.sa_handler = ignore_alarm;
  sigemptyset(&on_alarm.sa_mask);
  on_alarm.sa_flags = 0;  // no SA_RESTART, as in the sweep
  ASSERT_EQ(sigaction(SIGALRM, &on_alarm, &before), 0);
  const pthread_t waiter = pthread_self();
  std::thread other([&] {
    for (int k = 0; k < 10; ++k) {  // (several: the first may come before the wait has begun)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      pthread_kill(waiter, SIGALRM);  // interrupts the wait
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    close(fd);  // the other sweep is done
  });
  std::vector<std::string> missing;
  EXPECT_NO_THROW(missing = write_results(*plan, out, false));
  other.join();
  sigaction(SIGALRM, &before, nullptr);
  EXPECT_EQ(missing.size(), 1u);
  EXPECT_TRUE(fs::exists(out / "results.csv"));
  fs::remove_all(dir);
}

// The pace of a running realization is measured between two readings of its summary, so that
// the settling before t = 0 does not count: 300 s of settling, then 10 wall s per simulated s.
TEST(Sweep, DischargePaceLeavesTheSettlingOut) {
  const SummaryReading first{1.0, 310.0}, later{5.0, 350.0};
  EXPECT_DOUBLE_EQ(discharge_pace(first, later), 10.0);
  EXPECT_GT(later.wall / later.t, 60.0);                  // what wall / t would have said
  EXPECT_TRUE(std::isnan(discharge_pace(first, first)));  // not advanced: unknown
  EXPECT_TRUE(std::isnan(discharge_pace(later, first)));  // gone back: unknown
}

// The terminal line's ETA before any realization has finished, from the running ones' pace.
TEST(Sweep, EtaFromTheRunningRealizations) {
  // Two running at 10 and 20 wall s per simulated s, 100 s of discharge: 900 s and 1600 s left.
  EXPECT_DOUBLE_EQ(eta_from_running({{10.0, 10.0}, {20.0, 20.0}}, 0, 100.0), 1600.0);
  // Three more waiting, at the mean pace of 15 s/s: 3 x 1500 s; (900 + 1600 + 4500) / 2 jobs.
  EXPECT_DOUBLE_EQ(eta_from_running({{10.0, 10.0}, {20.0, 20.0}}, 3, 100.0), 3500.0);
  // One still settling (no pace yet) counts as a job and needs its whole discharge at the mean
  // pace: (500 + 1000 + 1000 for the waiting one) / 2 jobs.
  const double unknown = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(eta_from_running({{50.0, 10.0}, {0.0, unknown}}, 1, 100.0), 2500.0 / 2.0);
  EXPECT_TRUE(std::isnan(eta_from_running({{0.0, unknown}}, 4, 100.0)));
  EXPECT_TRUE(std::isnan(eta_from_running({}, 4, 100.0)));
  EXPECT_DOUBLE_EQ(eta_from_running({{100.0, 7.0}}, 0, 100.0), 0.0);  // about to finish
}

// A run stopped before its discharge began said "Q=0.0000 /s" (0 exits in 0 s) and exit status
// 130, and had no checkpoint: it says that nothing was measured (found by a read-only audit).
TEST(Sweep, ARunStoppedInItsSettlingSaysThatNothingWasMeasured) {
  const fs::path dir = scratch("stopped_settling");
  const fs::path log = dir / "log.txt";
  // 250 disks settle for 1e6 simulated seconds here (the default 5 s take tens of wall seconds,
  // which a faster machine could shorten to below the wait): 1 s in, it is settling.
  const pid_t pid = spawn(
      {"run", "--out", (dir / "run").string(), "-q", "--set", "experiment.settle_time=1e6"}, log);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  kill(pid, SIGINT);
  EXPECT_EQ(wait_for(pid), 130);
  const std::string said = slurp(log);
  EXPECT_NE(said.find("interrupted before the discharge began (deposit or settling): nothing "
                      "measured, no checkpoint to continue from"),
            std::string::npos)
      << said;
  EXPECT_EQ(said.find("Q="), std::string::npos) << said;
  fs::remove_all(dir);
}

// What goes to standard output must arrive: `clogsim config > my.ini` on a full disk gave a cut
// file and exit status 0 (found by a read-only audit). One check in main, for every command.
TEST(Sweep, AFullStandardOutputIsAnError) {
  if (::access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no /dev/full here";
  const fs::path dir = scratch("full_stdout");
  const fs::path log = dir / "stderr.txt";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"config"}, {"--help"}, {"sweep", "--help"}}) {
    fs::remove(log);
    const pid_t pid = spawn(args, log, "/dev/full");
    const int status = wait_for(pid);
    EXPECT_EQ(status, 1) << args[0];
    EXPECT_NE(slurp(log).find("cannot write to the standard output"), std::string::npos)
        << args[0] << ": " << slurp(log);
  }
  fs::remove_all(dir);
}

TEST(Sweep, StatusTellsHowFarEveryRealizationHasGotAndWhatTheRestCosts) {
  const fs::path dir = scratch("status");
  const fs::path ini = write(dir / "tiny.ini",
                             "[run]\nduration = 2\n[experiment]\nn_disks = 30\nsettle_time = 0.5\n"
                             "[sweep]\nengines = box2d\nsize_ratios = 0.4\nmixing_ratios = 0, 0.4\n"
                             "realizations = 3\nbase_seed = 7\n");
  const fs::path out = dir / "out";
  ASSERT_EQ(run({"sweep", ini, "--out", out}, dir / "log.txt"), 0) << slurp(dir / "log.txt");
  // Stage every state: chi = 0 #0 and #2 stay done; #1 reached 0.5 s in 30 wall s (a partial
  // summary), first without a checkpoint, then with one; chi = 0.4 #0 is gone; #1 has another
  // setting in its config.ini; #2 stays done.
  const fs::path runs = out / "runs";
  auto edit_summary = [&](const std::string& name, auto change) {
    auto j = nlohmann::json::parse(slurp(runs / name / "summary.json"));
    change(j);
    write(runs / name / "summary.json", j.dump());
  };
  edit_summary("box2d_r0.4_chi0_1", [](nlohmann::json& j) {
    j["complete"] = false;
    j["duration"] = 0.5;
    j["wall_seconds"] = 30.0;
  });
  edit_summary("box2d_r0.4_chi0_0", [](nlohmann::json& j) { j["wall_seconds"] = 10.0; });
  edit_summary("box2d_r0.4_chi0_2", [](nlohmann::json& j) { j["wall_seconds"] = 20.0; });
  edit_summary("box2d_r0.4_chi0.4_2", [](nlohmann::json& j) { j["wall_seconds"] = 30.0; });
  fs::remove_all(runs / "box2d_r0.4_chi0.4_0");
  {
    std::string cfg = slurp(runs / "box2d_r0.4_chi0.4_1" / "config.ini");
    const auto at = cfg.find("settle_time = 0.5");
    ASSERT_NE(at, std::string::npos) << cfg;
    write(runs / "box2d_r0.4_chi0.4_1" / "config.ini", cfg.replace(at, 17, "settle_time = 0.7"));
  }
  const auto plan = SweepPlan::load(out / "sweep.ini");
  auto rows = sweep_status(*plan, out);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].progress, Progress::kDone);
  EXPECT_EQ(rows[1].progress, Progress::kPartialRedo);
  EXPECT_DOUBLE_EQ(rows[1].reached, 0.5);
  EXPECT_EQ(rows[3].progress, Progress::kNotStarted);
  EXPECT_EQ(rows[4].progress, Progress::kOtherSettings);
  EXPECT_NE(rows[4].why.find("settle_time"), std::string::npos) << rows[4].why;
  EXPECT_EQ(rows[5].progress, Progress::kDone);
  {  // A summary that is there but cannot be read is said so, not "starting or settling".
    const fs::path summary = runs / rows[5].name / "summary.json";
    const std::string kept = slurp(summary);
    write(summary, kept.substr(0, kept.size() / 2));
    const auto damaged = sweep_status(*plan, out);
    EXPECT_EQ(damaged[5].progress, Progress::kUnreadable);
    EXPECT_NE(status_table(damaged).find("summary unreadable: summary.json: "), std::string::npos)
        << status_table(damaged);
    write(summary, kept);
  }
  // Pace, per cell: the finished ones, 10 and 20 wall s over 2 s each at chi = 0 (7.5 s per
  // simulated second), 30 over 2 s at chi = 0.4 (15). Partial to redo (chi = 0), not started and
  // other settings (chi = 0.4): 2 x 7.5 + 2 x 2 x 15.
  EXPECT_DOUBLE_EQ(remaining_core_seconds(rows), 75.0);
  write(runs / "box2d_r0.4_chi0_1" / "checkpoint.cbor", "a checkpoint");
  rows = sweep_status(*plan, out);
  EXPECT_EQ(rows[1].progress, Progress::kPartialResumable);
  EXPECT_DOUBLE_EQ(remaining_core_seconds(rows), 1.5 * 7.5 + 60.0);  // the 1.5 s left of #1
  const std::string table = status_table(rows);
  EXPECT_NE(table.find("| box2d_r0.4_chi0_1 | partial, resumable | 0.5 of 2 | "), std::string::npos)
      << table;
  EXPECT_NE(table.find("| box2d_r0.4_chi0.4_0 | not started | - of 2 | - |"), std::string::npos)
      << table;
  EXPECT_NE(table.find("3 of 6 realizations done; 90 wall seconds"), std::string::npos) << table;
  EXPECT_NE(table.find("about 0.0198 core-hours"), std::string::npos) << table;  // 71.25 s
  // A cell with no pace of its own (none of its realizations has a summary) takes the sweep's,
  // here that of the two finished at chi = 0.
  {
    auto unstarted = rows;
    for (auto& r : unstarted)
      if (r.name.rfind("box2d_r0.4_chi0.4_", 0) == 0) {
        r.reached = r.wall = std::nan("");
        r.progress = Progress::kNotStarted;
      }
    EXPECT_DOUBLE_EQ(remaining_core_seconds(unstarted), 1.5 * 7.5 + 3 * 2.0 * 7.5);
  }
  // Box2D summaries have no energy audit, so the table says nothing of it; event-driven ones
  // (edited in here) name the realizations whose collisions added energy.
  EXPECT_EQ(table.find("Energy audit"), std::string::npos) << table;
  edit_summary("box2d_r0.4_chi0_0", [](nlohmann::json& j) { j["counters"]["energy_gains"] = 0; });
  edit_summary("box2d_r0.4_chi0_2", [](nlohmann::json& j) { j["counters"]["energy_gains"] = 3; });
  rows = sweep_status(*plan, out);
  EXPECT_EQ(rows[0].energy_gains, 0);
  EXPECT_EQ(rows[2].energy_gains, 3);
  EXPECT_EQ(rows[5].energy_gains, -1);
  EXPECT_NE(status_table(rows).find("in the 2 realizations that record it: collisions that added "
                                    "energy in box2d_r0.4_chi0_2 (3): an engine defect."),
            std::string::npos)
      << status_table(rows);
  edit_summary("box2d_r0.4_chi0_2", [](nlohmann::json& j) { j["counters"]["energy_gains"] = 0; });
  EXPECT_NE(status_table(sweep_status(*plan, out))
                .find("in the 2 realizations that record it: no collision added energy."),
            std::string::npos);
  // The builds that ran them: all by this one (chi = 0.4 #0 is gone, #1 has other settings),
  // then one summary as an older binary wrote it (no "builds") and one continued by this build.
  const std::string id = build_id();
  EXPECT_NE(status_table(rows).find("Builds (summary.json \"builds\"): " + id + " in 4.\n"),
            std::string::npos)
      << status_table(rows);
  edit_summary("box2d_r0.4_chi0_0", [](nlohmann::json& j) { j.erase("builds"); });
  edit_summary("box2d_r0.4_chi0_2", [&](nlohmann::json& j) {
    j["builds"] = nlohmann::json::array({"0123456789ab", id});
  });
  rows = sweep_status(*plan, out);
  EXPECT_EQ(rows[2].builds, (std::vector<std::string>{"0123456789ab", id}));
  EXPECT_TRUE(rows[0].builds.empty());
  const std::string builds = status_table(rows).substr(status_table(rows).find("Builds ("));
  for (const std::string& group :
       {"0123456789ab then " + id + " in 1 (continued by another build: box2d_r0.4_chi0_2)",
        " " + id + " in 2", std::string("not recorded (older binaries) in 1")})
    EXPECT_NE(builds.find(group), std::string::npos) << group << "\n" << builds;
  EXPECT_EQ(std::count(builds.begin(), builds.end(), ';'), 2) << builds;  // three groups
  // A summary whose builds cannot be read keeps its progress.
  edit_summary("box2d_r0.4_chi0_2", [&](nlohmann::json& j) { j["builds"] = 7; });
  rows = sweep_status(*plan, out);
  EXPECT_EQ(rows[2].progress, Progress::kDone);
  EXPECT_EQ(rows[2].builds, (std::vector<std::string>{"(unreadable)"}));
  // No partial with a pace and nothing finished: the cost is unknown, and said so.
  EXPECT_TRUE(std::isnan(remaining_core_seconds({})));
  // Through the command line; a folder that is not a sweep is refused.
  EXPECT_EQ(sweep_command({"--status", out.string()}), 0);
  EXPECT_THROW(sweep_command({"--status", dir.string()}), SettingsError);
  EXPECT_THROW(sweep_command({"--status", out.string(), "--merge", out.string()}), SettingsError);
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(Sweep, LogsTheProgressOfRunningRealizations) {
  const fs::path dir = scratch("log_every");
  const fs::path ini = write(dir / "tiny.ini",
                             "[run]\nduration = 60\n[experiment]\nn_disks = 30\nsettle_time = 0.5\n"
                             "[sweep]\nengines = box2d\nsize_ratios = 0.4\nmixing_ratios = 0\n"
                             "realizations = 1\nbase_seed = 7\n");
  const fs::path log = dir / "log.txt";
  ASSERT_EQ(run({"sweep", ini, "--out", dir / "out", "--log-every", "0.1"}, log), 0) << slurp(log);
  const std::string text = slurp(log);
  EXPECT_NE(text.find("0/1 done, 0 failed"), std::string::npos) << text;
  EXPECT_NE(text.find("running: box2d_r0.4_chi0_0 (t = "), std::string::npos) << text;
  // Out of the whole discharge; at the first reading of a summary the pace is not known, then the
  // wall time the rest needs at the pace since then.
  EXPECT_NE(text.find(" of 60 s, "), std::string::npos) << text;
  const auto unknown = text.find(" exits, pace not yet measured)"), known = text.find(" left)");
  EXPECT_NE(unknown, std::string::npos) << text;
  EXPECT_NE(known, std::string::npos) << text;
  EXPECT_LT(unknown, known) << text;
  // The default (600 s) says nothing during so short a sweep.
  ASSERT_EQ(run({"sweep", ini, "--out", dir / "out2"}, dir / "log2.txt"), 0);
  EXPECT_EQ(slurp(dir / "log2.txt").find("running:"), std::string::npos);
  fs::remove_all(dir);
}

// A default changed since (here: an old edmd.sleep_group) in an engine the sweep does not run does
// not stop it from resuming; in an engine it runs, it does.
TEST(Sweep, ResumesDespiteChangedSettingsOfAnotherEngine) {
  const fs::path dir = scratch("other_engine");
  const std::string tiny =
      "[run]\nduration = 0.3\n[experiment]\nn_disks = 20\nsettle_time = 0.3\n"
      "[sweep]\nsize_ratios = 0.4\nmixing_ratios = 0\nrealizations = 1\nbase_seed = 7\n";
  // As if written by a clogsim whose default sleep_group was 12345.
  auto age = [](const fs::path& ini) {
    std::string text = slurp(ini);
    const auto at = text.find("sleep_group = ");
    ASSERT_NE(at, std::string::npos) << ini;
    text.replace(at, text.find('\n', at) - at, "sleep_group = 12345");
    write(ini, text);
  };
  for (const std::string engine : {"box2d", "edmd"}) {
    const fs::path ini = write(dir / (engine + ".ini"), tiny + "engines = " + engine + "\n");
    const fs::path out = dir / engine, log = dir / (engine + ".log");
    ASSERT_EQ(run({"sweep", ini, "--out", out}, log), 0) << slurp(log);
    age(out / "sweep.ini");
    age(out / "runs" / (engine + "_r0.4_chi0_0") / "config.ini");
    const int status = run({"sweep", ini, "--out", out}, log);
    if (engine == "box2d") {
      EXPECT_EQ(status, 0) << slurp(log);
      EXPECT_NE(slurp(log).find("1 already done, 0 to run"), std::string::npos) << slurp(log);
    } else {
      EXPECT_EQ(status, 2) << slurp(log);
      EXPECT_NE(slurp(log).find("edmd.sleep_group = 12345 in its sweep.ini"), std::string::npos)
          << slurp(log);
    }
  }
  fs::remove_all(dir);
}

TEST(Sweep, MergeRefusesMixedConfigsAndListsMissingRealizations) {
  const fs::path dir = scratch("merge");
  const fs::path ini = write(dir / "one.ini",
                             "[run]\nduration = 1\n[experiment]\nsettle_time = 0.5\n[sweep]\n"
                             "engines = box2d\nsize_ratios = 0.4\nmixing_ratios = 0\n"
                             "realizations = 2\n"),
                 log = dir / "log.txt", out = dir / "out";
  ASSERT_EQ(run({"sweep", ini, "--out", out}, log), 0) << slurp(log);
  EXPECT_EQ(sweep_command({"--merge", out}), 0);

  // A run folder made with another duration is refused, naming the setting.
  const fs::path cfg = out / "runs" / "box2d_r0.4_chi0_1" / "config.ini";
  const std::string good = slurp(cfg);
  std::string bad = good;
  bad.replace(bad.find("duration = 1\n"), 13, "duration = 2\n");
  write(cfg, bad);
  const std::string e = refusal({"--merge", out});
  EXPECT_NE(e.find("box2d_r0.4_chi0_1 was run with another config than the sweep's (run.duration"),
            std::string::npos)
      << e;
  write(cfg, good);

  // A plain file in the place of a run folder is kept and named, not deleted and redone.
  const fs::path run1 = out / "runs" / "box2d_r0.4_chi0_1";
  fs::rename(run1, dir / "kept");
  write(run1, "a file of its own");
  EXPECT_NE(refusal({"--merge", out}).find("it is not a folder"), std::string::npos);
  EXPECT_NE(run({"sweep", ini, "--out", out}, log), 0);
  EXPECT_EQ(slurp(run1), "a file of its own");
  fs::remove(run1);
  fs::rename(dir / "kept", run1);

  // A folder that is not part of the sweep is refused.
  fs::create_directories(out / "runs" / "box2d_r0.4_chi0.2_0");
  EXPECT_NE(refusal({"--merge", out}).find("is not a realization of the sweep"), std::string::npos);
  fs::remove_all(out / "runs" / "box2d_r0.4_chi0.2_0");

  // A missing realization: status 1, listed, and results.csv keeps the others.
  fs::remove_all(out / "runs" / "box2d_r0.4_chi0_0");
  EXPECT_EQ(sweep_command({"--merge", out}), 1);
  const std::string csv = slurp(out / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2) << csv;
  EXPECT_NE(csv.find("box2d,0.4,0,1,"), std::string::npos) << csv;
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace clogsim
