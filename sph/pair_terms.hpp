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

// Hydrostatic density difference rho_H(x_j) - rho_H(x_i), g.x_ji = gravity . (x_j - x_i).
// Within a kernel support |x| = rho0 |g.x_ji|/B is ~1e-3, so (1 + x)^a - 1 is evaluated by its
// cubic Taylor series (truncation error < x^4 < 1e-8 relative for |x| < 0.01), pow otherwise.
inline Real hydrostatic_density_difference(Real rho0, Real b, Real inv_gamma, Real g_dot_xji) {
  const Real x = rho0 * g_dot_xji / b;
  if (std::abs(x) < 0.01) {
    const Real a = inv_gamma;
    return rho0 * x * a * (1.0 + x * (a - 1.0) * 0.5 * (1.0 + x * (a - 2.0) / 3.0));
  }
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
