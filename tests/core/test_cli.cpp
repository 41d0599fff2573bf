// The command line: every bad input is refused before the run with one sentence naming the
// setting, the value and what is allowed; the same seed gives byte-identical output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/settings.hpp"
#include "tests/support/files.hpp"
#include "tools/commands.hpp"
#include "tools/configuration.hpp"

namespace clogsim {
namespace {

namespace fs = std::filesystem;

// `tag` names the output folder: a test whose run may be accepted needs one of its own, since the
// tests run in parallel and each clears its folder first.
std::string refusal(std::vector<std::string> args, const std::string& tag = "refused") {
  const fs::path out = fs::temp_directory_path() / ("clogsim_cli_" + tag);
  fs::remove_all(out);
  args.push_back("--out");
  args.push_back(out.string());
  args.push_back("--quiet");
  try {
    run_command(args);
  } catch (const SettingsError& e) {
    EXPECT_FALSE(fs::exists(out / "egress.csv")) << "a refused run started anyway";
    return e.what();
  }
  return "ACCEPTED";
}

void expect_refused(std::vector<std::string> args, const std::string& words) {
  const std::string e = refusal(args);
  EXPECT_NE(e.find(words), std::string::npos) << "got: " << e;
}

TEST(BadInput, SizeRatioOutsideZeroOne) {
  expect_refused({"--r", "0"}, "experiment.size_ratio = 0 is outside the allowed range (0, 1]");
  expect_refused({"--r", "1.2"}, "experiment.size_ratio = 1.2 is outside the allowed range (0, 1]");
  expect_refused({"--r", "-0.3"}, "outside the allowed range (0, 1]");
  // Small disks below 1e-6 of the container (6.36 m high): beyond the engines' resolution.
  expect_refused({"--r", "1e-5", "--chi", "0.4"},
                 "experiment.size_ratio = 1e-05: disks of radius 6.5e-07 m in a container of "
                 "6.36 m are beyond the resolution of the engines");
}

TEST(BadInput, MixingRatioOutsideZeroOne) {
  expect_refused({"--chi", "1"}, "experiment.mixing_ratio = 1 is outside the allowed range [0, 1)");
  expect_refused({"--chi", "-0.1"}, "experiment.mixing_ratio = -0.1 is outside");
}

TEST(BadInput, NonNumbers) {
  expect_refused({"--r", "half"}, "experiment.size_ratio = 'half' is not a finite number");
  expect_refused({"--seed", "x1"}, "run.seed = 'x1' is not a whole number");
  expect_refused({"--set", "experiment.kick_period=0.1s"},
                 "experiment.kick_period = '0.1s' is not a finite number");
}

TEST(BadInput, UnknownKeysSuggestTheNearestName) {
  expect_refused({"--set", "experiment.n_disk=10"},
                 "unknown setting 'experiment.n_disk' (did you mean 'experiment.n_disks'?)");
  expect_refused({"--set", "box2d.velocity_iteration=10"},
                 "did you mean 'box2d.velocity_iterations'");
  expect_refused({"--set", "no_equals_sign"}, "is not of the form section.key=value");
}

// Kick and clog clocks below a microsecond would hang the run (at 1e-300 s, t + period == t).
TEST(BadInput, KickPeriodAndClogTimeBelowAMicrosecond) {
  expect_refused({"--set", "experiment.kick_period=1e-300"},
                 "experiment.kick_period = 1e-300 is outside the allowed range [1e-06, 1e+09] s");
  expect_refused({"--set", "experiment.clog_time=1e-7"},
                 "experiment.clog_time = 1e-7 is outside the allowed range [1e-06, 1e+09] s");
}

// At 1e-300 s every frame fell at t = 0: the run hung, writing frames.
TEST(BadInput, FramesCloserThanAMicrosecond) {
  expect_refused({"--frames", "1e-300"}, "run.frames = 1e-300 s: frames must be at least 1e-06 s");
}

// A Box2D step of 1e-300 s overflowed the step count: "simulated" 0.5 s in which nothing moved.
TEST(BadInput, Box2DTimeStepBelowAMicrosecond) {
  expect_refused({"--engine", "box2d", "--set", "box2d.time_step=1e-300"},
                 "box2d.time_step = 1e-300 is outside the allowed range [1e-06, 1] s");
}

// A lift of 1e300 m/s overflowed Walton's rule (NaN velocities); one above wake_speed would wake
// every sleeper a lifted disk lands on again.
TEST(BadInput, LiftSpeedBelowLightAndWakeSpeed) {
  expect_refused({"--set", "edmd.lift_speed=1e300"},
                 "edmd.lift_speed = 1e300 is outside the allowed range [0, 299792458) m/s");
  expect_refused({"--set", "edmd.lift_speed=0.05"},
                 "edmd.lift_speed = 0.05 is above edmd.wake_speed = 0.01");
  // Numbers in messages as they were given, not in %f (a 300-digit number for 1e300).
  expect_refused({"--set", "edmd.sleep_speed=1e300"},
                 "edmd.wake_speed = 0.01 is below edmd.sleep_speed = 1e+300");
  // With sleeping off, wake_speed does nothing, and so does not bound the lift.
  EXPECT_EQ(refusal({"--set", "edmd.lift_speed=0.05", "--set", "edmd.sleep_speed=0", "--set",
                     "experiment.n_disks=10", "--set", "experiment.settle_time=0.1", "--chi", "0",
                     "--duration", "0.1"},
                    "lift_accepted"),
            "ACCEPTED");
}

// Kicks of 1e9 N s, or the default kick on disks of 1e-300 kg/m^2, gave speeds beyond light's:
// the run stalled after the first kick.
TEST(BadInput, KicksFasterThanLight) {
  expect_refused({"--set", "experiment.kick_max_impulse=1e9"},
                 "experiment.kick_max_impulse = 1e+09 N s: a kick would give the lightest disk "
                 "(0.00212372 kg) up to 9.41745e+11 m/s, faster than light");
  expect_refused({"--set", "experiment.areal_density=1e-300"}, "m/s, faster than light");
}

// With a Box2D step of 1 s, the kicks of a 0.5 s run (one every 0.1 s) merged into one, and the
// run lasted 0.9 s.
TEST(BadInput, Box2DTimeStepLongerThanTheKickPeriod) {
  expect_refused({"--engine", "box2d", "--set", "box2d.time_step=1"},
                 "box2d.time_step = 1 s is longer than experiment.kick_period = 0.1 s");
  // A duration between two grid points ran to the next one (0.0015 s became 0.002 s).
  expect_refused({"--engine", "box2d", "--duration", "0.0015"},
                 "run.duration = 0.0015 s is not a whole number of Box2D steps (box2d.time_step = "
                 "0.001 s): the run would end at 0.002 s");
  // The clog time too: at 1e-6 s one frozen state was found clogged 250226 times in a 0.5 s run.
  expect_refused({"--engine", "box2d", "--set", "experiment.clog_time=1e-06"},
                 "box2d.time_step = 0.001 s is longer than experiment.clog_time = 1e-06 s");
  // The step is Box2D's: it does not bound an EDMD run.
  EXPECT_EQ(refusal({"--set", "box2d.time_step=1", "--set", "experiment.n_disks=10", "--set",
                     "experiment.settle_time=0.1", "--chi", "0", "--duration", "0.1"},
                    "box2d_step_accepted"),
            "ACCEPTED");
}

// A gap of 1 m beside disks in a silo 1 m wide put the re-injected disks outside it.
TEST(BadInput, ReinjectionGapWiderThanTheSilo) {
  expect_refused({"--set", "experiment.reinjection_gap=1"},
                 "experiment.reinjection_gap = 1 m leaves no room for a re-injected disk");
  // Below the top: in a silo whose straight part is 0.24 m high the height binds (0.24 - 0.065 m).
  for (const char* mode : {"column", "top"})
    expect_refused(
        {"--set", std::string("experiment.reinjection=") + mode, "--set", "silo.total_height=1.6",
         "--set", "experiment.n_disks=10", "--set", "experiment.reinjection_gap=0.2"},
        "it must be below 0.175 m");
}

// Running again into the folder of a finished run replaced its files without a word.
TEST(BadInput, AFolderThatHoldsARunIsNotOverwritten) {
  const fs::path out = fs::temp_directory_path() / "clogsim_cli_holds_a_run";
  fs::remove_all(out);
  const std::vector<std::string> args{"--engine",   "box2d",
                                      "--set",      "experiment.n_disks=10",
                                      "--set",      "experiment.settle_time=0.1",
                                      "--chi",      "0",
                                      "--duration", "0.2",
                                      "--out",      out.string(),
                                      "--quiet"};
  ASSERT_EQ(run_command(args), 0);
  const std::string summary = test_support::slurp(out / "summary.json");
  try {
    run_command(args);
    ADD_FAILURE() << "ran again into " << out;
  } catch (const SettingsError& e) {
    // (a Box2D run has no checkpoint: --resume is not offered)
    EXPECT_NE(std::string(e.what()).find("already holds a run (config.ini): give another folder "
                                         "or remove this one"),
              std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find("--resume"), std::string::npos) << e.what();
  }
  std::ofstream(out / "checkpoint.cbor") << "x";  // (what an unfinished edmd run leaves)
  try {
    run_command(args);
    ADD_FAILURE() << "ran again into " << out;
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find(", or continue it from its checkpoint with --resume " +
                                         out.string()),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(test_support::slurp(out / "summary.json"), summary);
  fs::remove_all(out);
}

// chi < 1 with few disks could still round to no original disk (chi = 0.98, 20 disks: Q_tilde = 0
// for want of any), and chi > 0 to no added one (a pure run reported as mixed).
TEST(BadInput, MixingRatioThatLeavesASpeciesEmpty) {
  expect_refused({"--chi", "0.98", "--set", "experiment.n_disks=20"},
                 "experiment.mixing_ratio = 0.98 with experiment.n_disks = 20 leaves no original "
                 "disk (N_a = round(chi N) = 20)");
  expect_refused({"--chi", "0.5", "--set", "experiment.n_disks=1"}, "leaves no original disk");
  expect_refused({"--chi", "0.02", "--set", "experiment.n_disks=20"},
                 "experiment.mixing_ratio = 0.02 with experiment.n_disks = 20 gives no added disk");
}

// An aperture no disk can pass, the walls' skin included, ran to Q = 0: a Box2D skin of 0.5 m
// (only an overlap warning), of 0.09 m (not a word: 2 x (0.1495 - 0.09) = 0.119 m < 0.13 m), or no
// skin and a half-width of 0.05 m on either engine.
TEST(BadInput, AnApertureNoDiskCanPass) {
  expect_refused({"--engine", "box2d", "--set", "box2d.edge_radius=0.5"},
                 "the aperture lets no disk through: 2 x (silo.aperture_half_width = 0.1495 m - "
                 "box2d.edge_radius = 0.5 m)");
  expect_refused({"--engine", "box2d", "--chi", "0", "--set", "box2d.edge_radius=0.09"},
                 "is not wider than the smallest disk's diameter, 0.13 m");
  expect_refused({"--chi", "0", "--set", "silo.aperture_half_width=0.05"},
                 "2 x (silo.aperture_half_width = 0.05 m) = 0.1 m is not wider than the smallest "
                 "disk's diameter, 0.13 m");
  // The small disks (r = 0.4: 0.052 m) pass where the large would not: accepted.
  EXPECT_EQ(refusal({"--set", "silo.aperture_half_width=0.05", "--set", "experiment.n_disks=10",
                     "--set", "experiment.settle_time=0.1", "--duration", "0.1"},
                    "narrow_aperture"),
            "ACCEPTED");
}

// A folder given as the config file was read as an empty file: the run went ahead on the defaults.
TEST(BadInput, AFolderAsTheConfigFile) {
  const fs::path dir = fs::temp_directory_path() / "clogsim_cli_config_folder";
  fs::create_directories(dir);
  expect_refused({dir.string()}, "config file '" + dir.string() + "' is a folder, not a file");
  fs::remove_all(dir);
  // Nor is a file that is no text (run /dev/zero ran the default experiment): refused at its
  // first NUL byte, so that an endless device ends at once.
  const fs::path binary = fs::temp_directory_path() / "clogsim_cli_config_binary.ini";
  test_support::write(binary, std::string("[run]\nseed = 3\n\0\0\0", 18));
  expect_refused({binary.string()},
                 "config file '" + binary.string() + "' holds a NUL byte: not a text file");
  if (fs::exists("/dev/zero"))
    expect_refused({"/dev/zero"}, "config file '/dev/zero' holds a NUL byte");
  fs::remove(binary);
}

TEST(BadInput, NonPositiveDuration) {
  expect_refused({"--duration", "0"}, "run.duration = 0 is outside the allowed range (0, ");
  expect_refused({"--duration", "-5"}, "run.duration = -5 is outside");
}

TEST(BadInput, ApertureWiderThanTheSilo) {
  expect_refused({"--set", "silo.aperture_half_width=0.6"},
                 "silo.aperture_half_width = 0.6 m is not narrower than the silo");
}

TEST(BadInput, DisksThatCannotFit) {
  expect_refused({"--set", "experiment.n_disks=400"}, "experiment.n_disks = 400: only");
  expect_refused({"--set", "experiment.original_radius=0.6"}, "does not fit in a silo of width");
}

TEST(BadInput, UnwritableOutputFolder) {
  const fs::path file = fs::temp_directory_path() / "clogsim_cli_a_file";
  std::ofstream(file) << "x";
  try {
    run_command({"--out", (file / "sub").string(), "--quiet"});
    ADD_FAILURE() << "accepted an output folder below a file";
  } catch (const SettingsError& e) {
    EXPECT_NE(
        std::string(e.what()).find("run.out = '" + (file / "sub").string() + "' cannot be created"),
        std::string::npos)
        << e.what();
  }
  fs::remove(file);
  // A name the file system refuses: it gave the raw "filesystem error: status: File name too
  // long" (rc 1) before the folder was made through the same check.
  const fs::path too_long = fs::temp_directory_path() / std::string(300, 'a');
  try {
    run_command({"--out", too_long.string(), "--quiet"});
    ADD_FAILURE() << "accepted a 300-character folder name";
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("' cannot be created: File name too long"),
              std::string::npos)
        << e.what();
  }
}

// The commands that read a folder given on the command line: a name the file system cannot look
// up gave the raw "filesystem error: status: File name too long" (rc 1) before path_exists.
TEST(BadInput, FolderNamesTheSystemCannotLookUp) {
  const std::string too_long = (fs::temp_directory_path() / std::string(300, 'a')).string();
  const std::vector<std::vector<std::string>> commands = {
      {"run", "--resume", too_long},
      {"sweep", "--status", too_long},
      {"sweep", "--merge", too_long},
      {"clog-survival", too_long},
      {"arch-finder", too_long, "--tolerance", "1e-3"}};
  for (const auto& command : commands) {
    const std::vector<std::string> args(command.begin() + 1, command.end());
    try {
      if (command[0] == "run") run_command(args);
      if (command[0] == "sweep") sweep_command(args);
      if (command[0] == "clog-survival") clog_survival_command(args);
      if (command[0] == "arch-finder") arch_finder_command(args);
      ADD_FAILURE() << command[0] << " " << command[1] << ": accepted a 300-character name";
    } catch (const SettingsError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(too_long), std::string::npos) << command[0] << ": " << what;
      EXPECT_NE(what.find(": File name too long"), std::string::npos) << command[0] << ": " << what;
    }
  }
}

TEST(BadInput, BadEngineAndMissingConfig) {
  expect_refused({"--engine", "lammps"}, "run.engine = 'lammps' is not allowed: one of box2d edmd");
  expect_refused({"/nonexistent/clogsim.ini"},
                 "cannot read config file '/nonexistent/clogsim.ini'");
}

using test_support::slurp;

std::string egress_of(const std::string& seed, const std::string& tag) {
  const fs::path out = fs::temp_directory_path() / ("clogsim_cli_det_" + tag);
  fs::remove_all(out);
  EXPECT_EQ(run_command({"--engine", "box2d", "--chi", "0.2", "--duration", "2", "--seed", seed,
                         "--set", "experiment.settle_time=1.5", "--out", out.string(), "--quiet"}),
            0);
  EXPECT_TRUE(fs::exists(out / "config.ini"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "arches.jsonl"));
  return slurp(out / "egress.csv");
}

TEST(BadInput, SettingsOfTheOtherEngineAreFound) {
  // run and simulate warn about these: a box2d.* setting does nothing on an edmd run (the
  // default engine) and an edmd.* one nothing on a box2d run.
  const std::vector<std::string> sets = {"box2d.time_step=1e-4", "edmd.tc=1e-6",
                                         "experiment.gravity=9.81",
                                         " box2d .velocity_iterations=9"};
  EXPECT_EQ(other_engine_assignments(sets, "edmd"),
            (std::vector<std::string>{"box2d.time_step=1e-4", " box2d .velocity_iterations=9"}));
  EXPECT_EQ(other_engine_assignments(sets, "box2d"), std::vector<std::string>{"edmd.tc=1e-6"});
  EXPECT_TRUE(other_engine_assignments({"run.seed=3"}, "edmd").empty());
}

// Sleeping that outruns the kicks is allowed (it is a sensitivity test) but warned about: at
// edmd.sleep_speed = 1e-2 m/s, above the 2 x 5e-5 N s / 0.01327 kg = 7.53e-3 m/s that the
// individual and global kicks can give an original disk, the pure pile froze for 100 s.
TEST(Warnings, SleepingThatOutrunsTheKicks) {
  auto warning = [](const std::vector<std::string>& sets) {
    Configuration c;
    for (const auto& s : sets) c.registry.set_assignment(s);
    return sleep_outruns_kicks_warning(c);
  };
  EXPECT_EQ(warning({}), "");  // the default, 1e-3 m/s
  EXPECT_EQ(warning({"edmd.sleep_speed=7.5e-3"}), "");
  const std::string w = warning({"edmd.sleep_speed=7.6e-3"});
  EXPECT_NE(w.find("edmd.sleep_speed = 0.0076 m/s"), std::string::npos) << w;
  EXPECT_NE(w.find("0.00753"), std::string::npos) << w;
  // Without the global kick the largest change is half; without sleeping or on Box2D, none.
  EXPECT_NE(warning({"edmd.sleep_speed=4e-3", "experiment.global_kick=false"}), "");
  EXPECT_EQ(warning({"edmd.sleep_speed=3.7e-3", "experiment.global_kick=false"}), "");
  EXPECT_EQ(warning({"edmd.sleep_speed=1e-2", "run.engine=box2d"}), "");
  // No sleeping (sleep_speed 0; no weight to support without gravity) or no kicks: no warning.
  EXPECT_EQ(warning({"edmd.sleep_speed=0", "experiment.kick_max_impulse=1e-9"}), "");
  EXPECT_NE(warning({"edmd.sleep_speed=1e-3", "experiment.kick_max_impulse=1e-9"}), "");
  EXPECT_EQ(warning({"edmd.sleep_speed=1e-2", "experiment.gravity=0"}), "");
  EXPECT_EQ(warning({"experiment.kick_max_impulse=0"}), "");
  // Heavier disks get less from the same impulse.
  EXPECT_NE(warning({"experiment.areal_density=10"}), "");
}

// The integrity checks run at every whole simulated second and at every clog; the last stretch
// of a run, and all of one shorter than a second, was not checked. A lift of 1000 m/s (allowed
// with sleeping off) throws the disks kilometres above the silo within the first 0.5 s.
TEST(Integrity, TheLastStretchOfARunIsChecked) {
  const fs::path out = fs::temp_directory_path() / "clogsim_cli_last_stretch";
  fs::remove_all(out);
  EXPECT_EQ(
      run_command({"--set", "edmd.lift_speed=1000", "--set", "edmd.sleep_speed=0", "--set",
                   "experiment.n_disks=10", "--set", "experiment.settle_time=0.1", "--chi", "0",
                   "--duration", "0.5", "--seed", "3", "--out", out.string(), "--quiet"}),
      0);
  const nlohmann::json s = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(s["integrity"]["max_outside"].get<int>(), 10) << s["integrity"];
}

TEST(Determinism, SameSeedSameEgressDifferentSeedDifferentRun) {
  const std::string a = egress_of("11", "a"), b = egress_of("11", "b"), c = egress_of("12", "c");
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 2) << "too few exits to compare: " << a;
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace clogsim
