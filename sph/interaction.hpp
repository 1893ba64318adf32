// The particle-interaction pass: sums the pair terms over neighbours into per-particle rates
// (acceleration, density rate) and the per-particle quantities the time-step criteria need.
#pragma once

#include <array>
#include <vector>

#include "sph/model.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"

namespace kelp::sph {

// Per-particle record the interaction pass gathers neighbours from (scratch, one per slot).
template <int D>
struct NeighbourRecord {
  Real v[D];
  Real rho, press, inv_rho, tensile, mass, fluid;  // fluid: 1 or 0
};

template <int D>
struct Rates {
  std::vector<Vec<D>> acc;     // [m/s^2] total (gravity included) for fluid; 0 for boundary
  std::vector<Real> drho;      // [kg/m^3/s]
  std::vector<Real> press;     // [Pa] EOS pressure used in the pass
  std::vector<Real> inv_rho;   // [m^3/kg] 1/rho (scratch)
  std::vector<Real> tensile;   // cubic-spline tensile coefficient R (scratch)
  std::vector<Real> visc_max;  // [1/s] max_j |v_ij . x_ij| / (r^2 + eta^2) (fluid)
  std::vector<NeighbourRecord<D>> record;       // scratch of the pass
  std::vector<unsigned> fluid_before;           // scratch: fluid slots among order()[0 .. s)
  std::array<std::vector<Real>, D> sorted_pos;  // scratch: positions in cell order
  long interactions = 0;  // number of pairs within 2h summed (i,j and j,i both counted)
};

// One evaluation of the right-hand side. `grid` must be built on p.pos. Each particle's sums
// are accumulated by one thread in a fixed neighbour order, so results do not depend on the
// thread count.
template <int D>
void compute_rates(const ParticleSet<D>& p, const CellGrid<D>& grid, const FluidModel<D>& model,
                   Rates<D>& out);

}  // namespace kelp::sph
