// Kernel tests: normalisation (radial quadrature and lattice sums) and gradient consistency
// sum_j V_j (x_j - x_i) (x) grad_i W_ij = I, sum_j V_j grad_i W_ij = 0, in 2D and 3D; the
// hydrostatic series of the Fourtakas density diffusion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sph/kernel.hpp"
#include "sph/pair_terms.hpp"

namespace kelp::sph {
namespace {

constexpr Real kPi = 3.14159265358979323846;

// Calls f(x_j) for lattice points x_j = (k + 1/2) dp covering the support around the origin.
template <int D, class F>
void lattice_sum(Real dp, Real support, F&& f) {
  const long m = static_cast<long>(std::ceil(support / dp)) + 2;
  std::array<long, D> k{};
  k.fill(-m);
  while (true) {
    Vec<D> xj;
    for (int a = 0; a < D; ++a)
      xj[a] = (static_cast<Real>(k[a]) + 0.5) * dp;
    f(xj);
    int a = 0;
    while (a < D) {
      if (++k[a] <= m)
        break;
      k[a] = -m;
      ++a;
    }
    if (a == D)
      break;
  }
}

template <int D>
Real radial_integral(const KernelFunction<D>& w) {
  const int n = 20000;  // Simpson on [0, 2h]
  const Real b = w.support(), dr = b / n;
  Real s = 0;
  for (int i = 0; i <= n; ++i) {
    const Real r = i * dr;
    const Real c = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    s += c * w.w(r) * (D == 2 ? 2 * kPi * r : 4 * kPi * r * r);
  }
  return s * dr / 3;
}

struct Case {
  Kernel kernel;
  Real h_over_dp;
  Real tol_sum;  // |sum V W - 1|
  Real tol_m;    // max |M - I|
  Real tol_g;    // |sum V grad W| h
};

template <int D>
void check(const Case& c) {
  const Real dp = 0.01, h = c.h_over_dp * dp;
  const KernelFunction<D> w(c.kernel, h);
  EXPECT_NEAR(radial_integral(w), 1.0, 1e-9) << kelp::word_of(c.kernel) << " " << D << "D";
  Vec<D> xi;
  for (int a = 0; a < D; ++a)
    xi[a] = (0.13 + 0.21 * a) * dp;  // off the lattice
  const Real vol = std::pow(dp, D);
  Real sum = 0;
  Eigen::Matrix<Real, D, D> m = Eigen::Matrix<Real, D, D>::Zero();
  Vec<D> g = Vec<D>::Zero();
  lattice_sum<D>(dp, w.support(), [&](const Vec<D>& xj) {
    const Vec<D> xij = xi - xj;
    const Real r = xij.norm();
    sum += vol * w.w(r);
    const Vec<D> grad = w.grad_factor(r) * xij;
    m += vol * (xj - xi) * grad.transpose();
    g += vol * grad;
  });
  const Real err_m = (m - Eigen::Matrix<Real, D, D>::Identity()).cwiseAbs().maxCoeff();
  std::printf(
      "%s %dD h/dp=%.3f: |sum W V - 1| = %.3e, max|M - I| = %.3e, |sum grad W V| h = %.3e\n",
      kelp::word_of(c.kernel), D, c.h_over_dp, std::abs(sum - 1), err_m, g.norm() * h);
  EXPECT_NEAR(sum, 1.0, c.tol_sum);
  EXPECT_LT(err_m, c.tol_m);
  EXPECT_LT(g.norm() * h, c.tol_g);
}

TEST(SphKernel, Normalisation2DWendland) {
  check<2>({Kernel::Wendland, 4.0, 1e-5, 2e-4, 1e-3});               // fine lattice
  check<2>({Kernel::Wendland, std::sqrt(2.0), 1e-3, 1.5e-2, 3e-2});  // coefh = 1
}
TEST(SphKernel, Normalisation2DCubic) {
  check<2>({Kernel::CubicSpline, 4.0, 1e-5, 2e-4, 1e-3});               // fine lattice
  check<2>({Kernel::CubicSpline, std::sqrt(2.0), 1e-3, 1.5e-2, 3e-2});  // coefh = 1
}
TEST(SphKernel, Normalisation3DWendland) {
  check<3>({Kernel::Wendland, 3.0, 1e-5, 2e-4, 1e-3});               // fine lattice
  check<3>({Kernel::Wendland, std::sqrt(3.0), 1e-3, 1.5e-2, 3e-2});  // coefh = 1
}
TEST(SphKernel, Normalisation3DCubic) {
  check<3>({Kernel::CubicSpline, 3.0, 1e-5, 2e-4, 1e-3});               // fine lattice
  check<3>({Kernel::CubicSpline, std::sqrt(3.0), 1e-3, 1.5e-2, 3e-2});  // coefh = 1
}

// grad_factor(r) r equals dW/dr (central differences), and grad_i W_ij = -grad_j W_ji.
TEST(SphKernel, GradientMatchesDerivativeAndIsAntisymmetric) {
  for (Kernel k : {Kernel::Wendland, Kernel::CubicSpline}) {
    const KernelFunction<3> w(k, 0.02);
    for (Real q = 0.05; q < 1.99; q += 0.07) {
      const Real r = q * w.h(), e = 1e-7;
      const Real fd = (w.w(r + e) - w.w(r - e)) / (2 * e);
      EXPECT_NEAR(w.grad_factor(r) * r, fd, 1e-6 * std::abs(w.grad_factor(0.0) * w.h()))
          << kelp::word_of(k) << " q=" << q;
    }
    const Vec<3> xi(0.001, 0.002, -0.003), xj(0.011, -0.004, 0.006);
    const Vec<3> gij = w.grad_factor((xi - xj).norm()) * (xi - xj);
    const Vec<3> gji = w.grad_factor((xj - xi).norm()) * (xj - xi);
    EXPECT_EQ((gij + gji).norm(), 0.0);
    EXPECT_EQ(w.w(2.0 * w.h()), 0.0);
    EXPECT_EQ(w.grad_factor(2.0 * w.h()), 0.0);
  }
}

TEST(SphKernel, SmoothingLength) {
  EXPECT_DOUBLE_EQ(smoothing_length<2>(1.2, 0.01), 1.2 * std::sqrt(2.0) * 0.01);
  EXPECT_DOUBLE_EQ(smoothing_length<3>(1.0, 0.01), std::sqrt(3.0) * 0.01);
}

}  // namespace
}  // namespace kelp::sph

