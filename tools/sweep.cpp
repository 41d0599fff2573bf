// `clogsim sweep`: the plan of a sweep, its run folders, results.csv, and the local scheduler.
//
// Each realization runs in a child process (fork, no exec): a crash, an abort or a kill loses
// that realization only, and the Box2D library's global counters (b2_toiCalls, ...) are never
// shared between two simulations. A child dies with its parent (PR_SET_PDEATHSIG), so a killed
// sweep leaves no orphan writing into a folder that the resumed sweep redoes.
//
// Resuming is a rescan: a realization is done when its summary.json says "complete": true (and
// not "interrupted") and its config.ini equals the one the sweep would write (run.out aside, so
// that DIR may be moved or mounted elsewhere). An unfinished one of the sweep's settings is
// removed and run again (an edmd one continues from its checkpoint); a folder of other settings
// is kept and reported as an error; one that another process holds (runs/<name>.lock) is left to
// it.
#include "tools/sweep.hpp"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "core/build_id.hpp"
#include "core/experiment.hpp"
#include "core/random.hpp"
#include "core/run_output.hpp"
#include "core/version.hpp"
#include "tools/command_line.hpp"
#include "tools/commands.hpp"
#include "tools/realization.hpp"

namespace fs = std::filesystem;
namespace po = boost::program_options;

namespace clogsim {
namespace {

/// Settings that the sweep sets for each realization; a sweep config may not set them.
const std::map<std::string, std::string> kPerRealization = {
    {"run.engine", "sweep.engines"},
    {"run.seed", "sweep.base_seed"},
    {"run.out", "the sweep's --out"},
    {"experiment.size_ratio", "sweep.size_ratios"},
    {"experiment.mixing_ratio", "sweep.mixing_ratios"}};

/// Settings JSON ({section: {name: value}}) without the keys a sweep sets per realization.
nlohmann::json comparable(nlohmann::json j) {
  for (const auto& [key, by] : kPerRealization) {
    const auto dot = key.find('.');
    if (j.contains(key.substr(0, dot))) j[key.substr(0, dot)].erase(key.substr(dot + 1));
  }
  return j;
}

/// Writes `text` to `path` through a temp file unique to this process, then renames it: safe when
/// several processes (shards on several nodes) write the same file.
void replace_file(const fs::path& path, const std::string& text) {
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  const fs::path tmp = path.string() + "." + host + "." + std::to_string(getpid()) + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) {
  g_stop = true;
}

}  // namespace

std::string read_text_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json run_summary(const fs::path& dir, const std::string& name) {
  return nlohmann::json::parse(read_text_file(dir / "runs" / name / "summary.json"));
}

long long event_count(const nlohmann::json& summary) {
  if (!summary.contains("counters")) return -1;
  const auto& c = summary["counters"];
  for (const char* k : {"events_total", "steps", "events"})
    if (c.contains(k) && c[k].is_number_integer()) return c[k].get<long long>();
  return -1;
}

void SweepSettings::describe(SettingsRegistry& r) {
  r.add("sweep.engines", &engines, "comma list of engines (box2d, edmd)");
  r.add("sweep.size_ratios", &size_ratios, "comma list of size ratios r in (0, 1]");
  r.add("sweep.mixing_ratios", &mixing_ratios,
        "comma list of mixing ratios chi in [0, 1) (chi = 0 is run once per engine)");
  r.add("sweep.realizations", &realizations, "realizations per (engine, r, chi)", 1, 1000000);
  r.add("sweep.base_seed", &base_seed,
        "seed of realization i: RandomStream(base_seed, kSweep, i).bits()");
}

std::unique_ptr<SweepPlan> SweepPlan::load(const fs::path& file) {
  std::unique_ptr<SweepPlan> plan(new SweepPlan);
  plan->sweep_.describe(plan->base_.registry);

  // The keys a sweep sets itself are refused, and a config without [sweep] is a run config.
  std::ifstream in(file);
  if (!in) throw SettingsError("cannot read sweep config '" + file.string() + "'");
  std::string line, section;
  bool has_sweep = false;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto hash = comment_start(line);
    const std::string t = trim(hash == std::string::npos ? line : line.substr(0, hash));
    if (t.empty()) continue;
    if (t.front() == '[' && t.back() == ']') {
      section = trim(t.substr(1, t.size() - 2));
      has_sweep = has_sweep || section == "sweep";
      continue;
    }
    const std::string name = trim(t.substr(0, t.find('=')));
    const std::string key = section.empty() ? name : section + "." + name;
    has_sweep = has_sweep || key.rfind("sweep.", 0) == 0;
    const auto it = kPerRealization.find(key);
    if (it != kPerRealization.end())
      throw SettingsError(file.string() + ":" + std::to_string(number) + ": " + key +
                          " is set by the sweep for each realization (from " + it->second +
                          "): remove it");
  }
  if (!has_sweep)
    throw SettingsError("sweep config '" + file.string() +
                        "' has no [sweep] section (engines, size_ratios, mixing_ratios, "
                        "realizations, base_seed; see clogsim sweep --help)");
  plan->base_.registry.load_ini(file);
  const SweepSettings& s = plan->sweep_;

