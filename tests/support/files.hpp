// Small file helpers shared by the tests: read a whole file, write one, and rewrite the settings
// recorded in an EDMD checkpoint (to test how a resume treats a checkpoint of other settings).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tools/realization.hpp"

namespace clogsim::test_support {

/// The whole content of file p ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes text to p (replacing it) and returns p.
inline std::filesystem::path write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
  return p;
}

/// Writes to `file` the checkpoint in `cbor_bytes` (the bytes of a checkpoint file) with
/// change(checkpoint) applied, with a checksum that fits.
template <class Change>
void write_changed_checkpoint(const std::filesystem::path& file, const std::string& cbor_bytes,
                              Change change) {
  nlohmann::json cp = checkpoint_from_bytes(cbor_bytes, file.string());
  change(cp);
  write(file, checkpoint_bytes(cp));
}

/// The same with change(settings) applied to its recorded settings (the "settings" object of the
/// run's checkpoint, tools/realization.cpp).
template <class Change>
void write_checkpoint_with_settings(const std::filesystem::path& file,
                                    const std::string& cbor_bytes, Change change) {
  write_changed_checkpoint(file, cbor_bytes, [&](nlohmann::json& cp) { change(cp["settings"]); });
}

}  // namespace clogsim::test_support
