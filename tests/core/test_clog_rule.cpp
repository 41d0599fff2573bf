// The protocol on a staged engine whose disks never move on their own: the clog rule, the clock,
// kicks and re-injection, checked against times we know exactly.
#include <gtest/gtest.h>

#include <map>

#include "core/experiment.hpp"
#include "core/integrity.hpp"

namespace clogsim {
namespace {

class StagedEngine final : public Engine {
 public:
  explicit StagedEngine(std::vector<Vec2> at) : at_(std::move(at)) {}
  std::string name() const override { return "staged"; }
  double time() const override { return t_; }
  std::vector<int> advance(double t_end) override {
    if (ctrl_c && stop_at > t_ && stop_at < t_end) {
      *ctrl_c = true;
      if (stop_ && stop_->load()) {
        t_ = stop_at;
        return {};
      }
    }
    for (auto it = exits_.begin(); it != exits_.end(); ++it)
      if (it->first > t_ && it->first <= t_end) {
        t_ = it->first;
        return {it->second};
      }
    t_ = t_end;
    return {};
  }
  void apply_impulses(const std::vector<Vec2>& j) override {
    ASSERT_EQ(j.size(), at_.size());
    kicked.push_back({t_, j});
  }
  void place_disk(int id, const Vec2& p) override {
    at_[id] = p;
    placed.push_back(id);
  }
  DiskState state(int id) const override {
    DiskState s;
    s.position = at_[id];
    return s;
  }
  void remove_wall(int index) override { removed.push_back(index); }
  void set_stop_flag(const std::atomic<bool>* stop) override { stop_ = stop; }
  /// With ctrl_c and stop_at set: advance() raises *ctrl_c when it reaches stop_at (a Ctrl-C
  /// during a long advance) and, if it was given a stop flag, returns there, early.
  double stop_at = -1.0;
  std::atomic<bool>* ctrl_c = nullptr;
  nlohmann::json settings() const override { return {}; }
  nlohmann::json counters() const override { return {}; }

  std::multimap<double, int> exits_;
  std::vector<int> placed, removed;
  std::vector<std::pair<double, std::vector<Vec2>>> kicked;  // (time, impulses) of each kick

