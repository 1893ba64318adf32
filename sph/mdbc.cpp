// mDBC: signed distances of the builders' shapes, ghost offsets, and the ghost-node density
// pass (kernel-corrected first-order interpolation from fluid neighbours, English et al. 2022).
#include "sph/mdbc.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <Eigen/LU>

namespace kelp::sph {

namespace {

// Signed distance to the box [lo, hi] (bounds may be infinite), positive outside, and its
// gradient. Inside, the gradient is the outward normal of the nearest face; on ties (points
// equidistant from two faces) the normalised sum of their normals.
template <int D>
std::pair<Real, Vec<D>> box_distance(const Vec<D>& x, const Vec<D>& lo, const Vec<D>& hi) {
  Vec<D> q, side;  // q: signed distance along each axis (> 0 outside that slab)
  for (int a = 0; a < D; ++a) {
    const Real below = lo[a] - x[a], above = x[a] - hi[a];
    q[a] = std::max(below, above);
    side[a] = above >= below ? 1.0 : -1.0;
  }
  Real outside2 = 0;
  for (int a = 0; a < D; ++a)
    outside2 += q[a] > 0 ? q[a] * q[a] : 0.0;
  Vec<D> grad = Vec<D>::Zero();
  if (outside2 > 0) {
    const Real outside = std::sqrt(outside2);
    for (int a = 0; a < D; ++a)
      grad[a] = q[a] > 0 ? side[a] * q[a] / outside : 0.0;
    return {outside, grad};
  }
  const Real qmax = q.maxCoeff();
  const Real tie = 1.0e-9 * std::abs(qmax) + 1.0e-15;
  for (int a = 0; a < D; ++a)
    grad[a] = q[a] >= qmax - tie ? side[a] : 0.0;
  return {qmax, grad.normalized()};
}

template <int D>
Vec<D> numerical_gradient(const std::function<Real(const Vec<D>&)>& f, const Vec<D>& x, Real step) {
  Vec<D> g;
  for (int a = 0; a < D; ++a) {
    Vec<D> xp = x, xm = x;
    xp[a] += step;
    xm[a] -= step;
    g[a] = (f(xp) - f(xm)) / (2.0 * step);
  }
  return g;
}

template <int D>
Vec<D> shape_gradient(const SolidShape<D>& s, const Vec<D>& x, Real fd_step) {
  return s.gradient ? s.gradient(x) : numerical_gradient<D>(s.distance, x, fd_step);
}

}  // namespace

template <int D>
SolidShape<D> solid_box(const LatticeBox<D>& box) {
  const Vec<D> lo = box.lo, hi = box.hi;
  for (int a = 0; a < D; ++a) {
    if (!(hi[a] > lo[a]))
      throw std::invalid_argument("solid_box: hi must exceed lo on every axis");
  }
  SolidShape<D> s;
  s.distance = [lo, hi](const Vec<D>& x) { return box_distance<D>(x, lo, hi).first; };
  s.gradient = [lo, hi](const Vec<D>& x) { return box_distance<D>(x, lo, hi).second; };
  return s;
}

template <int D>
SolidShape<D> tank_walls(const LatticeBox<D>& inner, const bool* periodic) {
  const Real inf = std::numeric_limits<Real>::infinity();
  Vec<D> lo = inner.lo, hi = inner.hi;
  hi[D - 1] = inf;  // open top
  for (int a = 0; a < D - 1; ++a) {
    if (periodic && periodic[a]) {
      lo[a] = -inf;
      hi[a] = inf;
    }
  }
  for (int a = 0; a < D; ++a) {
    if (!(hi[a] > lo[a]))
      throw std::invalid_argument("tank_walls: hi must exceed lo on every axis");
  }
  // The fluid region is a box; the solid is its complement: distance and gradient negated.
  SolidShape<D> s;
  s.distance = [lo, hi](const Vec<D>& x) { return -box_distance<D>(x, lo, hi).first; };
  s.gradient = [lo, hi](const Vec<D>& x) { return Vec<D>(-box_distance<D>(x, lo, hi).second); };
  return s;
}

template <int D>
SolidShape<D> solid_cylinder(const Vec<D>& centre, int axis, Real radius, Real lo, Real hi) {
  const bool disc = D == 2 && axis == 2;  // 2D: a disc (cylinder out of the plane)
  if (!(disc || (axis >= 0 && axis < D))) {
    std::ostringstream msg;
    msg << "solid_cylinder: axis = " << axis << " is invalid: must be 0 to " << D - 1
        << (D == 2 ? " (or 2 for a disc in the plane)" : "");
    throw std::invalid_argument(msg.str());
  }
  if (!(radius > 0))
    throw std::invalid_argument("solid_cylinder: radius must be > 0");
  if (!(hi > lo))
    throw std::invalid_argument("solid_cylinder: hi must exceed lo");
  auto eval = [centre, axis, radius, lo, hi, disc](const Vec<D>& x) {
    Vec<D> rho = x - centre;
    Real dz = -std::numeric_limits<Real>::infinity();  // axial signed distance
    Real zsign = 0;
    if (!disc) {
      const Real z = x[axis];
      rho[axis] = 0;
      dz = std::max(lo - z, z - hi);
      zsign = (z - hi) >= (lo - z) ? 1.0 : -1.0;
    }
    const Real r = rho.norm();
    Vec<D> e_r = Vec<D>::Zero();
    if (r > 0) {
      e_r = rho / r;
    } else {
      e_r[axis == 0 ? 1 : 0] = 1.0;  // on the axis: any radial direction
    }
    Vec<D> e_z = Vec<D>::Zero();
    if (!disc)
      e_z[axis] = zsign;
    const Real dr = r - radius;
    if (dr > 0 || dz > 0) {
      const Real a = std::max(dr, Real(0)), b = std::max(dz, Real(0));
      const Real out = std::sqrt(a * a + b * b);
      return std::pair<Real, Vec<D>>{out, Vec<D>((a * e_r + b * e_z) / out)};
    }
    const Real dmax = std::max(dr, dz);
    const Real tie = 1.0e-9 * std::abs(dmax) + 1.0e-15;
    Vec<D> g = Vec<D>::Zero();
    if (dr >= dmax - tie)
      g += e_r;
    if (dz >= dmax - tie)
      g += e_z;
    return std::pair<Real, Vec<D>>{dmax, g.normalized()};
  };
  SolidShape<D> s;
  s.distance = [eval](const Vec<D>& x) { return eval(x).first; };
  s.gradient = [eval](const Vec<D>& x) { return eval(x).second; };
  return s;
}

template <int D>
SolidShape<D> solid_union(std::vector<SolidShape<D>> parts) {
  if (parts.empty())
    throw std::invalid_argument("solid_union: no solids given");
  bool analytic = true;
  for (const auto& s : parts) {
    if (!s.distance)
      throw std::invalid_argument("solid_union: a solid has no distance function");
    analytic = analytic && static_cast<bool>(s.gradient);
  }
  auto nearest = [parts](const Vec<D>& x) {
    std::size_t best = 0;
    Real d = parts[0].distance(x);
    for (std::size_t k = 1; k < parts.size(); ++k) {
      const Real dk = parts[k].distance(x);
      if (dk < d) {
        d = dk;
        best = k;
      }
    }
    return std::pair<Real, std::size_t>{d, best};
  };
  SolidShape<D> s;
  s.distance = [nearest](const Vec<D>& x) { return nearest(x).first; };
  if (analytic)
    s.gradient = [nearest, parts](const Vec<D>& x) { return parts[nearest(x).second].gradient(x); };
  return s;
}

template <int D>
Vec<D> ghost_offset(const SolidShape<D>& shape, const Vec<D>& x, Real fd_step, Real max_depth) {
  const Real d = shape.distance(x);
  if (!(d < 0) || -d > max_depth)
    return Vec<D>::Zero();
  const Vec<D> g = shape_gradient(shape, x, fd_step);
  const Real gn = g.norm();
  if (!(gn > 0) || !std::isfinite(gn)) {
    std::ostringstream msg;
    msg << "ghost_offset: the signed distance has no usable gradient at (" << x.transpose()
        << ") m (|grad| = " << gn << ")";
    throw std::invalid_argument(msg.str());
  }
  return -2.0 * d * g / gn;
}

template <int D>
std::size_t assign_ghost_offsets(ParticleSet<D>& p, const SolidShape<D>& shape, Real dp,
                                 std::size_t first, std::size_t last, Real max_depth) {
  if (!shape.distance)
    throw std::invalid_argument("assign_ghost_offsets: the solid has no distance function");
  if (!(dp > 0))
    throw std::invalid_argument("assign_ghost_offsets: dp must be > 0");
  if (first > last || last > p.size()) {
    std::ostringstream msg;
    msg << "assign_ghost_offsets: slot range [" << first << ", " << last << ") is invalid for "
        << p.size() << " particles";
    throw std::invalid_argument(msg.str());
  }
  p.ghost.resize(p.size(), Vec<D>::Zero());
  const Real fd_step = 1.0e-4 * dp;
  std::size_t n = 0;
  for (std::size_t i = first; i < last; ++i) {
    if (is_fluid(p.kind[i]))
      continue;
    p.ghost[i] = ghost_offset(shape, p.pos[i], fd_step, max_depth);
    n += p.ghost[i].squaredNorm() > 0 ? 1 : 0;
  }
  return n;
}

template <int D>
std::size_t assign_ghost_offsets(ParticleSet<D>& p, const SolidShape<D>& shape, Real dp,
                                 Real max_depth) {
  return assign_ghost_offsets(p, shape, dp, 0, p.size(), max_depth);
}

template <int D>
std::size_t assign_paddle_wall_ghosts(ParticleSet<D>& p, const PaddleWallGhosts<D>& g,
                                      Real face_x) {
  if (!(g.dp > 0))
    throw std::invalid_argument("assign_paddle_wall_ghosts: dp must be > 0");
  LatticeBox<D> fluid = g.tank;
  fluid.lo[0] = std::max(fluid.lo[0], face_x);
  const SolidShape<D> walls = tank_walls<D>(fluid, g.periodic.data());
  p.ghost.resize(p.size(), Vec<D>::Zero());
  const Real fd_step = 1.0e-4 * g.dp;
  std::size_t n = 0;
  // Only this tank's walls: within max_depth of its inner box across the flume (another tank
  // beside it keeps its own offsets).
  auto beside = [&g](const Vec<D>& x) {
    for (int a = 1; a < D; ++a) {
      if (x[a] < g.tank.lo[a] - g.max_depth || x[a] > g.tank.hi[a] + g.max_depth)
        return false;
    }
    return true;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::FixedBoundary || p.pos[i][0] > g.band_hi || !beside(p.pos[i]))
      continue;
    p.ghost[i] = ghost_offset(walls, p.pos[i], fd_step, g.max_depth);
    n += p.ghost[i].squaredNorm() > 0 ? 1 : 0;
  }
  return n;
}

