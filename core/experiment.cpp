#include "core/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/arch.hpp"
#include "core/integrity.hpp"
#include "core/kick.hpp"
#include "core/random.hpp"
#include "core/reinjection.hpp"

namespace clogsim {

Experiment::Experiment(const ExperimentSettings& settings, std::uint64_t seed)
    : settings_(settings), seed_(seed) {
  settings_.validate();
  disks_ = make_disks(settings_);
  scene_ = make_scene(settings_, disks_, deposit(settings_, disks_, seed_));
  for (const auto& p : disks_.properties) radii_.push_back(p.radius);
}

std::vector<Vec2> Experiment::kick_impulses(long k) const {
  return clogsim::kick_impulses(settings_, disks_.properties, seed_, k);
}

std::vector<Vec2> Experiment::positions(const Engine& engine) const {
  std::vector<Vec2> p(disks_.properties.size());
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = engine.state(static_cast<int>(i)).position;
  return p;
}

std::vector<DiskState> Experiment::states(const Engine& engine) const {
  std::vector<DiskState> s(disks_.properties.size());
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = engine.state(static_cast<int>(i));
  return s;
}

void Experiment::reinject(Engine& engine, int id, ExperimentResult& res) {
  const std::vector<Vec2> at = positions(engine);
  PlacementWorld world{&settings_.silo, &at, &radii_, false};
  RandomStream rng(seed_, Stream::kReinjection, static_cast<std::uint64_t>(reinjections_++));
  if (settings_.reinjection == "column") {
    engine.place_disk(id, reinjection_position(world, id, settings_.reinjection_gap,
                                               settings_.reinjection_tries, rng));
    return;
  }
  if (waiting_.empty()) {
    if (const auto p =
            top_position(world, id, settings_.reinjection_gap, settings_.reinjection_tries, rng)) {
      engine.place_disk(id, *p);
      return;
    }
  }
  // Wait outside: below the exit line (where the integrity checks, the arch finder and the
  // placements do not look) and beside the silo, one place per disk so that waiting disks never
  // meet. The engine reports the disk as an exit once; the discharge ignores that.
  waiting_.push_back(id);
  res.max_waiting = std::max(res.max_waiting, static_cast<long>(waiting_.size()));
  const double x = 0.5 * settings_.silo.width + 1.0 + 3.0 * settings_.original_radius * id;
  engine.place_disk(id, Vec2(x, -1.0));
}

void Experiment::release_waiting(Engine& engine) {
  while (!waiting_.empty()) {
    const int id = waiting_.front();
    const std::vector<Vec2> at = positions(engine);
    PlacementWorld world{&settings_.silo, &at, &radii_, false};
    RandomStream rng(seed_, Stream::kReinjection, static_cast<std::uint64_t>(reinjections_++));
    const auto p =
        top_position(world, id, settings_.reinjection_gap, settings_.reinjection_tries, rng);
    if (!p) return;
    engine.place_disk(id, *p);
    waiting_.erase(waiting_.begin());
  }
}

nlohmann::json to_json(const ExperimentState& s) {
  const ExperimentResult& r = s.result;
  return {{"t0", s.t0},
          {"next_kick", s.next_kick},
          {"next_report", s.next_report},
          {"next_frame", s.next_frame},
          {"last_exit", s.last_exit},
          {"reinjections", s.reinjections},
          {"waiting", s.waiting},
          {"result",
           {{"duration", r.duration},
            {"exits_original", r.exits_original},
            {"exits_added", r.exits_added},
            {"arches_removed", r.arches_removed},
            {"arches_not_found", r.arches_not_found},
            {"added_in_arches", r.added_in_arches},
            {"kicks", r.kicks},
            {"kinetic_energy_at_opening", r.kinetic_energy_at_opening},
            {"escapes", r.escapes},
            {"max_overlap", r.max_overlap},
            {"max_outside", r.max_outside},
            {"max_waiting", r.max_waiting}}}};
}

ExperimentState experiment_state_from_json(const nlohmann::json& j) {
  try {
    ExperimentState s;
    s.t0 = j.at("t0").get<double>();
    s.next_kick = j.at("next_kick").get<long>();
    s.next_report = j.at("next_report").get<long>();
    s.next_frame = j.at("next_frame").get<long>();
    s.last_exit = j.at("last_exit").get<double>();
    s.reinjections = j.at("reinjections").get<long>();
    // (absent from the checkpoints of versions without the top reading: no queue then)
    if (j.contains("waiting")) s.waiting = j.at("waiting").get<std::vector<int>>();
    const nlohmann::json& r = j.at("result");
    ExperimentResult& res = s.result;
    res.duration = r.at("duration").get<double>();
    res.exits_original = r.at("exits_original").get<long>();
    res.exits_added = r.at("exits_added").get<long>();
    res.arches_removed = r.at("arches_removed").get<long>();
    res.arches_not_found = r.at("arches_not_found").get<long>();
    res.added_in_arches = r.at("added_in_arches").get<long>();
    res.kicks = r.at("kicks").get<long>();
    res.kinetic_energy_at_opening = r.at("kinetic_energy_at_opening").get<double>();
    res.escapes = r.at("escapes").get<long>();
    res.max_overlap = r.at("max_overlap").get<double>();
    res.max_outside = r.at("max_outside").get<int>();
    if (r.contains("max_waiting")) res.max_waiting = r.at("max_waiting").get<long>();
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("experiment state: ") + e.what());
  }
}

