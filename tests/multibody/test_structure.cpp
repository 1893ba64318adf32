// Structure regression: the Jacobian half-bandwidths declared by ChainDae::bandwidths() must
// contain every dependency of the residual. Probed numerically on a random non-trivial state
// (N = 4, random rotations, velocities, multipliers; joint dampers and every load kind on) by
// perturbing each y and y' component and recording which residual rows change at all.
#include <algorithm>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "multibody/chain_dae.hpp"
#include "support.hpp"

namespace kelp::mb::test {
namespace {

TEST(Structure, DeclaredBandContainsEveryResidualDependency) {
  const int n = 4;
  const ChainModel model = discretise(reference_rod(n, JointPlacement::Hencky, 1e-3));
  ChainDae dae(model, 1e-9);
  dae.add_load(std::make_shared<TipPointLoad>(Eigen::Vector3d(1e-3, 2e-3, -1e-3)));
  dae.add_load(std::make_shared<UniformLineLoad>(0.01, Eigen::Vector3d(1.0, 1.0, 0.0)));
  dae.add_load(std::make_shared<GravityLoad>(Eigen::Vector3d(0.0, 0.0, -9.81)));
  dae.add_load(std::make_shared<MassProportionalDamping>(3.0));
  const int size = dae.size();

  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ChainState state = rest_state(model);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    state.orientation[j] =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * u(rng), axis)) * model.rest_orientation;
    state.position[j] += 0.01 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    state.velocity[j] = 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    state.angular_velocity[j] = Eigen::Vector3d(u(rng), u(rng), u(rng));
  }
  std::vector<double> y(size), yp(size);
  for (double& v : y)
    v = 1e-3 * u(rng);  // multipliers too
  for (double& v : yp)
    v = u(rng);
  dae.gather(state, y.data());

  std::vector<double> f0(size), f1(size);
  ASSERT_EQ(dae.residual(0.1, y.data(), yp.data(), f0.data()), 0);
  int declared_upper = 0, declared_lower = 0;
  dae.bandwidths(&declared_upper, &declared_lower);
  int upper = 0, lower = 0, outside = 0;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double>& v = pass == 0 ? y : yp;
    for (int col = 0; col < size; ++col) {
      const double saved = v[col];
      v[col] += 1e-6 * (1.0 + std::abs(saved));
      ASSERT_EQ(dae.residual(0.1, y.data(), yp.data(), f1.data()), 0);
      v[col] = saved;
      for (int row = 0; row < size; ++row) {
        if (f1[row] == f0[row])
          continue;
        upper = std::max(upper, col - row);
        lower = std::max(lower, row - col);
        if (col - row > declared_upper || row - col > declared_lower) {
          ++outside;
          ADD_FAILURE() << "residual row " << row << " (" << dae.describe_component(row)
                        << ") depends on " << (pass == 0 ? "y" : "y'") << "[" << col << "] ("
                        << dae.describe_component(col) << "), outside the declared band";
        }
      }
    }
  }
  record("band_declared_upper", declared_upper);
  record("band_declared_lower", declared_lower);
  record("band_probed_upper", upper);
  record("band_probed_lower", lower);
  EXPECT_EQ(outside, 0);
  // The band is also no wider than needed (a wider band only costs time).
  EXPECT_EQ(upper, declared_upper);
  EXPECT_EQ(lower, declared_lower);
}

}  // namespace
}  // namespace kelp::mb::test
