// Named settings: one registry that knows every configurable value of a run by its key
// ("section.name"), its unit and documentation, its default and its allowed range.
//
// Each settings struct (experiment, Box2D, EDMD, ...) keeps plain fields with their defaults and a
// `describe(SettingsRegistry&)` that registers them. Config files and `--set key=value` both go
// through SettingsRegistry::set, which is the one door at which bad input is refused: unknown
// keys (with the nearest known name suggested), values that are not numbers, values out of range.
// A range check that depends on several settings (an aperture wider than the silo) belongs to the
// struct that owns them, in a `validate()` that throws SettingsError.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace clogsim {

/// A user-input error: its message is one sentence that names the setting, the value and what is
/// allowed. The command line prints it and exits with status 2.
class SettingsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The whole of the text file `file` (what it is, e.g. "config file", names it in the errors):
/// SettingsError if it cannot be read, is a folder, holds more than `max_bytes` (an endless
/// device such as /dev/zero, or the wrong file) or a NUL byte (not text).
std::string read_text_input(const std::filesystem::path& file, const std::string& what,
                            std::size_t max_bytes);

/// Levenshtein distance between two words, for "did you mean" suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The shortest decimal text that reads back to `v` (1e+300, 0.01): for numbers in messages,
/// where std::to_string prints 300 digits or rounds 1e-7 to 0.000000.
std::string shortest_text(double v);

/// `s` without leading and trailing white space.
std::string trim(const std::string& s);

/// `s` safe to print on a terminal: control bytes other than line break and tab (an escape
/// sequence in a binary file named as a config) as \xNN.
std::string printable(const std::string& s);

/// `s` quoted in a message: its first `max_bytes` bytes, then "..." if there were more.
std::string excerpt(const std::string& s, std::size_t max_bytes = 80);

/// Where an INI comment starts in `line`: the first '#' or ';' that begins the line or follows a
/// space or tab; npos if none. (A string setting holding one is refused: config.ini could not
/// hold it.)
std::size_t comment_start(const std::string& line);

/// Why an INI file could not hold `value` as a setting's value ("" if it can): a comment start
/// in it (comment_start), or a line break.
std::string ini_cannot_hold(const std::string& value);

/// The trimmed entries of the comma list `text`, the value of `key` (named in the errors):
/// refuses an empty list and an empty entry.
std::vector<std::string> split_list(const std::string& key, const std::string& text);

class SettingsRegistry {
 public:
  /// A real number in [min, max]; an open end excludes the bound itself.
  struct Range {
    double min;
    double max;
    bool min_open = false;
    bool max_open = false;
  };

  void add(const std::string& key, double* value, const std::string& unit, const std::string& doc,
           Range range);
  void add(const std::string& key, int* value, const std::string& doc, int min, int max);
  void add(const std::string& key, std::uint64_t* value, const std::string& doc);
  void add(const std::string& key, bool* value, const std::string& doc);
  /// A string; if `choices` is not empty the value must be one of them.
  void add(const std::string& key, std::string* value, const std::string& doc,
           std::vector<std::string> choices = {});

  /// Set `key` from text. Throws SettingsError for an unknown key or a bad value.
  void set(const std::string& key, const std::string& text);
  /// Parse "key=value" (the form of --set).
  void set_assignment(const std::string& assignment);
  /// Read an INI file: "[section]" headers, "name = value" lines, comments from a '#' or ';' that
  /// begins the line or follows a blank (comment_start). A folder is refused.
  void load_ini(const std::filesystem::path& file);

  bool contains(const std::string& key) const;
  /// The value of `key` as text (as it would be written to a config file).
  std::string text(const std::string& key) const;
  /// All settings as nested JSON objects {section: {name: value}}.
  nlohmann::json to_json() const;
  /// All settings as an INI file, each preceded by its documentation and range.
  std::string to_ini() const;
  /// The known key closest to `key` (Levenshtein distance), for error messages.
  std::string nearest_key(const std::string& key) const;

 private:
  struct Entry {
    std::string key;
    std::string doc;
    std::string allowed;  // human description of the allowed values
    std::function<void(const std::string&)> parse;
    std::function<std::string()> print;
    std::function<nlohmann::json()> json;
  };
  const Entry* find(const std::string& key) const;
  void add_entry(Entry e);
  std::vector<Entry> entries_;
};

}  // namespace clogsim
