// `clogsim clog-survival`: a clogged state set up again and kicked, on both engines. Checked on
// staged states with known answers: an unsupported disk over the aperture leaves at the free-fall
// time, a trial shorter than any fall holds with the kicks counted, and bad run folders are
// refused with a sentence.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/settings.hpp"
#include "tests/support/files.hpp"
#include "tools/commands.hpp"
#include "tools/configuration.hpp"

namespace clogsim {
namespace {

namespace fs = std::filesystem;

constexpr int kDisks = 12;
constexpr double kRadius = 0.065;  // the paper's original disks; the pure system

// A run folder with the configuration of `kDisks` pure disks and one removed arch whose state
// has disk 0 at (x0, y0) and the others in two rows high in the silo.
fs::path staged_run(const std::string& name, double x0, double y0, double radius0 = kRadius) {
  const fs::path dir = fs::temp_directory_path() / ("clogsim_clog_survival_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  Configuration config;
  config.registry.set("experiment.n_disks", std::to_string(kDisks));
  config.registry.set("experiment.mixing_ratio", "0");
  config.registry.set("run.seed", "7");
  std::ofstream(dir / "config.ini") << config.registry.to_ini();
  nlohmann::json all = nlohmann::json::array();
  for (int i = 0; i < kDisks; ++i) {
    const bool first = i == 0;
    all.push_back({{"id", i},
                   {"species", "original"},
                   {"x", first ? x0 : -0.35 + 0.14 * ((i - 1) % 6)},
                   {"y", first ? y0 : 5.0 + 0.14 * ((i - 1) / 6)},
                   {"radius", first ? radius0 : kRadius}});
  }
  const nlohmann::json arch = nlohmann::json::array({{{"id", 0}}});  // disk 0 stands for the arch
  const nlohmann::json rec{{"index", 0},    {"time", 12.5}, {"found", true},
                           {"disks", arch}, {"n_added", 0}, {"all", all}};
  std::ofstream(dir / "arches.jsonl")
      << nlohmann::json{{"index", 0}, {"found", false}}.dump() << "\n"
      << rec.dump() << "\n";
  return dir;
}

struct Row {
  std::string outcome;
  double time;
  long kicks;
  double drift;
  double moved;
};

std::vector<Row> run_trials(std::vector<std::string> args) {
  const int status = clog_survival_command(args);
  EXPECT_EQ(status, 0);
  const fs::path out = args.at(std::find(args.begin(), args.end(), "--out") - args.begin() + 1);
  std::ifstream in(out);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "arch,trial,kick_seed,arch_disks,n_added,weak,outcome,time,kicks,drift,moved,"
            "wall_seconds");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<std::string> f;
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    EXPECT_EQ(f.size(), 12u) << line;
    if (f.size() == 12)
      rows.push_back({f[6], std::stod(f[7]), std::stol(f[8]), std::stod(f[9]), std::stod(f[10])});
  }
  return rows;
}

const char* kEngines[] = {"edmd", "box2d"};

TEST(ClogSurvival, AnUnsupportedDiskOverTheApertureLeavesAtTheFreeFallTime) {
  const double h = 0.03;  // centre height above the exit line: falls out before the first kick
  const double t_fall = std::sqrt(2.0 * h / 9.8);
  const fs::path dir = staged_run("fall", 0.0, h);
  for (const char* engine : kEngines) {
    const auto rows = run_trials(
        {dir.string(), "--engine", engine, "--trials", "2", "--out", (dir / "o.csv").string()});
    ASSERT_EQ(rows.size(), 2u) << engine;
    for (const Row& r : rows) {
      EXPECT_EQ(r.outcome, "broke") << engine;
      EXPECT_EQ(r.kicks, 0) << engine;
      // Exact on the event-driven engine; the time-stepped one sees the exit at the end of the
      // step in which it happens (1 ms steps), with its first-order integrator's lag.
      const bool exact = std::string(engine) == "edmd";
      EXPECT_NEAR(r.time, t_fall, exact ? 1e-12 : 2.5e-3) << engine;
      // The "arch" (disk 0) has fallen h when its centre crosses the exit line; Box2D reports
      // the end of that step, at most one step of 0.8 m/s later.
      EXPECT_NEAR(r.drift, exact ? h : h + 0.4e-3, exact ? 1e-12 : 0.5e-3) << engine;
    }
  }
}

TEST(ClogSurvival, AStateThatCannotEmptyInTheTrialHoldsThroughItsKicks) {
  // Disk 0 high on the axis: a 1.5 m fall takes 0.55 s, longer than the 0.25 s trial.
  const fs::path dir = staged_run("hold", 0.0, 1.5);
  for (const char* engine : kEngines) {
    const auto rows = run_trials(
        {dir.string(), "--engine", engine, "--for", "0.25", "--out", (dir / "o.csv").string()});
    ASSERT_EQ(rows.size(), 1u) << engine;
    EXPECT_EQ(rows[0].outcome, "held") << engine;
    EXPECT_DOUBLE_EQ(rows[0].time, 0.25) << engine;
    EXPECT_EQ(rows[0].kicks, 2) << engine;  // at 0.1 and 0.2 s
  }
}

TEST(ClogSurvival, TheSameSeedGivesTheSameTrials) {
  const fs::path dir = staged_run("same", 0.05, 0.6);
  auto csv_without_wall = [&](const std::string& engine) {
    run_trials({dir.string(), "--engine", engine, "--for", "0.5", "--trials", "2", "--out",
                (dir / "o.csv").string()});
    std::ifstream in(dir / "o.csv");
    std::string text, line;
    while (std::getline(in, line)) text += line.substr(0, line.rfind(',')) + "\n";
    return text;
  };
  for (const char* engine : kEngines) {
    const std::string a = csv_without_wall(engine);
    EXPECT_EQ(a, csv_without_wall(engine)) << engine;
    // Two trials of one state have different kick seeds (the third column).
    std::stringstream ss(a);
    std::vector<std::string> seeds;
    for (std::string line; std::getline(ss, line);) {
      std::stringstream fields(line);
      std::string f;
      for (int k = 0; k < 3; ++k) std::getline(fields, f, ',');
      seeds.push_back(f);
    }
    ASSERT_EQ(seeds.size(), 3u) << engine;
    EXPECT_NE(seeds[1], seeds[2]) << engine;
  }
}

std::string refusal(std::vector<std::string> args) {
  try {
    clog_survival_command(args);
  } catch (const SettingsError& e) {
    return e.what();
  }
  return "ACCEPTED";
}

TEST(ClogSurvival, RefusesWhatItCannotSetUp) {
  const fs::path dir = staged_run("bad", 0.0, 1.0);
  const std::string out = (dir / "o.csv").string();
  EXPECT_NE(refusal({(dir / "nowhere").string()}).find("is not a run folder"), std::string::npos);
  EXPECT_NE(refusal({dir.string(), "--arches", "3", "--out", out}).find("has no removed arch 3"),
            std::string::npos);
  EXPECT_NE(refusal({dir.string(), "--arches", "x", "--out", out}).find("expected arch indices"),
            std::string::npos);
  EXPECT_NE(refusal({dir.string(), "--for", "0", "--out", out}).find("--for must be"),
            std::string::npos);
  // The same arch twice ran its trials twice and counted them twice.
  EXPECT_NE(refusal({dir.string(), "--arches", "0,0", "--out", out})
                .find("--arches '0,0' names arch 0 more than once"),
            std::string::npos);
  // Only the engines' settings: --set silo.width=0.5 put a clog of a 1 m silo into a 0.5 m one.
  for (const std::string set :
       {"silo.width=0.5", "material.friction=0.1", "experiment.n_disks=3", "run.seed=4"})
    EXPECT_NE(refusal({dir.string(), "--set", set, "--out", out})
                  .find("--set " + set + " would change the run whose clogs are replayed"),
              std::string::npos)
        << set;
  // A negative seed was taken as 2^64 - 2 (program_options' reading), as run.seed is not.
  EXPECT_NE(refusal({dir.string(), "--seed", "-2", "--out", out})
                .find("--seed = '-2' is not a whole number in [0, 2^64)"),
            std::string::npos);
  // A state from another configuration (a disk of another size).
  const fs::path other = staged_run("bad_radius", 0.0, 1.0, 0.05);
  EXPECT_NE(refusal({other.string(), "--out", out}).find("has radius"), std::string::npos);
  // A record without the fields of clogsim's arches.
  const fs::path foreign = staged_run("foreign", 0.0, 1.0);
  std::ofstream(foreign / "arches.jsonl") << "{\"index\": 0, \"found\": true}\n";
  EXPECT_NE(refusal({foreign.string(), "--out", out}).find("line 1 is not an arch record"),
            std::string::npos);
  // A line of JSON that is no object, and disk ids that are no whole numbers of the run's
  // range (read as disk 0 and disk 3 by a narrowing get<int>), are refused naming the line.
  std::ofstream(foreign / "arches.jsonl") << "[1, 2]\n";
  EXPECT_NE(refusal({foreign.string(), "--out", out})
                .find("line 1 is not an arch record of clogsim (a JSON array, not an object)"),
            std::string::npos);
  for (const std::string bad : {"4294967296", "3.7", "-1", "\"0\""}) {
    std::string text = test_support::slurp(dir / "arches.jsonl");
    const std::string arch = "\"disks\":[{\"id\":0}]";
    ASSERT_NE(text.find(arch), std::string::npos) << text;
    text.replace(text.find(arch), arch.size(), "\"disks\":[{\"id\":" + bad + "}]");
    std::ofstream(foreign / "arches.jsonl") << text;
    EXPECT_NE(refusal({foreign.string(), "--out", out})
                  .find("line 2: arch disk " + bad + " is not a disk of the run's configuration"),
              std::string::npos)
        << bad;
  }
  // A line cut short (a run killed while writing).
  std::ofstream(dir / "arches.jsonl", std::ios::app) << "{\"index\": 1, \"fou";
  EXPECT_NE(refusal({dir.string(), "--out", out}).find("line 3 is not JSON"), std::string::npos);
  // Overlapping disks: the event-driven engine cannot start from them (Box2D can).
  const fs::path overlap = staged_run("overlap", -0.33, 5.0);
  EXPECT_NE(refusal({overlap.string(), "--engine", "edmd", "--out", out}).find("overlap"),
            std::string::npos);
}

TEST(ClogSurvival, SeparatesOverlappingDisksForTheEventDrivenEngine) {
  // Disk 0 1 cm into disk 1 from below (disk 1's other neighbours 1 and 0.5 cm away): each moves
  // half the overlap along the line of centres, and nothing else moves.
  const fs::path dir = staged_run("separate", -0.35, 5.0 - 0.12);
  const auto rows = run_trials({dir.string(), "--engine", "edmd", "--separate", "--for", "0.05",
                                "--out", (dir / "o.csv").string()});
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].outcome, "held");
  EXPECT_NEAR(rows[0].moved, 0.005, 1e-8);
  const fs::path apart = staged_run("apart", 0.0, 1.0);
  const auto none = run_trials({apart.string(), "--engine", "edmd", "--separate", "--for", "0.05",
                                "--out", (apart / "o.csv").string()});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].moved, 0.0);
}