  // Each listed value goes through the registry's own checks.
  Configuration probe;
  auto parse = [&](const std::string& list_key, const std::string& list, const std::string& key) {
    std::vector<std::string> texts;
    for (const auto& v : split_list(list_key, list)) {
      try {
        probe.registry.set(key, v);
      } catch (const SettingsError& e) {
        throw SettingsError(list_key + ": " + e.what());
      }
      const std::string text = probe.registry.text(key);
      if (std::find(texts.begin(), texts.end(), text) != texts.end())
        throw SettingsError(list_key + " = '" + list + "' lists " + v + " twice");
      texts.push_back(text);
    }
    return texts;
  };
  const auto engines = parse("sweep.engines", s.engines, "run.engine");
  std::vector<double> rs, chis;
  for (const auto& t : parse("sweep.size_ratios", s.size_ratios, "experiment.size_ratio"))
    rs.push_back(std::stod(t));
  for (const auto& t : parse("sweep.mixing_ratios", s.mixing_ratios, "experiment.mixing_ratio"))
    chis.push_back(std::stod(t));

  const nlohmann::json all = plan->base_.registry.to_json();
  for (auto sec = all.begin(); sec != all.end(); ++sec) {
    if (sec.key() == "sweep") continue;
    for (auto k = sec.value().begin(); k != sec.value().end(); ++k) {
      const std::string key = sec.key() + "." + k.key();
      if (!kPerRealization.count(key))
        plan->assignments_.emplace_back(key, plan->base_.registry.text(key));
    }
  }

  for (const auto& engine : engines)
    for (std::size_t ir = 0; ir < rs.size(); ++ir)
      for (const double chi : chis) {
        if (chi == 0.0 && ir > 0) continue;  // the pure system does not depend on r
        for (int i = 0; i < s.realizations; ++i) {
          SweepItem item{engine,
                         rs[ir],
                         chi,
                         i,
                         RandomStream(s.base_seed, Stream::kSweep, std::uint64_t(i)).bits(),
                         ""};
          item.name = engine + "_r" + shortest_text(item.r) + "_chi" + shortest_text(chi) + "_" +
                      std::to_string(i);
          if (i == 0) {  // every (engine, r, chi) passes the checks a run makes before it starts
            Configuration c;
            plan->configure(item, c, "unused");
            try {
              c.validate();
              Experiment experiment(c.experiment, item.seed);  // checks that the disks fit
              make_engine(engine, c, experiment.scene());
            } catch (const SettingsError& e) {
              throw SettingsError("sweep point " + engine + ", r = " + shortest_text(item.r) +
                                  ", chi = " + shortest_text(chi) + ": " + e.what());
            }
            // (its text depends on none of r, chi: said once, not once per sweep point)
            const std::string w = sleep_outruns_kicks_warning(c);
            if (!w.empty() && std::find(plan->warnings_.begin(), plan->warnings_.end(), w) ==
                                  plan->warnings_.end())
              plan->warnings_.push_back(w);
          }
          plan->items_.push_back(std::move(item));
        }
      }
  return plan;
}

std::string SweepPlan::resolved_ini() const {
  std::ostringstream os;
  os << "# clogsim " << kVersion << " (build " << build_id()
     << ") sweep: the resolved sweep config. run.engine, run.seed,\n"
     << "# run.out, experiment.size_ratio and experiment.mixing_ratio are set per realization.\n";
  std::istringstream in(base_.registry.to_ini());
  std::string line, section, comment;
  while (std::getline(in, line)) {
    if (!line.empty() && line.front() == '[') section = line.substr(1, line.size() - 2);
    if (!line.empty() && line.front() == '#') {
      comment = line;  // documentation of the next setting
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq != std::string::npos && kPerRealization.count(section + "." + line.substr(0, eq))) {
      comment.clear();
      continue;
    }
    if (!comment.empty()) os << comment << "\n";
    comment.clear();
    os << line << "\n";
  }
  return os.str();
}