namespace {

// The fluid particles in the grid's cell order, compacted (structure of arrays): the fluid
// among the candidates order()[begin .. end) of a run are rows fluid_before[begin] ..
// fluid_before[end], contiguous, so the inner loop reads no particle kinds and no indirection,
// and runs without fluid (dry walls) cost nothing.
template <int D>
struct FluidTable {
  std::vector<unsigned> fluid_before;  // fluid slots among order()[0 .. s)
  std::array<std::vector<Real>, D> x;
  std::vector<Real> mass, volume;

  FluidTable(const ParticleSet<D>& p, const CellGrid<D>& grid) {
    const std::vector<std::size_t>& order = grid.order();
    const std::size_t n = p.size();
    fluid_before.assign(n + 1, 0);
    for (std::size_t s = 0; s < n; ++s)
      fluid_before[s + 1] = fluid_before[s] + (is_fluid(p.kind[order[s]]) ? 1u : 0u);
    const std::size_t nf = fluid_before[n];
    for (int a = 0; a < D; ++a)
      x[a].resize(nf);
    mass.resize(nf);
    volume.resize(nf);
    for (std::size_t s = 0; s < n; ++s) {
      const std::size_t j = order[s];
      if (!is_fluid(p.kind[j]))
        continue;
      const std::size_t k = fluid_before[s];
      for (int a = 0; a < D; ++a)
        x[a][k] = p.pos[j][a];
      mass[k] = p.mass[j];
      volume[k] = p.mass[j] / p.rho[j];
    }
  }
};

// Per-thread scratch of one ghost node: the fluid rows within 2h and their kernel values.
struct GhostScratch {
  std::vector<std::size_t> row;      // FluidTable rows
  std::vector<Real> cand, r2, w, f;  // r^2 of a run; kept r^2, W, grad W / (x - x_j)

