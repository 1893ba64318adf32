// SPS turbulence (Dalrymple & Rogers 2006, DualSPHysics' Laminar+SPS): the velocity-gradient
// pass that gives every fluid particle its SPS stress, and the force pass that adds the
// divergence of that stress to the accelerations. Each particle sums its own pairs.
#include "sph/sps.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <omp.h>

namespace kelp::sph {

SpsConstants sps_constants(Real dp) {
  const Real delta = dp;  // filter width: the particle spacing (Dalrymple & Rogers 2006)
  const Real cs_delta = kSpsSmagorinsky * delta;
  return SpsConstants{delta, cs_delta * cs_delta, (2.0 / 3.0) * kSpsBlin * delta * delta};
}

namespace {

// Index of component (a, b), a <= b, of a symmetric tensor stored as its upper triangle, row
// major: 2D xx xz zz; 3D xx xy xz yy yz zz.
template <int D>
constexpr int sym_index(int a, int b) {
  return a * D - a * (a - 1) / 2 + (b - a);
}

// Per-thread scratch of one particle: its neighbours within 2h (slots), their displacements
// x_i - x_j and kernel-gradient factors F (grad_i W_ij = F (x_i - x_j)).
template <int D>
struct NeighbourScratch {
  std::vector<std::uint32_t> row;
  std::array<std::vector<Real>, D> d;
  std::vector<Real> r2, f;

  void reserve(std::size_t n) {
    if (row.size() >= n)
      return;
    n = std::max<std::size_t>(n, 2 * row.size());
    row.resize(n);
    for (int a = 0; a < D; ++a)
      d[a].resize(n);
    r2.resize(n);
    f.resize(n);
  }
};

// grad_factor of kernel.hpp for n distances, branch-free (both cubic-spline branches
// evaluated and selected) so that the loop vectorises.
template <int D>
void grad_factors(const KernelFunction<D>& kernel, std::size_t n, const Real* r2, Real* f) {
  const Real alpha = kernel.alpha(), inv_h = kernel.inv_h(), inv_h2 = inv_h * inv_h;
  if (kernel.type() == Kernel::Wendland) {
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
      const Real q = std::sqrt(r2[k]) * inv_h;
      const Real a = 1.0 - 0.5 * q;
      f[k] = -5.0 * alpha * a * a * a * inv_h2;
    }
  } else {
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
      const Real q = std::sqrt(r2[k]) * inv_h;
      const Real b = 2.0 - q;
      const Real f_near = alpha * (-3.0 + 2.25 * q) * inv_h2;
      const Real f_far = -0.75 * alpha * b * b * inv_h2 / std::max(q, Real(1));
      f[k] = q < 1.0 ? f_near : f_far;
    }
  }
}

// Whether the list in f can be used for p: same particles in the same slots, none moved more
// than half the skin since the build.
template <int D>
bool list_reusable(const ParticleSet<D>& p, const CellGrid<D>& grid, const FluidModel<D>& model,
                   const SpsFields<D>& f) {
  const std::size_t n = p.size();
  if (f.list_builds == 0 || f.list_id.size() != n || f.list_count.size() != n ||
      f.list_radius != 2.0 * model.h * (1.0 + model.opt.neighbour_skin))
    return false;
  const Real half_skin = 0.5 * (f.list_radius - 2.0 * model.h);
  if (!(half_skin > 0))
    return false;
  const Real limit2 = half_skin * half_skin;
  const std::ptrdiff_t np = static_cast<std::ptrdiff_t>(n);
  int ok = 1;
#pragma omp parallel for schedule(static) reduction(min : ok)
  for (std::ptrdiff_t i = 0; i < np; ++i) {
    const bool same = p.id[i] == f.list_id[i] &&
                      grid.displacement(p.pos[i], f.list_pos[i]).squaredNorm() < limit2;
    ok = std::min(ok, same ? 1 : 0);
  }
  return ok == 1;
}

