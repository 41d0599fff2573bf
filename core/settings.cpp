#include "core/settings.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

namespace clogsim {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::string printable(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\n' && c != '\t') || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

std::string excerpt(const std::string& s, std::size_t max_bytes) {
  return s.size() <= max_bytes ? s : s.substr(0, max_bytes) + "...";
}

std::string shortest_text(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::vector<std::string> split_list(const std::string& key, const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item = trim(item);
    if (item.empty())
      throw SettingsError(key + " = '" + text + "' has an empty entry: give a comma list");
    out.push_back(item);
  }
  if (out.empty()) throw SettingsError(key + " is empty: give at least one value");
  if (trim(text).back() == ',')  // (getline yields no entry after a last comma)
    throw SettingsError(key + " = '" + text + "' has an empty entry: give a comma list");
  return out;
}

// A comment starts at a '#' or ';' that begins the line or follows a blank: "x = 3  # m" is 3,
// "out = runs/a#2" keeps its '#'.
std::size_t comment_start(const std::string& line) {
  for (std::size_t k = line.find_first_of("#;"); k != std::string::npos;
       k = line.find_first_of("#;", k + 1))
    if (k == 0 || line[k - 1] == ' ' || line[k - 1] == '\t') return k;
  return std::string::npos;
}

std::string ini_cannot_hold(const std::string& value) {
  if (comment_start(value) != std::string::npos)
    return "a '#' or ';' after a blank (or first) starts a comment in an INI file";
  if (value.find_first_of("\n\r") != std::string::npos)
    return "a line break would end the line in an INI file";
  return "";
}

namespace {

double parse_double(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  // ERANGE also flags an underflow (1e-310, a subnormal, or 1e-400, rounded to 0): a finite value,
  // left to the setting's range; only an overflow (+-HUGE_VAL) is refused here. strtod also reads
  // hexadecimal (0x10 = 16), which no physicist means: decimal only.
  if (t.empty() || end != t.c_str() + t.size() || (errno == ERANGE && std::abs(v) > 1.0) ||
      !std::isfinite(v) || t.find_first_of("xX") != std::string::npos)
    throw SettingsError(key + " = '" + t + "' is not a finite number");
  return v;
}

long long parse_integer(const std::string& key, const std::string& text) {
  const std::string t = trim(text);
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size() || errno == ERANGE)
    throw SettingsError(key + " = '" + t + "' is not a whole number");
  return v;
}

std::string range_text(const SettingsRegistry::Range& r) {
  return std::string(r.min_open ? "(" : "[") + shortest_text(r.min) + ", " + shortest_text(r.max) +
         (r.max_open ? ")" : "]");
}

}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

void SettingsRegistry::add_entry(Entry e) {
  if (find(e.key)) throw std::logic_error("setting registered twice: " + e.key);
  entries_.push_back(std::move(e));
}

void SettingsRegistry::add(const std::string& key, double* value, const std::string& unit,
                           const std::string& doc, Range range) {
  const std::string allowed = range_text(range) + (unit.empty() ? "" : " " + unit);
  add_entry({key, doc + (unit.empty() ? "" : " [" + unit + "]"), allowed,
             [=](const std::string& text) {
               const double v = parse_double(key, text);
               const bool low = range.min_open ? v <= range.min : v < range.min;
               const bool high = range.max_open ? v >= range.max : v > range.max;
               if (low || high)
                 throw SettingsError(key + " = " + trim(text) + " is outside the allowed range " +
                                     allowed);
               *value = v;
             },
             [=] { return shortest_text(*value); }, [=] { return nlohmann::json(*value); }});
}

void SettingsRegistry::add(const std::string& key, int* value, const std::string& doc, int min,
                           int max) {
  const std::string allowed =
      "whole numbers in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  add_entry({key, doc, allowed,
             [=](const std::string& text) {
               const long long v = parse_integer(key, text);
               if (v < min || v > max)
                 throw SettingsError(key + " = " + trim(text) + " is outside the allowed range " +
                                     allowed);
               *value = static_cast<int>(v);
             },
             [=] { return std::to_string(*value); }, [=] { return nlohmann::json(*value); }});
}

void SettingsRegistry::add(const std::string& key, std::uint64_t* value, const std::string& doc) {
  add_entry({key, doc, "whole numbers in [0, 2^64)",
             [=](const std::string& text) {
               const std::string t = trim(text);
               char* end = nullptr;
               errno = 0;
               const unsigned long long v = std::strtoull(t.c_str(), &end, 10);
               // digits only: strtoull would also take a sign (and wrap "-1" to 2^64 - 1)
               const bool digits = !t.empty() && std::isdigit(static_cast<unsigned char>(t[0]));
               if (!digits || end != t.c_str() + t.size() || errno == ERANGE)
                 throw SettingsError(key + " = '" + t + "' is not a whole number in [0, 2^64)");
               *value = v;
             },
             [=] { return std::to_string(*value); }, [=] { return nlohmann::json(*value); }});
}

void SettingsRegistry::add(const std::string& key, bool* value, const std::string& doc) {
  add_entry({key, doc, "true or false",
             [=](const std::string& text) {
               std::string t = trim(text);
               std::transform(t.begin(), t.end(), t.begin(),
                              [](unsigned char c) { return std::tolower(c); });
               if (t == "true" || t == "1" || t == "yes" || t == "on")
                 *value = true;
               else if (t == "false" || t == "0" || t == "no" || t == "off")
                 *value = false;
               else
                 throw SettingsError(key + " = '" + trim(text) +
                                     "' is not true or false (nor 1 or 0, yes or no, on or off)");
             },
             [=] { return std::string(*value ? "true" : "false"); },
             [=] { return nlohmann::json(*value); }});
}

