// mDBC (modified dynamic boundary conditions): ghost offsets equal the analytic mirror images,
// the kernel-corrected ghost interpolation is exact for linear fields, a 2D still-water tank
// with mDBC is hydrostatic up to the walls, and in the 2D dam break the surge front matches
// the experiments while the flowing layer stays closer to the bed than with DBC.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "cases.hpp"
#include "reference_data.hpp"
#include "sph/mdbc.hpp"

namespace kelp::sph {
namespace {

constexpr Real kRho0 = 1000.0;  // [kg/m^3]
constexpr Real kG = 9.81;       // [m/s^2]

// --- Ghost offsets ------------------------------------------------------------------------

// 2D tank walls: bed particles mirror vertically across z = 0, side-wall particles
// horizontally across x = 0 / x = L, corner particles through the corner point.
TEST(SphMdbc, TankGhostOffsetsAreTheMirrorImages) {
  const Real dp = 0.01, length = 0.2, height = 0.15;
  ParticleSet<2> p;
  const LatticeBox<2> inner{Vec<2>(0, 0), Vec<2>(length, height)};
  const std::size_t n = add_tank<2>(p, inner, dp, kRho0, 3);
  EXPECT_EQ(assign_ghost_offsets<2>(p, tank_walls<2>(inner), dp), n);
  std::size_t bed = 0, side = 0, corner = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec<2> x = p.pos[i];
    Vec<2> expected;
    const bool below = x[1] < 0;
    const Real wall_x = x[0] < 0 ? 0.0 : length;
    const bool outside_x = x[0] < 0 || x[0] > length;
    if (below && !outside_x) {
      expected = Vec<2>(0, -2 * x[1]);  // depth (k + 1/2) dp -> 2 (k + 1/2) dp up
      ++bed;
    } else if (!below) {
      expected = Vec<2>(2 * (wall_x - x[0]), 0);
      ++side;
    } else {
      expected = 2 * (Vec<2>(wall_x, 0) - x);
      ++corner;
    }
    EXPECT_LT((p.ghost[i] - expected).norm(), 1e-12 * dp) << "particle at " << x.transpose();
  }
  EXPECT_EQ(bed, 3u * 20u);
  EXPECT_EQ(corner, 2u * 9u);
  EXPECT_EQ(side, 2u * 3u * 15u);
  // The bed particle at depth 2.5 dp mirrors 5 dp up.
  const std::size_t deep = [&] {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (std::abs(p.pos[i][0] - 0.105) < 1e-9 && std::abs(p.pos[i][1] + 0.025) < 1e-9)
        return i;
    }
    return p.size();
  }();
  ASSERT_LT(deep, p.size());
  EXPECT_NEAR(p.ghost[deep][1], 5 * dp, 1e-12);
}

// 3D tank periodic in y (no walls there): bed and x-walls mirror, no y component; the
// numerical gradient gives the same offsets as the analytic one to its truncation error.
TEST(SphMdbc, PeriodicTankAndNumericalGradient) {
  const Real dp = 0.02;
  const bool periodic[3] = {false, true, false};
  ParticleSet<3> p;
  const LatticeBox<3> inner{Vec<3>(0, 0, 0), Vec<3>(0.2, 0.12, 0.1)};
  add_tank<3>(p, inner, dp, kRho0, 2, periodic);
  assign_ghost_offsets<3>(p, tank_walls<3>(inner, periodic), dp);
  SolidShape<3> numeric = tank_walls<3>(inner, periodic);
  numeric.gradient = nullptr;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec<3> x = p.pos[i];
    Vec<3> expected = Vec<3>::Zero();
    if (x[0] < 0)
      expected[0] = -2 * x[0];
    if (x[0] > 0.2)
      expected[0] = 2 * (0.2 - x[0]);
    if (x[2] < 0)
      expected[2] = -2 * x[2];
    EXPECT_LT((p.ghost[i] - expected).norm(), 1e-12) << x.transpose();
    // Central differences: truncation error ~ (step / r)^2 relative on the curved distance
    // around a corner (r >= dp/sqrt(2) from the corner: < 2e-8), round-off ~ 1e-16 |x| / step.
    const Real tol = 1e-7 * expected.norm() + 1e-12;
    EXPECT_LT((ghost_offset<3>(numeric, x, 1e-4 * dp) - expected).norm(), tol) << x.transpose();
  }
}