ExperimentResult Experiment::run(Engine& engine, double duration, ExperimentObserver& observer,
                                 const std::atomic<bool>* stop, double frame_interval) {
  ExperimentResult res;
  engine.set_stop_flag(stop);
  auto stopped = [&] { return stop && stop->load(); };
  // Settle with the lid closed: nothing can leave, and an engine that lets a disk out (through a
  // wall) has failed. In stretches of 0.1 s, for the progress report: neither engine's events
  // depend on where advance() stops (EDMD streams lazily, Box2D keeps its step grid).
  constexpr double kSettleReport = 0.1;
  for (long stretch = 1; engine.time() < settings_.settle_time;) {
    if (stopped()) {
      res.interrupted = true;
      return res;
    }
    const double target =
        std::min(settings_.settle_time, static_cast<double>(stretch) * kSettleReport);
    const std::vector<int> out = engine.advance(target);
    if (!out.empty())
      throw std::runtime_error("disk " + std::to_string(out.front()) +
                               " left the closed silo at t = " + std::to_string(engine.time()) +
                               " s while the deposit settled (" + engine.name() + " engine)");
    if (engine.time() >= target) {
      observer.on_settling(engine.time(), settings_.settle_time);
      ++stretch;
    }
  }
  for (std::size_t i = 0; i < disks_.properties.size(); ++i) {
    const DiskState s = engine.state(static_cast<int>(i));
    const auto& p = disks_.properties[i];
    res.kinetic_energy_at_opening +=
        0.5 * p.mass * s.velocity.squaredNorm() + 0.5 * p.inertia * s.omega * s.omega;
  }
  engine.remove_wall(SiloShape::kLid);
  ExperimentState state;
  state.t0 = engine.time();
  state.last_exit = state.t0;  // the clog clock
  state.result = res;
  state.reinjections = reinjections_;
  if (frame_interval > 0.0) observer.on_frame(0.0, states(engine));
  return discharge(engine, state, duration, observer, stop, frame_interval);
}

ExperimentResult Experiment::resume(Engine& engine, const ExperimentState& state, double duration,
                                    ExperimentObserver& observer, const std::atomic<bool>* stop,
                                    double frame_interval) {
  engine.set_stop_flag(stop);
  return discharge(engine, state, duration, observer, stop, frame_interval);
}

