// Reference-wave flume benchmark / convergence run (not a test): runs the 2D piston flume at a
// given dp and prints, at gauges along the flume, the wave height, crest, trough, period and
// first/second-harmonic amplitudes against 2nd-order Stokes, the mid-depth velocity amplitude,
// the Goda & Suzuki reflection coefficient, and the wall time.
//   bench_sph_flume [dp=0.0175] [t_end=12] [order=second|first] [coefsound=10]
//                   [scheme=verlet|symplectic] [csv=path|""] [alpha=0.01|laminar] [dbc|mdbc]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "flume_run.hpp"
#include "hydro/wave_analysis.hpp"

using namespace kelp;

int main(int argc, char** argv) {
  flume::FlumeRunConfig c;
  if (argc > 1)
    c.dp = std::atof(argv[1]);
  if (argc > 2)
    c.t_end = std::atof(argv[2]);
  if (argc > 3 && std::string(argv[3]) == "first")
    c.order = hydro::WaveOrder::First;
  if (argc > 4)
    c.coefsound = std::atof(argv[4]);
  if (argc > 5 && std::string(argv[5]) == "symplectic")
    c.scheme = sph::TimeScheme::Symplectic;
  const std::string csv = argc > 6 ? argv[6] : "";
  if (argc > 7 && std::string(argv[7]) == "laminar")
    c.viscosity = sph::Viscosity::Laminar;
  else if (argc > 7)
    c.alpha = std::atof(argv[7]);
  if (argc > 8 && std::string(argv[8]) == "mdbc")
    c.boundary = sph::BoundaryMethod::Mdbc;
  c.gauges_x = {0.5, 1.0, 1.5, 1.71, 2.0, 2.28, 2.6};
  c.probes_x = {0.5, 2.28};
  c.verbose = true;
  const hydro::StokesWave w(flume::kHeight, flume::kPeriod, flume::kDepth);
  std::printf(
      "dp = %g m (H/dp = %.1f, h/dp = %.1f), coefsound %g, alpha %g, %s, order %s, "
      "L = %.4f m\n",
      c.dp, flume::kHeight / c.dp, flume::kDepth / c.dp, c.coefsound, c.alpha,
      kelp::word_of(c.scheme), hydro::to_string(c.order), w.wavelength());
  const auto r = flume::run_flume<2>(c);
  std::printf("boundary %s, viscosity %s\n", kelp::word_of(c.boundary), kelp::word_of(c.viscosity));
  std::printf("particles %zu, steps %ld, wall %.1f s\n", r.particles, r.steps, r.wall_s);
  const double eta2 = w.eta(0, 0) - 0.5 * flume::kHeight;  // bound 2nd-harmonic amplitude
  std::printf("Stokes: H %.4f crest %.4f trough %.4f eta2 %.4f u_amp(0.175) %.4f\n", flume::kHeight,
              0.5 * flume::kHeight + eta2, -0.5 * flume::kHeight + eta2, eta2,
              w.u_amplitude(0.175));
  if (!csv.empty()) {
    std::FILE* f = std::fopen(csv.c_str(), "w");
    std::fprintf(f, "t");
    for (double x : c.gauges_x)
      std::fprintf(f, ",eta_%g", x);
    std::fprintf(f, ",u_0.5,u_2.28\n");
    for (std::size_t k = 0; k < r.t.size(); ++k) {
      std::fprintf(f, "%.4f", r.t[k]);
      for (const auto& e : r.eta)
        std::fprintf(f, ",%.6f", e[k]);
      std::fprintf(f, ",%.6f,%.6f\n", r.u[0][k], r.u[1][k]);
    }
    std::fclose(f);
  }
  const double omega = w.omega();
  for (std::size_t g = 0; g < c.gauges_x.size(); ++g) {
    const double x = c.gauges_x[g];
    // Window: after the ramped front has passed (ramp + travel at the group velocity + 1 T).
    const double cg = hydro::group_velocity(omega, w.k(), flume::kDepth);
    const double t0 = c.ramp_periods * flume::kPeriod + x / cg + flume::kPeriod;
    const int nw = static_cast<int>(std::floor((c.t_end - t0) / flume::kPeriod));
    if (nw < 1)
      continue;
    const double t1 = t0 + nw * flume::kPeriod;
    const auto s = hydro::zero_crossing_stats(r.t, r.eta[g], t0, t1);
    const auto z = hydro::harmonic_fit(r.t, r.eta[g], omega, 3, t0, t1);
    std::printf(
        "x %.2f [%.1f, %.1f] waves %d T %.4f H %.4f (%+.1f%%) crest %.4f trough %.4f "
        "a1 %.4f a2 %.4f spread %.2f\n",
        x, t0, t1, s.waves, s.period, s.height, 100 * (s.height / flume::kHeight - 1), s.crest,
        s.trough, std::abs(z[1]), std::abs(z[2]), s.height_spread);
  }
  for (std::size_t g = 0; g < c.probes_x.size(); ++g) {
    const double x = c.probes_x[g];
    const double t0 = c.ramp_periods * flume::kPeriod + x / 1.28 + flume::kPeriod;
    const int nw = static_cast<int>(std::floor((c.t_end - t0) / flume::kPeriod));
    if (nw >= 1) {
      const auto s = hydro::zero_crossing_stats(r.t, r.u[g], t0, t0 + nw * flume::kPeriod);
      std::printf("u at (%.2f, %.3f): amplitude %.4f m/s (Stokes %.4f, %+.1f%%), mean %.4f\n", x,
                  c.probe_z, 0.5 * s.height, w.u_amplitude(c.probe_z),
                  100 * (0.5 * s.height / w.u_amplitude(c.probe_z) - 1), s.mean);
      if (g + 1 < c.probes_x.size())
        continue;
      // Reflection from gauges 1.71 and 2.28 (0.25 L apart).
      const double tr0 = t0, tr1 = t0 + nw * flume::kPeriod;
      const auto z1 = hydro::harmonic_fit(r.t, r.eta[3], omega, 2, tr0, tr1);
      const auto z2 = hydro::harmonic_fit(r.t, r.eta[5], omega, 2, tr0, tr1);
      const auto rs = hydro::goda_suzuki(z1[1], c.gauges_x[3], z2[1], c.gauges_x[5], w.k());
      std::printf("reflection: incident %.4f reflected %.4f Kr %.3f\n", rs.incident, rs.reflected,
                  rs.coefficient());
    }
  }
  std::printf("fluid particles outside the tank at the end: %zu\n", r.fluid_outside);
  return 0;
}