nlohmann::json SweepPlan::settings_json() const {
  std::set<std::string> engines;
  for (const auto& item : items_) engines.insert(item.engine);
  return without_other_engines(comparable(base_.registry.to_json()), engines);
}

void SweepPlan::configure(const SweepItem& item, Configuration& config,
                          const fs::path& run_dir) const {
  for (const auto& [key, text] : assignments_) config.registry.set(key, text);
  config.registry.set("run.engine", item.engine);
  config.registry.set("experiment.size_ratio", shortest_text(item.r));
  config.registry.set("experiment.mixing_ratio", shortest_text(item.chi));
  config.registry.set("run.seed", std::to_string(item.seed));
  config.registry.set("run.out", run_dir.string());
}

RunState run_state(const SweepPlan& plan, const SweepItem& item, const fs::path& dir,
                   std::string* why) {
  const fs::path run = dir / "runs" / item.name;
  auto say = [&](RunState s, const std::string& w) {
    if (why) *why = w;
    return s;
  };
  if (!fs::exists(run)) return RunState::kMissing;
  // Not ours to remove: a plain file there was deleted and the realization redone.
  if (!fs::is_directory(run)) return say(RunState::kMismatch, "it is not a folder");
  if (!fs::exists(run / "config.ini")) return say(RunState::kIncomplete, "no config.ini");
  Configuration got, want;
  try {
    got.registry.load_ini(run / "config.ini");
  } catch (const SettingsError& e) {
    return say(RunState::kMismatch, std::string("its config.ini cannot be read: ") + e.what());
  }
  plan.configure(item, want, run);
  nlohmann::json g = without_other_engines(got.registry.to_json(), {item.engine}),
                 w = without_other_engines(want.registry.to_json(), {item.engine});
  g["run"].erase("out");
  w["run"].erase("out");
  const std::string diff = first_difference(g, w, "its config.ini", "the sweep");
  if (!diff.empty()) return say(RunState::kMismatch, diff);
  try {
    const auto s = nlohmann::json::parse(read_text_file(run / "summary.json"));
    if (!s.value("complete", false) || s.value("interrupted", true))
      return say(RunState::kIncomplete, "not complete");
  } catch (const std::exception&) {
    return say(RunState::kIncomplete, "no readable summary.json");
  }
  return RunState::kComplete;
}

void claim_sweep_dir(const SweepPlan& plan, const fs::path& dir) {
  prepare_output_folder(dir / "runs", "sweep --out");
  const fs::path ini = dir / "sweep.ini";
  if (!fs::exists(ini)) {
    // link() fails if another shard created sweep.ini first: then that one is checked below.
    char host[256] = "host";
    gethostname(host, sizeof host - 1);
    const fs::path tmp =
        dir / (".sweep.ini." + std::string(host) + "." + std::to_string(getpid()) + ".tmp");
    std::ofstream(tmp, std::ios::binary | std::ios::trunc) << plan.resolved_ini();
    if (link(tmp.c_str(), ini.c_str()) != 0 && errno != EEXIST)
      throw std::runtime_error("cannot create " + ini.string() + ": " + std::strerror(errno));
    fs::remove(tmp);
  }
  std::unique_ptr<SweepPlan> there;
  try {
    there = SweepPlan::load(ini);
  } catch (const SettingsError& e) {
    throw SettingsError("--out " + dir.string() + " holds a sweep.ini this clogsim cannot read (" +
                        e.what() + "): use another --out");
  }
  const std::string diff = first_difference(there->settings_json(), plan.settings_json(),
                                            "its sweep.ini", "this config");
  if (!diff.empty())
    throw SettingsError("--out " + dir.string() + " holds another sweep (" + diff +
                        "): use another --out, or the same config to resume it");
}