// Solid box (an obstacle) and cylinder (a stem): offsets to the nearest face / radially.
TEST(SphMdbc, BoxAndCylinderGhostOffsets) {
  const Real inf = std::numeric_limits<Real>::infinity();
  const SolidShape<3> box = solid_box<3>({Vec<3>(0.9, 0.24, -inf), Vec<3>(1.02, 0.36, 0.45)});
  // 0.005 inside the x = 0.9 face, deeper from all others: mirrored to 0.005 outside it.
  EXPECT_LT((ghost_offset<3>(box, Vec<3>(0.905, 0.3, 0.2), 1e-6) - Vec<3>(-0.01, 0, 0)).norm(),
            1e-12);
  // Below the top face: mirrored up.
  EXPECT_LT((ghost_offset<3>(box, Vec<3>(0.95, 0.3, 0.44), 1e-6) - Vec<3>(0, 0, 0.02)).norm(),
            1e-12);
  // Outside the solid: no ghost.
  EXPECT_EQ(ghost_offset<3>(box, Vec<3>(0.85, 0.3, 0.2), 1e-6).norm(), 0.0);
  // Deeper than max_depth: no ghost.
  EXPECT_EQ(ghost_offset<3>(box, Vec<3>(0.95, 0.3, 0.2), 1e-6, 0.02).norm(), 0.0);

  const Real radius = 0.05;
  const SolidShape<3> stem = solid_cylinder<3>(Vec<3>(0.5, 0.5, 0), 2, radius, -inf, 0.3);
  const Vec<3> x(0.5 + 0.03 * 0.6, 0.5 + 0.03 * 0.8, 0.1);  // r = 0.03, 0.02 inside
  EXPECT_LT((ghost_offset<3>(stem, x, 1e-6) - Vec<3>(0.04 * 0.6, 0.04 * 0.8, 0)).norm(), 1e-12);
  // The union with a bed picks the nearest surface.
  const SolidShape<3> bed = tank_walls<3>({Vec<3>(-inf, -inf, 0), Vec<3>(inf, inf, 1)});
  const SolidShape<3> both = solid_union<3>({stem, bed});
  EXPECT_LT((ghost_offset<3>(both, Vec<3>(0.7, 0.5, -0.01), 1e-6) - Vec<3>(0, 0, 0.02)).norm(),
            1e-12);
  EXPECT_LT((ghost_offset<3>(both, x, 1e-6) - Vec<3>(0.04 * 0.6, 0.04 * 0.8, 0)).norm(), 1e-12);
  // 2D disc (axis 2 = out of the plane).
  const SolidShape<2> disc = solid_cylinder<2>(Vec<2>(0, 0), 2, radius);
  EXPECT_LT((ghost_offset<2>(disc, Vec<2>(0, 0.045), 1e-6) - Vec<2>(0, 0.01)).norm(), 1e-12);
  EXPECT_THROW(solid_cylinder<3>(Vec<3>::Zero(), 3, radius), std::invalid_argument);
}

// --- Corrected interpolation --------------------------------------------------------------

