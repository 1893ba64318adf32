// Modified dynamic boundary conditions (mDBC, English et al. 2022, as in DualSPHysics 5): ghost
// offsets of boundary particles from the signed distance of the solid, and the ghost-node
// density pass that replaces the DBC continuity update of boundary particles.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <vector>

#include "sph/geometry.hpp"
#include "sph/model.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"

namespace kelp::sph {

// |det A| below which the first-order system at a ghost node counts as ill conditioned and
// the Shepard (zeroth-order) density is used instead. det A is dimensionless (A ~ identity
// for a ghost node with a full kernel support of fluid); 1e-3 is DualSPHysics' value.
inline constexpr Real kMdbcDeterminantMin = 1.0e-3;

// Ill-conditioned ghost nodes whose kernel sum sum V W (the fluid fraction of their support)
// is below this lie beyond a free surface (a point on a flat surface has about 0.5): they get
// rho0 (pressure zero, as air) instead of the Shepard density, which would carry the density
// of the fluid below them up to the wall particles above the surface and push the fluid away
// from the wall at the contact line.
inline constexpr Real kMdbcShepardMinKernelSum = 0.5;

// A solid body for the ghost offsets: the signed distance to its surface [m], negative inside
// the solid, positive in the fluid. `gradient` (the unit normal pointing into the fluid, i.e.
// grad distance) may be empty: it is then taken by central differences.
template <int D>
struct SolidShape {
  std::function<Real(const Vec<D>&)> distance;
  std::function<Vec<D>(const Vec<D>&)> gradient;
};

// Solid box [lo, hi] (an obstacle). For a box standing on a wall, extend it through the wall
// (e.g. lo on the last axis = -infinity) so that no particle mirrors across the contact face.
template <int D>
SolidShape<D> solid_box(const LatticeBox<D>& box);

// Walls of an open-top tank whose fluid region is `inner` (as add_tank): the solid is the
// complement of the region {lo < x < hi on the side axes, x_last > lo_last}; the top
// (hi on the last axis) is open and axes flagged periodic have no walls.
template <int D>
SolidShape<D> tank_walls(const LatticeBox<D>& inner, const bool* periodic = nullptr);

// Solid cylinder of radius `radius` around the line through `centre` along axis `axis`
// (the last axis: vertical), between axial coordinates `lo` and `hi` (defaults: unbounded;
// use lo = -infinity for a stem standing on the bed).
template <int D>
SolidShape<D> solid_cylinder(const Vec<D>& centre, int axis, Real radius,
                             Real lo = -std::numeric_limits<Real>::infinity(),
                             Real hi = std::numeric_limits<Real>::infinity());

// Union of solids: the minimum of their distances (exact outside the union, and inside it
// wherever the nearest surface is not a face shared by two solids), gradient of the minimum.
template <int D>
SolidShape<D> solid_union(std::vector<SolidShape<D>> parts);

// Ghost offset x_g - x_b = -2 d grad d / |grad d| of a point at signed distance d < 0: the
// mirror image of x across the surface. Zero where d >= 0 (the point is not inside the solid)
// or -d > max_depth. `fd_step` [m] is the central-difference step when the shape has no
// analytic gradient.
template <int D>
Vec<D> ghost_offset(const SolidShape<D>& shape, const Vec<D>& x, Real fd_step,
                    Real max_depth = std::numeric_limits<Real>::infinity());

// Sets p.ghost of the boundary particles (fixed or moving) among slots [first, last) from the
// shape (fluid slots are left alone); fd_step = 1e-4 dp. Particles deeper than max_depth get
// a zero offset (pass 2h to skip those that never see fluid). Returns the number given a
// non-zero offset.
template <int D>
std::size_t assign_ghost_offsets(ParticleSet<D>& p, const SolidShape<D>& shape, Real dp,
                                 std::size_t first, std::size_t last,
                                 Real max_depth = std::numeric_limits<Real>::infinity());
// The same over all slots.
template <int D>
std::size_t assign_ghost_offsets(ParticleSet<D>& p, const SolidShape<D>& shape, Real dp,
                                 Real max_depth = std::numeric_limits<Real>::infinity());

// mDBC beside a translating piston paddle (the wavemaker). The fixed wall particles the paddle
// slides over take their ghost nodes from the fluid region as it is at the paddle's current
// position: the tank's inner box cut at the face, x > face. Those under or behind the face then
// mirror through the face's lower edge into the fluid. Mirrored across the bed alone (the static
// walls), their ghost nodes lie inside the paddle, where there is no fluid: they get rho0, zero
// pressure, and the fluid of the bottom row slips under the paddle's lower edge (measured in the
// 3D flume: one row of 12 particles behind the paddle by t = 0.18 s, the run stops at 1.88 s).
template <int D>
struct PaddleWallGhosts {
  LatticeBox<D> tank;              // inner (fluid) box of the tank the paddle stands in
  std::array<bool, D> periodic{};  // side axes without walls
  Real face_x = 0;                 // [m] x of the paddle face at rest
  // [m] the fixed particles with x <= band_hi follow the face: band_hi at or beyond the face's
  // largest x (in front of it the cut changes no ghost node).
  Real band_hi = 0;
  Real max_depth = std::numeric_limits<Real>::infinity();  // [m] as assign_ghost_offsets
  Real dp = 0;                                             // [m]
};

// Sets the ghost offsets of the fixed boundary particles with x <= g.band_hi, within
// g.max_depth of the tank's inner box on the other axes, for the paddle face at `face_x` [m].
// Returns the number of them given a non-zero offset.
template <int D>
std::size_t assign_paddle_wall_ghosts(ParticleSet<D>& p, const PaddleWallGhosts<D>& g, Real face_x);

// What the density pass did (numbers of boundary particles).
struct MdbcCounts {
  std::size_t first_order = 0;  // kernel-corrected density and gradient
  std::size_t shepard = 0;      // ill-conditioned system: Shepard density
  std::size_t no_fluid = 0;     // no fluid within 2h of the ghost node (or beyond a surface)
  std::size_t dbc = 0;          // zero ghost offset: left to DBC
};

// Result of the corrected interpolation at one point from its fluid neighbours.
template <int D>
struct GhostInterpolation {
  Real rho = 0;                  // [kg/m^3] density at the point
  Vec<D> grad = Vec<D>::Zero();  // [kg/m^4] its gradient (zero unless first order)
  // NoFluid: no fluid neighbour, or ill conditioned with a kernel sum below
  // kMdbcShepardMinKernelSum (beyond a free surface): rho = rho0.
  enum class Order { FirstOrder, Shepard, NoFluid } order = Order::NoFluid;
  Real determinant = 0;  // det of the moment matrix
  Real kernel_sum = 0;   // sum V W (1 for a full support of fluid)
};

// First-order kernel-corrected density and gradient at x from the FLUID particles within 2h
// (English et al. 2022, eq. 9-11): solves
//   [ sum V W        sum V (x_j - x)^T W       ] [rho ]   [ sum m W    ]
//   [ sum V grad W   sum V grad W (x_j - x)^T  ] [grad] = [ sum m gradW ],
// V = m/rho, W = W(x - x_j), gradients w.r.t. x; Shepard sum m W / sum V W when
// |det| < kMdbcDeterminantMin and sum V W >= kMdbcShepardMinKernelSum, rho0 otherwise (no
// fluid neighbour, or beyond a free surface). `grid` must be built on
// p.pos. Sums in the grid's candidate order (deterministic).
template <int D>
GhostInterpolation<D> interpolate_at(const Vec<D>& x, const ParticleSet<D>& p,
                                     const CellGrid<D>& grid, const FluidModel<D>& model);

// mDBC: every boundary particle b with a non-zero ghost offset takes
//   rho_b = max(rho0, rho_g + (x_b - x_g) . grad rho_g),  x_g = x_b + p.ghost[b]
// from interpolate_at(x_g). OpenMP over boundary particles (each particle's sums by one
// thread, in a fixed order: results do not depend on the thread count). Throws
// std::invalid_argument when there are boundary particles but none has a ghost offset.
template <int D>
MdbcCounts update_mdbc_density(ParticleSet<D>& p, const CellGrid<D>& grid,
                               const FluidModel<D>& model);

}  // namespace kelp::sph