ExperimentResult Experiment::discharge(Engine& engine, ExperimentState state, double duration,
                                       ExperimentObserver& observer, const std::atomic<bool>* stop,
                                       double frame_interval) {
  auto stopped = [&] { return stop && stop->load(); };
  reinjections_ = state.reinjections;
  waiting_ = state.waiting;
  ExperimentResult& res = state.result;
  const double t0 = state.t0;
  const double t_end = t0 + duration;
  long& next_kick = state.next_kick;
  long& next_report = state.next_report;
  long& next_frame = state.next_frame;
  double& last_exit = state.last_exit;
  const double kNoFrame = std::numeric_limits<double>::infinity();
  auto check_integrity = [&](const std::vector<Vec2>& at) {
    res.max_overlap = std::max(res.max_overlap, deepest_overlap(at, radii_));
    res.max_outside = std::max(res.max_outside, disks_outside(settings_.silo, at));
  };
  auto progress = [&](double t) {
    observer.on_progress(
        {t - t0, duration, res.exits_original, res.exits_added, res.arches_removed});
  };
  while (true) {
    if (stopped()) {
      res.interrupted = true;
      break;
    }
    const double t_kick = t0 + next_kick * settings_.kick_period;
    const double t_clog = last_exit + settings_.clog_time;
    const double t_report = t0 + static_cast<double>(next_report);
    const double t_frame = frame_interval > 0.0 ? t0 + next_frame * frame_interval : kNoFrame;
    const double target = std::min({t_kick, t_clog, t_report, t_frame, t_end});
    std::vector<int> exits = engine.advance(target);
    const double t = engine.time();
    if (!exits.empty()) {
      std::sort(exits.begin(), exits.end());
      bool flow = false;
      for (int id : exits) {
        if (std::find(waiting_.begin(), waiting_.end(), id) != waiting_.end())
          continue;  // a waiting disk, just put outside
        if (!passed_through_aperture(settings_.silo, engine.state(id).position)) {
          ++res.escapes;  // through a wall: not flow, and the clog clock runs on
          reinject(engine, id, res);
          continue;
        }
        flow = true;
        const Species sp = disks_.species[id];
        (sp == Species::kOriginal ? res.exits_original : res.exits_added)++;
        observer.on_exit({t - t0, id, sp});
        reinject(engine, id, res);
      }
      if (flow) last_exit = t;
    }
    // The queue is tried at exits and at the protocol's own instants, not at a frame alone: frames
    // are output, and each try takes a new index of the re-injection stream.
    const bool frame_only =
        exits.empty() && t >= target && t_frame < std::min({t_kick, t_clog, t_report, t_end});
    if (!frame_only) release_waiting(engine);
    if (t < target) continue;  // stopped early (exits, a stop request): the instant is ahead
    if (target == t_frame) {
      observer.on_frame(t - t0, states(engine));
      ++next_frame;
    }
    if (t >= t_end) break;
    if (target == t_kick) {
      engine.apply_impulses(kick_impulses(next_kick));
      ++next_kick;
      ++res.kicks;
    }
    if (target == t_clog && last_exit + settings_.clog_time <= t) {
      const std::vector<Vec2> at = positions(engine);
      check_integrity(at);
      const ArchQuery q{&settings_.silo, &at, &radii_, settings_.contact_tolerance,
                        engine.wall_skin()};
      ArchRecord rec;
      rec.index = static_cast<int>(res.arches_removed + res.arches_not_found);
      rec.time = t - t0;
      rec.all = states(engine);
      if (auto arch = find_arch(q)) {
        rec.disks = *arch;
        ++res.arches_removed;
        for (int id : rec.disks) res.added_in_arches += disks_.species[id] == Species::kAdded;
      } else {
        ++res.arches_not_found;
      }
      observer.on_arch(rec);
      for (int id : rec.disks) reinject(engine, id, res);
      last_exit = t;  // the clock restarts
    }
    if (target == t_report) {
      check_integrity(positions(engine));
      progress(t);
      ++next_report;
      state.reinjections = reinjections_;
      state.waiting = waiting_;
      observer.on_checkpoint(state);
    }
  }
  // The reports check every whole simulated second; the last stretch (all of a run shorter than
  // a second) is checked here.
  check_integrity(positions(engine));
  // A complete discharge lasted `duration`: engine.time() - t0 rounds in the last place (t0 is
  // not 0), and gave 7.999999999999999 s for 8 s and a Q of 7.875000000000001 for 63 exits.
  res.duration = engine.time() >= t_end ? duration : engine.time() - t0;
  progress(engine.time());
  return res;
}

}  // namespace clogsim