std::vector<std::string> write_results(const SweepPlan& plan, const fs::path& dir, bool strict) {
  // Scan and write as one: two sweeps into one DIR could otherwise rename an older scan over a
  // newer one and leave out a realization that had just finished.
  fs::create_directories(dir / "runs");
  const RunLock lock(dir / "runs" / "results.csv.lock", true);
  if (strict && fs::is_directory(dir / "runs")) {
    std::set<std::string> names;
    for (const auto& item : plan.items()) names.insert(item.name);
    for (const auto& entry : fs::directory_iterator(dir / "runs"))
      if (entry.is_directory() && !names.count(entry.path().filename().string()))
        throw SettingsError(entry.path().string() + " is not a realization of the sweep in " +
                            (dir / "sweep.ini").string() + ": remove it or merge elsewhere");
  }
  std::string csv =
      "engine,r,chi,realization,seed,Q,Q_tilde,exits_original,exits_added,arches_removed,"
      "added_per_arch,events,escapes,max_overlap,max_outside,arches_not_found,wall_seconds\n";
  std::vector<std::string> missing;
  for (const auto& item : plan.items()) {
    std::string why;
    const RunState state = run_state(plan, item, dir, &why);
    if (state == RunState::kMismatch && strict)
      throw SettingsError((dir / "runs" / item.name).string() +
                          " was run with another config than the sweep's (" + why + ")");
    if (state != RunState::kComplete) {
      missing.push_back(item.name);
      continue;
    }
    const auto s = run_summary(dir, item.name);
    const long long n_events = event_count(s);
    const std::string events = n_events < 0 ? "" : std::to_string(n_events);
    // Integrity (empty for summaries written before it was recorded): disks that left through a
    // wall, the deepest overlap relative to the smaller radius, and the most disks found outside
    // the silo at once; and the clogs at which the arch finder found no arch (the clock restarted,
    // nothing removed). Each empty where the summary does not hold it.
    std::string escapes, overlap, outside, not_found;
    if (s.contains("integrity")) {
      const auto& integrity = s["integrity"];
      escapes = std::to_string(integrity["escapes"].get<long>());
      overlap = shortest_text(integrity["max_overlap"].get<double>());
      if (integrity.contains("max_outside"))
        outside = std::to_string(integrity["max_outside"].get<long>());
    }
    if (s.contains("arches_not_found"))
      not_found = std::to_string(s["arches_not_found"].get<long>());
    char wall[32];
    std::snprintf(wall, sizeof wall, "%.2f", s["wall_seconds"].get<double>());
    csv +=
        item.engine + "," + shortest_text(item.r) + "," + shortest_text(item.chi) + "," +
        std::to_string(item.realization) + "," + std::to_string(item.seed) + "," +
        shortest_text(s["Q"].get<double>()) + "," + shortest_text(s["Q_tilde"].get<double>()) +
        "," + std::to_string(s["exits_original"].get<long>()) + "," +
        std::to_string(s["exits_added"].get<long>()) + "," +
        std::to_string(s["arches_removed"].get<long>()) + "," +
        (s["added_per_arch"].is_number() ? shortest_text(s["added_per_arch"].get<double>()) : "") +
        "," + events + "," + escapes + "," + overlap + "," + outside + "," + not_found + "," +
        wall + "\n";
  }
  replace_file(dir / "results.csv", csv);
  return missing;
}

int run_sweep_item(const SweepPlan& plan, const SweepItem& item, const fs::path& dir,
                   const std::atomic<bool>* stop) {
  const fs::path run = dir / "runs" / item.name;
  try {
    fs::create_directories(dir / "runs");
    // One process per realization (RunLock): two sweeps into one DIR (the same command started
    // twice, a re-queued Slurm task beside the one still running, shards of different N) would
    // otherwise resume from each other's checkpoints, or clear each other's folders.
    const fs::path lock_file = run_lock_file(run);
    const RunLock lock(lock_file);
    if (!lock.held()) {
      std::fprintf(stderr,
                   "clogsim sweep: %s: another process is running it (it holds %s): left to "
                   "that one; run this sweep again once it has ended\n",
                   item.name.c_str(), lock_file.c_str());
      return kLeftToAnotherProcess;
    }
    // Read again under the lock: another process may have finished it since the sweep listed it.
    std::string why;
    const RunState state = run_state(plan, item, dir, &why);
    if (state == RunState::kComplete) return 0;
    if (state == RunState::kMismatch)  // hours of another configuration's run, maybe
      throw SettingsError(run.string() + " was run with other settings (" + why +
                          "): it is kept as it is; remove it to redo it with these settings, or "
                          "continue it with the clogsim and the config that wrote it");
    Configuration config;
    plan.configure(item, config, run);
    config.validate();
    RealizationOptions options;
    options.stop = stop;
    // A realization stopped in flight continues from its last checkpoint (edmd runs write one
    // every simulated second) if it has a usable one; a damaged one is redone from scratch. Any
    // other refusal (a checkpoint of other settings, of another version or scene, one that cannot
    // be opened, a folder that cannot be written) is an error that leaves the folder as it is:
    // it may hold hours of a run.
    options.resume = fs::exists(run / kCheckpointFile);
    nlohmann::json s;
    if (options.resume) {
      try {
        s = run_realization(config, run, options);
      } catch (const CheckpointDamaged& e) {
        std::fprintf(stderr, "clogsim sweep: %s: cannot resume (%s): redone from scratch\n",
                     item.name.c_str(), e.what());
        options.resume = false;
      }
    }
    if (!options.resume) {
      fs::remove_all(run);  // a half-written folder of a killed sweep is redone from scratch
      s = run_realization(config, run, options);
    }
    return s["interrupted"].get<bool>() ? 130 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "clogsim sweep: %s: error: %s\n", item.name.c_str(), e.what());
    return 1;
  }
}

