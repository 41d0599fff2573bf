// gas_eos: the equation of state of elastic hard disks from the EDMD engine's collision virial
// (issue 5), a first real test of EdmdEngine::counters()["virial"] and
// counters()["kinetic_time_integral"].
//
// For each packing fraction phi, side^2 elastic smooth disks start on a square lattice in a
// periodic box with Gaussian velocities (T = 1), equilibrate, then run `blocks` blocks of equal
// simulated time. In each block
//   Z = P A / (N k T) = 1 + dV / (2 dK),
// with dV the increase of the virial counter (sum over disk-disk collisions of r_ij . J_i) and
// dK that of the kinetic time integral (N k T in 2D is the translational kinetic energy, so
// N k T dt integrated is dK). This is the virial theorem for hard disks averaged over the block.
// Three checks, each of which can fail:
//  1. kinetic integral: elastic collisions keep the kinetic energy K, so the integral over [0, t]
//     must be K t (relative 1e-9).
//  2. virial against the collision rate (no reference needed): for hard disks Z = 1 + 2 phi chi
//     with chi = g(sigma+), and the collision frequency per disk is exactly
//     omega = 8 phi chi sqrt(T/m) / (sqrt(pi) sigma) (hard_disk_gas.cpp), so
//     Z_rate = 1 + sqrt(pi) sigma omega / (4 sqrt(T/m)) estimates the same Z from the counted
//     collisions alone. The two differ only by the fluctuations of the impulses; tolerance 4
//     standard errors of the per-block difference.
//  3. against Henderson's equation of state (D. Henderson, Mol. Phys. 30, 971 (1975)),
//     Z_H = (1 + phi^2/8) / (1 - phi)^2, for phi <= 0.6: |Z - Z_H| <= 3 err + acc, where err is
//     the block standard error and acc = |Z_H - Z_V| + tail / 4 the accuracy of the reference:
//     Z_V is the virial series with the exact coefficients up to B10 (Clisby & McCoy 2006) plus
//     an estimated tail (hard_disk_gas.cpp), an independent estimate of the fluid's Z, and a
//     quarter of the estimated tail is allowed for that estimate's own error (fits to modern
//     simulation data lie 5-7 % of the tail below Z_V at 0.5 and 0.6; no source cited). acc is 3e-4
//     of Z at 0.3, 0.6 % at 0.5 and 1.8 % at 0.6.
//     At phi = 0.7 nothing is asserted: hard disks have a first-order liquid-hexatic transition
//     with coexistence from phi = 0.700 to 0.716 and a hexatic phase up to 0.720 (Bernard & Krauth,
//     PRL 107, 155704 (2011)), so 0.70 is the very end of the fluid branch, where both fluid
//     equations disagree by 2 % and finite-size effects and slow relaxation (long-lived
//     hexatic patches in a box of ~1000 disks) are largest; the result is printed beside them.
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "core/scene_io.hpp"
#include "events/edmd_engine.hpp"
#include "validation/gas/block_average.hpp"
#include "validation/gas/hard_disk_gas.hpp"

namespace po = boost::program_options;
using namespace clogsim;
using namespace clogsim::gas;

namespace {

struct Options {
  std::vector<double> phis;
  int side = 64;
  double equilibrate = 200.0;  // collisions per disk
  double production = 2000.0;  // collisions per disk
  int blocks = 40;
  std::uint64_t seed = 1;
};

struct Result {
  double phi = 0.0;
  long long collisions = 0;
  BlockEstimate z, z_rate, diff;
  double kinetic_error = 0.0;   // |K_int / t - K| / K
  double scene_io_error = 0.0;  // scene_result_json's pressure against ours over [0, t]
  double wall = 0.0;
};

double number(const nlohmann::json& c, const char* key) {
  return c.at(key).get<double>();
}

Result run(const Options& o, double phi) {
  const auto start = std::chrono::steady_clock::now();
  const Scene scene = lattice_gas(o.side * o.side, phi, 1.0, o.seed);
  EdmdSettings settings;
  settings.tc = 0.0;  // elastic anyway; the TC model plays no part
  EdmdEngine engine(scene, settings);
  const int n = static_cast<int>(scene.disks.size());
  const double k0 = translational_energy(scene, engine);
  // Times from collision counts through Enskog's rate with Henderson's chi (T = 1).
  const double omega = enskog_collision_rate(phi, henderson_contact(phi), k0 / n);
  const double t_eq = o.equilibrate / omega;
  const double t_block = o.production / o.blocks / omega;
  engine.advance(t_eq);

  Result r;
  r.phi = phi;
  nlohmann::json c = engine.counters();
  double v0 = number(c, "virial"), i0 = number(c, "kinetic_time_integral");
  long long n0 = c["events"]["disk-disk"].get<long long>();
  const long long n_start = n0;
  std::vector<double> z, z_rate, diff;
  for (int b = 1; b <= o.blocks; ++b) {
    engine.advance(t_eq + b * t_block);
    c = engine.counters();
    const double v1 = number(c, "virial"), i1 = number(c, "kinetic_time_integral");
    const long long n1 = c["events"]["disk-disk"].get<long long>();
    const double temperature = (i1 - i0) / (n * t_block);
    const double rate = 2.0 * static_cast<double>(n1 - n0) / (n * t_block);
    z.push_back(1.0 + (v1 - v0) / (2.0 * (i1 - i0)));
    z_rate.push_back(1.0 + std::sqrt(kPi) * kSigma * rate / (4.0 * std::sqrt(temperature / kMass)));
    diff.push_back(z.back() - z_rate.back());
    v0 = v1;
    i0 = i1;
    n0 = n1;
  }
  r.collisions = n0 - n_start;
  r.z = block_estimate(z);
  r.z_rate = block_estimate(z_rate);
  r.diff = block_estimate(diff);
  const double t = engine.time();
  const double k1 = translational_energy(scene, engine);
  r.kinetic_error = std::abs(i0 / t - k1) / k1;
  // scene_io's pressure over [0, t] against the same formula from the counters.
  const nlohmann::json out = scene_result_json(scene, engine);
  const double area = box_side(scene) * box_side(scene);
  const double z_io = out["pressure"].get<double>() * area / (i0 / t);
  const double z_all = 1.0 + v0 / (2.0 * i0);
  r.scene_io_error = std::abs(z_io - z_all) / z_all;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  po::options_description desc(
      "gas_eos: Z = PA/NkT of elastic hard disks from the EDMD collision virial, against "
      "Henderson's equation of state (validation/gas/README.md)");
  desc.add_options()("help", "this help")("phi",
                                          po::value<std::vector<double>>(&o.phis)->multitoken(),
                                          "packing fractions (default 0.1 0.2 ... 0.7)")(
      "side", po::value<int>(&o.side)->default_value(o.side), "side^2 disks")(
      "equilibrate", po::value<double>(&o.equilibrate)->default_value(o.equilibrate),
      "collisions per disk before measuring")(
      "production", po::value<double>(&o.production)->default_value(o.production),
      "collisions per disk measured")("blocks", po::value<int>(&o.blocks)->default_value(o.blocks),
                                      "blocks (even, >= 4)")(
      "seed", po::value<std::uint64_t>(&o.seed)->default_value(o.seed), "seed of the velocities");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
  } catch (const std::exception& e) {
    std::cerr << "gas_eos: " << e.what() << "\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  if (o.phis.empty()) o.phis = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  if (o.blocks < 4 || o.blocks % 2 || o.side < 4) {
    std::cerr << "gas_eos: need --blocks even and >= 4, --side >= 4\n";
    return 2;
  }