// Fluid lattice filling z > 0 (a half space, as next to a bed) with a linear density field;
// the interpolation at a ghost node 0.7 dp above the edge (a truncated kernel support) and
// the extrapolation 1.4 dp below it are exact to round-off, where Shepard is not.
template <int D>
void check_linear_field() {
  FluidOptions<D> opt;
  opt.dp = 0.01;
  opt.h_swl = 0.1;
  const FluidModel<D> model = make_fluid_model(opt);
  Vec<D> grad;
  for (int a = 0; a < D; ++a)
    grad[a] = 40.0 + 25.0 * a;  // [kg/m^4]
  ParticleSet<D> p;
  Vec<D> lo = Vec<D>::Zero(), hi = Vec<D>::Constant(0.1);
  add_box<D>(p, ParticleKind::Fluid, {lo, hi}, opt.dp, kRho0);
  auto field = [&](const Vec<D>& x) { return kRho0 + 5.0 + grad.dot(x); };
  for (std::size_t i = 0; i < p.size(); ++i)
    p.rho[i] = field(p.pos[i]);
  Domain<D> dom;
  dom.lo = lo - Vec<D>::Constant(0.05);
  dom.hi = hi + Vec<D>::Constant(0.05);
  CellGrid<D> grid(dom, 2 * model.h, 2);
  grid.build(p.pos);
  Vec<D> xg = Vec<D>::Constant(0.0523);
  xg[D - 1] = 0.007;  // 0.7 dp above the fluid's edge: the support is cut
  const GhostInterpolation<D> g = interpolate_at<D>(xg, p, grid, model);
  ASSERT_EQ(g.order, GhostInterpolation<D>::Order::FirstOrder);
  EXPECT_NEAR(g.rho, field(xg), 1e-9 * kRho0);
  EXPECT_LT((g.grad - grad).norm(), 1e-7 * grad.norm());
  Vec<D> xb = xg;
  xb[D - 1] = -0.007;  // the boundary particle it mirrors
  EXPECT_NEAR(g.rho + (xb - xg).dot(g.grad), field(xb), 1e-9 * kRho0);
  // Shepard at the same node is biased by the cut support (the test can fail).
  Real sum_mw = 0, sum_vw = 0;
  for (std::size_t j = 0; j < p.size(); ++j) {
    const Real w = model.kernel.w((xg - p.pos[j]).norm());
    sum_mw += p.mass[j] * w;
    sum_vw += p.mass[j] / p.rho[j] * w;
  }
  const Real shepard_error = std::abs(sum_mw / sum_vw - field(xg));
  std::printf("D = %d: det A = %.3f, corrected error %.2e, Shepard error %.2e kg/m^3\n", D,
              g.determinant, std::abs(g.rho - field(xg)), shepard_error);
  EXPECT_GT(shepard_error, 1e-3);
}

TEST(SphMdbc, CorrectedInterpolationIsExactForLinearDensity2D) {
  check_linear_field<2>();
}
TEST(SphMdbc, CorrectedInterpolationIsExactForLinearDensity3D) {
  check_linear_field<3>();
}

// One row of fluid: the first-order system is singular; on the row (kernel sum >= 0.5) the
// Shepard density, 0.7 dp above it (beyond the free surface) and far away rho0.
TEST(SphMdbc, FallbacksShepardAndRho0) {
  FluidOptions<2> opt;
  opt.dp = 0.01;
  opt.h_swl = 0.1;
  const FluidModel<2> model = make_fluid_model(opt);
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(0.1, 0.01)}, opt.dp, kRho0);
  for (auto& r : p.rho)
    r = 1010.0;
  Domain<2> dom;
  dom.lo = Vec<2>(-0.1, -0.1);
  dom.hi = Vec<2>(0.2, 0.2);
  CellGrid<2> grid(dom, 2 * model.h, 2);
  grid.build(p.pos);
  const auto line = interpolate_at<2>(Vec<2>(0.0523, 0.005), p, grid, model);
  EXPECT_EQ(line.order, GhostInterpolation<2>::Order::Shepard);
  EXPECT_LT(std::abs(line.determinant), kMdbcDeterminantMin);
  EXPECT_GE(line.kernel_sum, kMdbcShepardMinKernelSum);
  EXPECT_NEAR(line.rho, 1010.0, 1e-9);
  const auto above = interpolate_at<2>(Vec<2>(0.0523, 0.012), p, grid, model);
  EXPECT_LT(std::abs(above.determinant), kMdbcDeterminantMin);
  EXPECT_LT(above.kernel_sum, kMdbcShepardMinKernelSum);
  EXPECT_GT(above.kernel_sum, 0.0);
  EXPECT_EQ(above.order, GhostInterpolation<2>::Order::NoFluid);
  EXPECT_EQ(above.rho, kRho0);
  const auto none = interpolate_at<2>(Vec<2>(0.05, 0.15), p, grid, model);
  EXPECT_EQ(none.order, GhostInterpolation<2>::Order::NoFluid);
  EXPECT_EQ(none.rho, kRho0);
}

// --- Still water --------------------------------------------------------------------------

struct WallResult {
  // Time averages over the sampling window (the tank rings in its acoustic mode, period
  // 4H/c0 = 0.03 s, excited by the lattice start: a single instant samples its phase).
  Real interior_max = 0;  // max |p - rho0 g (H - z)| / (rho0 g H), interior fluid
  Real bed_layer = 0;     // mean |p - rho0 g (H - z)| / (rho0 g H), lowest fluid layer
  Real side_layer = 0;    // the same, the fluid columns next to the side walls (below H - 2h)
  Real final_interior_max = 0;
  // At the end:
  Real bed_gap = 0;   // [dp] mean height of the lowest fluid layer above the top bed row
  Real side_gap = 0;  // [dp] mean distance of the outermost fluid columns from the wall rows
  Real max_speed = 0;
};