// Builds the list: for every fluid and MovingBoundary slot, the slots within 2h + skin among
// its grid candidates, in candidate order (itself included: its terms vanish, x_ii = 0).
template <int D>
void build_list(const ParticleSet<D>& p, const CellGrid<D>& grid, const FluidModel<D>& model,
                SpsFields<D>& f) {
  const std::size_t n = p.size();
  const std::vector<std::size_t>& order = grid.order();
  f.list_radius = 2.0 * model.h * (1.0 + model.opt.neighbour_skin);
  const Real radius2 = f.list_radius * f.list_radius;
  f.list_part.assign(n, 0);
  f.list_count.assign(n, 0);
  f.list_begin.assign(n, 0);
  f.list_id = p.id;
  f.list_pos = p.pos;
  f.list_rows.resize(static_cast<std::size_t>(std::max(1, omp_get_max_threads())));
  const bool periodic = grid.any_periodic();
  const std::ptrdiff_t np = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel
  {
    const int part = omp_get_thread_num();
    std::vector<std::uint32_t>& rows = f.list_rows[static_cast<std::size_t>(part)];
    rows.clear();
    std::vector<Real> r2;
#pragma omp for schedule(dynamic, 128)
    for (std::ptrdiff_t ii = 0; ii < np; ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      if (p.kind[i] == ParticleKind::FixedBoundary)
        continue;
      const Vec<D> xi = p.pos[i];
      f.list_part[i] = static_cast<std::uint32_t>(part);
      f.list_begin[i] = rows.size();
      grid.for_each_candidate_run(i, [&](std::size_t begin, std::size_t end) {
        const std::size_t len = end - begin;
        r2.resize(len);
        for (std::size_t k = 0; k < len; ++k) {
          const std::size_t j = order[begin + k];
          r2[k] = periodic ? grid.displacement(xi, p.pos[j]).squaredNorm()
                           : (xi - p.pos[j]).squaredNorm();
        }
        for (std::size_t k = 0; k < len; ++k) {
          if (r2[k] < radius2)
            rows.push_back(static_cast<std::uint32_t>(order[begin + k]));
        }
      });
      f.list_count[i] = static_cast<std::uint32_t>(rows.size() - f.list_begin[i]);
    }
  }
  ++f.list_builds;
}

// Slot i's listed neighbours within 2h into buf (in list order), with displacements and
// grad W factors; returns their number.
template <int D>
std::size_t load_neighbours(std::size_t i, const ParticleSet<D>& p, const CellGrid<D>& grid,
                            const SpsFields<D>& f, const KernelFunction<D>& kernel,
                            NeighbourScratch<D>& buf) {
  const std::uint32_t* rows = f.list_rows[f.list_part[i]].data() + f.list_begin[i];
  const std::size_t len = f.list_count[i];
  buf.reserve(len);
  const Vec<D> xi = p.pos[i];
  const Real support2 = kernel.support() * kernel.support();
  const bool periodic = grid.any_periodic();
  std::size_t n = 0;
  for (std::size_t k = 0; k < len; ++k) {
    const std::uint32_t j = rows[k];
    const Vec<D> dij = periodic ? grid.displacement(xi, p.pos[j]) : Vec<D>(xi - p.pos[j]);
    const Real r2 = dij.squaredNorm();
    buf.row[n] = j;
    for (int a = 0; a < D; ++a)
      buf.d[a][n] = dij[a];
    buf.r2[n] = r2;
    n += r2 < support2 ? 1 : 0;
  }
  grad_factors<D>(kernel, n, buf.r2.data(), buf.f.data());
  return n;
}

template <int D>
void resize_fields(std::size_t n, SpsFields<D>& out) {
  out.grad_v.resize(n);
  out.strain.resize(n);
  out.strain_norm.resize(n);
  out.nu_t.resize(n);
  out.tau_rho.resize(n);
  out.volume.resize(n);
}

}  // namespace

template <int D>
void compute_sps_stress(const ParticleSet<D>& p, const CellGrid<D>& grid,
                        const FluidModel<D>& model, SpsFields<D>& out) {
  const std::size_t n = p.size();
  if (grid.order().size() != n) {
    std::ostringstream msg;
    msg << "compute_sps_stress: a grid of " << grid.order().size() << " particles for " << n
        << " particles: build it on p.pos";
    throw std::invalid_argument(msg.str());
  }
  resize_fields<D>(n, out);
  if (!list_reusable(p, grid, model, out))
    build_list(p, grid, model, out);
  const SpsConstants c = sps_constants(model.opt.dp);
  const std::ptrdiff_t np = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < np; ++i)
    out.volume[i] = p.mass[i] / p.rho[i];
#pragma omp parallel
  {
    NeighbourScratch<D> buf;
    buf.reserve(1024);
#pragma omp for schedule(dynamic, 128)
    for (std::ptrdiff_t ii = 0; ii < np; ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      if (!is_fluid(p.kind[i])) {
        out.grad_v[i].setZero();
        out.strain[i].setZero();
        out.strain_norm[i] = 0;
        out.nu_t[i] = 0;
        out.tau_rho[i].setZero();
        continue;
      }
      const std::size_t k_end = load_neighbours<D>(i, p, grid, out, model.kernel, buf);
      const Vec<D> vi = p.vel[i];
      Real g[D][D] = {};
      for (std::size_t k = 0; k < k_end; ++k) {
        const std::size_t j = buf.row[k];
        const Real w = out.volume[j] * buf.f[k];
        const Vec<D> dv = (p.vel[j] - vi) * w;
        for (int a = 0; a < D; ++a) {
          for (int b = 0; b < D; ++b)
            g[a][b] += dv[a] * buf.d[b][k];
        }
      }
      Tensor<D> grad;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b)
          grad(a, b) = g[a][b];
      const Tensor<D> strain = 0.5 * (grad + grad.transpose());
      const Real norm2 = 2.0 * strain.squaredNorm();  // |S|^2 = 2 S:S
      const Real norm = std::sqrt(norm2);
      const Real nu_t = c.smagorinsky * norm;
      const Real isotropic = -(2.0 / 3.0) * nu_t * strain.trace() - c.blin * norm2;
      out.grad_v[i] = grad;
      out.strain[i] = strain;
      out.strain_norm[i] = norm;
      out.nu_t[i] = nu_t;
      out.tau_rho[i] = 2.0 * nu_t * strain + isotropic * Tensor<D>::Identity();
    }
  }
}

