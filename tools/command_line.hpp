// The command-line parsing that every clogsim subcommand shares: its documented options plus one
// positional argument (a config, scene or run folder), which --help does not list as an option.
#pragma once

#include <boost/program_options.hpp>
#include <string>
#include <vector>

namespace clogsim {

/// Parses `args` against `options` and one positional argument stored as `positional`
/// (described as `what` in errors). Throws boost::program_options::error for unknown options
/// or a second positional argument.
inline boost::program_options::variables_map parse_arguments(
    const std::vector<std::string>& args,
    const boost::program_options::options_description& options, const char* positional,
    const char* what) {
  namespace po = boost::program_options;
  po::options_description hidden;
  hidden.add_options()(positional, po::value<std::string>(), what);
  po::options_description all;
  all.add(options).add(hidden);
  po::positional_options_description pos;
  pos.add(positional, 1);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
  po::notify(vm);
  return vm;
}

}  // namespace clogsim
