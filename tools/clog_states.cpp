#include "tools/clog_states.hpp"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/settings.hpp"

namespace clogsim {

std::vector<ClogState> read_clogs(const std::filesystem::path& file, const DiskSet& disks,
                                  bool with_unfound) {
  std::ifstream in(file);
  if (!in) throw SettingsError("cannot read " + file.string());
  std::vector<ClogState> clogs;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const std::string where = file.string() + " line " + std::to_string(number);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      throw SettingsError(where + " is not JSON (" + e.what() + "); a run killed mid-line?");
    }
    if (!j.is_object())
      throw SettingsError(where + " is not an arch record of clogsim (a JSON " + j.type_name() +
                          ", not an object)");
    const bool found = j.value("found", false);
    if (!found && !with_unfound) continue;  // no arch: no clogged state to kick
    try {
      ClogState c;
      c.index = j.at("index").get<int>();
      c.time = j.at("time").get<double>();
      c.found = found;
      c.positions.assign(disks.properties.size(), Vec2(NAN, NAN));
      // A disk's id, a whole number of the configuration's range (get<int> read 2^32 as disk 0
      // and 3.7 as disk 3).
      const auto n = static_cast<std::int64_t>(disks.properties.size());
      auto disk_id = [&](const nlohmann::json& d, const char* what) {
        const nlohmann::json& id = d.at("id");
        if (!id.is_number_integer() || id.get<std::int64_t>() < 0 || id.get<std::int64_t>() >= n)
          throw SettingsError(where + ": " + what + " " + id.dump() +
                              " is not a disk of the run's configuration (0 to " +
                              std::to_string(n - 1) + ")");
        return static_cast<int>(id.get<std::int64_t>());
      };
      for (const auto& d : j.at("disks")) c.arch.push_back(disk_id(d, "arch disk"));
      c.weak = j.value("weak", false);
      for (const auto& d : j.at("all")) {
        const int id = disk_id(d, "disk");
        const double r = d.at("radius").get<double>();
        const double want = disks.properties[id].radius;
        if (std::abs(r - want) > 1e-12 * want)
          throw SettingsError(where + ": disk " + std::to_string(id) + " has radius " +
                              std::to_string(r) + " m, the configuration gives " +
                              std::to_string(want) + " m");
        c.positions[id] = Vec2(d.at("x").get<double>(), d.at("y").get<double>());
      }
      for (const auto& p : c.positions)
        if (!std::isfinite(p.x()))
          throw SettingsError(where + ": not every disk of the configuration is listed");
      for (int id : c.arch) c.n_added += disks.species[id] == Species::kAdded;
      clogs.push_back(std::move(c));
    } catch (const nlohmann::json::exception& e) {
      throw SettingsError(where + " is not an arch record of clogsim (" + e.what() + ")");
    }
  }
  return clogs;
}

}  // namespace clogsim