struct SweepSignals::Saved {
  struct sigaction int_, term_;
};
SweepSignals::SweepSignals() : saved_(new Saved) {
  g_stop = false;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &saved_->int_);
  sigaction(SIGTERM, &sa, &saved_->term_);
}
SweepSignals::~SweepSignals() {
  sigaction(SIGINT, &saved_->int_, nullptr);
  sigaction(SIGTERM, &saved_->term_, nullptr);
}
std::atomic<bool>& sweep_stop_flag() {
  return g_stop;
}

std::vector<std::size_t> pending_items(const SweepPlan& plan, const fs::path& dir, int shard_k,
                                       int shard_n, std::size_t* slice_size) {
  std::vector<std::size_t> todo;
  *slice_size = 0;
  for (std::size_t i = 0; i < plan.items().size(); ++i) {
    if (shard_n > 0 && int(i % std::size_t(shard_n)) != shard_k - 1) continue;
    ++*slice_size;
    if (run_state(plan, plan.items()[i], dir) != RunState::kComplete) todo.push_back(i);
  }
  return todo;
}

namespace {

/// The local scheduler: up to `jobs` child processes at once.
int sweep_local(const SweepPlan& plan, const fs::path& dir, int jobs, int shard_k, int shard_n,
                double log_every) {
  claim_sweep_dir(plan, dir);
  for (const auto& w : plan.warnings())
    std::fprintf(stderr, "clogsim sweep: warning: %s\n", w.c_str());
  std::size_t slice = 0;
  const auto todo = pending_items(plan, dir, shard_k, shard_n, &slice);
  SweepSignals signals;
  SweepProgress progress(slice, slice - todo.size(), todo.size(), dir, log_every,
                         plan.settings_json()["run"]["duration"].get<double>());
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, bad = 0, left = 0;
  bool forwarded = false;
  const pid_t parent = getpid();
  while ((next < todo.size() && !g_stop) || !running.empty()) {
    while (!g_stop && running.size() < std::size_t(jobs) && next < todo.size()) {
      const SweepItem& item = plan.items()[todo[next]];
      std::fflush(nullptr);
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(1);
        const int code = run_sweep_item(plan, item, dir, &g_stop);
        std::fflush(nullptr);
        _exit(code);
      }
      progress.started(item);
      running[pid] = todo[next++];
    }
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int st = 0;
      if (waitpid(it->first, &st, WNOHANG) != it->first) {
        ++it;
        continue;
      }
      const int status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      if (status == kLeftToAnotherProcess)
        ++left;
      else if (status != 0)
        ++bad;
      progress.finished(plan.items()[it->second], status);
      // results.csv grows as realizations finish, so that it is current while a long sweep runs
      // and after a kill (shards leave it to --merge: several processes share the folder)
      if (status == 0 && shard_n == 0) write_results(plan, dir, false);
      it = running.erase(it);
      reaped = true;
    }
    if (g_stop && !forwarded) {  // a SIGTERM to the sweep alone (kill, Slurm) stops its children
      for (const auto& r : running) kill(r.first, SIGTERM);
      forwarded = true;
    }
    if (!reaped) {
      progress.redraw();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }
  progress.end();
  if (shard_n == 0) {
    const auto missing = write_results(plan, dir, false);
    std::fprintf(
        stderr, "clogsim sweep: %s: %zu rows%s\n", (dir / "results.csv").c_str(),
        plan.items().size() - missing.size(),
        missing.empty() ? "" : (", " + std::to_string(missing.size()) + " missing").c_str());
  } else {
    std::fprintf(stderr,
                 "clogsim sweep: shard %d/%d finished; once every shard is, run "
                 "`clogsim sweep --merge %s`\n",
                 shard_k, shard_n, dir.c_str());
  }
  if (g_stop) return 130;
  return bad > 0 ? 1 : left > 0 ? kLeftToAnotherProcess : 0;
}