void SettingsRegistry::add(const std::string& key, std::string* value, const std::string& doc,
                           std::vector<std::string> choices) {
  std::string allowed = "any text";
  if (!choices.empty()) {
    allowed = "one of";
    for (const auto& c : choices) allowed += " " + c;
  }
  add_entry({key, doc, allowed,
             [=](const std::string& text) {
               const std::string t = trim(text);
               if (!choices.empty() &&
                   std::find(choices.begin(), choices.end(), t) == choices.end())
                 throw SettingsError(key + " = '" + t + "' is not allowed: " + allowed);
               if (const std::string why = ini_cannot_hold(t); !why.empty())
                 throw SettingsError(key + " = '" + t + "': " + why +
                                     ", so config.ini could not hold this value");
               *value = t;
             },
             [=] { return *value; }, [=] { return nlohmann::json(*value); }});
}

const SettingsRegistry::Entry* SettingsRegistry::find(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

bool SettingsRegistry::contains(const std::string& key) const {
  return find(key) != nullptr;
}

std::string SettingsRegistry::nearest_key(const std::string& key) const {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& e : entries_) {
    const std::size_t d = edit_distance(key, e.key);
    if (d < best_d) best_d = d, best = e.key;
  }
  return best;
}

void SettingsRegistry::set(const std::string& key, const std::string& text) {
  const Entry* e = find(trim(key));
  if (!e) {
    std::string msg = "unknown setting '" + trim(key) + "'";
    const std::string near = nearest_key(trim(key));
    if (!near.empty()) msg += " (did you mean '" + near + "'?)";
    throw SettingsError(msg);
  }
  e->parse(text);
}

void SettingsRegistry::set_assignment(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw SettingsError("--set '" + assignment + "' is not of the form section.key=value");
  set(assignment.substr(0, eq), assignment.substr(eq + 1));
}

std::string read_text_input(const std::filesystem::path& file, const std::string& what,
                            std::size_t max_bytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))  // (an ifstream opens a folder and reads nothing)
    throw SettingsError(what + " '" + file.string() + "' is a folder, not a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SettingsError("cannot read " + what + " '" + file.string() + "'");
  std::string text;
  char buffer[65536];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    const std::string_view chunk(buffer, static_cast<std::size_t>(in.gcount()));
    if (chunk.find('\0') != std::string_view::npos)  // (checked as read: /dev/zero never ends)
      throw SettingsError(what + " '" + file.string() + "' holds a NUL byte: not a text file");
    if (text.size() + chunk.size() > max_bytes)
      throw SettingsError(what + " '" + file.string() + "' holds more than " +
                          std::to_string(max_bytes) + " bytes: not a " + what);
    text += chunk;
  }
  if (in.bad()) throw SettingsError("cannot read " + what + " '" + file.string() + "'");
  return text;
}

void SettingsRegistry::load_ini(const std::filesystem::path& file) {
  // (a config.ini is some 7 kB; 16 MiB is more than any)
  std::string text = read_text_input(file, "config file", std::size_t{16} << 20);
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a UTF-8 mark (Windows editors)
  std::istringstream in(text);
  std::string line, section;
  int number = 0;
  std::map<std::string, int> seen;  // key -> line: a key set twice in one file is a slip
  while (std::getline(in, line)) {
    ++number;
    const auto hash = comment_start(line);
    const std::string t = trim(hash == std::string::npos ? line : line.substr(0, hash));
    if (t.empty()) continue;
    const std::string where = file.string() + ":" + std::to_string(number) + ": ";
    if (t.front() == '[') {
      if (t.back() != ']')
        throw SettingsError(where + "unclosed section header '" + excerpt(t) + "'");
      section = trim(t.substr(1, t.size() - 2));
      continue;
    }
    const auto eq = t.find('=');
    if (eq == std::string::npos)
      throw SettingsError(where + "expected 'name = value', got '" + excerpt(t) + "'");
    const std::string name = trim(t.substr(0, eq));
    const std::string key = section.empty() ? name : section + "." + name;
    if (const auto [at, fresh] = seen.emplace(key, number); !fresh)
      throw SettingsError(where + "'" + key + "' is set twice in this file (line " +
                          std::to_string(at->second) + " and here): keep one");
    try {
      set(key, t.substr(eq + 1));
    } catch (const SettingsError& err) {
      throw SettingsError(where + err.what());
    }
  }
}

std::string SettingsRegistry::text(const std::string& key) const {
  const Entry* e = find(key);
  if (!e) throw std::logic_error("no such setting: " + key);
  return e->print();
}

nlohmann::json SettingsRegistry::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : entries_) {
    const auto dot = e.key.find('.');
    j[e.key.substr(0, dot)][e.key.substr(dot + 1)] = e.json();
  }
  return j;
}

std::string SettingsRegistry::to_ini() const {
  std::map<std::string, std::vector<const Entry*>> sections;
  std::vector<std::string> order;
  for (const auto& e : entries_) {
    const std::string s = e.key.substr(0, e.key.find('.'));
    if (!sections.count(s)) order.push_back(s);
    sections[s].push_back(&e);
  }
  std::ostringstream os;
  for (const auto& s : order) {
    os << "[" << s << "]\n";
    for (const Entry* e : sections[s])
      os << "# " << e->doc << "; allowed: " << e->allowed << "\n"
         << e->key.substr(e->key.find('.') + 1) << " = " << e->print() << "\n";
    os << "\n";
  }
  return os.str();
}

}  // namespace clogsim
