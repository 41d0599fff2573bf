// The settings of the paper's experiment (README, "The experiment (core/)"), engine-neutral: the
// silo, the two species, the contact material, the kicks, the clog rule, the deposit and the
// re-injection. Every field has its unit and default here; describe() registers them as
// "experiment.*", "material.*", "silo.*"; validate() checks what single ranges cannot (an aperture
// wider than the silo, disks that cannot fit).
#pragma once

#include <cmath>
#include <string>

#include "core/engine.hpp"
#include "core/settings.hpp"
#include "geometry/silo.hpp"

namespace clogsim {

struct ExperimentSettings {
  // Species (the paper: r_o = 6.5 cm, density 1 kg/m^2, N_o + N_a = 250).
  int n_disks = 250;               ///< N = N_o + N_a
  double size_ratio = 0.4;         ///< r = r_a / r_o
  double mixing_ratio = 0.4;       ///< chi = N_a / N
  double original_radius = 0.065;  ///< r_o [m]
  double areal_density = 1.0;      ///< [kg/m^2]

  SiloShape silo;        ///< W, H_s + H_h, H_h, R [m]
  double gravity = 9.8;  ///< [m/s^2], downwards
  Material material;     ///< e = 0.1, mu = 0.5

  // Vibration: every kick_period each disk receives an impulse of uniform direction and
  // magnitude uniform in [0, kick_max_impulse]; one more such impulse (the global kick) is
  // applied identically to every disk at the same instant.
  double kick_period = 0.1;        ///< [s]
  double kick_max_impulse = 5e-5;  ///< [N s]
  bool global_kick = true;         ///< add the global kick
  /// The global kick gives every disk the velocity change it gives an original disk (impulse
  /// scaled by mass / original mass: a shake of the silo) instead of the same impulse. The same in
  /// the pure system; in a mixture the added disks then get the originals' velocity change, not
  /// 1 / r^2 times it.
  bool global_kick_velocity = false;

  double clog_time = 5.0;      ///< a clog is broken after this long without an exit [s]
  double settle_time = 5.0;    ///< the deposit settles this long with the aperture closed [s]
  double deposit_gap = 0.002;  ///< extra spacing of the deposit lattice, relative to the diameter
  /// Every deposited disk starts with this speed in a random direction [m/s]. At 0 (dropped at
  /// rest) the jittered lattice already collapses into a dense random packing as it falls into
  /// the funnel; a speed of ~1 m/s gives a looser packing with voids.
  double deposit_speed = 0.0;

  /// Where a disk that left goes back in (core/reinjection.hpp): "column", laid at rest on the
  /// column where it lands; "top", at rest at the top of the silo, falling onto the column (with a
  /// queue of disks waiting for room at the top).
  std::string reinjection = "column";
  double reinjection_gap = 1e-4;  ///< clearance above the landing height of a re-injected disk [m]
  int reinjection_tries = 64;     ///< random abscissae tried (column: then the silo is full)

  /// Two disks (or a disk and a hopper wall) touch, for the arch finder, when their gap is below
  /// this fraction of the smaller radius.
  double contact_tolerance = 0.05;

  void describe(SettingsRegistry& r);
  /// Throws SettingsError for combinations that no single range can refuse.
  void validate() const;

  int n_added() const;
  int n_original() const { return n_disks - n_added(); }
  double added_radius() const { return size_ratio * original_radius; }
  /// [kg] the mass of a disk of this radius: areal_density pi radius^2 (in that order of products)
  double mass_of(double radius) const { return areal_density * M_PI * radius * radius; }
  /// The radius of the smallest disk in the silo (the added one's if there are any).
  double smallest_radius() const { return mixing_ratio > 0.0 ? added_radius() : original_radius; }
};

}  // namespace clogsim
