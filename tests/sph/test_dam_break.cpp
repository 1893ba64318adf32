// 2D dam break (column L x 2L): surge front Z = x/L against T = t sqrt(2g/L) from
// Martin & Moyce (1952) and Koshizuka & Oka (1996); data in tests/data/sph (line 1 = source).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cases.hpp"
#include "reference_data.hpp"

namespace kelp::sph {
namespace {

using Series = test::ReferenceSeries;

Real front(const ParticleSet<2>& p, Real dp) {
  Real x = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i]) && p.pos[i][1] < 0.5 * 0.25)
      x = std::max(x, p.pos[i][0]);
  }
  return x + 0.5 * dp;
}

TEST(SphDamBreak, SurgeFrontMatchesExperiments) {
  const Real width = 0.25, dp = width / 25, g = 9.81;
  const Real tscale = std::sqrt(2 * g / width);
  // Martin & Moyce: T, Z already dimensionless. Koshizuka & Oka: t [s], x [m] for L = 1 m.
  const Series mm = test::read_reference_csv("martin_moyce1952_surge_lethe.csv", 1, 1);
  const Series ko =
      test::read_reference_csv("koshizuka_oka1996_dam_tip_L1m.csv", std::sqrt(2 * g / 1.0), 1);
  ASSERT_FALSE(mm.t.empty());
  ASSERT_FALSE(ko.t.empty());
  EXPECT_NE(mm.source.find("Martin & Moyce"), std::string::npos);
  EXPECT_NE(ko.source.find("Koshizuka & Oka"), std::string::npos);

  auto sim = test::dam_break(width, dp, FluidOptions<2>{});
  const Real mass0 = sim.total_mass();
  const std::vector<Real> times = {0.5, 1.0, 1.5, 2.0, 2.5};  // T
  std::vector<Real> z_sph, z_exp;
  for (Real tt : times) {
    sim.advance_to(tt / tscale);
    const Real z = front(sim.particles(), dp) / width;
    auto interp = [&](const Series& s) {
      for (std::size_t k = 1; k < s.t.size(); ++k) {
        if (s.t[k] >= tt) {
          const Real a = (tt - s.t[k - 1]) / (s.t[k] - s.t[k - 1]);
          return s.v[k - 1] + a * (s.v[k] - s.v[k - 1]);
        }
      }
      return s.v.back();
    };
    const Real zm = interp(mm);
    const bool in_ko = tt >= ko.t.front();
    const Real zk = in_ko ? interp(ko) : zm;
    std::printf("T = %.2f: Z_sph = %.3f, Z_MM = %.3f, Z_KO = %s%.3f (steps %ld)\n", tt, z, zm,
                in_ko ? "" : "n/a ", zk, sim.steps());
    // Band: the SPH front may lead the experiments by up to 0.25 L and trail by 0.05 L. The
    // lead is the known time offset of the experiments (finite gate release, which a numerical
    // dam break does not have): over T in [1.5, 2.5] the front speed matches (checked below),
    // so the offset is a shift of about 0.15 in T. 0.05 L covers digitising error (a few %)
    // and the front resolution (dp = 0.04 L).
    EXPECT_GT(z, std::min(zm, zk) - 0.05) << "T = " << tt;
    EXPECT_LT(z, std::max(zm, zk) + 0.25) << "T = " << tt;
    z_sph.push_back(z);
    z_exp.push_back(0.5 * (zm + zk));
  }
  // Front speed dZ/dT over T = 1.5..2.5 (established surge) within 6 % of the experiments'.
  const Real u_sph = (z_sph[4] - z_sph[2]) / 1.0, u_exp = (z_exp[4] - z_exp[2]) / 1.0;
  std::printf("front speed dZ/dT, T = 1.5..2.5: SPH %.3f, experiments %.3f\n", u_sph, u_exp);
  EXPECT_NEAR(u_sph / u_exp, 1.0, 0.06);
  EXPECT_DOUBLE_EQ(sim.total_mass(), mass0);
}

}  // namespace
}  // namespace kelp::sph