  void reserve(std::size_t n) {
    if (row.size() >= n)
      return;
    n = std::max<std::size_t>(n, 2 * row.size());
    row.resize(n);
    for (auto* a : {&cand, &r2, &w, &f})
      a->resize(n);
  }
};

// W(r) and grad_factor(r) of kernel.hpp for n distances, both kernels, written branch-free
// (both cubic-spline branches evaluated and selected) so that the loop vectorises.
template <int D>
void kernel_values(const KernelFunction<D>& kernel, std::size_t n, const Real* r2, Real* w,
                   Real* f) {
  const Real alpha = kernel.alpha(), inv_h = kernel.inv_h(), inv_h2 = inv_h * inv_h;
  if (kernel.type() == Kernel::Wendland) {
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
      const Real q = std::sqrt(r2[k]) * inv_h;
      const Real a = 1.0 - 0.5 * q;
      const Real a3 = a * a * a;
      w[k] = alpha * a3 * a * (2.0 * q + 1.0);
      f[k] = -5.0 * alpha * a3 * inv_h2;
    }
  } else {
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
      const Real q = std::sqrt(r2[k]) * inv_h;
      const Real b = 2.0 - q;
      const bool near = q < 1.0;
      const Real w_near = alpha * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
      const Real w_far = 0.25 * alpha * b * b * b;
      const Real f_near = alpha * (-3.0 + 2.25 * q) * inv_h2;
      const Real f_far = -0.75 * alpha * b * b * inv_h2 / std::max(q, Real(1));
      w[k] = near ? w_near : w_far;
      f[k] = near ? f_near : f_far;
    }
  }
}

