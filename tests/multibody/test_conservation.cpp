// Conservation regression: an undamped chain released from a bent equilibrium (relaxed under
// a tip force, then the loads removed) keeps kinetic + elastic energy within 0.1 % over 20
// periods, its joints assembled (gap < 1e-9 L) and its quaternions unit (|1 - |q|| < 1e-10);
// the clamp force matches the rate of change of the linear momentum.
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "support.hpp"

namespace kelp::mb::test {
namespace {

Eigen::Vector3d linear_momentum(const ChainSystem& chain) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  const ChainState s = chain.state();
  for (int i = 0; i < chain.model().size(); ++i)
    p += chain.model().segments[i].mass * s.velocity[i];
  return p;
}

TEST(Conservation, ReleasedBentStemKeepsEnergyJointsAndNorms) {
  const int n = 8;
  const RodSpec rod = reference_rod(n);  // undamped
  const double EI = bending_stiffness(rod);
  const double L = rod.length;
  ChainSystem chain(discretise(rod), solver_options(1e-7, 1e-10));
  // Bent start: equilibrium under a tip force P L^2 / EI = 1 (tip ~0.3 L sideways).
  chain.add_load(std::make_shared<TipPointLoad>(Eigen::Vector3d(EI / (L * L), 0.0, 0.0)));
  relax_to_equilibrium(chain, 1e-8, 30.0);
  const double bent_tip = chain.tip().x();
  chain.clear_loads();
  chain.restart();
  const double t0 = chain.time();
  const double e0 = chain.kinetic_energy() + chain.elastic_energy();
  ASSERT_GT(e0, 0.0);

  const double period = 2.0 * kPi / first_omega(rod);
  // First period sampled finely (momentum balance check), then 19 periods at T/20.
  std::vector<double> times;
  for (int k = 1; k <= 400; ++k)
    times.push_back(t0 + k * period / 400.0);
  for (int k = 1; k <= 19 * 20; ++k)
    times.push_back(t0 + period + k * period / 20.0);
  double drift = 0.0, gap = 0.0, norm_error = 0.0, min_tip = bent_tip;
  std::vector<Eigen::Vector3d> momentum{linear_momentum(chain)}, clamp{chain.base_reaction_force()};
  Stopwatch clock;
  for (std::size_t k = 0; k < times.size(); ++k) {
    chain.advance_to(times[k]);
    const double e = chain.kinetic_energy() + chain.elastic_energy();
    drift = std::max(drift, std::abs(e - e0) / e0);
    gap = std::max(gap, chain.max_joint_gap());
    norm_error = std::max(norm_error, chain.max_quaternion_norm_error());
    min_tip = std::min(min_tip, chain.tip().x());
    if (k < 400) {
      momentum.push_back(linear_momentum(chain));
      clamp.push_back(chain.base_reaction_force());
    }
  }
  const double wall = clock.seconds();
  record("conservation_N8_energy_drift_20_periods", drift);
  record("conservation_N8_max_joint_gap_over_L", gap / L);
  record("conservation_N8_max_quaternion_norm_error", norm_error);
  record("conservation_N8_min_tip_over_bent_tip", min_tip / bent_tip);
  record("conservation_N8_wall_s", wall);
  // With no loads the clamp force is the only external force: P(t+dt) - P(t-dt) must equal
  // its integral (Simpson's rule over the two chunks).
  double misfit = 0.0, scale = 0.0;
  for (std::size_t k = 1; k + 1 < momentum.size(); k += 2) {
    const Eigen::Vector3d impulse =
        period / 400.0 / 3.0 * (clamp[k - 1] + 4.0 * clamp[k] + clamp[k + 1]);
    misfit = std::max(misfit, (momentum[k + 1] - momentum[k - 1] - impulse).norm());
    scale = std::max(scale, (momentum[k + 1] - momentum[k - 1]).norm());
  }
  record("conservation_N8_momentum_impulse_misfit", misfit / scale);
  EXPECT_LT(misfit, 0.02 * scale);
  EXPECT_LT(drift, 1e-3);
  EXPECT_LT(gap, 1e-9 * L);
  EXPECT_LT(norm_error, 1e-10);
  // It really swings through the straight position to the other side.
  EXPECT_LT(min_tip / bent_tip, -0.8);
}

}  // namespace
}  // namespace kelp::mb::test
