// Sub-particle-scale (SPS) turbulence: the Smagorinsky-type eddy-viscosity model of Dalrymple &
// Rogers (2006) as DualSPHysics' "Laminar+SPS", as its own pass over the particles after the
// interaction pass (velocity gradient -> SPS stress tau/rho -> acceleration).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sph/interaction.hpp"
#include "sph/model.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"

namespace kelp::sph {

// Smagorinsky constant C_s [-] (Dalrymple & Rogers 2006; DualSPHysics).
inline constexpr Real kSpsSmagorinsky = 0.12;
// Blin constant C_I [-] of the isotropic SPS term (Dalrymple & Rogers 2006; DualSPHysics).
inline constexpr Real kSpsBlin = 0.0066;

// Symmetric D x D tensor (strain rate [1/s], SPS stress over density [m^2/s^2]).
template <int D>
using Tensor = Eigen::Matrix<Real, D, D>;

// The model constants for a particle spacing dp [m]: the filter width Delta = dp [m],
// smagorinsky = (C_s Delta)^2 [m^2], blin = (2/3) C_I Delta^2 [m^2].
struct SpsConstants {
  Real delta;
  Real smagorinsky;
  Real blin;
};
SpsConstants sps_constants(Real dp);

// Per-particle SPS state of the latest pass (slots as in the ParticleSet it was computed on).
// Boundary particles: all zero (tau = 0 as in DualSPHysics; they enter the fluid's velocity
// gradient as neighbours).
template <int D>
struct SpsFields {
  std::vector<Tensor<D>> grad_v;   // [1/s] velocity gradient G_ab = dv_a/dx_b (fluid)
  std::vector<Tensor<D>> strain;   // [1/s] S = (G + G^T)/2
  std::vector<Real> strain_norm;   // [1/s] |S| = sqrt(2 S:S)
  std::vector<Real> nu_t;          // [m^2/s] eddy viscosity (C_s Delta)^2 |S|
  std::vector<Tensor<D>> tau_rho;  // [m^2/s^2] SPS stress over density tau/rho
  // Scratch of the passes, per slot: volume m/rho and tau/rho^2 (upper triangle, row major;
  // zero for boundaries).
  std::vector<Real> volume;
  std::array<std::vector<Real>, D*(D + 1) / 2> tau_rho2;
  // Neighbour list of the passes (fluid and MovingBoundary particles; slots within
  // 2h + skin at the build, skin = FluidOptions::neighbour_skin * 2h, in the grid's candidate
  // order): slot i's neighbours are list_rows[list_part[i]][list_begin[i] .. + list_count[i])
  // (one part per building thread). Reused while the particles (ids per slot) are unchanged
  // and none has moved more than skin/2 since the build.
  std::vector<std::vector<std::uint32_t>> list_rows;
  std::vector<std::uint32_t> list_part, list_count;
  std::vector<std::size_t> list_begin;
  std::vector<std::int64_t> list_id;  // id of each slot at the build
  std::vector<Vec<D>> list_pos;       // [m] position of each slot at the build
  Real list_radius = 0;               // [m] 2h + skin
  long list_builds = 0;
};

// Pass 1: for every fluid particle i, from all its neighbours j within 2h (fluid and boundary)
//   G_i = sum_j (m_j/rho_j) (v_j - v_i) (x) grad_i W_ij,  S = (G + G^T)/2,  |S| = sqrt(2 S:S),
//   nu_t = (C_s Delta)^2 |S|,
//   tau/rho = 2 nu_t S - (2/3) nu_t tr(S) I - (2/3) C_I Delta^2 |S|^2 I
// (the 3D coefficients also in 2D, as DualSPHysics, whose 2D runs are 3D with no y motion).
// The neighbour list in `out` is rebuilt from `grid` (built on p.pos) when it is not reusable.
// OpenMP over particles, each particle's sums by one thread in its list's order: results do
// not depend on the thread count.
template <int D>
void compute_sps_stress(const ParticleSet<D>& p, const CellGrid<D>& grid,
                        const FluidModel<D>& model, SpsFields<D>& out);

// Pass 2 (after compute_sps_stress on the same state and grid): adds
//   sum_j m_j (tau_i/rho_i^2 + tau_j/rho_j^2) . grad_i W_ij   (tau = 0 on boundaries)
// to acc[i] of every fluid particle and, as the reaction of the fluid's SPS stress (Newton's
// third law, so that the SPS force summed over all particles vanishes), of every
// MovingBoundary particle (Rates::acc is the fluid's force over the mass there). Fixed
// boundaries are left alone. acc has p.size() entries.
template <int D>
void add_sps_acceleration(const ParticleSet<D>& p, const CellGrid<D>& grid,
                          const FluidModel<D>& model, SpsFields<D>& fields,
                          std::vector<Vec<D>>& acc);

// Both passes: the hook of Simulation::evaluate (turbulence = Sps), right after compute_rates.
template <int D>
void apply_sps(const ParticleSet<D>& p, const CellGrid<D>& grid, const FluidModel<D>& model,
               SpsFields<D>& fields, Rates<D>& rates);

// Dissipation rate of the model [W] (2D: W/m), sum over fluid particles of
// m_i (tau_i/rho_i) : S_i (= m_i 2 nu_t S:S for a divergence-free field, plus the isotropic
// terms times tr S), from the latest compute_sps_stress.
template <int D>
Real sps_dissipation(const ParticleSet<D>& p, const SpsFields<D>& fields);

}  // namespace kelp::sph
