// Validation runs of the 2D SPH solver (ctest label "validation", not in the default suite):
// (1) the Lobovsky et al. (2014) dam break, H = 0.3 m: water levels at H3 and H4 and the
//     right-wall pressure at sensor 1 against the experiment (tests/data/sph, line 1 = source);
// (2) grid convergence of the surge front of the test_dam_break geometry as dp halves.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cases.hpp"
#include "reference_data.hpp"
#include "sph/gauges.hpp"

namespace kelp::sph {
namespace {

constexpr Real kGravity = 9.81;  // [m/s^2]

using Series = test::ReferenceSeries;

// Linear interpolation of s at t (clamped to the ends); s.t ascending.
Real interp(const Series& s, Real t) {
  if (t <= s.t.front())
    return s.v.front();
  const auto it = std::lower_bound(s.t.begin(), s.t.end(), t);
  if (it == s.t.end())
    return s.v.back();
  const std::size_t k = static_cast<std::size_t>(it - s.t.begin());
  const Real a = (t - s.t[k - 1]) / (s.t[k] - s.t[k - 1]);
  return s.v[k - 1] + a * (s.v[k] - s.v[k - 1]);
}

// RMSE and max |sim - exp| over samples with T in [t0, t1].
struct ErrorStats {
  Real rmse = 0, max = 0;
};
ErrorStats errors(const std::vector<Real>& tt, const std::vector<Real>& sim, const Series& exp,
                  Real t0, Real t1) {
  ErrorStats e;
  int n = 0;
  for (std::size_t k = 0; k < tt.size(); ++k) {
    if (tt[k] < t0 || tt[k] > t1)
      continue;
    const Real d = sim[k] - interp(exp, tt[k]);
    e.rmse += d * d;
    e.max = std::max(e.max, std::abs(d));
    ++n;
  }
  e.rmse = n > 0 ? std::sqrt(e.rmse / n) : std::numeric_limits<Real>::quiet_NaN();
  return e;
}

// Lobovsky et al. (2014) geometry: column H x L at the left wall of a tank 1.61 m long.
constexpr Real kColumnHeight = 0.3;     // H [m]
constexpr Real kColumnWidth = 0.6;      // L [m]
constexpr Real kTankLength = 1.61;      // [m]
constexpr Real kWallHeight = 1.0;       // [m], above the run-up on the right wall (~0.6 m)
constexpr Real kGaugeH3 = 1.114;        // [m] from the left wall
constexpr Real kGaugeH4 = 1.3625;       // [m]
constexpr Real kSensor1Height = 0.003;  // [m] above the bed, on the right wall

Simulation<2> lobovsky(Real dp) {
  FluidOptions<2> opt;
  opt.dp = dp;
  opt.h_swl = kColumnHeight;
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(kColumnWidth, kColumnHeight)}, dp,
             opt.rho0);
  add_tank<2>(p, {Vec<2>(0, 0), Vec<2>(kTankLength, kWallHeight)}, dp, opt.rho0, 3);
  Domain<2> dom;
  dom.lo = Vec<2>(-4 * dp, -4 * dp);
  dom.hi = Vec<2>(kTankLength + 4 * dp, 2 * kWallHeight);
  return Simulation<2>(std::move(p), opt, dom);
}

