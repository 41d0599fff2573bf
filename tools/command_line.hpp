// The command-line parsing that every clogsim subcommand shares: its documented options plus its
// positional arguments (a config, scene or run folder, or several), which --help does not list as
// options.
#pragma once

#include <boost/program_options.hpp>
#include <string>
#include <vector>

namespace clogsim {

/// Parses `args` against `options`, with `count` positional arguments (-1: any number) stored as
/// `positional` with the value semantic `value` (described as `what` in errors). Throws
/// boost::program_options::error for unknown options or a positional argument too many.
inline boost::program_options::variables_map parse_with_positionals(
    const std::vector<std::string>& args,
    const boost::program_options::options_description& options, const char* positional,
    const boost::program_options::value_semantic* value, int count, const char* what) {
  namespace po = boost::program_options;
  po::options_description hidden;
  hidden.add_options()(positional, value, what);
  po::options_description all;
  all.add(options).add(hidden);
  po::positional_options_description pos;
  pos.add(positional, count);
  po::variables_map vm;
  po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
  po::notify(vm);
  return vm;
}

/// One positional argument, a std::string.
inline boost::program_options::variables_map parse_arguments(
    const std::vector<std::string>& args,
    const boost::program_options::options_description& options, const char* positional,
    const char* what) {
  return parse_with_positionals(args, options, positional,
                                boost::program_options::value<std::string>(), 1, what);
}

/// Any number of positional arguments, a std::vector<std::string>.
inline boost::program_options::variables_map parse_argument_list(
    const std::vector<std::string>& args,
    const boost::program_options::options_description& options, const char* positional,
    const char* what) {
  return parse_with_positionals(args, options, positional,
                                boost::program_options::value<std::vector<std::string>>(), -1,
                                what);
}

}  // namespace clogsim
