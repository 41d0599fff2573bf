// Experiment::resume with EdmdEngine::restore_state: a run that is stopped at one of its
// checkpoints (every simulated second) and continued in a fresh Experiment and engine gives the
// exits, arch removals and result of the run that went on, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "core/experiment.hpp"
#include "events/edmd_engine.hpp"

namespace clogsim {
namespace {

struct Checkpoint {
  nlohmann::json experiment;
  std::vector<std::uint8_t> engine;  // CBOR, as a file would hold it
};

struct Recorder final : ExperimentObserver {
  const EdmdEngine* engine = nullptr;
  std::vector<ExitRecord> exits;
  std::vector<ArchRecord> arches;
  std::vector<Checkpoint> checkpoints;
  void on_exit(const ExitRecord& e) override { exits.push_back(e); }
  void on_arch(const ArchRecord& a) override { arches.push_back(a); }
  void on_checkpoint(const ExperimentState& s) override {
    checkpoints.push_back({to_json(s), nlohmann::json::to_cbor(engine->save_state())});
  }
};

ExperimentSettings small_silo() {
  ExperimentSettings s;
  s.n_disks = 30;
  s.mixing_ratio = 0.25;
  s.settle_time = 0.2;
  s.clog_time = 0.3;  // so that arches are removed within the run
  return s;
}

void expect_same(const ExitRecord& a, const ExitRecord& b) {
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.id, b.id);
}

// Runs `settings` for 3 s, then again from each checkpoint; *out is the whole run's result.
// arch_after_each_stop: the run removes an arch after 2 s (so each continuation redoes one).
void expect_resumed_runs_match(const ExperimentSettings& settings, bool arch_after_each_stop,
                               ExperimentResult* out, std::uint64_t seed = 11) {
  const double duration = 3.0;
  Experiment ex(settings, seed);
  EdmdEngine engine(ex.scene(), EdmdSettings{});
  Recorder whole;
  whole.engine = &engine;
  const ExperimentResult full = ex.run(engine, duration, whole);
  *out = full;
  ASSERT_EQ(whole.checkpoints.size(), 2u);  // at 1 and 2 s (none at the end)
  EXPECT_GT(full.exits_original + full.exits_added, 10);
  EXPECT_GT(full.arches_removed + full.arches_not_found, 0);

  for (int k : {0, 1}) {  // continue from t = 1 s and from t = 2 s
    const ExperimentState state = experiment_state_from_json(whole.checkpoints[k].experiment);
    Experiment again(settings, seed);
    EdmdEngine restored(again.scene(), EdmdSettings{});
    restored.restore_state(nlohmann::json::from_cbor(whole.checkpoints[k].engine));
    Recorder rest;
    rest.engine = &restored;
    const ExperimentResult res = again.resume(restored, state, duration, rest);

    const double t_stop = k + 1.0;
    std::vector<ExitRecord> later;
    for (const ExitRecord& e : whole.exits)
      if (e.time > t_stop) later.push_back(e);
    ASSERT_EQ(rest.exits.size(), later.size()) << "from " << t_stop << " s";
    for (std::size_t i = 0; i < later.size(); ++i) expect_same(rest.exits[i], later[i]);
    std::size_t arches_before = 0;
    for (const ArchRecord& a : whole.arches) arches_before += a.time <= t_stop ? 1 : 0;
    ASSERT_EQ(rest.arches.size(), whole.arches.size() - arches_before);
    if (arch_after_each_stop) {
      EXPECT_GT(rest.arches.size(), 0u);  // redone after the stop
    }
    for (std::size_t i = 0; i < rest.arches.size(); ++i) {
      EXPECT_EQ(rest.arches[i].index, whole.arches[arches_before + i].index);
      EXPECT_EQ(rest.arches[i].disks, whole.arches[arches_before + i].disks);
    }
    EXPECT_EQ(to_json(ExperimentState{0, 0, 0, 0, 0, 0, {}, res}),
              to_json(ExperimentState{0, 0, 0, 0, 0, 0, {}, full}));
    EXPECT_EQ(restored.save_state(), engine.save_state());
    ASSERT_EQ(rest.checkpoints.size(), whole.checkpoints.size() - (k + 1));
    for (std::size_t i = 0; i < rest.checkpoints.size(); ++i)
      EXPECT_EQ(rest.checkpoints[i].experiment, whole.checkpoints[k + 1 + i].experiment);
  }
}

TEST(ExperimentResume, ContinuesFromACheckpointBitForBit) {
  ExperimentResult full;
  // Seed 12 removes an arch after 2 s; seed 11 did until the rule's normal speed lost its
  // rounding (collision_rule.cpp), which changed the trajectory.
  expect_resumed_runs_match(small_silo(), true, &full, 12);
}

// experiment.reinjection = top: the queue of disks waiting for room at the top is part of the
// checkpoint, and the waiting disks are outside, below the exit line, and only they.
TEST(ExperimentResume, TopReinjectionWaitsOutsideAndContinuesBitForBit) {
  ExperimentSettings s = small_silo();
  s.reinjection = "top";
  s.silo.width = 0.6;  // a narrow top: two or three disks side by side
  // A seed whose 3 s see a clog removal at the default tc (expect_resumed_runs_match checks
  // arches_removed + arches_not_found > 0; seed 11 has none at tc = 1e-6 s).
  const std::uint64_t seed = 5;
  ExperimentResult full;
  expect_resumed_runs_match(s, false, &full, seed);
  EXPECT_GT(full.max_waiting, 0) << "no disk had to wait: the queue was not exercised";

  struct Outside final : ExperimentObserver {
    const EdmdEngine* engine = nullptr;
    int n = 0, checks = 0;
    void on_checkpoint(const ExperimentState& st) override {
      std::vector<int> below;
      for (int i = 0; i < n; ++i)
        if (engine->state(i).position.y() < 0.0) below.push_back(i);
      std::vector<int> waiting = st.waiting;
      std::sort(waiting.begin(), waiting.end());
      EXPECT_EQ(below, waiting) << "at checkpoint " << checks;
      ++checks;
    }
  } outside;
  Experiment ex(s, seed);
  EdmdEngine engine(ex.scene(), EdmdSettings{});
  outside.engine = &engine;
  outside.n = s.n_disks;
  const ExperimentResult again = ex.run(engine, 3.0, outside);
  EXPECT_EQ(outside.checks, 2);
  EXPECT_EQ(again.exits_original + again.exits_added, full.exits_original + full.exits_added);
}

// Frames are output only, with disks waiting at the top too: the same run with a frame every
// 0.05 s gives the same exits. (Each frame instant used to try the queue once more, taking a new
// index of the re-injection stream and placing waiting disks at other times and places.)
TEST(ExperimentResume, FramesDoNotChangeTopReinjection) {
  ExperimentSettings s = small_silo();
  s.reinjection = "top";
  s.silo.width = 0.6;
  std::vector<ExitRecord> exits[2];
  long waited = 0;
  for (int k = 0; k < 2; ++k) {
    Experiment ex(s, 11);
    EdmdEngine engine(ex.scene(), EdmdSettings{});
    Recorder rec;
    rec.engine = &engine;
    const ExperimentResult r = ex.run(engine, 3.0, rec, nullptr, k == 0 ? 0.0 : 0.05);
    exits[k] = rec.exits;
    waited = std::max(waited, r.max_waiting);
  }
  EXPECT_GT(waited, 0) << "no disk had to wait: the queue was not exercised";
  ASSERT_EQ(exits[0].size(), exits[1].size());
  for (std::size_t i = 0; i < exits[0].size(); ++i) expect_same(exits[0][i], exits[1][i]);
}

// The settling is reported every 0.1 s of simulated time (for the progress bar), in stretches
// of engine.advance() that leave the events as one advance to settle_time would.
TEST(ExperimentSettling, ReportedEveryTenthOfASecondWithTheEventsOfOneAdvance) {
  struct Settling final : ExperimentObserver {
    const EdmdEngine* engine = nullptr;
    std::vector<double> times;
    nlohmann::json last;
    void on_settling(double t, double settle_time) override {
      EXPECT_EQ(settle_time, 0.35);
      times.push_back(t);
      last = engine->save_state();
    }
  } settling;
  ExperimentSettings s = small_silo();
  s.settle_time = 0.35;
  Experiment ex(s, 11);
  EdmdEngine engine(ex.scene(), EdmdSettings{});
  settling.engine = &engine;
  ex.run(engine, 0.1, settling);
  ASSERT_EQ(settling.times.size(), 4u);
  EXPECT_NEAR(settling.times[0], 0.1, 1e-15);
  EXPECT_NEAR(settling.times[2], 0.3, 1e-15);
  EXPECT_EQ(settling.times[3], 0.35);

  Experiment same(s, 11);
  EdmdEngine at_once(same.scene(), EdmdSettings{});
  at_once.advance(0.35);
  EXPECT_GT(at_once.counters()["events_total"].get<long long>(), 1000);
  EXPECT_EQ(settling.last, at_once.save_state());
}

TEST(ExperimentResume, MalformedStateIsRefused) {
  nlohmann::json j = to_json(ExperimentState{});
  j.erase("last_exit");
  EXPECT_THROW(experiment_state_from_json(j), std::invalid_argument);
  const nlohmann::json ok = to_json(ExperimentState{});
  EXPECT_EQ(to_json(experiment_state_from_json(ok)), ok);
}

}  // namespace
}  // namespace clogsim