// The tank of test_still_water.cpp (0.4 m, depth 0.2 m, dp 0.01 m, 3 wall layers). The walls
// start at rho0 (pressure zero), as DualSPHysics' GenCase sets boundaries, unless
// hydrostatic_walls.
WallResult run_tank(BoundaryMethod method, bool hydrostatic_walls, Real t_end) {
  const Real dp = 0.01, length = 0.4, depth = 0.2;
  FluidOptions<2> opt;
  opt.boundary = method;
  auto sim = test::still_tank(dp, length, depth, opt);
  if (!hydrostatic_walls) {
    ParticleSet<2>& q = sim.mutable_particles();
    for (std::size_t i = 0; i < q.size(); ++i)
      q.rho[i] = is_fluid(q.kind[i]) ? q.rho[i] : kRho0;
  }
  const std::size_t n_fluid = sim.particles().count(ParticleKind::Fluid);
  const Real mass0 = sim.total_mass();
  const Real h = sim.model().h;
  const Real scale = kRho0 * kG * depth;
  WallResult r;
  const int samples = 21;
  const Real window = 0.1;  // [s] about 3 acoustic periods
  Real gap_z = 0, gap_x = 0;
  for (int k = 0; k < samples; ++k) {
    sim.advance_to(t_end - window + window * k / (samples - 1));
    const auto& p = sim.particles();
    const auto press = sim.pressures();
    auto err = [&](std::size_t i) {
      return std::abs(press[i] - kRho0 * kG * (depth - p.pos[i][1])) / scale;
    };
    Real z_min = std::numeric_limits<Real>::infinity(), x_min = z_min, x_max = -z_min;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!is_fluid(p.kind[i]))
        continue;
      z_min = std::min(z_min, p.pos[i][1]);
      if (p.pos[i][1] < depth - 2 * h) {
        x_min = std::min(x_min, p.pos[i][0]);
        x_max = std::max(x_max, p.pos[i][0]);
      }
    }
    Real interior = 0, bed_sum = 0, bed_z = 0, side_sum = 0, side_d = 0;
    std::size_t n_bed = 0, n_side = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!is_fluid(p.kind[i]))
        continue;
      const Real x = p.pos[i][0], z = p.pos[i][1];
      if (z < z_min + 0.5 * dp && x > 2 * h && x < length - 2 * h) {
        bed_sum += err(i);
        bed_z += z;
        ++n_bed;
      }
      if (z > 2 * h && z < depth - 2 * h && (x < x_min + 0.5 * dp || x > x_max - 0.5 * dp)) {
        side_sum += err(i);
        side_d += std::min(x, length - x);
        ++n_side;
      }
      if (x > 2 * h && x < length - 2 * h && z > 2 * h && z < depth - 2 * h)
        interior = std::max(interior, err(i));
    }
    r.interior_max += interior / samples;
    r.bed_layer += bed_sum / static_cast<Real>(n_bed) / samples;
    r.side_layer += side_sum / static_cast<Real>(n_side) / samples;
    r.final_interior_max = interior;
    // The nearest wall rows are at z = -dp/2 and x = -dp/2, L + dp/2.
    gap_z = (bed_z / static_cast<Real>(n_bed) + 0.5 * dp) / dp;
    gap_x = (side_d / static_cast<Real>(n_side) + 0.5 * dp) / dp;
  }
  r.bed_gap = gap_z;
  r.side_gap = gap_x;
  const auto& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i]))
      continue;
    EXPECT_GT(p.pos[i][0], 0.0);  // no particle through a wall
    EXPECT_LT(p.pos[i][0], length);
    EXPECT_GT(p.pos[i][1], 0.0);
    r.max_speed = std::max(r.max_speed, p.vel[i].norm());
  }
  EXPECT_EQ(sim.particles().count(ParticleKind::Fluid), n_fluid);
  EXPECT_DOUBLE_EQ(sim.total_mass(), mass0);
  std::printf(
      "%s, walls from %s, t = %.2f-%.2f s: interior max err %.4f (final %.4f); lowest layer "
      "mean err %.4f, gap %.2f dp; wall columns mean err %.4f, gap %.2f dp; max|v| %.4f m/s\n",
      kelp::word_of(method), hydrostatic_walls ? "hydrostatic" : "rho0", t_end - window, sim.time(),
      r.interior_max, r.final_interior_max, r.bed_layer, r.bed_gap, r.side_layer, r.side_gap,
      r.max_speed);
  return r;
}

