// Trajectories: the state of every disk every `run.frames` seconds of simulated time, in
// RUN_DIR/trajectory.xyz, written by an ExperimentObserver (on_frame), so it is the same for
// both engines.
//
// Why extended XYZ. It is plain text that the common particle viewers open as it is, with no
// plugin and no converter: OVITO reads every column, the cell and the time (its XYZ importer
// maps the extended-XYZ names species/pos/id/radius/velo to its Particle Type, Position,
// Identifier, Radius and Velocity properties, and keeps the others, angle and omega here, as
// user properties); ParaView's XYZ reader takes the first four columns of each line as
// "symbol x y z", which is why species and a three-component position come first. ASE and the
// libAtoms extxyz reader also read it. A frame is self-contained (its own count and header line),
// so frames are appended one at a time and a cut file stays readable up to its last whole frame.
//
// 2D. OVITO treats a data set as two-dimensional when no column maps to Position.Z, i.e. with
// pos:R:2. We write pos:R:3 with z = 0 instead, because ParaView's reader and ASE need three
// coordinates; in OVITO the system then shows as a flat 3D layer, and ticking "2D" in the
// Simulation cell panel makes it 2D. The third cell vector is not zero (OVITO ignores a cell
// with a zero vector): it is the largest disk diameter, centred on z = 0.
//
// One frame (N = number of disks, one line per disk, ids in order 0 .. N-1):
//
//   N
//   Lattice="W 0 0 0 H 0 0 0 D" Origin="-W/2 0 -D/2" pbc="F F F"
//   Properties=species:S:1:pos:R:3:id:I:1:radius:R:1:angle:R:1:velo:R:2:omega:R:1 Time=t original x
//   y 0 id radius angle vx vy omega
//   ...
//
// The lattice is the silo's bounding box (x in [-W/2, W/2], y in [0, H], W = silo.width,
// H = silo.total_height), D the largest disk diameter; species is "original" (ids 0 .. N_o-1) or
// "added"; lengths in m, angles in rad (counter-clockwise), velocities in m/s, omega in rad/s;
// t is the time since the opening of the aperture [s]. Every number is printed as the shortest
// text that reads back to the same double, so a frame read back equals the engine's state.
//
// Each frame is one fwrite followed by a flush: an interrupted run keeps every complete frame and
// at most one cut frame at the end, which readers (read_trajectory here, tools/py/trajectory.py)
// ignore.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/deposit.hpp"
#include "core/engine.hpp"
#include "core/experiment.hpp"
#include "geometry/silo.hpp"

namespace clogsim {

/// The file name of the trajectory inside a run folder.
inline constexpr const char* kTrajectoryFile = "trajectory.xyz";

struct TrajectoryDisk {
  int id = 0;
  Species species = Species::kOriginal;
  double radius = 0.0;  ///< [m]
  DiskState state;      ///< position, velocity, angle, omega
};

struct TrajectoryFrame {
  double time = 0.0;                  ///< since the opening [s]
  Vec2 lattice = Vec2::Zero();        ///< the box's width and height [m]
  Vec2 origin = Vec2::Zero();         ///< the box's lower-left corner [m]
  std::vector<TrajectoryDisk> disks;  ///< in the order of the file (by id)
};

/// The text of one frame (count line, comment line, one line per disk), ending with a newline.
std::string format_trajectory_frame(double time, const std::vector<DiskState>& states,
                                    const DiskSet& disks, const SiloShape& silo);

/// Appends a frame to `path` (created or truncated at construction) at every on_frame.
class TrajectoryWriter final : public ExperimentObserver {
 public:
  /// `append`: continue the file of a resumed run.
  TrajectoryWriter(const std::filesystem::path& path, const Experiment& experiment,
                   bool append = false);
  ~TrajectoryWriter() override;
  TrajectoryWriter(const TrajectoryWriter&) = delete;
  TrajectoryWriter& operator=(const TrajectoryWriter&) = delete;

  void on_frame(double time, const std::vector<DiskState>& states) override;
  long frames_written() const { return frames_; }

 private:
  std::filesystem::path path_;
  const Experiment& experiment_;
  std::FILE* file_ = nullptr;
  long frames_ = 0;
};

/// Every complete frame of `text`. A last frame cut short (the file ends before its last line's
/// newline) is left out; anything malformed before that throws std::runtime_error naming the
/// line.
std::vector<TrajectoryFrame> parse_trajectory(std::string_view text);

/// parse_trajectory of the file's contents; throws std::runtime_error if it cannot be read.
std::vector<TrajectoryFrame> read_trajectory(const std::filesystem::path& path);

}  // namespace clogsim