template <int D>
void add_sps_acceleration(const ParticleSet<D>& p, const CellGrid<D>& grid,
                          const FluidModel<D>& model, SpsFields<D>& fields,
                          std::vector<Vec<D>>& acc) {
  constexpr int kComponents = D * (D + 1) / 2;
  const std::size_t n = p.size();
  if (fields.tau_rho.size() != n || fields.list_count.size() != n || acc.size() != n) {
    std::ostringstream msg;
    msg << "add_sps_acceleration: fields of " << fields.tau_rho.size() << " and " << acc.size()
        << " accelerations for " << n
        << " particles: call compute_sps_stress on the same state first";
    throw std::invalid_argument(msg.str());
  }
  const std::ptrdiff_t np = static_cast<std::ptrdiff_t>(n);
  for (int c = 0; c < kComponents; ++c)
    fields.tau_rho2[c].resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t j = 0; j < np; ++j) {
    const Real inv_rho = 1.0 / p.rho[j];
    for (int a = 0; a < D; ++a)
      for (int b = a; b < D; ++b)
        fields.tau_rho2[sym_index<D>(a, b)][j] = fields.tau_rho[j](a, b) * inv_rho;
  }
#pragma omp parallel
  {
    NeighbourScratch<D> buf;
    buf.reserve(1024);
#pragma omp for schedule(dynamic, 128)
    for (std::ptrdiff_t ii = 0; ii < np; ++ii) {
      const std::size_t i = static_cast<std::size_t>(ii);
      if (p.kind[i] == ParticleKind::FixedBoundary)
        continue;
      const std::size_t k_end = load_neighbours<D>(i, p, grid, fields, model.kernel, buf);
      Real ti[kComponents];
      for (int c = 0; c < kComponents; ++c)
        ti[c] = fields.tau_rho2[c][i];  // zero on boundaries
      Real sum[D] = {};
      for (std::size_t k = 0; k < k_end; ++k) {
        const std::size_t j = buf.row[k];
        const Real w = p.mass[j] * buf.f[k];
        Real t[kComponents];
        for (int c = 0; c < kComponents; ++c)
          t[c] = ti[c] + fields.tau_rho2[c][j];
        for (int a = 0; a < D; ++a) {
          Real s = 0;
          for (int b = 0; b < D; ++b)
            s += t[a <= b ? sym_index<D>(a, b) : sym_index<D>(b, a)] * buf.d[b][k];
          sum[a] += w * s;
        }
      }
      for (int a = 0; a < D; ++a)
        acc[i][a] += sum[a];
    }
  }
}

template <int D>
void apply_sps(const ParticleSet<D>& p, const CellGrid<D>& grid, const FluidModel<D>& model,
               SpsFields<D>& fields, Rates<D>& rates) {
  compute_sps_stress(p, grid, model, fields);
  add_sps_acceleration(p, grid, model, fields, rates.acc);
}

template <int D>
Real sps_dissipation(const ParticleSet<D>& p, const SpsFields<D>& fields) {
  Real sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i]))
      sum += p.mass[i] * fields.tau_rho[i].cwiseProduct(fields.strain[i]).sum();
  }
  return sum;
}

#define KELP_SPH_SPS_INSTANTIATE(D)                                                           \
  template void compute_sps_stress<D>(const ParticleSet<D>&, const CellGrid<D>&,              \
                                      const FluidModel<D>&, SpsFields<D>&);                   \
  template void add_sps_acceleration<D>(const ParticleSet<D>&, const CellGrid<D>&,            \
                                        const FluidModel<D>&, SpsFields<D>&,                  \
                                        std::vector<Vec<D>>&);                                \
  template void apply_sps<D>(const ParticleSet<D>&, const CellGrid<D>&, const FluidModel<D>&, \
                             SpsFields<D>&, Rates<D>&);                                       \
  template Real sps_dissipation<D>(const ParticleSet<D>&, const SpsFields<D>&);

KELP_SPH_SPS_INSTANTIATE(2)
KELP_SPH_SPS_INSTANTIATE(3)

#undef KELP_SPH_SPS_INSTANTIATE

}  // namespace kelp::sph
