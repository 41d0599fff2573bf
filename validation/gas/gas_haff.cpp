// gas_haff: homogeneous cooling of an inelastic smooth hard-disk gas (no gravity, periodic box)
// against Haff's law with Enskog's collision frequency (issue 5).
//
// Theory (P. K. Haff, J. Fluid Mech. 134, 401 (1983); for 2D with the Enskog factor as in
// S. Luding, M. Huthmann, S. McNamara and A. Zippelius, PRE 58, 3416 (1998), smooth limit).
// T = translational kinetic energy per disk (two degrees of freedom: E = N T). A collision of two
// smooth disks of mass m with normal relative speed g_n loses (1 - e^2) m g_n^2 / 4. Collisions
// sample g_n with weight g_n (the flux), and g_n is half-Gaussian of variance 2T/m, so the mean
// loss per collision is (1 - e^2)/4 m <g_n^3>/<g_n> = (1 - e^2)/4 m (4 T/m) = (1 - e^2) T. There
// are N omega / 2 collisions per unit time, omega = 8 phi chi sqrt(T/m) / (sqrt(pi) sigma) (Enskog,
// hard_disk_gas.cpp), so
//   dE/dt = -(N omega / 2)(1 - e^2) T   =>   dT/dt = -(1 - e^2) omega(T) T / 2 ∝ T^{3/2},
// solved by Haff's law
//   T(t) = T0 / (1 + t/t0)^2,   1/t0 = (1 - e^2) omega0 / 4 = 2 (1 - e^2) phi chi sqrt(T0/m)
//                                                             / (sqrt(pi) sigma),
// omega0 = omega(T0); after t the disks have collided tau = (4 / (1 - e^2)) ln(1 + t/t0) times
// each. chi = (1 - 7 phi/16)/(1 - phi)^2 (Henderson 1975; gas_eos checks it through Z = 1 + 2 phi
// chi). Known corrections, not included: the homogeneous cooling state is not Maxwellian; its
// Sonine coefficient a2 = 16 (1-e)(1-2e^2) / (57 - 25 e + 30 (1-e) e^2) in 2D (van Noije & Ernst,
// Granular Matter 1, 57 (1998)) is -0.027 at e = 0.9 and -0.019 at e = 0.95 and changes the
// cooling rate by (1 + 3 a2 / 16), -0.5 % and -0.35 %. A rate slower by a constant delta gives
// T / T_Haff = [s / (1 + (1 - delta)(s - 1))]^2 with s = 1 + t/t0, which levels off at
// (1 - delta)^-2 ~ 1 + 2 delta: 1.005 at s = 2 and 1.009 at s = 10 for e = 0.9.
//
// The homogeneous state is unstable in a box larger than a critical size of order the mean free
// path / sqrt(1 - e^2) (Goldhirsch & Zanetti, PRL 70, 1619 (1993); McNamara & Young, PRE 53, 5089
// (1996)): first a shear (vortex) mode grows, whose kinetic energy decays more slowly than the
// heat, then density clusters form, in which disks collide more often but with correlated
// velocities. T (measured in the box frame, flow included) then rises above Haff's law. The run
// reports, on a coarse grid of about 50 disks a cell: the flow fraction F = (sum over cells of
// |P_cell|^2 / 2 M_cell) / E, about cells/N for uncorrelated velocities, and the density
// fluctuation D = var(n_cell) / mean(n_cell), each relative to its value at t = 0; agreement
// "ends" at the first sample where |T / T_Haff - 1| exceeds the threshold (5 %: about five times
// the a2 drift of 0.9 % at 1 + t/t0 = 10).
//
// Per collision the same theory says dT/dtau = -(1 - e^2) T / 2 (tau: collisions per disk), so
// T_tau = T0 exp(-(1 - e^2) tau / 2) whatever the collision frequency: T/T_tau tests the loss per
// collision alone (velocity statistics), T/T_Haff also Enskog's frequency. Both are asserted
// within the threshold up to must_agree: a restitution of 0.904 for 0.9 would put T/T_tau 8 %
// off by 19 collisions per disk, whatever Enskog's factor. (Not tighter: in the fast subset
// T/T_tau reaches 1.028 at 1 + t/t0 = 2.5, where the shear modes have begun, F/F(0) = 1.6.)
//
// Protocol: side^2 disks on a square lattice with Gaussian velocities, equilibrated elastically
// for 100 collisions per disk, then a new engine with restitution e from that state; t = 0 there.
// The TC model (edmd.tc) is set to 1e-6 sigma sqrt(m/T0), 2e-6 of the initial mean free time at
// phi = 0.25 and ever less later (the free time grows as 1/sqrt(T)): it turns only near-
// simultaneous collisions elastic. Their count is printed and must stay below 1e-4 of all
// collisions (each changes the loss of one collision; measured: 0 or 1 in 5e5).
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "events/edmd_engine.hpp"
#include "validation/gas/hard_disk_gas.hpp"