int merge(const fs::path& dir) {
  std::unique_ptr<SweepPlan> plan;
  if (!path_exists(dir / "sweep.ini", "--merge " + dir.string()))
    throw SettingsError("--merge " + dir.string() + ": no sweep.ini there (not a sweep folder)");
  plan = SweepPlan::load(dir / "sweep.ini");
  const auto missing = write_results(*plan, dir, true);
  std::fprintf(stderr, "clogsim sweep: %s: %zu of %zu realizations\n",
               (dir / "results.csv").c_str(), plan->items().size() - missing.size(),
               plan->items().size());
  if (missing.empty()) return 0;
  std::fprintf(stderr, "clogsim sweep: %zu missing:", missing.size());
  for (const auto& m : missing) std::fprintf(stderr, " %s", m.c_str());
  std::fprintf(stderr, "\n");
  return 1;
}

/// The world size announced by an MPI launcher (OpenMPI, MPICH/Hydra, Slurm + PMIx), or 0.
int mpi_world_size_from_env() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* s = std::getenv(v)) return std::atoi(s);
  if (std::getenv("PMIX_RANK"))
    if (const char* s = std::getenv("SLURM_STEP_NUM_TASKS")) return std::atoi(s);
  return 0;
}

const char* kSweepHelp =
    "clogsim sweep SWEEP_CONFIG --out DIR [--jobs N] [--shard K/N]\n"
    "clogsim sweep --merge DIR\n"
    "clogsim sweep --status DIR\n"
    "mpirun -np P clogsim sweep SWEEP_CONFIG --out DIR [--shard K/N]   (built with CLOGSIM_MPI)\n"
    "\n"
    "Runs every realization of engines x size_ratios x mixing_ratios (chi = 0 once per engine),\n"
    "each in DIR/runs/<engine>_r<r>_chi<chi>_<i>/, then writes DIR/results.csv (one row per\n"
    "realization; every column but the last, wall_seconds, is reproducible). Re-running the same\n"
    "command resumes: complete realizations are kept, the others redone (edmd realizations\n"
    "continue from their last checkpoint, every simulated second). A realization run, or\n"
    "checkpointed, with other settings fails with the setting named, and its folder is kept;\n"
    "one that another process is running (it holds DIR/runs/<name>.lock) is left to it.\n"
    "Exit status: 0 all done, 1 a realization failed, 130 stopped by a signal, 75 none failed\n"
    "but some were left to other processes (run the command again once they have ended).\n"
    "\n"
    "SWEEP_CONFIG is a run config (clogsim config) plus a section\n"
    "  [sweep]\n"
    "  engines = box2d, edmd\n"
    "  size_ratios = 0.2, 0.4\n"
    "  mixing_ratios = 0, 0.2, 0.4\n"
    "  realizations = 10\n"
    "  base_seed = 1\n"
    "It may not set run.engine, run.seed, run.out, experiment.size_ratio, "
    "experiment.mixing_ratio.\n"
    "\n"
    "Options";

}  // namespace