// Walls from rest density: DBC walls must first be compressed by the fluid (continuity), and
// the tank is far from hydrostatic next to them for a long time; mDBC walls take the fluid's
// extrapolated density at once, so the fluid is hydrostatic up to the walls and stays at its
// lattice distance from them.
TEST(SphMdbc, StillWaterHydrostaticUpToTheWalls) {
  const Real t_end = 0.5;
  const WallResult dbc = run_tank(BoundaryMethod::Dbc, false, t_end);
  const WallResult mdbc = run_tank(BoundaryMethod::Mdbc, false, t_end);
  EXPECT_LT(mdbc.interior_max, 0.02);
  EXPECT_LT(mdbc.final_interior_max, 0.02);
  EXPECT_LT(mdbc.bed_layer, 0.02);
  EXPECT_LT(mdbc.side_layer, 0.02);
  EXPECT_LT(mdbc.max_speed, 0.01);
  EXPECT_NEAR(mdbc.bed_gap, 1.0, 0.05);
  EXPECT_NEAR(mdbc.side_gap, 1.0, 0.05);
  // Closer to hydrostatic next to the walls than DBC from the same start.
  EXPECT_LT(mdbc.bed_layer, dbc.bed_layer);
  EXPECT_LT(mdbc.side_layer, dbc.side_layer);
}

// --- Dam break ----------------------------------------------------------------------------

using Series = test::ReferenceSeries;

Real interpolate(const Series& s, Real t) {
  for (std::size_t k = 1; k < s.t.size(); ++k) {
    if (s.t[k] >= t)
      return s.v[k - 1] + (t - s.t[k - 1]) / (s.t[k] - s.t[k - 1]) * (s.v[k] - s.v[k - 1]);
  }
  return s.v.back();
}

struct SurgeResult {
  std::vector<Real> front;  // Z = x/L at the sample times
  Real bed_gap = 0;         // [dp] at the last sample
};

// Surge front and the height of the flowing layer above the bed: the mean over the columns
// between 0.5 L and (front - 0.5 L) of the lowest fluid particle's height above the top bed
// row, in dp (1 on the initial lattice).
SurgeResult run_surge(BoundaryMethod method, Real width, Real dp, const std::vector<Real>& times) {
  FluidOptions<2> opt;
  opt.boundary = method;
  auto sim = test::dam_break(width, dp, opt);
  const Real mass0 = sim.total_mass();
  const Real tscale = std::sqrt(2 * kG / width);
  SurgeResult r;
  for (Real tt : times) {
    sim.advance_to(tt / tscale);
    const auto& p = sim.particles();
    Real x_front = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (is_fluid(p.kind[i]) && p.pos[i][1] < 0.5 * width)
        x_front = std::max(x_front, p.pos[i][0]);
    }
    r.front.push_back((x_front + 0.5 * dp) / width);
    const std::size_t columns = static_cast<std::size_t>(5 * width / dp);
    std::vector<Real> z_low(columns, std::numeric_limits<Real>::infinity());
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!is_fluid(p.kind[i]))
        continue;
      const auto c = static_cast<std::size_t>(p.pos[i][0] / dp);
      if (c < columns)
        z_low[c] = std::min(z_low[c], p.pos[i][1]);
    }
    Real sum = 0;
    std::size_t n = 0;
    for (std::size_t c = 0; c < columns; ++c) {
      const Real xc = (static_cast<Real>(c) + 0.5) * dp;
      if (xc > 0.5 * width && xc < x_front - 0.5 * width && std::isfinite(z_low[c])) {
        sum += z_low[c];
        ++n;
      }
    }
    r.bed_gap = n > 0 ? (sum / static_cast<Real>(n) + 0.5 * dp) / dp : 0.0;
    std::printf("%s T = %.1f: Z = %.3f, layer above the bed %.2f dp (%zu columns)\n",
                kelp::word_of(method), tt, r.front.back(), r.bed_gap, n);
  }
  EXPECT_DOUBLE_EQ(sim.total_mass(), mass0);
  return r;
}

