#include "core/trajectory.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace clogsim {
namespace {

constexpr const char* kProperties =
    "species:S:1:pos:R:3:id:I:1:radius:R:1:angle:R:1:velo:R:2:omega:R:1";

/// Shortest text that reads back to the same double (the same rule as egress.csv).
void put(std::string& out, double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  out.append(buf, end);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

[[noreturn]] void fail(long line, const std::string& what) {
  throw std::runtime_error("trajectory line " + std::to_string(line) + ": " + what);
}

double to_double(std::string_view s, long line) {
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    fail(line, "'" + std::string(s) + "' is not a number");
  return v;
}

long to_long(std::string_view s, long line) {
  long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    fail(line, "'" + std::string(s) + "' is not an integer");
  return v;
}

/// The value of key=value or key="v a l u e" in an extended-XYZ comment line; empty if absent.
std::string_view header_value(std::string_view comment, std::string_view key) {
  std::size_t pos = 0;
  while ((pos = comment.find(key, pos)) != std::string_view::npos) {
    const bool starts = pos == 0 || comment[pos - 1] == ' ' || comment[pos - 1] == '\t';
    const std::size_t eq = pos + key.size();
    if (starts && eq < comment.size() && comment[eq] == '=') {
      std::size_t b = eq + 1;
      if (b < comment.size() && comment[b] == '"') {
        const std::size_t e = comment.find('"', b + 1);
        return e == std::string_view::npos ? std::string_view() : comment.substr(b + 1, e - b - 1);
      }
      std::size_t e = b;
      while (e < comment.size() && comment[e] != ' ' && comment[e] != '\t' && comment[e] != '\r')
        ++e;
      return comment.substr(b, e - b);
    }
    pos = eq;
  }
  return {};
}

/// Column layout of a frame, from its Properties= value.
struct Columns {
  int species = -1, x = -1, y = -1, id = -1, radius = -1, angle = -1, vx = -1, vy = -1, omega = -1;
  int count = 0;
};

Columns parse_properties(std::string_view props, long line) {
  Columns c;
  std::vector<std::string_view> f;
  std::size_t i = 0;
  while (i <= props.size()) {
    const std::size_t j = std::min(props.find(':', i), props.size());
    f.push_back(props.substr(i, j - i));
    i = j + 1;
  }
  if (f.size() % 3 != 0) fail(line, "Properties= must be name:type:count triples");
  for (std::size_t k = 0; k < f.size(); k += 3) {
    const std::string_view name = f[k];
    const int n = static_cast<int>(to_long(f[k + 2], line));
    const int at = c.count;
    if (name == "species") c.species = at;
    if (name == "pos" && n >= 2) {
      c.x = at;
      c.y = at + 1;
    }
    if (name == "id") c.id = at;
    if (name == "radius") c.radius = at;
    if (name == "angle") c.angle = at;
    if (name == "velo" && n >= 2) {
      c.vx = at;
      c.vy = at + 1;
    }
    if (name == "omega") c.omega = at;
    c.count += n;
  }
  if (c.species < 0 || c.x < 0 || c.id < 0 || c.radius < 0)
    fail(line, "Properties= needs species, pos, id and radius");
  return c;
}

}  // namespace

std::string format_trajectory_frame(double time, const std::vector<DiskState>& states,
                                    const DiskSet& disks, const SiloShape& silo) {
  double dmax = 0.0;
  for (const auto& p : disks.properties) dmax = std::max(dmax, 2.0 * p.radius);
  std::string out;
  out.reserve(96 * states.size() + 256);
  out += std::to_string(states.size());
  out += "\nLattice=\"";
  put(out, silo.width);
  out += " 0 0 0 ";
  put(out, silo.total_height);
  out += " 0 0 0 ";
  put(out, dmax);
  out += "\" Origin=\"";
  put(out, -0.5 * silo.width);
  out += " 0 ";
  put(out, -0.5 * dmax);
  out += "\" pbc=\"F F F\" Properties=";
  out += kProperties;
  out += " Time=";
  put(out, time);
  out += '\n';
  for (std::size_t i = 0; i < states.size(); ++i) {
    const DiskState& s = states[i];
    out += species_name(disks.species[i]);
    for (double v : {s.position.x(), s.position.y()}) {
      out += ' ';
      put(out, v);
    }
    out += " 0 ";
    out += std::to_string(i);
    for (double v :
         {disks.properties[i].radius, s.angle, s.velocity.x(), s.velocity.y(), s.omega}) {
      out += ' ';
      put(out, v);
    }
    out += '\n';
  }
  return out;
}

TrajectoryWriter::TrajectoryWriter(const std::filesystem::path& path, const Experiment& experiment,
                                   bool append)
    : path_(path), experiment_(experiment) {
  file_ = std::fopen(path_.c_str(), append ? "a" : "w");
  if (!file_)
    throw std::runtime_error("cannot create " + path_.string() + ": " + std::strerror(errno));
}

TrajectoryWriter::~TrajectoryWriter() {
  if (file_) std::fclose(file_);
}

void TrajectoryWriter::on_frame(double time, const std::vector<DiskState>& states) {
  // One fwrite of the whole frame, then a flush: a kill leaves complete frames and at most one
  // cut frame at the end (see parse_trajectory).
  const std::string text =
      format_trajectory_frame(time, states, experiment_.disks(), experiment_.settings().silo);
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size() || std::fflush(file_) != 0)
    throw std::runtime_error("write error in " + path_.string() + ": " + std::strerror(errno));
  ++frames_;
}