template <int D>
GhostInterpolation<D> interpolate(const Vec<D>& x, const FluidTable<D>& fluid,
                                  const CellGrid<D>& grid, const FluidModel<D>& model,
                                  GhostScratch& buf) {
  using Matrix = Eigen::Matrix<Real, D + 1, D + 1>;
  using Column = Eigen::Matrix<Real, D + 1, 1>;
  Vec<D> xq = x;
  grid.wrap(xq);
  const Real support2 = 4.0 * model.h * model.h;
  const bool periodic = grid.any_periodic();
  // 1. filter: r^2 of each run of fluid rows (contiguous, vectorised), then a branch-free
  // compaction of the rows within 2h
  std::size_t n = 0;
  grid.for_each_candidate_run_at(xq, [&](std::size_t begin, std::size_t end) {
    const std::size_t k0 = fluid.fluid_before[begin], k1 = fluid.fluid_before[end];
    const std::size_t len = k1 - k0;
    buf.reserve(n + len);
    Real* cand = buf.cand.data();
    if (periodic) {
      for (std::size_t k = 0; k < len; ++k) {
        Vec<D> xj;
        for (int l = 0; l < D; ++l)
          xj[l] = fluid.x[l][k0 + k];
        cand[k] = grid.displacement(xq, xj).squaredNorm();
      }
    } else {
      const Real* x0 = fluid.x[0].data() + k0;
      const Real* x1 = fluid.x[1].data() + k0;
      const Real* x2 = fluid.x[D - 1].data() + k0;
      const Real q0 = xq[0], q1 = xq[1], q2 = xq[D - 1];
#pragma omp simd
      for (std::size_t k = 0; k < len; ++k) {
        const Real d0 = q0 - x0[k], d1 = q1 - x1[k];
        Real r2 = d0 * d0 + d1 * d1;
        if constexpr (D == 3) {
          const Real d2 = q2 - x2[k];
          r2 += d2 * d2;
        }
        cand[k] = r2;
      }
    }
    std::size_t* rows = buf.row.data();
    Real* r2 = buf.r2.data();
    for (std::size_t k = 0; k < len; ++k) {
      rows[n] = k0 + k;
      r2[n] = cand[k];
      n += cand[k] < support2 ? 1 : 0;
    }
  });
  // 2. kernel values, then 3. the moment sums in neighbour order
  kernel_values<D>(model.kernel, n, buf.r2.data(), buf.w.data(), buf.f.data());
  Matrix a = Matrix::Zero();
  Column b = Column::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t j = buf.row[k];
    Vec<D> d;  // x - x_j
    for (int l = 0; l < D; ++l)
      d[l] = xq[l] - fluid.x[l][j];
    if (periodic) {
      Vec<D> xj;
      for (int l = 0; l < D; ++l)
        xj[l] = fluid.x[l][j];
      d = grid.displacement(xq, xj);
    }
    const Real w = buf.w[k], m = fluid.mass[j], v = fluid.volume[j];
    const Vec<D> grad_w = buf.f[k] * d;  // grad_x W(x - x_j)
    // Row 0: the kernel sum; rows 1..D: the kernel-gradient sums; columns 1..D multiply
    // x_j - x = -d.
    a(0, 0) += v * w;
    b(0) += m * w;
    for (int l = 0; l < D; ++l)
      a(0, 1 + l) -= v * w * d[l];
    for (int c = 0; c < D; ++c) {
      a(1 + c, 0) += v * grad_w[c];
      b(1 + c) += m * grad_w[c];
      for (int l = 0; l < D; ++l)
        a(1 + c, 1 + l) -= v * grad_w[c] * d[l];
    }
  }
  const std::size_t neighbours = n;
  GhostInterpolation<D> out;
  if (neighbours == 0) {
    out.rho = model.eos.rho0;
    out.order = GhostInterpolation<D>::Order::NoFluid;
    return out;
  }
  out.determinant = a.determinant();
  out.kernel_sum = a(0, 0);
  if (std::abs(out.determinant) >= kMdbcDeterminantMin) {
    const Column sol = a.inverse() * b;  // closed form (cofactors) for 3x3 and 4x4
    out.rho = sol(0);
    out.grad = sol.template tail<D>();
    out.order = GhostInterpolation<D>::Order::FirstOrder;
  } else if (a(0, 0) >= kMdbcShepardMinKernelSum) {
    out.rho = b(0) / a(0, 0);
    out.order = GhostInterpolation<D>::Order::Shepard;
  } else {
    out.rho = model.eos.rho0;
    out.order = GhostInterpolation<D>::Order::NoFluid;
  }
  return out;
}

}  // namespace