int sweep_command(const std::vector<std::string>& args) {
  po::options_description opts(kSweepHelp);
  opts.add_options()("help,h", "this help")("out", po::value<std::string>(),
                                            "the sweep's folder (required)")(
      "jobs,j", po::value<int>()->default_value(1), "realizations run at once on this machine")(
      "shard", po::value<std::string>(),
      "K/N: run only the realizations whose index i (in results.csv order, from 0) has\n"
      "i mod N = K - 1; K from 1 to N (Slurm array task ids 1..N, GNU parallel {#}).\n"
      "Shards write no results.csv: merge them")(
      "merge", po::value<std::string>(), "DIR: rebuild DIR/results.csv from all run folders")(
      "status", po::value<std::string>(),
      "DIR: print how far every realization has got (a Markdown table; safe beside a\n"
      "running sweep) and the core-hours the rest needs at the pace so far")(
      "mpi", "use MPI even if the launcher is not recognised (built with CLOGSIM_MPI)")(
      "log-every", po::value<double>()->default_value(600.0),
      "off a terminal, print every this many seconds how far each running realization has\n"
      "got (simulated time, exits, and the wall time left at its pace of discharge);\n"
      "0: never");
  const po::variables_map vm = parse_arguments(args, opts, "config", "sweep config");
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return 0;
  }
  if (vm.count("status")) {
    if (vm.count("config") || vm.count("out") || vm.count("shard") || vm.count("merge"))
      throw SettingsError(
          "sweep --status DIR takes no config, --out, --shard or --merge: it reads "
          "DIR/sweep.ini");
    const fs::path dir = vm["status"].as<std::string>();
    if (!path_exists(dir / "sweep.ini", "--status " + dir.string()))
      throw SettingsError("--status " + dir.string() + ": no sweep.ini there (not a sweep folder)");
    std::cout << status_table(sweep_status(*SweepPlan::load(dir / "sweep.ini"), dir));
    return 0;
  }
  if (vm.count("merge")) {
    if (vm.count("config") || vm.count("out") || vm.count("shard"))
      throw SettingsError(
          "sweep --merge DIR takes no config, --out or --shard: it reads "
          "DIR/sweep.ini");
    return merge(vm["merge"].as<std::string>());
  }
  if (!vm.count("config")) throw SettingsError("sweep needs a SWEEP_CONFIG file (see --help)");
  if (!vm.count("out")) throw SettingsError("sweep needs --out DIR, the sweep's folder");
  const int jobs = vm["jobs"].as<int>();
  if (jobs < 1 || jobs > 4096)
    throw SettingsError("--jobs " + std::to_string(jobs) +
                        " is outside the allowed range [1, 4096]");
  int shard_k = 0, shard_n = 0;
  if (vm.count("shard")) {
    const std::string s = vm["shard"].as<std::string>();
    const auto slash = s.find('/');
    char* end = nullptr;
    bool ok = slash != std::string::npos && slash > 0;
    if (ok) {  // (read as long and bounded: int(4294967297) was shard 1)
      errno = 0;
      const long k = std::strtol(s.c_str(), &end, 10);
      ok = end == s.c_str() + slash;
      const long n = std::strtol(s.c_str() + slash + 1, &end, 10);
      ok = ok && *end == '\0' && slash + 1 < s.size() && errno == 0 && k >= 1 && n >= 1 &&
           k <= INT_MAX && n <= INT_MAX;  // (int(-4294967295) was 1 too)
      shard_k = ok ? int(k) : 0;
      shard_n = ok ? int(n) : 0;
    }
    if (!ok || shard_n < 1 || shard_k < 1 || shard_k > shard_n)
      throw SettingsError("--shard '" + s + "' is not K/N with 1 <= K <= N (K counts from 1)");
  }
  const double log_every = vm["log-every"].as<double>();
  if (!(log_every >= 0.0) || !std::isfinite(log_every))
    throw SettingsError("--log-every " + shortest_text(log_every) +
                        " must be a finite number of seconds >= 0");
  const fs::path config = vm["config"].as<std::string>(), dir = vm["out"].as<std::string>();
  // Each realization's config.ini names its folder, DIR/runs/<name>: a folder it could not hold
  // would fail every realization, and only once the sweep had started.
  if (const std::string why = ini_cannot_hold(dir.string()); !why.empty())
    throw SettingsError("--out '" + dir.string() + "': " + why +
                        ", so it cannot be written in the realizations' config.ini (run.out); "
                        "choose another folder name");
  const int world = mpi_world_size_from_env();
  if (vm.count("mpi") || world > 1) {
#ifdef CLOGSIM_WITH_MPI
    if (!vm["jobs"].defaulted())
      throw SettingsError("--jobs has no meaning under MPI: each rank runs one realization");
    return sweep_mpi(config, dir, shard_k, shard_n, log_every);
#else
    throw SettingsError("this clogsim was built without MPI (cmake -DCLOGSIM_MPI=ON): under " +
                        std::to_string(world) +
                        " MPI ranks every rank would run the whole sweep; use --jobs or --shard");
#endif
  }
  const auto plan = SweepPlan::load(config);
  return sweep_local(*plan, dir, jobs, shard_k, shard_n, log_every);
}

}  // namespace clogsim
