// clogsim: the command line. Subcommands live in tools/*_command.cpp; this file dispatches and
// turns errors into exit codes: 2 for bad input (a sentence naming the setting), 1 for a failure
// during the run, 0 for success.
#include <boost/program_options/errors.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "core/build_id.hpp"
#include "core/settings.hpp"
#include "core/version.hpp"
#include "tools/commands.hpp"
#include "tools/configuration.hpp"

namespace {

const char* kUsage =
    "clogsim - vibrated hard disks flowing and clogging through a 2D hopper\n"
    "\n"
    "usage: clogsim <command> [options]      (clogsim <command> --help for each)\n"
    "\n"
    "commands:\n"
    "  run [CONFIG]   the paper's experiment on one engine (--engine edmd|box2d, default edmd)\n"
    "  simulate SCENE.json --until T\n"
    "                 a scene of your own (JSON: walls or a periodic box, disks) on one engine;\n"
    "                 prints, or writes to --out FILE, its state at T\n"
    "  sweep CONFIG --out DIR   many realizations over engines x r x chi (--jobs, --shard, MPI)\n"
    "  clog-survival RUN   kick the clogged states of a run again, on either engine: do its\n"
    "                 arches hold? (--engine, --for T, --trials N)\n"
    "  arch-finder RUN... --tolerance T   find the arches of a run's clogged states again with\n"
    "                 another contact tolerance: which removals would change\n"
    "  clog-statics RUN...   do a run's clogged states stand by statics: the least residual\n"
    "                 forces of the disks at rest, and the arch's share (Python, scipy)\n"
    "  config         print every setting with its default and documentation (an INI file)\n"
    "  analyze DIR    report.md and the paper's figures from a sweep (Python, matplotlib)\n"
    "  crosscheck     both engines on the same realizations, compared (Python)\n"
    "  snapshot RUN   draw a run at an arch removal (--arch K) or a time (--time T)\n"
    "  movie RUN...   render one or more runs side by side (needs run --frames)\n"
    "\n"
    "  --version      print the version\n"
    "  --help         this text\n";

/// This binary's own path, for the Python commands that call it back.
std::string self_path(const char* argv0) {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : p.string();
}

}  // namespace

namespace clogsim {
int config_command(const std::vector<std::string>& args) {
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h")) {
    std::cout
        << "clogsim config\n\nPrints every setting as an INI file: its documentation, unit, "
           "allowed range and default.\nSave it, edit it and pass it to `clogsim run CONFIG`.\n";
    return 0;
  }
  if (!args.empty()) throw SettingsError("config takes no arguments, got '" + args[0] + "'");
  Configuration config;
  std::cout << config.registry.to_ini();
  return 0;
}
}  // namespace clogsim

namespace {

int dispatch(const std::string& cmd, const std::vector<std::string>& args, const char* argv0) {
  try {
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage;
      return 0;
    }
    if (cmd == "--version") {
      std::cout << "clogsim " << clogsim::kVersion << " (build " << clogsim::build_id() << ")\n";
      return 0;
    }
    if (cmd == "run") return clogsim::run_command(args);
    if (cmd == "config") return clogsim::config_command(args);
    if (cmd == "simulate") return clogsim::simulate_command(args);
    if (cmd == "sweep") return clogsim::sweep_command(args);
    if (cmd == "clog-survival") return clogsim::clog_survival_command(args);
    if (cmd == "arch-finder") return clogsim::arch_finder_command(args);
    for (const char* py : {"analyze", "snapshot", "movie", "crosscheck"})
      if (cmd == py) return clogsim::python_command(cmd, self_path(argv0), args);
    if (cmd == "clog-statics")  // tools/py/clog_statics.py
      return clogsim::python_command("clog_statics", self_path(argv0), args);
    std::cerr << "clogsim: unknown command '" << clogsim::printable(clogsim::excerpt(cmd))
              << "'\n\n"
              << kUsage;
    return 2;
  } catch (const clogsim::SettingsError& e) {
    std::cerr << "clogsim: " << clogsim::printable(e.what()) << "\n";
    return 2;
  } catch (const boost::program_options::error& e) {
    std::cerr << "clogsim " << cmd << ": " << clogsim::printable(e.what()) << " (see clogsim "
              << cmd << " --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "clogsim: error: " << clogsim::printable(e.what()) << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const int status = dispatch(argv[1], std::vector<std::string>(argv + 2, argv + argc), argv[0]);
  // What went to standard output must have arrived: `clogsim config > my.ini` on a full disk
  // left a cut file and status 0.
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "clogsim: error: cannot write to the standard output: " << std::strerror(errno)
              << "\n";
    return status != 0 ? status : 1;
  }
  return status;
}
