#include "tools/configuration.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include "events/edmd_engine.hpp"

namespace clogsim {

void RunSettings::describe(SettingsRegistry& r) {
  r.add("run.engine", &engine, "contact engine", {"box2d", "edmd"});
  r.add("run.duration", &duration, "s", "discharge time after the aperture opens",
        SettingsRegistry::Range{0.0, 1e9, true});
  r.add("run.seed", &seed, "seed of every random stream (deposit, kicks, re-injection)");
  r.add("run.out", &out, "output folder (empty: runs/<timestamp>-<seed>)");
  r.add("run.frames", &frames, "s", "simulated time between trajectory frames (0: no frames)",
        SettingsRegistry::Range{0.0, 1e9});
}

Configuration::Configuration() {
  run.describe(registry);
  experiment.describe(registry);
  box2d.describe(registry);
  edmd.describe(registry);
}

void Configuration::validate() const {
  experiment.validate();
  // As for the kick and clog clocks (experiment_settings.cpp): frames closer than a microsecond
  // stop advancing time (at 1e-300 s every frame fell at t = 0, and the run wrote a gigabyte of
  // them in 5 s without moving).
  if (run.frames > 0.0 && run.frames < 1e-6) {
    std::ostringstream os;
    os << "run.frames = " << run.frames
       << " s: frames must be at least 1e-06 s apart (or 0: no frames)";
    throw SettingsError(os.str());
  }
  // No disk could pass an aperture narrower than the smallest disk, the walls' skin included
  // (Box2D's act box2d.edge_radius beyond their segments): Q = 0, and at edge_radius = 0.09 m not
  // a word (0.5 m gave only an overlap warning).
  {
    const ExperimentSettings& e = experiment;
    const double smallest = e.smallest_radius();
    const double skin = wall_skin_of(*this);
    const double clear = 2.0 * (e.silo.aperture_half_width - skin);
    if (clear <= 2.0 * smallest) {
      std::ostringstream os;
      os << "the aperture lets no disk through: 2 x (silo.aperture_half_width = "
         << e.silo.aperture_half_width << " m";
      if (skin > 0.0) os << " - box2d.edge_radius = " << skin << " m";
      os << ") = " << clear << " m is not wider than the smallest disk's diameter, "
         << 2.0 * smallest << " m";
      throw SettingsError(os.str());
    }
  }
  // Box2D keeps the experiment's clocks on its step grid: a step longer than the kick period
  // would merge kicks (at 1 s, five kicks of a 0.5 s run became one, and it ran 0.9 s), and one
  // longer than the clog time would find the same clog again and again in one frozen state (at
  // clog_time = 1e-6 s, 250226 times in a 0.5 s run, with a 1.29 GB arches.jsonl).
  const std::pair<const char*, double> clocks[] = {
      {"experiment.kick_period", experiment.kick_period},
      {"experiment.clog_time", experiment.clog_time}};
  // And its discharge ends on the grid: a run.duration between two grid points ran to the next
  // one (0.0015 s with steps of 1 ms: 0.002 s, recorded as such, against the 0.0015 s asked).
  if (run.engine == "box2d") {
    const double steps = run.duration / box2d.time_step;
    if (std::abs(steps - std::round(steps)) > 1e-9 * steps) {
      std::ostringstream os;
      os << "run.duration = " << run.duration << " s is not a whole number of Box2D steps "
         << "(box2d.time_step = " << box2d.time_step << " s): the run would end at "
         << std::ceil(steps) * box2d.time_step << " s; give a multiple of the step";
      throw SettingsError(os.str());
    }
  }
  for (const auto& [name, period] : clocks)
    if (run.engine == "box2d" && box2d.time_step > period) {
      std::ostringstream os;
      os << "box2d.time_step = " << box2d.time_step << " s is longer than " << name << " = "
         << period << " s: the experiment's clocks could not be kept on Box2D's step grid";
      throw SettingsError(os.str());
    }
}

namespace {

// The section and the key that an assignment "section.key=value" names, trimmed.
std::pair<std::string, std::string> assigned_setting(const std::string& s) {
  const std::string name = s.substr(0, s.find('='));
  const auto dot = name.find('.');
  return {trim(name.substr(0, dot)), dot == std::string::npos ? "" : trim(name.substr(dot + 1))};
}

}  // namespace

std::vector<std::string> other_engine_assignments(const std::vector<std::string>& sets,
                                                  const std::string& engine) {
  std::vector<std::string> other;
  for (const std::string& s : sets) {
    const std::string section = assigned_setting(s).first;
    if ((section == "box2d" || section == "edmd") && section != engine) other.push_back(s);
  }
  return other;
}

std::vector<std::string> non_engine_assignments(const std::vector<std::string>& sets) {
  std::vector<std::string> ignored;
  for (const std::string& s : sets) {
    const auto [section, key] = assigned_setting(s);
    if (section != "box2d" && section != "edmd" && !(section == "run" && key == "engine"))
      ignored.push_back(s);
  }
  return ignored;
}

std::string first_difference(const nlohmann::json& a, const nlohmann::json& b,
                             const std::string& a_name, const std::string& b_name) {
  std::set<std::string> keys;
  for (const auto* j : {&a, &b})
    for (auto s = j->begin(); s != j->end(); ++s)
      for (auto k = s.value().begin(); k != s.value().end(); ++k)
        keys.insert(s.key() + "." + k.key());
  for (const auto& key : keys) {
    const nlohmann::json::json_pointer p("/" + key.substr(0, key.find('.')) + "/" +
                                         key.substr(key.find('.') + 1));
    const std::string va = a.contains(p) ? a[p].dump() : "(absent)";
    const std::string vb = b.contains(p) ? b[p].dump() : "(absent)";
    if (va != vb) return key + " = " + va + " in " + a_name + ", " + vb + " in " + b_name;
  }
  return "";
}

nlohmann::json without_other_engines(nlohmann::json j, const std::set<std::string>& used) {
  for (const char* engine : {"box2d", "edmd"})
    if (!used.count(engine)) j.erase(engine);
  return j;
}

std::string sleep_outruns_kicks_warning(const Configuration& config) {
  const ExperimentSettings& e = config.experiment;
  // (no warning where the engine does not sleep, without gravity, or where there are no kicks)
  if (config.run.engine != "edmd" || config.edmd.sleep_speed <= 0.0 || e.gravity <= 0.0 ||
      e.kick_max_impulse <= 0.0)
    return "";
  const double original_mass = e.mass_of(e.original_radius);
  const double largest = (e.global_kick ? 2.0 : 1.0) * e.kick_max_impulse / original_mass;
  if (config.edmd.sleep_speed < largest) return "";
  std::ostringstream os;
  os << "edmd.sleep_speed = " << config.edmd.sleep_speed
     << " m/s is not below the largest velocity change a kick gives an original disk, " << largest
     << " m/s (experiment.kick_max_impulse / its mass"
     << (e.global_kick ? ", twice with the global kick" : "")
     << "): a kicked original disk can fall asleep again at its first supported collision, so "
        "the kicks can hardly break a clog of original disks";
  return os.str();
}

double wall_skin_of(const Configuration& config) {
  return config.run.engine == "box2d" ? config.box2d.edge_radius : 0.0;
}

std::unique_ptr<Engine> make_engine(const std::string& name, const Configuration& config,
                                    const Scene& scene) {
  if (name == "box2d") return std::make_unique<Box2DEngine>(scene, config.box2d);
  if (name == "edmd") return std::make_unique<EdmdEngine>(scene, config.edmd);
  throw SettingsError("run.engine = '" + name + "' is not allowed: one of box2d edmd");
}

}  // namespace clogsim