  std::printf(
      "gas_eos: %d elastic hard disks, periodic box, %.0f collisions/disk to equilibrate, %.0f "
      "measured in %d blocks, seed %llu\n",
      o.side * o.side, o.equilibrate, o.production, o.blocks,
      static_cast<unsigned long long>(o.seed));
  std::printf(
      "  Z: collision virial, Z_rate: from the collision rate, Z_H: Henderson 1975, Z_V: virial "
      "series B2..B10 + tail\n");
  std::printf("%5s %9s %9s %7s %9s %8s %9s %9s %7s %8s %5s  %s\n", "phi", "collis.", "Z", "err",
              "Z-Z_rate", "(sigmas)", "Z_H", "Z_V", "acc", "(Z-Z_H)", "wall", "verdict");
  bool all_ok = true;
  for (double phi : o.phis) {
    const Result r = run(o, phi);
    double tail = 0.0;
    const double zh = henderson_z(phi), zv = virial_series_z(phi, &tail);
    const double ref_accuracy = std::abs(zh - zv) + 0.25 * tail;
    const double dev = r.z.mean - zh;
    const bool kinetic_ok = r.kinetic_error < 1e-9;
    const bool io_ok = r.scene_io_error < 1e-12;
    const bool rate_ok = std::abs(r.diff.mean) <= 4.0 * r.diff.error + 1e-12;
    const bool asserted = phi <= 0.6 + 1e-12;
    const bool ref_ok = !asserted || std::abs(dev) <= 3.0 * r.z.error + ref_accuracy;
    const bool ok = kinetic_ok && io_ok && rate_ok && ref_ok;
    all_ok = all_ok && ok;
    std::string verdict = ok ? "ok" : "FAIL";
    if (!kinetic_ok) verdict += " kinetic_integral";
    if (!io_ok) verdict += " scene_io";
    if (!rate_ok) verdict += " virial!=rate";
    if (!ref_ok) verdict += " reference";
    if (!asserted) verdict += " (vs reference: reported only, see README)";
    std::printf("%5.2f %9lld %9.5f %7.5f %9.5f %8.1f %9.5f %9.5f %7.5f %+7.2f%% %5.1f  %s\n", phi,
                r.collisions, r.z.mean, r.z.error, r.diff.mean,
                r.diff.error > 0 ? r.diff.mean / r.diff.error : 0.0, zh, zv, ref_accuracy,
                100.0 * dev / zh, r.wall, verdict.c_str());
    std::fflush(stdout);
    if (!kinetic_ok)
      std::printf("      kinetic integral / t differs from the kinetic energy by %.3g\n",
                  r.kinetic_error);
    if (!io_ok) std::printf("      scene_result_json pressure differs by %.3g\n", r.scene_io_error);
  }
  std::printf(
      "tolerances: Z vs Z_rate 4 err(diff); Z vs Z_H (phi <= 0.6) 3 err + acc, acc = "
      "|Z_H - Z_V| + tail(Z_V)/4; kinetic integral 1e-9\n");
  std::printf("%s\n", all_ok ? "gas_eos: PASS" : "gas_eos: FAIL");
  return all_ok ? 0 : 1;
}