// 2D dam break (test_dam_break.cpp's case at dp = L/20): the mDBC surge front stays in the
// band test_dam_break.cpp justifies against Martin & Moyce (1952) / Koshizuka & Oka (1996);
// DBC lifts the flowing layer off the bed (its boundary density grows by continuity under
// the moving fluid), mDBC keeps it near the lattice distance.
TEST(SphMdbc, DamBreakFrontAndLayerOnTheBed) {
  const Real width = 0.25, dp = width / 20;
  const std::vector<Real> times = {0.5, 1.0, 1.5, 2.0};  // T = t sqrt(2g/L)
  const Series mm = test::read_reference_csv("martin_moyce1952_surge_lethe.csv", 1);
  const Series ko =
      test::read_reference_csv("koshizuka_oka1996_dam_tip_L1m.csv", std::sqrt(2 * kG / 1.0));
  ASSERT_FALSE(mm.t.empty());
  ASSERT_FALSE(ko.t.empty());
  const SurgeResult dbc = run_surge(BoundaryMethod::Dbc, width, dp, times);
  const SurgeResult mdbc = run_surge(BoundaryMethod::Mdbc, width, dp, times);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const Real zm = interpolate(mm, times[k]);
    const Real zk = times[k] >= ko.t.front() ? interpolate(ko, times[k]) : zm;
    EXPECT_GT(mdbc.front[k], std::min(zm, zk) - 0.05) << "T = " << times[k];
    EXPECT_LT(mdbc.front[k], std::max(zm, zk) + 0.25) << "T = " << times[k];
  }
  EXPECT_LT(mdbc.bed_gap, 1.3);
  EXPECT_LT(mdbc.bed_gap, dbc.bed_gap - 0.3);
}

// --- Moving and periodic boundaries, threads -----------------------------------------------

// A piston (moving boundary, pure translation: ghost offsets travel with it unchanged) pushes
// still water with mDBC: no fluid gets behind its face, the fluid in front moves, and the
// submerged front layer of the piston carries a positive pressure.
TEST(SphMdbc, MovingPistonWithMdbc) {
  const Real inf = std::numeric_limits<Real>::infinity();
  FluidOptions<2> opt;
  opt.dp = 0.01;
  opt.h_swl = 0.1;
  opt.boundary = BoundaryMethod::Mdbc;
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(0.3, 0.1)}, opt.dp, opt.rho0);
  const LatticeBox<2> inner{Vec<2>(-0.05, 0), Vec<2>(0.3, 0.2)};
  add_tank<2>(p, inner, opt.dp, opt.rho0, 3);
  const std::size_t first_piston = p.size();
  add_box<2>(p, ParticleKind::MovingBoundary, {Vec<2>(-0.03, 0), Vec<2>(0, 0.15)}, opt.dp, opt.rho0,
             1);
  assign_ghost_offsets<2>(p, tank_walls<2>(inner), opt.dp, 0, first_piston);
  // The piston's face is x = 0; it slides on the bed and its back is dry: a half-plane solid.
  EXPECT_EQ(assign_ghost_offsets<2>(p, solid_box<2>({Vec<2>(-inf, -inf), Vec<2>(0, 0.15)}), opt.dp,
                                    first_piston, p.size()),
            p.size() - first_piston);
  Domain<2> dom;
  dom.lo = Vec<2>(-0.1, -0.05);
  dom.hi = Vec<2>(0.4, 0.4);
  Simulation<2> sim(std::move(p), opt, dom);
  const Real u = 0.2, t_end = 0.05;
  sim.set_motion(1, {[u](Real t) { return Vec<2>(u * t, 0); }, [u](Real) { return Vec<2>(u, 0); }});
  const Real mass0 = sim.total_mass();
  sim.advance_to(t_end);
  const auto& q = sim.particles();
  Real fluid_u = 0, min_front_rho = inf;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (is_fluid(q.kind[i])) {
      EXPECT_GT(q.pos[i][0], u * t_end);  // in front of the piston face
      if (q.pos[i][0] < 0.03 + u * t_end)
        fluid_u = std::max(fluid_u, q.vel[i][0]);
    }
    if (q.kind[i] == ParticleKind::MovingBoundary && q.pos0[i][0] > -0.01 && q.pos[i][1] < 0.08)
      min_front_rho = std::min(min_front_rho, q.rho[i]);
  }
  std::printf("piston: max fluid u next to it %.3f m/s, min front-layer density %.3f kg/m^3\n",
              fluid_u, min_front_rho);
  EXPECT_GT(fluid_u, 0.5 * u);
  EXPECT_GT(min_front_rho, opt.rho0);
  EXPECT_DOUBLE_EQ(sim.total_mass(), mass0);
}

