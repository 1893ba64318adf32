// FieldSampler (sph/field_sampler.hpp): the corrected velocity gradient reproduces every
// linear field exactly (interior, free surface, corner; 2D and 3D, uneven volumes), the
// vorticity is its curl, too few particles give NaN, and a periodic seam sees across.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sph/field_sampler.hpp"

namespace {

using namespace kelp::sph;

template <int D>
struct Block {
  std::vector<Vec<D>> pos, vel;
  std::vector<Real> vol, press;
};

// A lattice block [0, n dp]^D (cell centres) with velocity a + G x and volumes varying 5 %.
template <int D>
Block<D> block(Real dp, int n, const Vec<D>& a, const Eigen::Matrix<Real, D, D>& g) {
  Block<D> b;
  const int total = D == 2 ? n * n : n * n * n;
  for (int k = 0; k < total; ++k) {
    Vec<D> x;
    int r = k;
    for (int d = 0; d < D; ++d) {
      x[d] = (r % n + 0.5) * dp;
      r /= n;
    }
    b.pos.push_back(x);
    b.vel.push_back(a + g * x);
    b.vol.push_back(std::pow(dp, D) * (1.0 + 0.05 * std::sin(40.0 * x[0] + 7.0 * x[D - 1])));
    b.press.push_back(0.0);
  }
  return b;
}

template <int D>
Domain<D> box(Real lo, Real hi) {
  Domain<D> d;
  d.lo = Vec<D>::Constant(lo);
  d.hi = Vec<D>::Constant(hi);
  return d;
}

TEST(FieldSampler, CorrectedGradientIsExactForLinearFields2D) {
  const Real dp = 0.01;
  Eigen::Matrix2d g;
  g << 0.3, -1.7, 2.2, 0.4;
  Block<2> b = block<2>(dp, 20, Vec<2>(0.1, -0.2), g);
  const KernelFunction<2> kernel(Kernel::Wendland, std::sqrt(2.0) * dp);
  FieldSampler<2> s(kernel, dp, box<2>(-0.05, 0.25));
  s.bind(b.pos, b.vel, b.vol, b.press);
  // Interior, the top surface, a corner, just outside the fluid.
  for (const Vec<2>& x :
       {Vec<2>(0.1, 0.1), Vec<2>(0.1, 0.2), Vec<2>(0.0, 0.0), Vec<2>(0.203, 0.1)}) {
    const Eigen::Matrix2d got = s.velocity_gradient(x);
    EXPECT_LT((got - g).cwiseAbs().maxCoeff(), 1e-9) << x.transpose();
    EXPECT_NEAR(s.vorticity(x)[1], g(0, 1) - g(1, 0), 1e-9);
    EXPECT_EQ(s.vorticity(x)[0], 0.0);
  }
  // Shepard velocity is exact for a constant field only: here it is off near the surface.
  EXPECT_GT((s.velocity(Vec<2>(0.1, 0.2)) - (Vec<2>(0.1, -0.2) + g * Vec<2>(0.1, 0.2))).norm(),
            1e-4);
  // Far from the particles: NaN.
  EXPECT_TRUE(std::isnan(s.velocity_gradient(Vec<2>(0.24, 0.24))(0, 0)));
}

TEST(FieldSampler, CorrectedGradientIsExactForLinearFields3D) {
  const Real dp = 0.02;
  Eigen::Matrix3d g;
  g << 0.3, -1.7, 0.5, 2.2, 0.4, -0.9, 1.1, 0.6, -0.7;
  Block<3> b = block<3>(dp, 8, Vec<3>(0.1, -0.2, 0.3), g);
  const KernelFunction<3> kernel(Kernel::CubicSpline, std::sqrt(3.0) * dp);
  FieldSampler<3> s(kernel, dp, box<3>(-0.1, 0.26));
  s.bind(b.pos, b.vel, b.vol, b.press);
  for (const Vec<3>& x :
       {Vec<3>(0.08, 0.08, 0.08), Vec<3>(0.08, 0.08, 0.16), Vec<3>(0.0, 0.0, 0.0)}) {
    EXPECT_LT((s.velocity_gradient(x) - g).cwiseAbs().maxCoeff(), 1e-9) << x.transpose();
    const Eigen::Vector3d w = s.vorticity(x);
    EXPECT_NEAR(w[0], g(2, 1) - g(1, 2), 1e-9);
    EXPECT_NEAR(w[1], g(0, 2) - g(2, 0), 1e-9);
    EXPECT_NEAR(w[2], g(1, 0) - g(0, 1), 1e-9);
  }
}

TEST(FieldSampler, TooFewParticlesGiveNaN) {
  const Real dp = 0.01;
  const KernelFunction<2> kernel(Kernel::Wendland, std::sqrt(2.0) * dp);
  FieldSampler<2> s(kernel, dp, box<2>(-0.1, 0.1));
  s.bind({Vec<2>(0, 0)}, {Vec<2>(1, 0)}, {dp * dp}, {5.0});
  EXPECT_TRUE(std::isnan(s.velocity_gradient(Vec<2>(0.001, 0))(0, 0)));
  EXPECT_DOUBLE_EQ(s.velocity(Vec<2>(0.001, 0))[0], 1.0);
  EXPECT_DOUBLE_EQ(s.pressure(Vec<2>(0.001, 0)), 5.0);
}

TEST(FieldSampler, PeriodicSeamSeesAcross) {
  const Real dp = 0.01;
  Eigen::Matrix2d g;
  g << 0, 1.5, 0, 0;  // u_x = 1.5 z: periodic in x
  Block<2> b = block<2>(dp, 10, Vec<2>::Zero(), g);
  b.vol.assign(b.vol.size(), dp * dp);  // a uniform lattice: the seam is like the middle
  Domain<2> d;
  d.lo = Vec<2>(0, -0.05);
  d.hi = Vec<2>(0.1, 0.15);
  d.periodic = {true, false};
  const KernelFunction<2> kernel(Kernel::Wendland, std::sqrt(2.0) * dp);
  FieldSampler<2> s(kernel, dp, d);
  s.bind(b.pos, b.vel, b.vol, b.press);
  EXPECT_NEAR(s.vorticity(Vec<2>(0.0, 0.05))[1], 1.5, 1e-9);
  EXPECT_NEAR(s.fluid_fraction(Vec<2>(0.0, 0.05)), s.fluid_fraction(Vec<2>(0.05, 0.05)), 1e-9);
}

}  // namespace
