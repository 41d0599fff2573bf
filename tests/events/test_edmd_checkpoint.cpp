// EdmdEngine::save_state / restore_state: a run stopped, saved (through CBOR, as a file would hold
// it), restored into a fresh engine built from the same scene, and continued must give the same
// events and states, bit for bit, as the run that never stopped; a state that does not fit the
// engine is refused with a sentence.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "events/edmd_engine.hpp"
#include "tests/events/edmd_test_scenes.hpp"

namespace clogsim {
namespace {

constexpr int kN = 30;

// Settle, kick three times, open the lid, run on: sleeping, waking, lifts, exits and the TC
// model all happen. `stop_at`: the step after which the engine is saved and replaced.
std::unique_ptr<EdmdEngine> run(const Scene& s, const EdmdSettings& set, int stop_at) {
  auto eng = std::make_unique<EdmdEngine>(s, set);
  std::mt19937_64 rng(7);
  for (int step = 0; step < 7; ++step) {
    if (step == 0) eng->advance(1.0);
    if (step >= 1 && step <= 3) {
      eng->apply_impulses(test::paper_kick(kN, rng));
      eng->advance(eng->time() + 0.1);
    }
    if (step == 4) eng->remove_wall(SiloShape::kLid);
    if (step >= 4) {
      const std::vector<int> exits = eng->advance(eng->time() + 0.1);
      for (int id : exits) eng->place_disk(id, Vec2(0.0, 1.0 + 0.14 * id));
    }
    if (step == stop_at) {
      const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(eng->save_state());
      eng = std::make_unique<EdmdEngine>(s, set);
      eng->restore_state(nlohmann::json::from_cbor(bytes));
    }
  }
  return eng;
}

// Also with edmd.audit_balance, whose sleepers' times (balance_audit_seconds) span the stop, with
// edmd.group_balance, whose refused groups wait (edmd.sleep_retry) across it, and with
// edmd.pile_check, whose next check and waits do.
TEST(EdmdCheckpoint, RestoredRunContinuesBitForBit) {
  const Scene s = test::silo_scene(kN, 0.3, 0.3, 3);
  for (int mode = 0; mode < 4; ++mode) {
    const bool audit = mode == 1;
    EdmdSettings set;
    set.audit_balance = audit;
    set.group_balance = mode == 2;
    set.sleep_retry = 0.05;  // (long enough to span a stop)
    if (mode == 3) {
      set.pile_check = 0.03;  // (not a divisor of the stops' times)
      set.pile_check_wait = 4e-3;
    }
    const auto whole = run(s, set, -1);
    EXPECT_GT(whole->counters()["sleeps"].get<long long>(), 0);
    EXPECT_GT(whole->counters()["elastic_tc"].get<long long>(), 0);
    EXPECT_EQ(whole->counters()["balance_audit_disks"].get<long long>() > 0, audit);
    if (mode == 2) {
      EXPECT_GT(whole->counters()["unbalanced_groups"].get<long long>(), 0);
    }
    EXPECT_EQ(whole->counters()["pile_checks"].get<long long>() > 0, mode == 3);
    if (mode == 3) {
      EXPECT_GT(whole->counters()["pile_check_woken"].get<long long>(), 0);
    }
    for (int stop_at : {2, 5}) {  // among sleeping kicked disks; after the opening
      const auto resumed = run(s, set, stop_at);
      EXPECT_EQ(resumed->counters().dump(), whole->counters().dump())
          << "stopped after " << stop_at;
      EXPECT_EQ(resumed->time(), whole->time());
      for (int i = 0; i < kN; ++i) {
        const DiskState a = whole->state(i), b = resumed->state(i);
        EXPECT_EQ(a.position, b.position) << i << ", stopped after " << stop_at;
        EXPECT_EQ(a.velocity, b.velocity) << i;
        EXPECT_EQ(a.angle, b.angle) << i;
        EXPECT_EQ(a.omega, b.omega) << i;
        EXPECT_EQ(whole->asleep(i), resumed->asleep(i)) << i;
      }
      EXPECT_EQ(resumed->save_state(), whole->save_state()) << "stopped after " << stop_at;
    }
  }
}

std::string refusal(const Scene& s, const EdmdSettings& set, const nlohmann::json& state) {
  EdmdEngine eng(s, set);
  try {
    eng.restore_state(state);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(EdmdCheckpoint, StateThatDoesNotFitIsRefused) {
  const Scene s = test::silo_scene(kN, 0.3, 0.3, 3);
  EdmdSettings set;
  EdmdEngine eng(s, set);
  eng.advance(0.2);
  const nlohmann::json state = eng.save_state();

  EdmdSettings other = set;
  other.tc = 3 * set.tc;
  EXPECT_NE(refusal(s, other, state).find("other engine settings"), std::string::npos);
  // A state saved before a setting existed is read with that setting at its default, and only so.
  nlohmann::json before_setting = state;
  ASSERT_EQ(before_setting["settings"]["edmd"].erase("wedge_friction"), 1u);
  EXPECT_EQ(refusal(s, set, before_setting), "accepted");
  EdmdSettings strict = set;
  strict.wedge_friction = false;
  EXPECT_NE(refusal(s, strict, before_setting).find("other engine settings"), std::string::npos);
  EXPECT_NE(refusal(test::silo_scene(kN - 1, 0.3, 0.3, 3), set, state)
                .find("the state has 30 disks, the scene 29"),
            std::string::npos);
  Scene bigger = s;
  bigger.disks[4].radius *= 1.01;
  EXPECT_NE(refusal(bigger, set, state).find("disk 4 has another radius"), std::string::npos);
  nlohmann::json cut = state;
  cut.erase("events");
  EXPECT_NE(refusal(s, set, cut).find("incomplete or malformed"), std::string::npos);
  nlohmann::json frozen = state;
  frozen["forced_unsupported_frozen"]["since"].erase(0);
  EXPECT_NE(refusal(s, set, frozen).find("since has 29 entries for 30 disks"), std::string::npos);
  // The balance audit's classes and the sleep waits must fit the rest of the state.
  nlohmann::json classed = state;
  classed["balance_audit"]["rolling_class"][3] = 1;  // a class for a disk not asleep so
  EXPECT_NE(refusal(s, set, classed).find("rolling_class holds 1 for disk 3"), std::string::npos);
  nlohmann::json longer = state;
  longer["balance_audit"]["rolling_groups"].push_back(0);
  EXPECT_NE(refusal(s, set, longer).find("wrong length"), std::string::npos);
  nlohmann::json waiting = state;
  waiting["sleep_retry_at"][2] = 1e9;
  EXPECT_NE(refusal(s, set, waiting).find("sleep_retry_at holds"), std::string::npos);
  // edmd.pile_check: a next check or a wait out of reach, a check pending with the check off, a
  // wait array of the wrong length; a state from before the check resumes with it off only.
  EdmdSettings checking = set;
  checking.pile_check = 0.01;
  EdmdEngine checked(s, checking);
  checked.advance(0.2);
  const nlohmann::json cs = checked.save_state();
  EXPECT_EQ(refusal(s, checking, cs), "accepted");
  nlohmann::json far = cs;
  far["pile_check"]["next"] = 5.0;
  EXPECT_NE(refusal(s, checking, far).find("pile_check.next is"), std::string::npos);
  nlohmann::json pending = state;
  pending["pile_check"]["next"] = 0.3;
  EXPECT_NE(refusal(s, set, pending).find("pile_check.next is"), std::string::npos);
  nlohmann::json late = cs;
  late["pile_check"]["wait_until"][1] = 1.0;
  EXPECT_NE(refusal(s, checking, late).find("pile_check.wait_until holds"), std::string::npos);
  nlohmann::json short_wait = cs;
  short_wait["pile_check"]["wait_until"].erase(0);
  EXPECT_NE(refusal(s, checking, short_wait).find("pile_check.wait_until has"), std::string::npos);
  nlohmann::json before_check = state;
  before_check.erase("pile_check");
  EXPECT_EQ(refusal(s, set, before_check), "accepted");
  nlohmann::json before_check_on = cs;
  before_check_on.erase("pile_check");
  EXPECT_NE(refusal(s, checking, before_check_on).find("without edmd.pile_check"),
            std::string::npos);
  // A state of group_balance's earlier test (before edmd.sleep_retry) is another run.
  EdmdSettings balance = set;
  balance.group_balance = true;
  EdmdEngine balanced(s, balance);
  balanced.advance(0.2);
  nlohmann::json earlier = balanced.save_state();
  EXPECT_EQ(refusal(s, balance, earlier), "accepted");
  ASSERT_EQ(earlier["settings"]["edmd"].erase("sleep_retry"), 1u);
  EXPECT_NE(refusal(s, balance, earlier).find("another one (before edmd.sleep_retry)"),
            std::string::npos);
  EXPECT_THROW(EdmdEngine(s, balance).restore_state(earlier), StateMismatch);
  nlohmann::json wrong = state;
  wrong["version"] = 99;
  EXPECT_NE(refusal(s, set, wrong).find("version 99"), std::string::npos);
  // Another version, other settings or another scene: an intact state of another run
  // (StateMismatch, which a sweep keeps); a malformed one is not (a sweep redoes that run).
  EXPECT_THROW(EdmdEngine(s, set).restore_state(wrong), StateMismatch);
  EXPECT_THROW(EdmdEngine(s, other).restore_state(state), StateMismatch);
  EXPECT_THROW(EdmdEngine(bigger, set).restore_state(state), StateMismatch);
  try {
    EdmdEngine(s, set).restore_state(cut);
    ADD_FAILURE() << "accepted";
  } catch (const StateMismatch&) {
    ADD_FAILURE() << "a state without its events called a mismatch";
  } catch (const std::invalid_argument&) {
  }
  // A refused state leaves the engine as it was.
  EdmdEngine fresh(s, set);
  const nlohmann::json before = fresh.save_state();
  nlohmann::json bad = state;
  bad["disks"][kN - 1]["cell"] = -5;
  EXPECT_THROW(fresh.restore_state(bad), std::invalid_argument);
  EXPECT_EQ(fresh.save_state(), before);
  // Also when what is missing comes after the disks and the queue (it used to be read after they
  // had been replaced, and left the engine half restored).
  for (const char* key : {"stamp", "other_counters", "kinetic_integral"}) {
    nlohmann::json late = state;
    late.erase(key);
    EXPECT_THROW(fresh.restore_state(late), std::invalid_argument) << key;
    EXPECT_EQ(fresh.save_state(), before) << key;
  }
}

// Disks inside one another or inside a wall, in a state that passes every other check (a
// checkpoint edited on purpose, its checksum made to match): refused, naming them, and the engine
// left as it was. Round-off overlaps (1e-9 of a radius here) are a state the engine can leave.
TEST(EdmdCheckpoint, OverlapsInAStateAreRefused) {
  Scene s = test::box_scene(1.0, 1.0);  // floor y = 0, walls x = 0 and x = 1
  test::add_disk(s, 0.05, Vec2(0.3, 0.5));
  test::add_disk(s, 0.05, Vec2(0.5, 0.5));
  EdmdSettings set;
  set.cell_factor = 20.0;  // one cell of 2 m: the edited disks stay in their cell
  EdmdEngine eng(s, set);
  eng.advance(0.01);  // both in free fall, side by side
  const nlohmann::json state = eng.save_state();
  ASSERT_EQ(refusal(s, set, state), "accepted");
  const double x0 = state["disks"][0]["pos"][0].get<double>();
  auto with_x = [&](int disk, double x) {
    nlohmann::json edited = state;
    edited["disks"][disk]["pos"][0] = x;
    return refusal(s, set, edited);
  };
  EXPECT_NE(with_x(1, x0 + 0.095).find("in the state, disks 0 and 1 overlap by 0.004999"),
            std::string::npos)
      << with_x(1, x0 + 0.095);
  EXPECT_EQ(with_x(1, x0 + 0.1 - 5e-11), "accepted");  // 1e-9 of the radius
  EXPECT_NE(with_x(0, 0.04).find("disk 0 overlaps wall 1 by 0.01"), std::string::npos)
      << with_x(0, 0.04);
  EdmdEngine fresh(s, set);
  const nlohmann::json before = fresh.save_state();
  nlohmann::json bad = state;
  bad["disks"][1]["pos"][0] = x0 + 0.05;
  EXPECT_THROW(fresh.restore_state(bad), std::invalid_argument);
  EXPECT_EQ(fresh.save_state(), before);
}

// A damaged state whose indices do not fit the scene is refused with a message, before it can
// crash the engine (an index out of range) or hang it (a cell list with a cycle).
TEST(EdmdCheckpoint, DamagedIndicesAreRefused) {
  const Scene s = test::silo_scene(kN, 0.3, 0.3, 3);
  EdmdSettings set;
  EdmdEngine eng(s, set);
  eng.advance(0.2);
  const nlohmann::json state = eng.save_state();
  ASSERT_EQ(refusal(s, set, state), "accepted");
  // A disk at the head of a list, and one linked after another (the lists of the grid).
  int head = -1, cell = -1;
  for (std::size_t c = 0; c < state["heads"].size() && head < 0; ++c)
    if (state["heads"][c].get<int>() >= 0) head = state["heads"][c], cell = static_cast<int>(c);
  ASSERT_GE(head, 0);
  auto changed = [&](auto&& change) {
    nlohmann::json bad = state;
    change(bad);
    return refusal(s, set, bad);
  };
  auto says = [](const std::string& refusal, const std::string& what) {
    return refusal.find(what) != std::string::npos;
  };
  const std::string broken = "the cell list of cell " + std::to_string(cell) + " is broken";
  EXPECT_TRUE(says(changed([&](auto& b) { b["disks"][head]["next"] = head; }), broken));  // cycle
  EXPECT_TRUE(says(changed([&](auto& b) { b["disks"][head]["next"] = kN; }), broken));
  EXPECT_TRUE(says(changed([&](auto& b) { b["disks"][head]["next"] = 12345; }), broken));
  EXPECT_TRUE(says(changed([&](auto& b) { b["disks"][head]["prev"] = 3; }), broken));
  EXPECT_TRUE(says(changed([&](auto& b) { b["heads"][cell] = 999; }), "starts at disk 999"));
  EXPECT_TRUE(says(changed([&](auto& b) {
                     for (auto& h : b["heads"]) h = 0;
                   }),
                   "is broken at disk 0"));
  EXPECT_TRUE(says(changed([&](auto& b) { b["heads"][cell] = -1; }), "is in no cell list"));
  // A disk moved away from its cell (0.3 m, a few cells, towards the middle of the silo).
  const double x = state["disks"][head]["pos"][0].get<double>();
  EXPECT_TRUE(
      says(changed([&](auto& b) { b["disks"][head]["pos"][0] = x > 0 ? x - 0.3 : x + 0.3; }),
           "disk " + std::to_string(head) + " at ("));
  EXPECT_TRUE(
      says(changed([&](auto& b) { b["disks"][head]["pos"][0] = x > 0 ? x - 0.3 : x + 0.3; }),
           "is not in its cell " + std::to_string(cell)));
  // The disks' states, the events and the other indices.
  EXPECT_TRUE(says(changed([&](auto& b) { b["disks"][2]["inv_inertia"] = 1.0; }),
                   "disk 2 has another inverse mass or inertia"));
  EXPECT_TRUE(says(changed([&](auto& b) { b["disks"][2]["pos"][0] = nullptr; }),
                   "incomplete or malformed"));
  EXPECT_TRUE(says(changed([&](auto& b) { b["disks"][2]["vel"][1] = 1e308 * 10; }),
                   "disk 2 has a non-finite state"));
  EXPECT_TRUE(says(changed([&](auto& b) { b["events"][5][2] = 6; }), "the event of disk 5"));
  EXPECT_TRUE(says(changed([&](auto& b) {
                     b["events"][5][1] = static_cast<int>(EventKind::kDiskDisk);
                     b["events"][5][3] = kN;
                   }),
                   "the event of disk 5"));
  EXPECT_TRUE(says(changed([&](auto& b) {
                     b["events"][5][1] = static_cast<int>(EventKind::kDiskWall);
                     b["events"][5][3] = 1000;
                   }),
                   "the event of disk 5"));
  EXPECT_TRUE(says(changed([&](auto& b) { b["events"][5][0] = 0.1; }), "the event of disk 5"));
  EXPECT_TRUE(says(changed([&](auto& b) { b["recent"][0][2] = kN; }), "a recent event names"));
  EXPECT_TRUE(says(changed([&](auto& b) { b["lift_disk"] = 999; }), "the lifted disk is 999"));
  EXPECT_TRUE(says(changed([&](auto& b) { b["time"] = -1.0; }), "is not a time"));
}

// A checkpoint written before the energy audit existed (no "energy_audit"), before the time of
// unsupported forced sleepers was counted (no "forced_unsupported_frozen"), or before the balance
// audit's rolling classes, is continued, with
// those counting from the resumption; the events are the same.
TEST(EdmdCheckpoint, StateFromBeforeTheEnergyAuditIsContinued) {
  const Scene s = test::silo_scene(kN, 0.3, 0.3, 3);
  EdmdSettings set;
  EdmdEngine eng(s, set);
  eng.advance(0.3);
  nlohmann::json old = eng.save_state();
  ASSERT_TRUE(old.contains("energy_audit"));
  old.erase("energy_audit");
  ASSERT_TRUE(old.contains("forced_unsupported_frozen"));
  old.erase("forced_unsupported_frozen");
  ASSERT_TRUE(old.contains("sleep_retry_at"));
  old.erase("sleep_retry_at");  // (edmd.sleep_retry's waits, from 2026-12-24 on)
  for (const char* key : {"rolling_class", "rolling_groups", "rolling_seconds"}) {
    ASSERT_TRUE(old.at("balance_audit").contains(key)) << key;
    old.at("balance_audit").erase(key);  // (the balance audit's classes, from 2026-12-24 on)
  }
  EdmdEngine resumed(s, set);
  resumed.restore_state(old);
  EXPECT_EQ(resumed.counters()["energy_gains"].get<long long>(), 0);
  eng.advance(0.6);
  resumed.advance(0.6);
  // The frozen time counts from the resumption (here, forced sleeps happen after it); the rest,
  // events included, is the same.
  nlohmann::json a = resumed.save_state(), b = eng.save_state();
  const auto frozen = [](const nlohmann::json& st) {
    return st.at("forced_unsupported_frozen").at("seconds").get<double>();
  };
  EXPECT_LE(frozen(a), frozen(b));
  a.erase("forced_unsupported_frozen");
  b.erase("forced_unsupported_frozen");
  EXPECT_TRUE(a == b) << "the resumed run's state differs beyond the counters it starts afresh";
}

}  // namespace
}  // namespace clogsim
