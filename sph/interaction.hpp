// The particle-interaction pass: sums the pair terms over neighbours into per-particle rates
// (acceleration, density rate) and the per-particle quantities the time-step criteria need.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "sph/model.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"

namespace kelp::sph {

// Per-particle record the deterministic pass gathers neighbours from (scratch, one per slot).
template <int D>
struct NeighbourRecord {
  Real x[D];  // position (unused: the deterministic pass reads Rates::sorted_pos)
  Real v[D];
  Real rho, press, inv_rho, tensile, mass, fluid;  // fluid: 1 or 0
};

// Per-particle records of the default pass, in list order, 32 bytes each (aligned), so that
// one vector load fetches a neighbour's record and four of them are transposed into lanes.
// PositionRecord: the position in double (2D: x[2] = 0) and the fluid flag.
// CompactRecord: the other fields in single precision, widened to double for the pair terms;
// rho is stored as rho - rho0, so that density differences (density diffusion) keep
// double-level absolute accuracy (2D: v[2] = 0). The sums are accumulated in double. Relative
// error of each stored float field <= 2^-24 (6e-8).
template <int D>
struct alignas(32) PositionRecord {
  Real x[3];   // [m]
  Real fluid;  // 1 or 0
};

template <int D>
struct alignas(32) CompactRecord {
  float v[3];
  float rho_dev, press, inv_rho, tensile, mass;  // rho_dev: rho - rho0
};

// Both records of a particle in one cache line.
template <int D>
struct alignas(64) PassRecord {
  PositionRecord<D> position;
  CompactRecord<D> fields;
};

// Verlet neighbour list of the default (pair-once) pass: every pair (k, j), j > k, within
// radius = 2h + skin at the build, in list order (cell order at the build), boundary-boundary
// pairs left out. Reused while the particles (ids, kinds, slots) are unchanged and no particle
// has moved more than skin/2 since the build, so it holds every pair within 2h at every
// evaluation. Scratch of compute_rates; `grid` bins with cells of radius/2.
template <int D>
struct NeighbourList {
  std::vector<std::size_t> slot;        // list index k -> particle slot at the build
  std::vector<std::int64_t> id;         // particle id of k at the build
  std::vector<ParticleKind> kind;       // kind of k at the build
  std::vector<Vec<D>> pos;              // [m] position of k at the build
  std::vector<std::size_t> start;       // row k: nbr[start[k] .. start[k + 1]), ascending
  std::vector<std::uint32_t> nbr;       // list indices j > k
  std::optional<CellGrid<D>> grid;      // binning of the build (cells >= radius/2, 5^D stencil)
  Real radius = 0;                      // [m] 2h + skin
  Real skin = 0;                        // [m]
  long builds = 0;                      // number of builds so far
  double build_seconds = 0;             // [s] wall time of those builds
  std::vector<std::vector<Real>> sums;  // per-thread sums of the pass (n records of D + 2)
  std::vector<std::vector<std::uint32_t>> parts;  // per-thread rows of the build
  std::vector<std::size_t> part_size;
  std::vector<PassRecord<D>> record;  // scratch of the pass: records of k
  // The rows' split between threads (thread t: rows row_split[t] .. row_split[t + 1]), set
  // for the build split_build and adapted to the threads' speeds; row_seconds: each thread's
  // time in its rows on the latest evaluation [s].
  std::vector<std::size_t> row_split;
  std::vector<double> row_seconds;
  long split_build = -1;
};

template <int D>
struct Rates {
  // [m/s^2] fluid: total acceleration (gravity included); MovingBoundary: the fluid's force on
  // the particle over its mass (pressure, viscous and tensile terms of its fluid neighbours,
  // no gravity; with turbulence = Sps the SPS stress term is added by sph/sps.hpp after the
  // pass), so p.mass[i] * acc[i] is the force [N] (2D: N/m); FixedBoundary: 0.
  std::vector<Vec<D>> acc;
  std::vector<Real> drho;     // [kg/m^3/s]
  std::vector<Real> press;    // [Pa] EOS pressure used in the pass
  std::vector<Real> inv_rho;  // [m^3/kg] 1/rho (scratch)
  std::vector<Real> tensile;  // cubic-spline tensile coefficient R (scratch)
  // [1/s] max |v_ij . x_ij| / (r^2 + eta^2) over the pairs counted at particle i: deterministic
  // pass, all pairs of a fluid particle (0 for boundaries); default pass, the pairs of i's list
  // row (either kind). The maximum over all particles is the same, every pair's in both.
  std::vector<Real> visc_max;
  std::vector<NeighbourRecord<D>> record;       // scratch of the pass
  std::vector<unsigned> fluid_before;           // scratch: fluid slots among order()[0 .. s)
  std::array<std::vector<Real>, D> sorted_pos;  // scratch: positions in cell order
  NeighbourList<D> list;                        // scratch: default pass (deterministic = false)
  long interactions = 0;  // number of pairs within 2h summed (i,j and j,i both counted)
};

// One evaluation of the right-hand side.
// - model.opt.deterministic = false (default): each pair within 2h is evaluated once, from
//   out.list (rebuilt here when it is not reusable, see neighbour_list_reusable); its terms
//   are added to both particles in per-thread sums, reduced in thread order, so results
//   depend on the thread count at round-off level only. `grid` is not used (it may be stale).
// - deterministic = true: `grid` must be built on p.pos; each particle's sums are accumulated
//   by one thread in a fixed neighbour order (every pair evaluated from both sides), so
//   results are bitwise identical for any thread count.
template <int D>
void compute_rates(const ParticleSet<D>& p, const CellGrid<D>& grid, const FluidModel<D>& model,
                   Rates<D>& out);

// Whether compute_rates would reuse r.list for p: default pass, same particles in the same
// slots, and no particle moved more than half the skin since the build. Simulation reorders
// the particles by cell only when this is false (the list is about to be rebuilt).
template <int D>
bool neighbour_list_reusable(const ParticleSet<D>& p, const FluidModel<D>& model,
                             const Rates<D>& r);

}  // namespace kelp::sph