namespace kelp::sph {
namespace {

// The Fourtakas hydrostatic density difference rho0 ((1 + x)^(1/gamma) - 1) by its 8-term
// binomial series within |x| < kHydrostaticSeriesLimit and by pow beyond: against pow over the
// whole series range: truncation below 3e-12 relative at the limit (the first neglected term
// |binomial(1/7, 9)| x^9 over x / 7, 2.9e-12, the rest of the tail smaller) plus the round-off
// of the reference pow(1 + x) - 1 itself (a few 1e-16 absolute), for both signs of the split
// form p(+-x) = even +- odd.
TEST(SphPairTerms, HydrostaticSeriesMatchesPowWithinItsRange) {
  const Real gamma = 7, inv_gamma = 1 / gamma, rho0 = 1000;
  const pair::HydrostaticSeries series(inv_gamma);
  Real worst = 0;
  for (int i = -1000; i <= 1000; ++i) {
    const Real x = pair::kHydrostaticSeriesLimit * i / 1000.0 * (1 - 1e-12);
    if (x == 0)
      continue;
    const Real exact = std::pow(1 + x, inv_gamma) - 1;
    Real odd, even;
    series.parts(x, odd, even);
    const Real exact_minus = std::pow(1 - x, inv_gamma) - 1;
    const Real err = std::max(std::abs((odd + even) - exact), std::abs((even - odd) - exact_minus));
    worst = std::max(worst, err / std::abs(exact));
    EXPECT_LE(err, 3e-12 * std::abs(exact) + 1e-15) << "x = " << x;
  }
  std::printf("largest relative difference from pow: %.2e\n", worst);
  // The scalar form switches to pow beyond the limit (B = rho0 c0^2 / gamma, c0 = 10 m/s).
  const Real b = rho0 * 100 / gamma;
  for (const Real gx : {-5.0, -1.0, -1e-3, 1e-3, 1.0, 5.0}) {  // x = 0.07 g.x
    const Real x = rho0 * gx / b;
    EXPECT_NEAR(pair::hydrostatic_density_difference(rho0, b, inv_gamma, gx),
                rho0 * (std::pow(1 + x, inv_gamma) - 1), 1e-11 * rho0 * std::abs(x))
        << "g.x = " << gx;
  }
}

}  // namespace
}  // namespace kelp::sph