namespace po = boost::program_options;
using namespace clogsim;
using namespace clogsim::gas;

namespace {

struct Options {
  std::vector<std::string> cases;  // "e:phi"
  int side = 100;
  double until = 100.0;     // last sample at 1 + t/t0 = until
  double must_agree = 2.0;  // agreement asserted up to 1 + t/t0 = must_agree
  double threshold = 0.05;  // relative deviation that ends agreement
  double tc = 1e-6;         // edmd.tc [sigma sqrt(m/T0)]
  int samples_per_decade = 10;
  std::uint64_t seed = 1;
  bool fast = false;
  bool quiet = false;
};

struct Sample {
  double scaled_time;    // 1 + t/t0
  double tau;            // collisions per disk so far
  double ratio;          // T / T_Haff
  double per_collision;  // T / (T0 exp(-(1 - e^2) tau / 2))
  double flow;           // flow fraction / its value at t = 0
  double density;        // density fluctuation / its value at t = 0
};

// Flow fraction F and density fluctuation D on a g x g grid (see the top of the file).
void coarse_grained(const Scene& s, const Engine& engine, double* flow, double* density) {
  const int n = static_cast<int>(s.disks.size());
  const int g = std::max(2, static_cast<int>(std::sqrt(n / 50.0)));
  const double cell = box_side(s) / g;
  std::vector<double> mass(g * g, 0.0);
  std::vector<Vec2> momentum(g * g, Vec2::Zero());
  double energy = 0.0;
  for (int i = 0; i < n; ++i) {
    const DiskState st = engine.state(i);
    const int cx = std::min(g - 1, static_cast<int>(st.position.x() / cell));
    const int cy = std::min(g - 1, static_cast<int>(st.position.y() / cell));
    mass[cy * g + cx] += s.disks[i].mass;
    momentum[cy * g + cx] += s.disks[i].mass * st.velocity;
    energy += 0.5 * s.disks[i].mass * st.velocity.squaredNorm();
  }
  double flow_energy = 0.0, mean = 0.0, var = 0.0;
  for (int c = 0; c < g * g; ++c) {
    if (mass[c] > 0) flow_energy += momentum[c].squaredNorm() / (2.0 * mass[c]);
    mean += mass[c] / kMass / (g * g);
  }
  for (int c = 0; c < g * g; ++c) var += (mass[c] / kMass - mean) * (mass[c] / kMass - mean);
  var /= (g * g - 1);
  *flow = flow_energy / energy;
  *density = var / mean;
}

struct CaseResult {
  double e = 0.0, phi = 0.0;
  std::vector<Sample> samples;
  double end_scaled = -1.0;         // 1 + t/t0 where agreement ended (-1: never)
  double end_per_collision = -1.0;  // 1 + t/t0 where |T/T_tau - 1| first exceeded the threshold
  double end_tau = 0.0;
  int shear = -1;    // index of the first sample with F/F(0) > 2
  int cluster = -1;  // index of the first sample with D/D(0) > 2
  long long collisions = 0, elastic_tc = 0;
  double wall = 0.0;
  bool ok = true;
  std::string why;
};

CaseResult run_case(const Options& o, double e, double phi) {
  const auto start = std::chrono::steady_clock::now();
  CaseResult r;
  r.e = e;
  r.phi = phi;
  const Scene lattice = lattice_gas(o.side * o.side, phi, 1.0, o.seed);
  const int n = static_cast<int>(lattice.disks.size());
  const double chi = henderson_contact(phi);
  // Not validated, even in the sanitizer build whose default it is: its scan of every disk after
  // every event is O(N) per event at N = 2500 (test_edmd_periodic validates the gas instead).
  EdmdSettings elastic_settings;
  elastic_settings.tc = 0.0;
  elastic_settings.validate = false;
  EdmdEngine warm(lattice, elastic_settings);
  warm.advance(100.0 / enskog_collision_rate(phi, chi, 1.0));
  const Scene scene = continue_with(lattice, warm, e);

  EdmdSettings settings;
  settings.tc = o.tc;
  settings.validate = false;
  EdmdEngine engine(scene, settings);
  const double t_initial = translational_energy(scene, engine) / n;
  const double omega0 = enskog_collision_rate(phi, chi, t_initial);
  const double t0 = 4.0 / ((1.0 - e * e) * omega0);
  double flow0 = 0.0, density0 = 0.0;
  coarse_grained(scene, engine, &flow0, &density0);
  const int last = static_cast<int>(std::ceil(o.samples_per_decade * std::log10(o.until)));
  for (int k = 1; k <= last; ++k) {
    const double s = std::pow(10.0, static_cast<double>(k) / o.samples_per_decade);
    engine.advance((s - 1.0) * t0);
    const double temperature = translational_energy(scene, engine) / n;
    const double haff = t_initial / (s * s);
    double flow = 0.0, density = 0.0;
    coarse_grained(scene, engine, &flow, &density);
    const long long coll = engine.counters()["events"]["disk-disk"].get<long long>();
    const double tau = 2.0 * coll / n;
    const double by_collisions = t_initial * std::exp(-0.5 * (1.0 - e * e) * tau);
    r.samples.push_back({s, tau, temperature / haff, temperature / by_collisions, flow / flow0,
                         density / density0});
    if (r.end_per_collision < 0 && std::abs(temperature / by_collisions - 1.0) > o.threshold)
      r.end_per_collision = s;
    if (r.end_scaled < 0 && std::abs(temperature / haff - 1.0) > o.threshold) {
      r.end_scaled = s;
      r.end_tau = r.samples.back().tau;
    }
  }
  for (int k = 0; k < static_cast<int>(r.samples.size()); ++k) {
    if (r.shear < 0 && r.samples[k].flow > 2.0) r.shear = k;
    if (r.cluster < 0 && r.samples[k].density > 2.0) r.cluster = k;
  }
  const nlohmann::json c = engine.counters();
  r.collisions = c["events"]["disk-disk"].get<long long>();
  r.elastic_tc = c["elastic_tc"].get<long long>();
  if (r.end_scaled > 0 && r.end_scaled <= o.must_agree) {
    r.ok = false;
    r.why = "agreement ended before 1 + t/t0 = " + std::to_string(o.must_agree);
  }
  if (r.end_per_collision > 0 && r.end_per_collision <= o.must_agree) {
    r.ok = false;
    r.why += " T/T_tau (the loss per collision) left the threshold at 1 + t/t0 = " +
             std::to_string(r.end_per_collision);
  }
  if (r.elastic_tc > 1e-4 * r.collisions) {
    r.ok = false;
    r.why += " TC-elastic collisions: " + std::to_string(r.elastic_tc);
  }
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void print_case(const Options& o, const CaseResult& r) {
  const int n = o.side * o.side;
  const double box = std::sqrt(n * kPi / (4.0 * r.phi));
  const double mfp = kPi * kSigma / (8.0 * std::sqrt(2.0) * r.phi * henderson_contact(r.phi));
  std::printf(
      "\ne = %.2f, phi = %.2f: N = %d, L = %.1f sigma = %.0f mean free paths, chi = %.4f, "
      "tc = %g\n",
      r.e, r.phi, n, box, box / mfp, henderson_contact(r.phi), o.tc);
  if (!o.quiet) {
    std::printf("  %9s %8s %9s %9s %8s %8s\n", "1+t/t0", "coll/disk", "T/T_Haff", "T/T_tau",
                "F/F(0)", "D/D(0)");
    for (const Sample& s : r.samples)
      std::printf("  %9.3f %8.1f %9.4f %9.4f %8.2f %8.2f%s\n", s.scaled_time, s.tau, s.ratio,
                  s.per_collision, s.flow, s.density,
                  std::abs(s.ratio - 1.0) > o.threshold ? "  *" : "");
  }
  if (r.end_scaled > 0)
    std::printf("  agreement within %.0f%% ends at 1 + t/t0 = %.3g (%.0f collisions per disk)\n",
                100 * o.threshold, r.end_scaled, r.end_tau);
  else
    std::printf("  agreement within %.0f%% up to the end, 1 + t/t0 = %.3g\n", 100 * o.threshold,
                r.samples.back().scaled_time);
  auto onset = [&](const char* what, int k) {
    const Sample* sm = k >= 0 ? &r.samples[k] : nullptr;
    if (sm)
      std::printf("  %s from 1 + t/t0 = %.3g (%.0f collisions per disk, T/T_Haff = %.3f)\n", what,
                  sm->scaled_time, sm->tau, sm->ratio);
    else
      std::printf("  %s: not within the run\n", what);
  };
  onset("shear modes (F/F(0) > 2)", r.shear);
  onset("clusters (D/D(0) > 2)", r.cluster);
  std::printf("  %lld collisions, %lld TC-elastic, %.1f s wall: %s%s\n", r.collisions, r.elastic_tc,
              r.wall, r.ok ? "ok" : "FAIL ", r.why.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  po::options_description desc(
      "gas_haff: homogeneous cooling of inelastic smooth hard disks against Haff's law "
      "(validation/gas/README.md)");
  desc.add_options()("help", "this help")(
      "case", po::value<std::vector<std::string>>(&o.cases)->multitoken(),
      "cases e:phi (default 0.9:0.05 0.9:0.25 0.95:0.05 0.95:0.25)")(
      "side", po::value<int>(&o.side)->default_value(o.side), "side^2 disks")(
      "until", po::value<double>(&o.until)->default_value(o.until), "last sample at 1 + t/t0")(
      "must-agree", po::value<double>(&o.must_agree)->default_value(o.must_agree),
      "fail if agreement ends at or before this 1 + t/t0")(
      "threshold", po::value<double>(&o.threshold)->default_value(o.threshold),
      "|T/T_Haff - 1| that ends agreement")("tc", po::value<double>(&o.tc)->default_value(o.tc),
                                            "edmd.tc [sigma sqrt(m/T0)]")(
      "seed", po::value<std::uint64_t>(&o.seed)->default_value(o.seed), "seed of the velocities")(
      "quiet", po::bool_switch(&o.quiet), "no sample tables")(
      "fast", po::bool_switch(&o.fast),
      "the fast subset: e = 0.9, phi = 0.05, 50^2 disks, until 1 + t/t0 = 2.5");
  po::variables_map vm;
  try {
    po::store(po::parse_command_line(argc, argv, desc), vm);
    po::notify(vm);
  } catch (const std::exception& ex) {
    std::cerr << "gas_haff: " << ex.what() << "\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  if (o.fast) {
    o.cases = {"0.9:0.05"};
    o.side = 50;
    o.until = 2.5;
  }
  if (o.cases.empty()) o.cases = {"0.9:0.05", "0.9:0.25", "0.95:0.05", "0.95:0.25"};
  std::printf(
      "gas_haff: T(t) against Haff's law T0/(1 + t/t0)^2 with Enskog's t0 (Henderson's chi); "
      "F: flow fraction, D: density fluctuation (relative to t = 0); '*': |T/T_Haff - 1| > "
      "%.0f%%\n",
      100 * o.threshold);
  bool all_ok = true;
  for (const std::string& c : o.cases) {
    double e = 0.0, phi = 0.0;
    char colon = 0;
    std::istringstream in(c);
    if (!(in >> e >> colon >> phi) || colon != ':' || !(e > 0 && e < 1) ||
        !(phi > 0 && phi < 0.7)) {
      std::cerr << "gas_haff: --case '" << c << "' is not e:phi with 0 < e < 1, 0 < phi < 0.7\n";
      return 2;
    }
    const CaseResult r = run_case(o, e, phi);
    print_case(o, r);
    std::fflush(stdout);
    all_ok = all_ok && r.ok;
  }
  std::printf(
      "\ntolerance: agreement within %.0f%% (T/T_Haff and T/T_tau) must hold beyond 1 + t/t0 = %g "
      "(T/T0 = %.3g); TC-elastic collisions < 1e-4 of all\n",
      100 * o.threshold, o.must_agree, 1.0 / (o.must_agree * o.must_agree));
  std::printf("%s\n", all_ok ? "gas_haff: PASS" : "gas_haff: FAIL");
  return all_ok ? 0 : 1;
}