template <int D>
GhostInterpolation<D> interpolate_at(const Vec<D>& x, const ParticleSet<D>& p,
                                     const CellGrid<D>& grid, const FluidModel<D>& model) {
  GhostScratch buf;
  return interpolate<D>(x, FluidTable<D>(p, grid), grid, model, buf);
}

template <int D>
MdbcCounts update_mdbc_density(ParticleSet<D>& p, const CellGrid<D>& grid,
                               const FluidModel<D>& model) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
  if (p.ghost.size() != p.size()) {
    std::ostringstream msg;
    msg << "update_mdbc_density: " << p.ghost.size() << " ghost offsets for " << p.size()
        << " particles";
    throw std::invalid_argument(msg.str());
  }
  const Real rho0 = model.eos.rho0;
  const FluidTable<D> fluid(p, grid);
  std::size_t first = 0, shepard = 0, none = 0, dbc = 0;
#pragma omp parallel reduction(+ : first, shepard, none, dbc)
  {
    GhostScratch buf;  // per thread
    buf.reserve(512);
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      if (is_fluid(p.kind[i]))
        continue;
      const Vec<D> offset = p.ghost[i];
      if (!(offset.squaredNorm() > 0)) {
        ++dbc;
        continue;
      }
      const GhostInterpolation<D> g = interpolate<D>(p.pos[i] + offset, fluid, grid, model, buf);
      // Extrapolate from the ghost node back to the particle: x_b - x_g = -offset.
      const Real rho = g.rho - offset.dot(g.grad);
      p.rho[i] = std::max(rho0, rho);
      first += g.order == GhostInterpolation<D>::Order::FirstOrder ? 1 : 0;
      shepard += g.order == GhostInterpolation<D>::Order::Shepard ? 1 : 0;
      none += g.order == GhostInterpolation<D>::Order::NoFluid ? 1 : 0;
    }
  }
  const std::size_t boundary = first + shepard + none + dbc;
  if (boundary > 0 && dbc == boundary) {
    std::ostringstream msg;
    msg << "boundary = Mdbc, but none of the " << boundary
        << " boundary particles has a ghost offset: set them with assign_ghost_offsets "
           "(sph/mdbc.hpp)";
    throw std::invalid_argument(msg.str());
  }
  return MdbcCounts{first, shepard, none, dbc};
}

#define KELP_SPH_MDBC_INSTANTIATE(D)                                                               \
  template SolidShape<D> solid_box<D>(const LatticeBox<D>&);                                       \
  template SolidShape<D> tank_walls<D>(const LatticeBox<D>&, const bool*);                         \
  template SolidShape<D> solid_cylinder<D>(const Vec<D>&, int, Real, Real, Real);                  \
  template SolidShape<D> solid_union<D>(std::vector<SolidShape<D>>);                               \
  template Vec<D> ghost_offset<D>(const SolidShape<D>&, const Vec<D>&, Real, Real);                \
  template std::size_t assign_ghost_offsets<D>(ParticleSet<D>&, const SolidShape<D>&, Real,        \
                                               std::size_t, std::size_t, Real);                    \
  template std::size_t assign_ghost_offsets<D>(ParticleSet<D>&, const SolidShape<D>&, Real, Real); \
  template std::size_t assign_paddle_wall_ghosts<D>(ParticleSet<D>&, const PaddleWallGhosts<D>&,   \
                                                    Real);                                         \
  template GhostInterpolation<D> interpolate_at<D>(const Vec<D>&, const ParticleSet<D>&,           \
                                                   const CellGrid<D>&, const FluidModel<D>&);      \
  template MdbcCounts update_mdbc_density<D>(ParticleSet<D>&, const CellGrid<D>&,                  \
                                             const FluidModel<D>&);

KELP_SPH_MDBC_INSTANTIATE(2)
KELP_SPH_MDBC_INSTANTIATE(3)

#undef KELP_SPH_MDBC_INSTANTIATE

}  // namespace kelp::sph
