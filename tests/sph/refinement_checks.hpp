// The two-level still-water check shared by test_refinement.cpp (2D) and
// test_refinement_validation.cpp (3D), and the Shepard pressure gauge that reads either level.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "refinement_cases.hpp"
#include "sph/field_sampler.hpp"

namespace kelp::sph::test {

// Shepard pressure over the fluid particles of one level that `keep` selects.
template <int D, class Keep>
Real sampled_pressure(const Simulation<D>& sim, const Vec<D>& x, Keep keep) {
  const auto& p = sim.particles();
  std::vector<Vec<D>> pos, vel;
  std::vector<Real> vol, press;
  const auto pr = sim.pressures();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i]) || !keep(p.pos[i]))
      continue;
    pos.push_back(p.pos[i]);
    vel.push_back(p.vel[i]);
    vol.push_back(p.mass[i] / p.rho[i]);
    press.push_back(pr[i]);
  }
  FieldSampler<D> s(sim.model().kernel, sim.model().opt.dp, sim.domain());
  s.bind(pos, vel, vol, press);
  return s.pressure(x);
}

// Still water in a tank with a full-depth fine box: after t_end, the active particles of both
// levels are slower than 1 % of sqrt(g depth), the coarse mass is unchanged, the fine level
// holds its particles to 1 %, and the gauges (x, z pairs on the tank's centre line) read the
// hydrostatic pressure within 1 % of rho0 g depth and (with compare_uniform) the uniform run of
// their level within 0.5 % of it.
template <int D>
void still_water_two_levels(const Vec<D>& extent, Real depth, const RefinementBox<D>& box, Real dpc,
                            Real dpf, Real t_end,
                            const std::vector<std::pair<Real, Real>>& gauges,
                            bool compare_uniform = true) {
  FluidOptions<D> opt;
  opt.dp = dpc;
  FluidOptions<D> fopt = opt;
  fopt.dp = dpf;
  fopt.h_swl = depth;
  Simulation<D> coarse = open_tank<D>(extent, depth, opt);
  Simulation<D> fine = make_fine_level<D>(box, fopt, coarse.domain(), depth);
  TwoLevelFluid<D> two(std::move(coarse), std::move(fine), box);
  const Real coarse_mass = two.coarse().total_mass();
  const std::size_t fine_fluid0 = two.fine().particles().count(ParticleKind::Fluid);
  two.advance_to(t_end);
  auto uniform_coarse = open_tank<D>(extent, depth, opt);
  auto uniform_fine = open_tank<D>(extent, depth, fopt);
  if (compare_uniform) {
    uniform_coarse.advance_to(t_end);
    uniform_fine.advance_to(t_end);
  }

  const Real speed_limit = 0.01 * std::sqrt(kG * depth);
  Real max_coarse = 0, max_fine = 0;
  for (std::size_t i = 0; i < two.coarse().particles().size(); ++i) {
    const auto& p = two.coarse().particles();
    if (is_fluid(p.kind[i]) && !two.in_box(p.pos[i]))
      max_coarse = std::max(max_coarse, p.vel[i].norm());
  }
  for (std::size_t i = 0; i < two.fine().particles().size(); ++i) {
    const auto& p = two.fine().particles();
    if (is_fluid(p.kind[i]) && two.in_box(p.pos[i]))
      max_fine = std::max(max_fine, p.vel[i].norm());
  }
  const auto& c = two.counts();
  const std::size_t fine_fluid = two.fine().particles().count(ParticleKind::Fluid);
  std::printf(
      "%dD t = %.3f s, %ld coarse steps, %ld fine steps; max |v| coarse %.4f, fine %.4f "
      "m/s (limit %.4f); fine fluid %zu -> %zu, spawned %ld, filled %ld, erased %ld; exchanges "
      "%.1f s\n",
      D, two.time(), two.coarse().steps(), two.fine().steps(), max_coarse, max_fine, speed_limit,
      fine_fluid0, fine_fluid, c.spawned, c.filled, c.erased, c.seconds);
  EXPECT_LT(max_coarse, speed_limit);
  EXPECT_LT(max_fine, speed_limit);
  EXPECT_EQ(two.coarse().total_mass(), coarse_mass);
  EXPECT_LT(std::abs(static_cast<double>(fine_fluid) - static_cast<double>(fine_fluid0)),
            0.01 * static_cast<double>(fine_fluid0));

  const Real rho0 = opt.rho0, p_bed = rho0 * kG * depth;
  auto everywhere = [](const Vec<D>&) { return true; };
  for (const auto& [x, z] : gauges) {
    Vec<D> at = 0.5 * extent;
    at[0] = x;
    at[D - 1] = z;
    const bool fine_zone = two.in_box(at);
    const Real p = fine_zone ? sampled_pressure<D>(two.fine(), at,
                                                   [&](const Vec<D>& y) { return two.in_box(y); })
                             : sampled_pressure<D>(two.coarse(), at,
                                                   [&](const Vec<D>& y) { return !two.in_box(y); });
    const Real p_uniform = compare_uniform ? sampled_pressure<D>(
                                                 fine_zone ? uniform_fine : uniform_coarse, at,
                                                 everywhere)
                                           : p;
    const Real p_formula = rho0 * kG * (depth - z);
    std::printf(
        "  gauge x = %.2f z = %.2f (%s): p = %.1f Pa; formula %+.2f %%, uniform %+.2f %% "
        "of rho0 g H\n",
        x, z, fine_zone ? "fine" : "coarse", p, 100.0 * (p - p_formula) / p_bed,
        100.0 * (p - p_uniform) / p_bed);
    EXPECT_NEAR(p, p_formula, 0.01 * p_bed) << "x = " << x << ", z = " << z;
    if (compare_uniform) {
      EXPECT_NEAR(p, p_uniform, 0.005 * p_bed) << "x = " << x << ", z = " << z;
    }
  }
}

}  // namespace kelp::sph::test