 private:
  std::vector<Vec2> at_;
  double t_ = 0.0;
  const std::atomic<bool>* stop_ = nullptr;
};

struct Recorder final : ExperimentObserver {
  std::vector<ExitRecord> exits;
  std::vector<ArchRecord> arches;
  void on_exit(const ExitRecord& e) override { exits.push_back(e); }
  void on_arch(const ArchRecord& a) override { arches.push_back(a); }
};

/// Ten original disks: a three-disk arch at the aperture (0, 1, 2), the rest far above.
std::vector<Vec2> staged_positions(const SiloShape& silo) {
  const double r = 0.065, y = 0.05;
  const double x = silo.half_width_at(y) - r / std::cos(silo.hopper_wall_angle()) - 1e-9;
  std::vector<Vec2> at = {Vec2(-x, y), Vec2(0.0, y + std::sqrt(4 * r * r * (1 + 1e-9) - x * x)),
                          Vec2(x, y)};
  for (int k = 0; k < 7; ++k) at.push_back(Vec2(0.0, 2.0 + 0.2 * k));
  return at;
}

ExperimentSettings ten_disks() {
  ExperimentSettings s;
  s.n_disks = 10;
  s.mixing_ratio = 0.0;
  s.settle_time = 0.0;
  return s;
}

TEST(ClogRule, ArchIsRemovedAfterFiveSecondsAndTheClockRestarts) {
  Experiment ex(ten_disks(), 1);
  StagedEngine engine(staged_positions(ex.settings().silo));
  Recorder rec;
  const ExperimentResult res = ex.run(engine, 12.0, rec);
  ASSERT_EQ(rec.arches.size(), 2u);
  EXPECT_DOUBLE_EQ(rec.arches[0].time, 5.0);
  EXPECT_EQ(rec.arches[0].disks, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(engine.placed, (std::vector<int>{0, 1, 2}));
  // The arch's disks went to the top: at t = 10 nothing joins the walls.
  EXPECT_DOUBLE_EQ(rec.arches[1].time, 10.0);
  EXPECT_TRUE(rec.arches[1].disks.empty());
  EXPECT_EQ(res.arches_removed, 1);
  EXPECT_EQ(res.arches_not_found, 1);
  EXPECT_EQ(engine.removed, (std::vector<int>{SiloShape::kLid}));
  for (int id : {0, 1, 2}) EXPECT_GT(engine.state(id).position.y(), 1.0);
  EXPECT_GE(engine.kicked.size(), 119u);
  EXPECT_LE(engine.kicked.size(), 120u);
  EXPECT_DOUBLE_EQ(res.duration, 12.0);
}

// A complete discharge lasted what was asked, to the last bit: t_end - t0 rounds when t0 (the
// end of the settling) is not 0 (an 8 s run recorded 7.999999999999999 s, and Q = 63 / that).
TEST(ClogRule, ACompleteRunLastsExactlyItsDuration) {
  ExperimentSettings s = ten_disks();
  s.settle_time = 5.0;
  Experiment ex(s, 1);
  StagedEngine engine(staged_positions(s.silo));
  Recorder rec;
  const ExperimentResult res = ex.run(engine, 3.3, rec);  // (5 + 3.3) - 5 = 3.3000000000000007
  EXPECT_FALSE(res.interrupted);
  EXPECT_EQ(res.duration, 3.3);
}

TEST(ClogRule, AnExitRestartsTheClock) {
  Experiment ex(ten_disks(), 1);
  StagedEngine engine(staged_positions(ex.settings().silo));
  engine.exits_.insert({3.0, 9});
  Recorder rec;
  const ExperimentResult res = ex.run(engine, 12.0, rec);
  ASSERT_EQ(rec.exits.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.exits[0].time, 3.0);
  EXPECT_EQ(rec.exits[0].id, 9);
  EXPECT_EQ(rec.exits[0].species, Species::kOriginal);
  EXPECT_EQ(res.exits_original, 1);
  ASSERT_EQ(rec.arches.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.arches[0].time, 8.0);  // 3 s + 5 s
  // The exited disk was re-injected first, then the arch.
  EXPECT_EQ(engine.placed, (std::vector<int>{9, 0, 1, 2}));
}

// Kick k comes at t0 + k kick_period (none at the opening, none at the end) and hands the engine
// the experiment's own draw for k, every disk's impulse.
TEST(ClogRule, KickKComesAtItsTimeWithItsOwnImpulses) {
  Experiment ex(ten_disks(), 7);
  StagedEngine engine(staged_positions(ex.settings().silo));
  Recorder rec;
  ex.run(engine, 1.0, rec);
  ASSERT_EQ(engine.kicked.size(), 9u);  // 0.1 ... 0.9 s
  for (std::size_t k = 1; k <= engine.kicked.size(); ++k) {
    EXPECT_DOUBLE_EQ(engine.kicked[k - 1].first, k * 0.1) << "kick " << k;
    EXPECT_EQ(engine.kicked[k - 1].second, ex.kick_impulses(static_cast<long>(k))) << "kick " << k;
  }
  EXPECT_NE(ex.kick_impulses(1), ex.kick_impulses(2));  // a new draw each time
}

// An exit at the very instant the clock reads clog_time comes first and cancels that check: the
// arch stays until the next one, 5 s after the exit.
TEST(ClogRule, AnExitAtTheDeadlineCancelsThatCheck) {
  Experiment ex(ten_disks(), 1);
  StagedEngine engine(staged_positions(ex.settings().silo));
  engine.exits_.insert({5.0, 9});
  Recorder rec;
  ex.run(engine, 12.0, rec);
  ASSERT_EQ(rec.exits.size(), 1u);
  ASSERT_EQ(rec.arches.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.arches[0].time, 10.0);
  EXPECT_EQ(rec.arches[0].disks, (std::vector<int>{0, 1, 2}));
}

// Exits are counted by species (ids from N_o on are added disks: 6 ... 9 of 10 at chi = 0.4),
// and so are the added disks of removed arches (none in this arch of originals).
TEST(ClogRule, ExitsAreCountedBySpecies) {
  ExperimentSettings s = ten_disks();
  s.mixing_ratio = 0.4;
  Experiment ex(s, 1);
  StagedEngine engine(staged_positions(s.silo));
  engine.exits_.insert({1.0, 9});
  engine.exits_.insert({2.0, 5});
  engine.exits_.insert({3.0, 8});
  Recorder rec;
  const ExperimentResult res = ex.run(engine, 10.0, rec);
  EXPECT_EQ(res.exits_added, 2);
  EXPECT_EQ(res.exits_original, 1);
  ASSERT_EQ(rec.exits.size(), 3u);
  EXPECT_EQ(rec.exits[0].species, Species::kAdded);
  EXPECT_EQ(rec.exits[1].species, Species::kOriginal);
  EXPECT_EQ(rec.exits[2].species, Species::kAdded);
  ASSERT_EQ(rec.arches.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.arches[0].time, 8.0);  // 3 s + 5 s
  EXPECT_EQ(res.arches_removed, 1);
  EXPECT_EQ(res.added_in_arches, 0);
  EXPECT_DOUBLE_EQ(res.duration, 10.0);
}

TEST(ClogRule, ShorterClogTimeGivesMoreChecks) {
  ExperimentSettings s = ten_disks();
  s.clog_time = 2.0;
  Experiment ex(s, 1);
  StagedEngine engine(staged_positions(s.silo));
  Recorder rec;
  ex.run(engine, 7.0, rec);
  ASSERT_EQ(rec.arches.size(), 3u);  // at 2, 4, 6
  EXPECT_DOUBLE_EQ(rec.arches[2].time, 6.0);
}

TEST(ClogRule, SettlingLastsTheFullSettleTimeAndAnEscapeIsAnError) {
  ExperimentSettings s = ten_disks();
  s.settle_time = 2.0;
  {
    Experiment ex(s, 1);
    StagedEngine engine(staged_positions(s.silo));
    Recorder rec;
    ex.run(engine, 1.0, rec);
    EXPECT_DOUBLE_EQ(engine.time(), 3.0);  // 2 s of settling, then 1 s of discharge
  }
  Experiment ex(s, 1);
  StagedEngine engine(staged_positions(s.silo));
  engine.exits_.insert({0.5, 4});  // a disk through the closed lid
  Recorder rec;
  EXPECT_THROW(ex.run(engine, 1.0, rec), std::runtime_error);
}

TEST(ClogRule, AStopRequestEndsTheRunAtTheNextScheduledInstant) {
  Experiment ex(ten_disks(), 1);
  struct Stopping final : ExperimentObserver {
    std::atomic<bool>* stop;
    void on_progress(const ExperimentProgress& p) override {
      if (p.time >= 3.0) *stop = true;
    }
  };
  std::atomic<bool> stop{false};
  Stopping obs;
  obs.stop = &stop;
  StagedEngine engine(staged_positions(ex.settings().silo));
  const ExperimentResult res = ex.run(engine, 100.0, obs, &stop);
  EXPECT_TRUE(res.interrupted);
  EXPECT_DOUBLE_EQ(res.duration, 3.0);
  EXPECT_EQ(res.arches_removed, 0);
}

// A disk that crosses the exit line outside the aperture went through a wall: an escape, not
// flow. It is re-injected, not counted as an exit, and does not restart the clog clock.
TEST(ClogRule, AnExitOutsideTheApertureIsAnEscape) {
  Experiment ex(ten_disks(), 1);
  std::vector<Vec2> at = staged_positions(ex.settings().silo);
  at[9] = Vec2(0.3, 0.5);  // beside the aperture edge (R = 0.1495 m)
  StagedEngine engine(at);
  engine.exits_.insert({3.0, 9});
  Recorder rec;
  const ExperimentResult res = ex.run(engine, 6.0, rec);
  EXPECT_TRUE(rec.exits.empty());
  EXPECT_EQ(res.exits_original, 0);
  EXPECT_EQ(res.escapes, 1);
  ASSERT_EQ(rec.arches.size(), 1u);
  EXPECT_DOUBLE_EQ(rec.arches[0].time, 5.0);  // the clock was not restarted at 3 s
  EXPECT_EQ(engine.placed, (std::vector<int>{9, 0, 1, 2}));
  EXPECT_EQ(res.max_outside, 1);  // beyond the hopper wall at the checks of 1 s and 2 s
}

TEST(Integrity, OverlapAndOutside) {
  const SiloShape silo;
  EXPECT_TRUE(passed_through_aperture(silo, Vec2(0.149, -0.01)));
  EXPECT_FALSE(passed_through_aperture(silo, Vec2(-0.2, -0.01)));
  // Two disks of radii 0.1 and 0.05 overlapping by 0.01: depth / min radius = 0.2; a third far.
  const std::vector<double> radii = {0.1, 0.05, 0.1};
  std::vector<Vec2> at = {Vec2(0.0, 3.0), Vec2(0.14, 3.0), Vec2(0.0, 4.0)};
  EXPECT_NEAR(deepest_overlap(at, radii), 0.2, 1e-12);
  at[1] = Vec2(0.16, 3.0);  // touching: no overlap
  EXPECT_NEAR(deepest_overlap(at, radii), 0.0, 1e-12);
  at[1] = Vec2(0.0, -0.01);  // below the exit line: not checked
  at[0] = Vec2(0.0, -0.02);
  EXPECT_EQ(deepest_overlap(at, radii), 0.0);
  // Outside: beyond a silo wall, beyond a hopper wall, above the top; inside; below the line.
  const std::vector<Vec2> pts = {Vec2(0.6, 3.0), Vec2(0.3, 0.1), Vec2(0.0, 7.0), Vec2(0.0, 3.0),
                                 Vec2(5.0, -1.0)};
  EXPECT_EQ(disks_outside(silo, pts), 3);
}

// A stop request during a long advance: the engine returns early without exits; the run ends
// there, without the kick or clog check that was scheduled later.
TEST(ClogRule, AStopDuringAnAdvanceEndsTheRunWhereTheEngineStopped) {
  Experiment ex(ten_disks(), 1);
  StagedEngine engine(staged_positions(ex.settings().silo));
  engine.stop_at = 4.95;  // between the kicks of 4.9 s and 5.0 s, before the clog check at 5 s
  std::atomic<bool> stop{false};
  engine.ctrl_c = &stop;
  Recorder rec;
  const ExperimentResult res = ex.run(engine, 100.0, rec, &stop);
  EXPECT_TRUE(res.interrupted);
  EXPECT_DOUBLE_EQ(res.duration, 4.95);
  EXPECT_TRUE(rec.arches.empty());
  EXPECT_EQ(engine.kicked.size(), 49u);
}

// ... and during the settling of the deposit.
TEST(ClogRule, AStopDuringTheSettlingEndsTheRun) {
  ExperimentSettings s = ten_disks();
  s.settle_time = 5.0;
  Experiment ex(s, 1);
  StagedEngine engine(staged_positions(s.silo));
  engine.stop_at = 2.05;  // inside a stretch of the settling (it advances 0.1 s at a time)
  std::atomic<bool> stop{false};
  engine.ctrl_c = &stop;
  Recorder rec;
  const ExperimentResult res = ex.run(engine, 100.0, rec, &stop);
  EXPECT_TRUE(res.interrupted);
  EXPECT_EQ(res.duration, 0.0);
  EXPECT_TRUE(engine.removed.empty());  // the lid was never opened
  EXPECT_EQ(engine.kicked.size(), 0u);
}

}  // namespace
}  // namespace clogsim
