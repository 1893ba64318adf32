// Per-pair physics kernels (pure functions): continuity, density diffusion, pressure
// gradient, tensile correction, artificial and laminar viscosity. The interaction loop only
// sums them; reciprocals (1/rho, 1/(r^2 + eta^2)) are computed once by the caller.
#pragma once

#include <cmath>

#include "sph/types.hpp"

namespace kelp::sph::pair {

// Notation: x_ij = x_i - x_j, v_ij = v_i - v_j, gradW = grad_i W_ij = F(r) x_ij.

// Continuity: drho_i/dt += m_j v_ij . gradW
template <int D>
inline Real continuity(Real m_j, const Vec<D>& v_ij, const Vec<D>& grad_w) {
  return m_j * v_ij.dot(grad_w);
}

// Density diffusion (Molteni & Colagrossi 2009 / Fourtakas et al. 2019):
//   drho_i/dt += delta h c0 * 2 (rho_j - rho_i - rhoH_ji) (x_ji . gradW)/(r^2 + eta^2) m_j/rho_j
// rhoH_ji = rho_H(x_j) - rho_H(x_i) = rho0 ((1 + rho0 g.x_ji / B)^(1/gamma) - 1) for Fourtakas,
// 0 for Molteni. x_ji . gradW = -F r^2 >= 0.
inline Real density_diffusion(Real delta_h_c0, Real rho_i, Real rho_j, Real rho_h_ji,
                              Real m_over_rho_j, Real xji_dot_gradw, Real inv_r2_eta2) {
  return delta_h_c0 * 2.0 * (rho_j - rho_i - rho_h_ji) * xji_dot_gradw * inv_r2_eta2 * m_over_rho_j;
}

// Hydrostatic density difference rho_H(x_j) - rho_H(x_i) = rho0 ((1 + x)^a - 1), a = 1/gamma,
// x = rho0 g.x_ji / B, g.x_ji = gravity . (x_j - x_i). Within a kernel support |x| <= gamma 2h g
// / c0^2 (0.017 in the reference wave flume, coefsound 10), so the binomial series of
// (1 + x)^a - 1 to x^8 is used for |x| < kHydrostaticSeriesLimit (truncation < 3e-12 relative
// there), pow beyond. The series is split into odd and even parts, p(+-x) = E(x^2) +- O(x^2) x,
// so that a pair gets both signs (x_ji for i, x_ij = -x_ji for j) from one evaluation.
inline constexpr Real kHydrostaticSeriesLimit = 0.05;
inline constexpr int kHydrostaticSeriesTerms = 8;

struct HydrostaticSeries {
  Real c[kHydrostaticSeriesTerms + 1] = {};  // c[n] = binomial(a, n), c[0] unused
  explicit HydrostaticSeries(Real inv_gamma) {
    Real term = 1;
    for (int n = 1; n <= kHydrostaticSeriesTerms; ++n) {
      term *= (inv_gamma - (n - 1)) / n;
      c[n] = term;
    }
  }
  HydrostaticSeries() = default;
  // Odd and even parts at x: (1 + x)^a - 1 ~ odd + even, (1 - x)^a - 1 ~ -odd + even.
  void parts(Real x, Real& odd, Real& even) const {
    const Real y = x * x;
    odd = x * (c[1] + y * (c[3] + y * (c[5] + y * c[7])));
    even = y * (c[2] + y * (c[4] + y * (c[6] + y * c[8])));
  }
  Real operator()(Real x) const {
    Real odd, even;
    parts(x, odd, even);
    return odd + even;
  }
};

inline Real hydrostatic_density_difference(Real rho0, Real b, Real inv_gamma, Real g_dot_xji) {
  const Real x = rho0 * g_dot_xji / b;
  if (std::abs(x) < kHydrostaticSeriesLimit)
    return rho0 * HydrostaticSeries(inv_gamma)(x);
  return rho0 * (std::pow(1.0 + x, inv_gamma) - 1.0);
}

// Pressure gradient: dv_i/dt += -m_j (p_i + p_j)/(rho_i rho_j) gradW; returns the scalar
// factor multiplying gradW.
inline Real pressure_factor(Real m_j, Real p_i, Real p_j, Real inv_rho_i, Real inv_rho_j) {
  return -m_j * (p_i + p_j) * inv_rho_i * inv_rho_j;
}

// Tensile correction for the cubic spline (Monaghan 2000, as DualSPHysics applies it with that
// kernel): added to (p_i + p_j)/(rho_i rho_j), f^4 (R_i + R_j), f = W(r)/W(dp), with the
// per-particle R = p/rho^2 * (0.01 if p > 0 else -0.2) from tensile_coefficient().
inline Real tensile_coefficient(Real p, Real inv_rho) {
  return p * inv_rho * inv_rho * (p > 0 ? 0.01 : -0.2);
}
inline Real cubic_tensile_term(Real w_over_wdp, Real r_i, Real r_j) {
  const Real f2 = w_over_wdp * w_over_wdp;
  return f2 * f2 * (r_i + r_j);
}

// Artificial viscosity (Monaghan 1992): Pi_ij = -alpha c0 mu_ij / rhobar_ij for approaching
// pairs (v_ij . x_ij < 0), mu_ij = h v_ij.x_ij/(r^2 + eta^2); dv_i/dt += -m_j Pi_ij gradW.
// Returns the factor multiplying gradW.
inline Real artificial_viscosity_factor(Real m_j, Real alpha_c0_h, Real vdotx, Real inv_r2_eta2,
                                        Real rho_i, Real rho_j) {
  if (vdotx >= 0) {
    return 0.0;
  }
  const Real mu_over_h = vdotx * inv_r2_eta2;
  const Real pi_ij = -alpha_c0_h * mu_over_h / (0.5 * (rho_i + rho_j));
  return -m_j * pi_ij;
}

// Laminar viscosity (Lo & Shao 2002): dv_i/dt += m_j 4 nu (x_ij . gradW) / ((rho_i + rho_j)
// (r^2 + eta^2)) v_ij. Returns the factor multiplying v_ij.
inline Real laminar_viscosity_factor(Real m_j, Real nu, Real xij_dot_gradw, Real rho_i, Real rho_j,
                                     Real inv_r2_eta2) {
  return m_j * 4.0 * nu * xij_dot_gradw * inv_r2_eta2 / (rho_i + rho_j);
}

}  // namespace kelp::sph::pair
