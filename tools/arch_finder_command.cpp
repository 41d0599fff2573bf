// `clogsim arch-finder RUN_DIR... --tolerance T...`: how much the arch finder's contact definition
// matters, measured on the clogged states runs recorded, without simulating anything.
//
// Every record of RUN_DIR/arches.jsonl holds every disk at the instant a clog was ended (after
// clog_time without an exit). The arch is found again in that state with each contact tolerance
// asked for (experiment.contact_tolerance; the run's wall skin as its engine had it) and compared
// with what the run removed. The tolerance is used by the arch finder only, so a run made with
// another tolerance is the same run, bit for bit, up to the first record where the arch found
// differs; from there on it would diverge. What this counts is therefore exact: the clogs whose
// removal the reading changes, and the first of them.
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "core/arch.hpp"
#include "core/run_output.hpp"
#include "tools/clog_states.hpp"
#include "tools/command_line.hpp"
#include "tools/commands.hpp"
#include "tools/configuration.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace clogsim {
namespace {

std::string ids(const std::vector<int>& v) {
  std::string s;
  for (int id : v) s += (s.empty() ? "" : " ") + std::to_string(id);
  return s;
}

}  // namespace

int arch_finder_command(const std::vector<std::string>& args) {
  po::options_description opts(
      "clogsim arch-finder RUN_DIR... --tolerance T [--tolerance T2 ...] [options]\n\n"
      "Finds the arch of every clogged state of each run (arches.jsonl) again with each contact\n"
      "tolerance (a gap below T times the smaller radius is a contact), and compares it with the\n"
      "arch the run removed. A run made with tolerance T would be the same run up to the first\n"
      "state where they differ. Options");
  std::vector<double> tolerances;
  opts.add_options()("help,h", "this help")(
      "tolerance", po::value<std::vector<double>>(&tolerances)->composing(),
      "a contact tolerance to try, in [0, 1]; repeatable")(
      "out", po::value<std::string>(), "CSV file, one row per state and tolerance (replaced)");
  const po::variables_map vm = parse_argument_list(args, opts, "run", "run folder");
  const std::vector<std::string> runs =
      vm.count("run") ? vm["run"].as<std::vector<std::string>>() : std::vector<std::string>{};
  if (vm.count("help")) {
    std::cout << opts
              << "\nCSV columns: run, record (index in arches.jsonl), time [s], tolerance, "
                 "recorded (the arch the run removed, disk ids left to right; empty if it found "
                 "none), found (the arch found with this tolerance), same (1 if equal).\n";
    return 0;
  }
  if (runs.empty())
    throw SettingsError(
        "arch-finder needs run folders: clogsim arch-finder RUN_DIR... --tolerance T");
  if (tolerances.empty())
    throw SettingsError(
        "arch-finder needs at least one --tolerance T (the run's own is 0.05 by "
        "default)");
  for (double t : tolerances)
    if (!(t >= 0.0 && t <= 1.0))
      throw SettingsError("--tolerance " + shortest_text(t) + " is outside [0, 1]");

  UniqueFile file(nullptr);
  std::string out_path;
  if (vm.count("out")) {
    out_path = vm["out"].as<std::string>();
    file.reset(std::fopen(out_path.c_str(), "w"));
    if (!file) throw SettingsError("cannot write " + out_path);
    append_line(file.get(), "run,record,time,tolerance,recorded,found,same\n", out_path);
  }
  for (const std::string& run : runs) {
    const fs::path dir = run;
    if (!path_exists(dir / "config.ini", "'" + run + "'") || !fs::exists(dir / "arches.jsonl"))
      throw SettingsError("'" + run +
                          "' is not a run folder (it needs config.ini and arches.jsonl)");
    Configuration config;
    config.registry.load_ini(dir / "config.ini");
    config.validate();
    const ExperimentSettings& es = config.experiment;
    const DiskSet disks = make_disks(es);
    const std::vector<ClogState> clogs = read_clogs(dir / "arches.jsonl", disks, true);
    std::vector<double> radii;
    for (const auto& p : disks.properties) radii.push_back(p.radius);
    const double skin = wall_skin_of(config);  // what the run's engine gave its arch finder
    for (double tol : tolerances) {
      int same = 0, other = 0, none = 0, first = -1;
      double first_time = 0.0;
      for (const ClogState& c : clogs) {
        const ArchQuery q{&es.silo, &c.positions, &radii, tol, skin};
        const std::optional<std::vector<int>> arch = find_arch(q);
        const std::vector<int> found = arch ? *arch : std::vector<int>{};
        const bool equal = found == c.arch;
        if (equal)
          ++same;
        else if (found.empty())
          ++none;
        else
          ++other;
        if (!equal && first < 0) {
          first = c.index;
          first_time = c.time;
        }
        if (file) {
          std::ostringstream row;
          row.precision(17);
          row << run << "," << c.index << "," << c.time << "," << tol << "," << ids(c.arch) << ","
              << ids(found) << "," << (equal ? 1 : 0) << "\n";
          append_line(file.get(), row.str(), out_path);
        }
      }
      std::cout << run << ": tolerance " << tol << " (the run's " << es.contact_tolerance
                << "): " << clogs.size() << " clogged states, " << same << " the same arch, "
                << other << " another arch, " << none << " none where the run found one";
      if (first >= 0)
        std::cout << "; the run would diverge at record " << first << " (t = " << first_time
                  << " s)";
      else
        std::cout << "; the run would be the same";
      std::cout << "\n";
    }
  }
  return 0;
}

}  // namespace clogsim