// A Box2D run's walls act box2d.edge_radius beyond their segments: its clogs set up on walls of
// another skin (the event-driven engine's, none) are not the same clogs, and the command says so.
TEST(ClogSurvival, WarnsWhenTheTrialsWallsHaveAnotherSkinThanTheRuns) {
  const fs::path dir = staged_run("skin", 0.0, 1.0);
  Configuration config;
  config.registry.load_ini(dir / "config.ini");
  config.registry.set("run.engine", "box2d");
  std::ofstream(dir / "config.ini") << config.registry.to_ini();
  auto warning = [&](std::vector<std::string> args) {
    args.insert(args.end(), {"--for", "0.05", "--out", (dir / "o.csv").string()});
    args.insert(args.begin(), dir.string());
    testing::internal::CaptureStderr();
    run_trials(args);
    return testing::internal::GetCapturedStderr();
  };
  const std::string to_edmd = warning({"--engine", "edmd"});
  EXPECT_NE(to_edmd.find("the run's walls acted 0.01 m beyond their segments"), std::string::npos)
      << to_edmd;
  EXPECT_NE(to_edmd.find("the trial's act 0 m"), std::string::npos) << to_edmd;
  EXPECT_EQ(warning({}).find("warning"), std::string::npos);  // on Box2D, its own skin
  EXPECT_NE(warning({"--set", "box2d.edge_radius=0.005"}).find("the trial's act 0.005 m"),
            std::string::npos);
}

}  // namespace
}  // namespace clogsim
