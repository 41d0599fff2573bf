// The subcommands of the clogsim program; each returns the process exit status and throws
// SettingsError (status 2) for bad input.
#pragma once

#include <atomic>
#include <string>
#include <vector>

namespace clogsim {
/// Makes SIGINT and SIGTERM set the returned flag (a run stops cleanly, keeping what it wrote).
const std::atomic<bool>* stop_on_signals();
int run_command(const std::vector<std::string>& args);
int config_command(const std::vector<std::string>& args);
int simulate_command(const std::vector<std::string>& args);
int sweep_command(const std::vector<std::string>& args);
int clog_survival_command(const std::vector<std::string>& args);
int arch_finder_command(const std::vector<std::string>& args);
/// `clogsim NAME ...` for the commands in tools/py/NAME.py; `self` is this binary's path.
int python_command(const std::string& name, const std::string& self,
                   const std::vector<std::string>& args);
}  // namespace clogsim
