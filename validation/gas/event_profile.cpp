// event_profile: where the event-driven engine spends its events in the paper's experiment.
//
// Runs the experiment (core/experiment.hpp) on EdmdEngine with the default settings and, every
// --slice seconds of the discharge, records the events executed in the slice, how many of them
// were TC-elastic collisions, and how many disks were awake at its end. It prints the events of
// the discharge grouped by the time since the last kick (kicks every 0.1 s) and by the number of
// awake disks, and the events per second per awake disk. With --out it writes one CSV row per
// slice: t_end, events, elastic_tc, awake, kinetic_energy (translational, J).
// Settings as in `clogsim run` (--set KEY=VALUE, same checks); the engine is always edmd.
// Nothing is asserted: this is a profile of one run, like gas_benchmark.
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/experiment.hpp"
#include "core/run_output.hpp"
#include "core/settings.hpp"
#include "events/edmd_engine.hpp"
#include "tools/configuration.hpp"

namespace po = boost::program_options;
using namespace clogsim;

namespace {

struct Slice {
  double t_end;
  long long events;
  long long elastic_tc;
  int awake;
  double kinetic_energy;
};

class Profiler final : public ExperimentObserver {
 public:
  Profiler(const EdmdEngine& engine, const DiskSet& disks) : engine_(engine), disks_(disks) {}

  void on_frame(double time, const std::vector<DiskState>& states) override {
    const nlohmann::json c = engine_.counters();
    const long long events = c["events_total"].get<long long>();
    const long long tc = c["elastic_tc"].get<long long>();
    int awake = 0;
    double ke = 0.0;
    for (int i = 0; i < static_cast<int>(states.size()); ++i) {
      awake += engine_.asleep(i) ? 0 : 1;
      ke += 0.5 * disks_.properties[i].mass * states[i].velocity.squaredNorm();
    }
    if (started_) slices.push_back({time, events - events_, tc - tc_, awake, ke});
    started_ = true;  // the first frame is the opening: the deposit's events are not profiled
    events_ = events;
    tc_ = tc;
  }

  std::vector<Slice> slices;

 private:
  const EdmdEngine& engine_;
  const DiskSet& disks_;
  bool started_ = false;
  long long events_ = 0, tc_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  double slice = 0.005;
  std::string out;
  std::vector<std::string> sets;
  Configuration config;  // every setting of clogsim run, with its range checks
  config.run.duration = 10.0;
  config.run.seed = 3;
  config.experiment.mixing_ratio = 0.0;
  po::options_description opts("event_profile [options]");
  opts.add_options()("help", "this help")("chi", po::value<std::string>(), "mixing ratio (0)")(
      "r", po::value<std::string>(), "size ratio (0.4)")("seed", po::value<std::string>(),
                                                         "seed of the realization (3)")(
      "duration", po::value<std::string>(), "seconds of discharge (10)")(
      "set", po::value(&sets)->composing(), "KEY=VALUE, any setting of clogsim run (repeatable)")(
      "slice", po::value(&slice)->default_value(slice), "profile interval [s]")(
      "out", po::value(&out), "CSV of the slices");
  try {
    po::variables_map vm;
    po::store(po::parse_command_line(argc, argv, opts), vm);
    po::notify(vm);
    if (vm.count("help")) {
      std::cout << opts;
      return 0;
    }
    const std::pair<const char*, const char*> flags[] = {{"chi", "experiment.mixing_ratio"},
                                                         {"r", "experiment.size_ratio"},
                                                         {"seed", "run.seed"},
                                                         {"duration", "run.duration"}};
    for (const auto& [flag, key] : flags)
      if (vm.count(flag)) config.registry.set(key, vm[flag].as<std::string>());
    for (const std::string& a : sets) config.registry.set_assignment(a);
    config.validate();
    if (!(slice > 0.0) || slice > config.run.duration)
      throw SettingsError("--slice = " + std::to_string(slice) +
                          " is not allowed: need 0 < --slice <= run.duration");
  } catch (const std::exception& e) {
    std::cerr << "event_profile: " << e.what() << "\n";
    return 2;
  }
  try {
    const ExperimentSettings& settings = config.experiment;
    const double r = settings.size_ratio, chi = settings.mixing_ratio;
    const std::uint64_t seed = config.run.seed;
    Experiment experiment(settings, seed);
    EdmdEngine engine(experiment.scene(), config.edmd);
    Profiler profiler(engine, experiment.disks());
    const ExperimentResult res =
        experiment.run(engine, config.run.duration, profiler, nullptr, slice);

    long long total = 0, total_tc = 0;
    double awake_seconds = 0.0;
    std::map<int, long long> by_phase;                  // slice index since the last kick
    std::map<int, std::pair<long long, int>> by_awake;  // awake / 25 -> events, slices
    const double kick = settings.kick_period;
    double t_prev = 0.0;
    for (const Slice& s : profiler.slices) {
      total += s.events;
      total_tc += s.elastic_tc;
      awake_seconds += s.awake * (s.t_end - t_prev);
      const double phase = std::fmod(t_prev + 1e-12 * kick, kick);
      by_phase[static_cast<int>(phase / slice)] += s.events;
      auto& a = by_awake[s.awake / 25];
      a.first += s.events;
      a.second += 1;
      t_prev = s.t_end;
    }
    std::printf(
        "event_profile: edmd, r = %g, chi = %g, seed %llu, %g s of discharge (%ld exits, %ld "
        "arches removed), slices of %g s\n",
        r, chi, static_cast<unsigned long long>(seed), res.duration,
        res.exits_original + res.exits_added, res.arches_removed, slice);
    std::printf(
        "events %lld (%.3g per simulated s), TC-elastic %.1f %%, mean awake disks %.1f, "
        "events per awake disk per s %.3g\n",
        total, total / res.duration, 100.0 * total_tc / std::max(1LL, total),
        awake_seconds / res.duration, total / std::max(1e-300, awake_seconds));
    std::printf("\nby time since the last kick (kick every %g s)\n  %-12s %8s\n", kick,
                "since [ms]", "events %");
    for (const auto& [k, ev] : by_phase)
      std::printf("  %5.0f-%-5.0f %8.1f\n", 1e3 * k * slice, 1e3 * (k + 1) * slice,
                  100.0 * ev / std::max(1LL, total));
    std::printf("\nby awake disks at the end of the slice\n  %-9s %8s %8s\n", "awake", "slices %",
                "events %");
    for (const auto& [k, a] : by_awake)
      std::printf("  %3d-%-5d %8.1f %8.1f\n", 25 * k, 25 * k + 24,
                  100.0 * a.second / std::max<std::size_t>(1, profiler.slices.size()),
                  100.0 * a.first / std::max(1LL, total));
    if (!out.empty()) {
      const UniqueFile file(std::fopen(out.c_str(), "w"));
      if (!file) {
        std::cerr << "event_profile: cannot write " << out << "\n";
        return 1;
      }
      append_line(file.get(), "t_end,events,elastic_tc,awake,kinetic_energy\n", out);
      for (const Slice& s : profiler.slices) {
        char row[160];
        std::snprintf(row, sizeof row, "%.6f,%lld,%lld,%d,%.6e\n", s.t_end, s.events, s.elastic_tc,
                      s.awake, s.kinetic_energy);
        append_line(file.get(), row, out);
      }
    }
  } catch (const std::exception& e) {
    std::cerr << "event_profile: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