std::vector<TrajectoryFrame> parse_trajectory(std::string_view text) {
  std::vector<TrajectoryFrame> frames;
  std::size_t pos = 0;
  long line_no = 0;
  // The next whole line (without its newline); false at the end of the text or if the last line
  // has no newline (a cut frame).
  auto next_line = [&](std::string_view& line) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) return false;
    line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    return true;
  };
  std::string_view line;
  while (next_line(line)) {
    const auto count_tokens = split(line);
    if (count_tokens.empty() && pos >= text.size()) break;  // a blank last line
    if (count_tokens.size() != 1) fail(line_no, "expected the number of disks");
    const long n = to_long(count_tokens[0], line_no);
    if (n < 0) fail(line_no, "negative number of disks");
    std::string_view comment;
    if (!next_line(comment)) break;
    const Columns c = parse_properties(header_value(comment, "Properties"), line_no);
    TrajectoryFrame f;
    const std::string_view t = header_value(comment, "Time");
    if (t.empty()) fail(line_no, "no Time= in the header");
    f.time = to_double(t, line_no);
    const auto lat = split(header_value(comment, "Lattice"));
    if (lat.size() == 9) f.lattice = Vec2(to_double(lat[0], line_no), to_double(lat[4], line_no));
    const auto org = split(header_value(comment, "Origin"));
    if (org.size() >= 2) f.origin = Vec2(to_double(org[0], line_no), to_double(org[1], line_no));
    f.disks.resize(static_cast<std::size_t>(n));
    bool cut = false;
    for (auto& d : f.disks) {
      if (!next_line(line)) {
        cut = true;
        break;
      }
      const auto tok = split(line);
      if (static_cast<int>(tok.size()) != c.count)
        fail(line_no, "expected " + std::to_string(c.count) + " columns, found " +
                          std::to_string(tok.size()));
      if (tok[c.species] == "original")
        d.species = Species::kOriginal;
      else if (tok[c.species] == "added")
        d.species = Species::kAdded;
      else
        fail(line_no, "unknown species '" + std::string(tok[c.species]) + "'");
      d.id = static_cast<int>(to_long(tok[c.id], line_no));
      d.radius = to_double(tok[c.radius], line_no);
      d.state.position = Vec2(to_double(tok[c.x], line_no), to_double(tok[c.y], line_no));
      if (c.angle >= 0) d.state.angle = to_double(tok[c.angle], line_no);
      if (c.vx >= 0)
        d.state.velocity = Vec2(to_double(tok[c.vx], line_no), to_double(tok[c.vy], line_no));
      if (c.omega >= 0) d.state.omega = to_double(tok[c.omega], line_no);
    }
    if (cut) break;
    frames.push_back(std::move(f));
  }
  return frames;
}

std::vector<TrajectoryFrame> read_trajectory(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string() + ": " + std::strerror(errno));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_trajectory(text);
}

}  // namespace clogsim
