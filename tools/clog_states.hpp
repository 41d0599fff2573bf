// The clogged states of a run: every disk at each clog the clog rule ended (arches.jsonl, written
// by core/run_output.cpp), read back and checked against the disks of the run's configuration.
// Used by `clogsim clog-survival` (kick them again) and `clogsim arch-finder` (find their arch
// again with another contact definition).
#pragma once

#include <filesystem>
#include <vector>

#include "core/deposit.hpp"

namespace clogsim {

/// A clogged state: the positions of every disk when the clog of record `index` was ended.
struct ClogState {
  int index = 0;
  double time = 0.0;  ///< of the record, since the opening [s]
  bool found = true;  ///< the arch finder found an arch there (and it was removed)
  std::vector<Vec2> positions;
  std::vector<int> arch;  ///< the arch's disks, left wall to right (empty if none was found)
  int n_added = 0;        ///< added disks in the arch
  bool weak = false;      ///< its largest branch-vector angle exceeds 180 degrees
};

/// The clogged states of `file`, in its order: those with a removed arch, and with
/// `with_unfound` also those where no arch was found. Throws SettingsError naming the line of
/// anything that is not an arch record of these disks.
std::vector<ClogState> read_clogs(const std::filesystem::path& file, const DiskSet& disks,
                                  bool with_unfound);

}  // namespace clogsim
