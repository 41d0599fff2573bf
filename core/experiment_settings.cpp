#include "core/experiment_settings.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/scene_io.hpp"

namespace clogsim {

void ExperimentSettings::describe(SettingsRegistry& r) {
  using R = SettingsRegistry::Range;
  constexpr double kHuge = 1e9;
  // Below a microsecond the kick and clog clocks stop advancing time in practice (at 1e-300 s
  // they never do: t + period == t), and the run hangs.
  constexpr double kShortest = 1e-6;
  r.add("experiment.n_disks", &n_disks, "number of disks N = N_o + N_a", 1, 100000);
  r.add("experiment.size_ratio", &size_ratio, "", "size ratio r = r_a / r_o", R{0.0, 1.0, true});
  r.add("experiment.mixing_ratio", &mixing_ratio, "", "mixing ratio chi = N_a / N",
        R{0.0, 1.0, false, true});
  r.add("experiment.original_radius", &original_radius, "m", "radius r_o of the original disks",
        R{0.0, kHuge, true});
  r.add("experiment.areal_density", &areal_density, "kg/m^2", "areal density of every disk",
        R{0.0, kHuge, true});
  r.add("silo.width", &silo.width, "m", "silo width W", R{0.0, kHuge, true});
  r.add("silo.total_height", &silo.total_height, "m", "total height H_s + H_h",
        R{0.0, kHuge, true});
  r.add("silo.hopper_height", &silo.hopper_height, "m", "hopper height H_h", R{0.0, kHuge, true});
  r.add("silo.aperture_half_width", &silo.aperture_half_width, "m",
        "aperture half-width R (the paper: 2.3 r_o)", R{0.0, kHuge, true});
  r.add("experiment.gravity", &gravity, "m/s^2", "gravitational acceleration, downwards",
        R{0.0, kHuge});
  r.add("material.restitution", &material.restitution, "", "normal restitution e", R{0.0, 1.0});
  r.add("material.friction", &material.friction, "", "Coulomb friction mu (static = dynamic)",
        R{0.0, kHuge});
  r.add("material.tangential_restitution", &material.tangential_restitution, "",
        "Walton's tangential restitution beta_0 of sticking contacts (event-driven engine)",
        R{-1.0, 1.0});
  r.add("experiment.kick_period", &kick_period, "s", "time between kicks", R{kShortest, kHuge});
  r.add("experiment.kick_max_impulse", &kick_max_impulse, "N s",
        "largest kick impulse (magnitudes are uniform in [0, this])", R{0.0, kHuge});
  r.add("experiment.global_kick", &global_kick, "add one global kick, the same for all disks");
  r.add("experiment.global_kick_velocity", &global_kick_velocity,
        "the global kick is the same velocity change for all disks (that of an original disk), "
        "not the same impulse");
  r.add("experiment.clog_time", &clog_time, "s",
        "after this long without an exit the blocking arch is removed", R{kShortest, kHuge});
  r.add("experiment.settle_time", &settle_time, "s",
        "settling time of the deposit before the aperture opens", R{0.0, kHuge});
  r.add("experiment.deposit_gap", &deposit_gap, "",
        "extra spacing of the deposit lattice / diameter", R{0.0, 10.0});
  r.add("experiment.deposit_speed", &deposit_speed, "m/s",
        "initial speed of every deposited disk, in a random direction", R{0.0, 100.0});
  r.add("experiment.reinjection", &reinjection,
        "where a disk that left goes back in: column (at rest on the column where it lands) or top "
        "(at rest at the top of the silo, falling; disks wait outside while the top is full)",
        {"column", "top"});
  r.add("experiment.reinjection_gap", &reinjection_gap, "m",
        "clearance above the landing height of a re-injected disk (column), or around it (top)",
        R{0.0, 1.0});
  r.add("experiment.reinjection_tries", &reinjection_tries,
        "random abscissae tried for a re-injected disk (column: before the silo is full; top: "
        "before it waits)",
        1, 100000);
  r.add("experiment.contact_tolerance", &contact_tolerance, "",
        "arch finder: a gap below this fraction of the smaller radius is a contact", R{0.0, 1.0});
}

int ExperimentSettings::n_added() const {
  return static_cast<int>(std::lround(mixing_ratio * n_disks));
}

void ExperimentSettings::validate() const {
  std::ostringstream os;
  const double rmax = original_radius;
  if (silo.aperture_half_width >= 0.5 * silo.width) {
    os << "silo.aperture_half_width = " << silo.aperture_half_width
       << " m is not narrower than the silo: it must be below silo.width / 2 = " << 0.5 * silo.width
       << " m";
    throw SettingsError(os.str());
  }
  // N_a = round(chi N): at least one disk of each species the mixing ratio names (chi = 0.98 with
  // 20 disks left no original disk, and Q_tilde was 0 for want of any).
  if (n_added() >= n_disks) {
    os << "experiment.mixing_ratio = " << mixing_ratio << " with experiment.n_disks = " << n_disks
       << " leaves no original disk (N_a = round(chi N) = " << n_added()
       << "): Q_tilde would have nothing to count";
    throw SettingsError(os.str());
  }
  if (mixing_ratio > 0.0 && n_added() == 0) {
    os << "experiment.mixing_ratio = " << mixing_ratio << " with experiment.n_disks = " << n_disks
       << " gives no added disk (N_a = round(chi N) = 0): that is the pure system, chi = 0";
    throw SettingsError(os.str());
  }
  if (silo.hopper_height >= silo.total_height) {
    os << "silo.hopper_height = " << silo.hopper_height
       << " m must be below silo.total_height = " << silo.total_height << " m";
    throw SettingsError(os.str());
  }
  // The container must lie within the engines' reach of the origin, kReachInSmallestRadii
  // smallest radii (validate_scene, which would refuse it later with a scene's message): that
  // bounds r from below.
  const double smallest = smallest_radius();
  const double extent = std::max(silo.total_height, 0.5 * silo.width);
  if (kReachInSmallestRadii * smallest < extent) {
    os << "experiment.size_ratio = " << size_ratio << ": disks of radius " << smallest
       << " m in a container of " << extent << " m are beyond the resolution of the engines (the"
       << " container must lie within 1e6 smallest radii: r must be at least "
       << extent / (kReachInSmallestRadii * original_radius)
       << " with experiment.original_radius = " << original_radius << " m)";
    throw SettingsError(os.str());
  }
  // A kick gives the lightest disk at most kick_max_impulse / m_min, and as much again from the
  // global kick (the same impulse, or the velocity change of an original disk): below light's
  // speed, as every speed of a scene (validate_scene).
  const double m_min = mass_of(smallest);
  const double m_original = mass_of(original_radius);
  const double kick_speed =
      kick_max_impulse / m_min +
      (global_kick ? kick_max_impulse / (global_kick_velocity ? m_original : m_min) : 0.0);
  if (kick_max_impulse > 0.0 && !(kick_speed < kSpeedOfLight)) {
    os << "experiment.kick_max_impulse = " << kick_max_impulse << " N s: a kick would give the "
       << "lightest disk (" << m_min << " kg) up to " << kick_speed
       << " m/s, faster than light (experiment.areal_density = " << areal_density << " kg/m^2)";
    throw SettingsError(os.str());
  }
  if (2.0 * rmax * (1.0 + deposit_gap) > silo.width) {
    os << "experiment.original_radius = " << original_radius
       << " m: a disk of that size does not fit in a silo of width " << silo.width << " m";
    throw SettingsError(os.str());
  }
  // A re-injected disk is placed at least reinjection_gap from the side walls and below the top of
  // the silo (in both modes, column and top): with a gap wider than the room left beside a disk,
  // the abscissae were drawn beyond the side walls and the disks went back in outside the silo.
  const double room = std::min(0.5 * silo.width, silo.total_height - silo.hopper_height) - rmax;
  if (reinjection_gap >= room) {
    os << "experiment.reinjection_gap = " << reinjection_gap << " m leaves no room for a "
       << "re-injected disk of radius " << rmax << " m: it must be below " << room
       << " m (the smaller of silo.width / 2 and the height of the silo above the hopper, less "
       << "the radius)";
    throw SettingsError(os.str());
  }
}

}  // namespace clogsim