// Periodic in x: ghost nodes near x = 0 and x = L find their fluid neighbours across the
// periodic boundary; a uniform stream keeps hydrostatic pressure.
TEST(SphMdbc, PeriodicChannelWithMdbc) {
  FluidOptions<2> opt;
  opt.dp = 0.01;
  opt.h_swl = 0.1;
  opt.boundary = BoundaryMethod::Mdbc;
  ParticleSet<2> p;
  add_box<2>(p, ParticleKind::Fluid, {Vec<2>(0, 0), Vec<2>(0.2, 0.1)}, opt.dp, opt.rho0);
  const bool periodic[2] = {true, false};
  const LatticeBox<2> inner{Vec<2>(0, 0), Vec<2>(0.2, 0.15)};
  add_tank<2>(p, inner, opt.dp, opt.rho0, 3, periodic);
  assign_ghost_offsets<2>(p, tank_walls<2>(inner, periodic), opt.dp);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i]))
      p.vel[i] = Vec<2>(0.3, 0);
  }
  const auto m = make_fluid_model(opt);
  set_hydrostatic_density<2>(p, ParticleKind::Fluid, 0.1, kRho0, 7, m.c0, kG);
  Domain<2> dom;
  dom.lo = Vec<2>(0, -0.05);
  dom.hi = Vec<2>(0.2, 0.3);
  dom.periodic = {true, false};
  Simulation<2> sim(std::move(p), opt, dom);
  sim.advance_to(0.2);
  const auto& q = sim.particles();
  const auto press = sim.pressures();
  Real max_err = 0, bed_min = std::numeric_limits<Real>::infinity(), bed_max = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Real z = q.pos[i][1];
    if (!is_fluid(q.kind[i])) {
      if (z > -0.006) {  // top bed row: uniform along the periodic axis
        bed_min = std::min(bed_min, press[i]);
        bed_max = std::max(bed_max, press[i]);
      }
      continue;
    }
    EXPECT_GE(q.pos[i][0], 0.0);
    EXPECT_LT(q.pos[i][0], 0.2);
    EXPECT_GT(z, 0.0);
    if (z > 2 * m.h && z < 0.1 - 2 * m.h)
      max_err = std::max(max_err, std::abs(press[i] - kRho0 * kG * (0.1 - z)) / (kRho0 * kG * 0.1));
  }
  std::printf("periodic mDBC channel: max err %.4f, top bed row p %.1f..%.1f Pa\n", max_err,
              bed_min, bed_max);
  EXPECT_LT(max_err, 0.02);
  // Hydrostatic at z = -dp/2: 1030 Pa; every bed particle (those next to x = 0 and L too).
  EXPECT_NEAR(bed_min, kRho0 * kG * 0.105, 0.03 * kRho0 * kG * 0.1);
  EXPECT_NEAR(bed_max, kRho0 * kG * 0.105, 0.03 * kRho0 * kG * 0.1);
}

ParticleSet<2> run_mdbc_dam(int threads, int steps) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  FluidOptions<2> opt;
  opt.boundary = BoundaryMethod::Mdbc;
  opt.deterministic = true;
  auto sim = test::dam_break(0.1, 0.005, opt);
  for (int k = 0; k < steps; ++k)
    sim.step();
  omp_set_num_threads(before);
  return sim.particles();
}

TEST(SphMdbc, BitwiseIndependentOfThreadCount) {
  const auto a = run_mdbc_dam(1, 40);
  const auto b = run_mdbc_dam(2, 40);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.id[i], b.id[i]);
    ASSERT_EQ(a.pos[i], b.pos[i]);
    ASSERT_EQ(a.rho[i], b.rho[i]);
  }
}

TEST(SphMdbc, MdbcWithoutGhostOffsetsIsRefused) {
  FluidOptions<2> opt;
  auto sim = test::still_tank(0.02, 0.2, 0.1, opt);  // built without offsets (Dbc)
  ParticleSet<2> p = sim.particles();
  opt.boundary = BoundaryMethod::Mdbc;
  opt.dp = 0.02;
  opt.h_swl = 0.1;
  Simulation<2> bad(std::move(p), opt, sim.domain());
  EXPECT_THROW(bad.step(), std::invalid_argument);
}

}  // namespace
}  // namespace kelp::sph
