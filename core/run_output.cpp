#include "core/run_output.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "core/arch_angles.hpp"
#include "core/settings.hpp"

namespace clogsim {

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(errno));
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {  // (e.g. a folder of that name): no .tmp left behind
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("cannot replace " + path.string() + ": " + ec.message());
  }
}

bool path_exists(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (status.type() == std::filesystem::file_type::not_found) return false;
  if (ec) throw SettingsError(what + ": " + ec.message());
  return true;
}

void prepare_output_folder(const std::filesystem::path& dir, const std::string& key) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw SettingsError(key + " = '" + dir.string() +
                        "' cannot be created: " + (ec ? ec.message() : "not a folder"));
  const std::filesystem::path probe = dir / ".clogsim-write-test";
  std::FILE* f = std::fopen(probe.c_str(), "w");
  if (!f)
    throw SettingsError(key + " = '" + dir.string() +
                        "' cannot be written: " + std::strerror(errno));
  std::fclose(f);
  std::filesystem::remove(probe, ec);
}

RunWriter::RunWriter(const std::filesystem::path& dir, const Experiment& experiment,
                     std::function<nlohmann::json()> summary, bool append_to_files)
    : dir_(dir), experiment_(experiment), summary_(std::move(summary)) {
  const char* mode = append_to_files ? "a" : "w";
  egress_ = std::fopen((dir_ / "egress.csv").c_str(), mode);
  arches_ = std::fopen((dir_ / "arches.jsonl").c_str(), mode);
  if (!egress_ || !arches_)
    throw std::runtime_error("cannot create output files in " + dir_.string());
  if (!append_to_files) append(egress_, "egress.csv", "t,id,species\n");
}

RunWriter::~RunWriter() {
  if (egress_) std::fclose(egress_);
  if (arches_) std::fclose(arches_);
}

void append_line(std::FILE* f, const std::string& line, const std::string& where) {
  // One fwrite of a whole line, then a flush: a kill leaves only complete lines behind (short
  // writes to a local file are not split in practice).
  if (std::fwrite(line.data(), 1, line.size(), f) != line.size() || std::fflush(f) != 0)
    throw std::runtime_error("write error in " + where + ": " + std::strerror(errno));
}

void RunWriter::on_exit(const ExitRecord& e) {
  // Shortest text that reads back to the same double: the event-driven engine's exit times are
  // exact, and rounding them here would make ties out of distinct exits.
  char t[32];
  const auto end = std::to_chars(t, t + sizeof t, e.time).ptr;
  append(egress_, "egress.csv",
         std::string(t, end) + "," + std::to_string(e.id) + "," + species_name(e.species) + "\n");
}

void RunWriter::on_arch(const ArchRecord& a) {
  // One line per clog broken:
  //   index, time, found, disks (the arch, left wall to right: id, species, x, y, radius),
  //   n_added, branch_angles_deg (one per arch disk, core/arch_angles.hpp: the angle on the
  //   aperture side between the disk's two branch vectors; the end disks' wall contact counts),
  //   wall_contacts ([[x, y], [x, y]]: the end disks' contact points on the left and right
  //   hopper walls), max_angle_deg (largest over the inner disks; null for fewer than three
  //   disks), weak (max_angle_deg > 180), and all (every disk at that instant: id, species, x,
  //   y, radius, and its velocity vx, vy [m/s] and spin omega [rad/s]), so that the scene can be
  //   drawn later and its statics tested with the moving disks told apart (an event-driven
  //   sleeper, or a disk at rest, has all three exactly 0; tools/py/clog_statics.py).
  const auto& d = experiment_.disks();
  auto disk_json = [&](int id) {
    const auto& s = a.all[id];
    return nlohmann::json{{"id", id},
                          {"species", species_name(d.species[id])},
                          {"x", s.position.x()},
                          {"y", s.position.y()},
                          {"radius", d.properties[id].radius}};
  };
  nlohmann::json j;
  j["index"] = a.index;
  j["time"] = a.time;
  j["found"] = !a.disks.empty();
  nlohmann::json disks = nlohmann::json::array();
  std::vector<Vec2> centres;
  int added = 0;
  for (int id : a.disks) {
    added += d.species[id] == Species::kAdded;
    disks.push_back(disk_json(id));
    centres.push_back(a.all[id].position);
  }
  j["disks"] = disks;
  j["n_added"] = added;
  j["branch_angles_deg"] = nlohmann::json::array();
  j["wall_contacts"] = nlohmann::json::array();
  j["max_angle_deg"] = nullptr;
  j["weak"] = false;
  if (!centres.empty()) {
    const ArchAngles angles = arch_angles(experiment_.settings().silo, centres);
    j["branch_angles_deg"] = angles.angles_deg;
    j["wall_contacts"] = {{angles.left_wall_contact.x(), angles.left_wall_contact.y()},
                          {angles.right_wall_contact.x(), angles.right_wall_contact.y()}};
    if (angles.max_inner_deg) j["max_angle_deg"] = *angles.max_inner_deg;
    j["weak"] = angles.weak;
  }
  nlohmann::json all = nlohmann::json::array();
  for (std::size_t id = 0; id < a.all.size(); ++id) {
    nlohmann::json disk = disk_json(static_cast<int>(id));
    disk["vx"] = a.all[id].velocity.x();
    disk["vy"] = a.all[id].velocity.y();
    disk["omega"] = a.all[id].omega;
    all.push_back(std::move(disk));
  }
  j["all"] = all;
  append(arches_, "arches.jsonl", j.dump() + "\n");
}

void RunWriter::on_progress(const ExperimentProgress&) {
  write_summary();
}

void RunWriter::write_summary() {
  write_file_atomically(dir_ / "summary.json", summary_().dump(2) + "\n");
}

}  // namespace clogsim