TEST(SphLobovskyValidation, WaterLevelsAndWallPressure) {
  const Series h3 = test::read_reference_csv("lobovsky2014_waterlevel_H3.csv");
  const Series h4 = test::read_reference_csv("lobovsky2014_waterlevel_H4.csv");
  const Series pw = test::read_reference_csv("lobovsky2014_pressure_file5.csv");
  ASSERT_FALSE(h3.t.empty());
  ASSERT_FALSE(h4.t.empty());
  ASSERT_FALSE(pw.t.empty());
  for (const Series* s : {&h3, &h4, &pw})
    EXPECT_NE(s->source.find("Lobovsky"), std::string::npos);

  const Real dp = kColumnHeight / 30;
  const Real tscale = std::sqrt(kGravity / kColumnHeight);  // T = t tscale
  const Real t_end = 7.0 / tscale;
  const Real level_interval = 0.005, pressure_interval = 0.0005;  // [s]
  auto sim = lobovsky(dp);
  GaugeSampler<2> gauges(sim.model(), sim.domain());
  // Pressure gauge 2h inside the fluid from the right wall at the sensor's height: the
  // Shepard-normalised kernel average of the fluid pressure, whose support then just touches
  // the wall. Closer in, the average is taken over the fluid layer next to the DBC wall,
  // whose pressure is depressed (quasi-static mean 0.41 rho g H at h, 0.36 at dp/2 from the
  // wall against 0.76 at 2h and 0.71 measured); wall particles are not sampled.
  const Vec<2> sensor(kTankLength - 2 * sim.model().h, kSensor1Height);
  const Real rho_g_h = sim.model().opt.rho0 * kGravity * kColumnHeight;

  std::vector<Real> t_level, lev3, lev4, t_press, press;
  const auto start = std::chrono::steady_clock::now();
  const int n_steps = static_cast<int>(std::ceil(t_end / pressure_interval));
  const int level_every = static_cast<int>(std::lround(level_interval / pressure_interval));
  for (int k = 0; k <= n_steps; ++k) {
    if (k > 0)
      sim.advance_to(k * pressure_interval);
    gauges.bind(sim.particles());
    const Real tt = sim.time() * tscale;
    const Real pr = gauges.pressure(sensor);
    t_press.push_back(tt);
    press.push_back(std::isnan(pr) ? 0 : pr / rho_g_h);
    if (k % level_every == 0) {
      auto level = [&](Real x) {
        const Real z = gauges.elevation(Vec<2>(x, 0));
        return std::isnan(z) ? 0 : z / kColumnHeight;  // no fluid on the line: dry
      };
      t_level.push_back(tt);
      lev3.push_back(level(kGaugeH3));
      lev4.push_back(level(kGaugeH4));
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("Lobovsky H = 0.3 m, dp = H/30, %zu particles, %ld steps, %.1f s wall\n",
              sim.particles().size(), sim.steps(), wall);
  std::printf("   T   h3/H sph  exp   h4/H sph  exp\n");
  for (std::size_t k = 0; k < t_level.size(); k += 20)
    std::printf("%5.2f  %7.3f %6.3f  %7.3f %6.3f\n", t_level[k], lev3[k], interp(h3, t_level[k]),
                lev4[k], interp(h4, t_level[k]));

  // Water levels up to T = 5.5, before the wave reflected from the right wall reaches H4
  // (T ~ 5.7 in the experiment), and over the whole run for information.
  const Real t_reflect = 5.5;
  const ErrorStats e3 = errors(t_level, lev3, h3, 0, t_reflect);
  const ErrorStats e4 = errors(t_level, lev4, h4, 0, t_reflect);
  const ErrorStats e3b = errors(t_level, lev3, h3, t_reflect, 7.0);
  const ErrorStats e4b = errors(t_level, lev4, h4, t_reflect, 7.0);
  std::printf("h/H error T in [0, %.1f]: H3 RMSE %.3f max %.3f; H4 RMSE %.3f max %.3f\n", t_reflect,
              e3.rmse, e3.max, e4.rmse, e4.max);
  std::printf("h/H error T in [%.1f, 7]: H3 RMSE %.3f max %.3f; H4 RMSE %.3f max %.3f\n", t_reflect,
              e3b.rmse, e3b.max, e4b.rmse, e4b.max);

  // Wall pressure: impact time (first p > 0.5 rho g H), peak in T in [2, 3.5], and the mean of
  // the quasi-static phase T in [3, 5.5].
  auto impact = [](const std::vector<Real>& tt, const std::vector<Real>& p) {
    for (std::size_t k = 0; k < tt.size(); ++k)
      if (p[k] > 0.5)
        return tt[k];
    return std::numeric_limits<Real>::quiet_NaN();
  };
  auto peak = [](const std::vector<Real>& tt, const std::vector<Real>& p, Real& t_peak) {
    Real m = -1;
    for (std::size_t k = 0; k < tt.size(); ++k)
      if (tt[k] >= 2 && tt[k] <= 3.5 && p[k] > m) {
        m = p[k];
        t_peak = tt[k];
      }
    return m;
  };
  auto mean = [](const std::vector<Real>& tt, const std::vector<Real>& p, Real a, Real b) {
    Real s = 0;
    int n = 0;
    for (std::size_t k = 0; k < tt.size(); ++k)
      if (tt[k] >= a && tt[k] <= b) {
        s += p[k];
        ++n;
      }
    return s / n;
  };
  Real tp_sph = 0, tp_exp = 0;
  const Real pk_sph = peak(t_press, press, tp_sph), pk_exp = peak(pw.t, pw.v, tp_exp);
  const Real ti_sph = impact(t_press, press), ti_exp = impact(pw.t, pw.v);
  const Real pm_sph = mean(t_press, press, 3, 5.5), pm_exp = mean(pw.t, pw.v, 3, 5.5);
  std::printf(
      "wall pressure p/(rho g H) at y = 3 mm: impact T sph %.3f exp %.3f; peak sph %.3f "
      "at T %.3f, exp %.3f at T %.3f; mean T in [3, 5.5] sph %.3f exp %.3f\n",
      ti_sph, ti_exp, pk_sph, tp_sph, pk_exp, tp_exp, pm_sph, pm_exp);

  // Bands (docs/SPH.md, "What is validated"): water levels before the reflection within
  // 0.1 H RMSE and 0.3 H max (the max is set by the front arrival, where a time lead of
  // 0.15 in T, as in the Martin & Moyce comparison, meets a steep rise); impact time within
  // 0.2 in T; quasi-static wall pressure within 25 %; the peak only loosely (a factor 3).
  EXPECT_LT(e3.rmse, 0.1);
  EXPECT_LT(e4.rmse, 0.1);
  EXPECT_LT(e3.max, 0.3);
  EXPECT_LT(e4.max, 0.3);
  EXPECT_NEAR(ti_sph, ti_exp, 0.2);
  EXPECT_NEAR(tp_sph, tp_exp, 0.2);
  EXPECT_NEAR(pm_sph / pm_exp, 1.0, 0.25);
  EXPECT_GT(pk_sph, pk_exp / 3);
  EXPECT_LT(pk_sph, pk_exp * 3);
}

// Surge front of the test_dam_break geometry (column L x 2L, tank 5L): largest x of the fluid
// particles below z = L/2, plus dp/2 (the particle's own half spacing).
Real surge_front(const ParticleSet<2>& p, Real width, Real dp) {
  Real x = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (is_fluid(p.kind[i]) && p.pos[i][1] < 0.5 * width)
      x = std::max(x, p.pos[i][0]);
  return x + 0.5 * dp;
}

TEST(SphDamBreakValidation, SurgeFrontConvergesAsDpHalves) {
  const Real width = 0.25;
  const Real t_front = 2.0 / std::sqrt(2 * kGravity / width);  // T = t sqrt(2g/L) = 2
  const std::vector<int> resolutions = {10, 20, 40};           // L/dp
  std::vector<Real> fronts;
  std::printf("   dp/L     Z(T=2)    |dZ|      order   wall s\n");
  for (std::size_t r = 0; r < resolutions.size(); ++r) {
    const Real dp = width / resolutions[r];
    const auto start = std::chrono::steady_clock::now();
    auto sim = test::dam_break(width, dp, FluidOptions<2>{});
    sim.advance_to(t_front);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fronts.push_back(surge_front(sim.particles(), width, dp) / width);
    const Real diff = r > 0 ? std::abs(fronts[r] - fronts[r - 1]) : 0;
    const Real order = r > 1 ? std::log2(std::abs(fronts[r - 1] - fronts[r - 2]) / diff) : Real(0);
    std::printf("1/%-4d  %8.4f  %8.4f  %8.3f  %7.1f\n", resolutions[r], fronts[r], diff, order,
                wall);
  }
  // Successive differences shrink, at an observed order p = log2(d1/d2) > 0.5 (a first-order
  // front: the front is located to within a particle, O(dp), and the WCSPH interior is at
  // best second order; 0.5 leaves room for the particle noise of one front particle).
  const Real d1 = std::abs(fronts[1] - fronts[0]), d2 = std::abs(fronts[2] - fronts[1]);
  EXPECT_LT(d2, d1);
  EXPECT_GT(std::log2(d1 / d2), 0.5);
}

}  // namespace
}  // namespace kelp::sph
