// The particle-interaction pass, in two versions (FluidOptions::deterministic).
//
// Default: each pair once. A Verlet list (pairs k < j within 2h + skin, no boundary-boundary
// pairs, rows in cell order) is built with its own cell grid and reused while no particle has
// moved more than skin/2. Per row (pair_once_rows): (1) filter: r^2 of every listed candidate
// (four position records per vector step), then a branch-free compaction of the list indices
// within 2h; (2) gather the kept neighbours' records (PassRecord: double position, single-
// precision fields, one cache line) into double structure-of-arrays buffers, four records per
// vector load and transpose; (3) the pair terms for both particles as a branch-free
// element-wise map (vectorised; AVX-512 and AVX2 clones on CPUs that have them), with the row
// particle's sums reduced in the map; (4) the neighbours' terms scattered into per-thread
// accumulators, reduced in thread order: results depend on the thread count at round-off
// level only.
//
// Deterministic: every particle sums its own pairs (each pair from both sides), candidates
// from the caller's cell grid: per particle, (1) r^2 of each run of candidate slots of the
// stencil (contiguous, vectorised) and a branch-free compaction of those within 2h (boundary
// particles skip runs without fluid), (2) gather, (3) the same kind of map, then sums in
// neighbour order. The order of each particle's sums is fixed by the code, so results are
// bitwise identical for any thread count.
#include "sph/interaction.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "sph/pair_terms.hpp"

// The pair-once rows are compiled three times, for x86-64-v4 (AVX-512), x86-64-v3 (AVX2, FMA)
// and the baseline, and the loader picks one by the CPU (GCC function multiversioning): vector
// width without instruction-set flags in the build. Results then differ between CPU kinds at
// round-off level; all threads of a run use the same clone. The map and the distance pass ask
// for 8 lanes (simdlen), which the AVX-512 clone gets as one 512-bit vector of doubles (GCC
// otherwise keeps to 256 bits there).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(KELP_SPH_NO_CLONES)
#define KELP_SPH_CLONES \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
// The pair-term map is inlined into each clone, so it is compiled for the clone's target.
#define KELP_SPH_INLINE __attribute__((always_inline)) inline
#else
#define KELP_SPH_CLONES
#define KELP_SPH_INLINE inline
#endif

namespace kelp::sph {

namespace {

template <int D>
using Packed = NeighbourRecord<D>;

// Per-thread scratch: the kept neighbours of one particle, structure of arrays.
template <int D>
struct PairBuffer {
  std::vector<std::size_t> j;          // kept neighbours: slots in cell order
  std::array<std::vector<Real>, D> x;  // x_ij (filled by the gather)
  std::array<std::vector<Real>, D> v;  // v_ij
  std::vector<Real> r2, m, rho, press, inv_rho, tensile, fluid;
  std::array<std::vector<Real>, D> t_a;  // per-pair terms (loop 3a)
  std::vector<Real> t_drho, t_drho_j, t_vr, t_xh;
  std::vector<Real> cand;  // r^2 of one run of candidates (loop 1)

  void reserve(std::size_t n) {
    if (j.size() >= n)
      return;
    n = std::max<std::size_t>(n, 2 * j.size());
    j.resize(n);
    for (int k = 0; k < D; ++k) {
      x[k].resize(n);
      v[k].resize(n);
      t_a[k].resize(n);
    }
    for (auto* a : {&r2, &m, &rho, &press, &inv_rho, &tensile, &fluid, &t_drho, &t_drho_j, &t_vr,
                    &t_xh, &cand})
      a->resize(n);
  }
};

// Constants of one evaluation.
struct PassConstants {
  Real support2, eta2, inv_h, alpha, inv_h2, inv_wdp;
  Real delta_h_c0, alpha_c0_h, inv_gamma, rho0, b, nu;
  Real rho0_over_b;                // Fourtakas: rho0/B
  pair::HydrostaticSeries series;  // Fourtakas: (1 + x)^(1/gamma) - 1
};

// The physics of a fluid particle i over its n kept neighbours (loop 3). Cubic, Laminar and
// the diffusion variant are template parameters so that the loop body has no branches. 3a is
// a pure element-wise map (per-pair terms into buffers), which the compiler vectorises; 3b
// sums the terms in neighbour order.
template <int D, bool Cubic, bool Laminar, DensityDiffusion Diff>
void fluid_sums(PairBuffer<D>& b, std::size_t n, const PassConstants c, const Vec<D> g, Real rho_i,
                Real p_i, Real inv_rho_i, Real tensile_i, Vec<D>& acc_out, Real& drho_out,
                Real& visc_out) {
  const Real* __restrict x0 = b.x[0].data();
  const Real* __restrict x1 = b.x[1].data();
  const Real* __restrict x2 = b.x[D - 1].data();
  const Real* __restrict v0 = b.v[0].data();
  const Real* __restrict v1 = b.v[1].data();
  const Real* __restrict v2 = b.v[D - 1].data();
  const Real* __restrict r2a = b.r2.data();
  const Real* __restrict ma = b.m.data();
  const Real* __restrict rhoa = b.rho.data();
  const Real* __restrict pa = b.press.data();
  const Real* __restrict ira = b.inv_rho.data();
  const Real* __restrict ta = b.tensile.data();
  const Real* __restrict fa = b.fluid.data();
  Real* __restrict t_drho = b.t_drho.data();
  Real* __restrict t_a0 = b.t_a[0].data();
  Real* __restrict t_a1 = b.t_a[1].data();
  Real* __restrict t_a2 = b.t_a[D - 1].data();
  Real* __restrict t_vr = b.t_vr.data();
  Real* __restrict t_xh = b.t_xh.data();
  const Real g0 = g[0], g1 = g[1], g2 = g[D - 1];
  // 3a. per-pair terms (omp simd: the buffers do not overlap)
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const Real r2 = r2a[k];
    const Real r = std::sqrt(r2);
    const Real q = r * c.inv_h;
    const Real rho_j = rhoa[k];
    // One division for the three reciprocals 1/max(q, 1), 1/(r^2 + eta^2), 1/rhobar.
    const Real dq = Cubic ? std::max(q, Real(1)) : 1.0;
    const Real dr = r2 + c.eta2;
    const Real db = Laminar ? rho_i + rho_j : 0.5 * (rho_i + rho_j);
    const Real inv_all = 1.0 / (dq * dr * db);
    const Real inv_r2_eta2 = inv_all * (dq * db);
    const Real inv_db = inv_all * (dq * dr);
    Real f, w_over_wdp = 0;
    if constexpr (Cubic) {  // W and grad W together, both branches evaluated, then selected
      const Real bq = 2.0 - q;
      const bool near = q < 1.0;
      const Real f_near = c.alpha * (-3.0 + 2.25 * q) * c.inv_h2;
      const Real f_far = -0.75 * c.alpha * bq * bq * c.inv_h2 * (inv_all * (dr * db));
      f = near ? f_near : f_far;
      const Real w_near = c.alpha * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
      const Real w_far = 0.25 * c.alpha * bq * bq * bq;
      w_over_wdp = (near ? w_near : w_far) * c.inv_wdp;
    } else {
      const Real a = 1.0 - 0.5 * q;
      f = -5.0 * c.alpha * a * a * a * c.inv_h2;
    }
    const Real xd = D == 3 ? x2[k] : 0.0;
    const Real vd = D == 3 ? v2[k] : 0.0;
    const Real gx0 = f * x0[k], gx1 = f * x1[k], gx2 = f * xd;
    const Real m_j = ma[k];
    Real drho = m_j * (v0[k] * gx0 + v1[k] * gx1 + (D == 3 ? vd * gx2 : 0.0));
    const Real inv_rho_j = ira[k];
    if constexpr (Diff != DensityDiffusion::None) {
      Real rho_h = 0;
      if constexpr (Diff == DensityDiffusion::Fourtakas) {
        // Series branch of pair::hydrostatic_density_difference; |x| >= the series limit is
        // fixed up in 3b.
        const Real g_dot_xji = -(g0 * x0[k] + g1 * x1[k] + (D == 3 ? g2 * xd : 0.0));
        const Real xh = c.rho0_over_b * g_dot_xji;
        rho_h = c.rho0 * c.series(xh);
        t_xh[k] = fa[k] > 0 ? xh : 0.0;
      }
      const Real dd = pair::density_diffusion(c.delta_h_c0, rho_i, rho_j, rho_h, m_j * inv_rho_j,
                                              -f * r2, inv_r2_eta2);
      drho += fa[k] > 0 ? dd : 0.0;
    }
    Real factor = -m_j * (p_i + pa[k]) * inv_rho_i * inv_rho_j;
    if constexpr (Cubic) {
      const Real f2 = w_over_wdp * w_over_wdp;
      factor -= m_j * (f2 * f2 * (tensile_i + ta[k]));
    }
    const Real vdotx = v0[k] * x0[k] + v1[k] * x1[k] + (D == 3 ? vd * xd : 0.0);
    Real a0 = 0, a1 = 0, a2 = 0;
    if constexpr (Laminar) {
      const Real lf = m_j * 4.0 * c.nu * (f * r2) * inv_r2_eta2 * inv_db;
      a0 = lf * v0[k];
      a1 = lf * v1[k];
      a2 = lf * vd;
    } else {
      const Real pi_ij = -c.alpha_c0_h * (vdotx * inv_r2_eta2) * inv_db;
      factor += vdotx < 0 ? -m_j * pi_ij : 0.0;
    }
    t_drho[k] = drho;
    t_a0[k] = a0 + factor * gx0;
    t_a1[k] = a1 + factor * gx1;
    if constexpr (D == 3)
      t_a2[k] = a2 + factor * gx2;
    t_vr[k] = std::abs(vdotx) * inv_r2_eta2;
  }
  // 3b. sums in neighbour order
  Real drho = 0, visc = 0, a0 = 0, a1 = 0, a2 = 0;
  bool big = false;  // Fourtakas: a hydrostatic argument that needs pow (none in practice)
#pragma omp simd reduction(max : visc)  // a maximum: the same in any order
  for (std::size_t k = 0; k < n; ++k)
    visc = std::max(visc, t_vr[k]);
  for (std::size_t k = 0; k < n; ++k) {
    drho += t_drho[k];
    a0 += t_a0[k];
    a1 += t_a1[k];
    if constexpr (D == 3)
      a2 += t_a2[k];
    if constexpr (Diff == DensityDiffusion::Fourtakas)
      big = big || !(std::abs(t_xh[k]) < pair::kHydrostaticSeriesLimit);
  }
  if constexpr (Diff == DensityDiffusion::Fourtakas) {
    if (big) {  // exact pow where the series is not accurate enough
      for (std::size_t k = 0; k < n; ++k) {
        const Real xh = t_xh[k];
        if (std::abs(xh) < pair::kHydrostaticSeriesLimit)
          continue;
        const Real taylor = c.rho0 * c.series(xh);
        const Real exact = c.rho0 * (std::pow(1.0 + xh, c.inv_gamma) - 1.0);
        const Real q = std::sqrt(b.r2[k]) * c.inv_h;
        Real f;
        if constexpr (Cubic) {
          f = q < 1.0 ? c.alpha * (-3.0 + 2.25 * q) * c.inv_h2
                      : -0.75 * c.alpha * (2.0 - q) * (2.0 - q) * c.inv_h2 / q;
        } else {
          const Real a1q = 1.0 - 0.5 * q;
          f = -5.0 * c.alpha * a1q * a1q * a1q * c.inv_h2;
        }
        // density_diffusion is linear in rho_h: add the difference of the two.
        drho +=
            pair::density_diffusion(c.delta_h_c0, 0.0, 0.0, exact - taylor, b.m[k] * b.inv_rho[k],
                                    -f * b.r2[k], 1.0 / (b.r2[k] + c.eta2));
      }
    }
  }
  acc_out[0] = a0;
  acc_out[1] = a1;
  if constexpr (D == 3)
    acc_out[2] = a2;
  drho_out = drho;
  visc_out = visc;
}

// Continuity of a boundary particle over its kept (fluid) neighbours: map, then ordered sum.
template <int D, bool Cubic>
Real boundary_sum(PairBuffer<D>& b, std::size_t n, const PassConstants c) {
  const Real* __restrict r2a = b.r2.data();
  const Real* __restrict ma = b.m.data();
  const Real* __restrict x0 = b.x[0].data();
  const Real* __restrict x1 = b.x[1].data();
  const Real* __restrict x2 = b.x[D - 1].data();
  const Real* __restrict v0 = b.v[0].data();
  const Real* __restrict v1 = b.v[1].data();
  const Real* __restrict v2 = b.v[D - 1].data();
  Real* __restrict t_drho = b.t_drho.data();
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const Real q = std::sqrt(r2a[k]) * c.inv_h;
    Real f;
    if constexpr (Cubic) {
      const Real bq = 2.0 - q;
      const Real f_near = c.alpha * (-3.0 + 2.25 * q) * c.inv_h2;
      const Real f_far = -0.75 * c.alpha * bq * bq * c.inv_h2 / std::max(q, Real(1));
      f = q < 1.0 ? f_near : f_far;
    } else {
      const Real a = 1.0 - 0.5 * q;
      f = -5.0 * c.alpha * a * a * a * c.inv_h2;
    }
    Real vg = v0[k] * (f * x0[k]) + v1[k] * (f * x1[k]);
    if constexpr (D == 3)
      vg += v2[k] * (f * x2[k]);
    t_drho[k] = ma[k] * vg;
  }
  Real drho = 0;
  for (std::size_t k = 0; k < n; ++k)
    drho += t_drho[k];
  return drho;
}

template <int D, bool Cubic, bool Laminar>
auto pick_diffusion(DensityDiffusion d) {
  switch (d) {
    case DensityDiffusion::None:
      return &fluid_sums<D, Cubic, Laminar, DensityDiffusion::None>;
    case DensityDiffusion::Molteni:
      return &fluid_sums<D, Cubic, Laminar, DensityDiffusion::Molteni>;
    default:
      return &fluid_sums<D, Cubic, Laminar, DensityDiffusion::Fourtakas>;
  }
}

template <int D>
auto pick_fluid_sums(bool cubic, bool laminar, DensityDiffusion d) {
  if (cubic)
    return laminar ? pick_diffusion<D, true, true>(d) : pick_diffusion<D, true, false>(d);
  return laminar ? pick_diffusion<D, false, true>(d) : pick_diffusion<D, false, false>(d);
}

// Constants of one evaluation from the model.
template <int D>
PassConstants pass_constants(const FluidModel<D>& model) {
  const auto& opt = model.opt;
  const KernelFunction<D>& kernel = model.kernel;
  const Real h = model.h;
  PassConstants c{};
  c.support2 = 4.0 * h * h;
  c.eta2 = model.eta2;
  c.inv_h = kernel.inv_h();
  c.alpha = kernel.alpha();
  c.inv_h2 = c.inv_h * c.inv_h;
  c.inv_wdp = 1.0 / kernel.w(opt.dp);
  c.delta_h_c0 = opt.delta * h * model.c0;
  c.alpha_c0_h = opt.alpha * model.c0 * h;
  c.inv_gamma = 1.0 / model.eos.gamma;
  c.rho0 = model.eos.rho0;
  c.b = model.eos.b;
  c.nu = opt.nu;
  c.rho0_over_b = c.rho0 / c.b;
  c.series = pair::HydrostaticSeries(c.inv_gamma);
  return c;
}

// The deterministic pass: every particle sums its own pairs (candidates from `grid`).
template <int D>
void compute_rates_per_particle(const ParticleSet<D>& p, const CellGrid<D>& grid,
                                const FluidModel<D>& model, Rates<D>& out) {
  const std::size_t n = p.size();
  out.acc.assign(n, Vec<D>::Zero());
  out.drho.assign(n, 0.0);
  out.press.resize(n);
  out.inv_rho.resize(n);
  out.tensile.resize(n);
  out.visc_max.assign(n, 0.0);
  const std::ptrdiff_t ns = static_cast<std::ptrdiff_t>(n);
  std::vector<Packed<D>>& packed = out.record;
  packed.resize(n);

#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < ns; ++i) {
    out.press[i] = model.eos.pressure(p.rho[i]);
    out.inv_rho[i] = 1.0 / p.rho[i];
    out.tensile[i] = pair::tensile_coefficient(out.press[i], out.inv_rho[i]);
  }
  // Records and positions in cell order (slot s holds particle order()[s]), so that the inner
  // loops read contiguous memory without indirection.
  const std::vector<std::size_t>& order = grid.order();
  std::array<std::vector<Real>, D>& sx = out.sorted_pos;
  for (int k = 0; k < D; ++k)
    sx[k].resize(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t s = 0; s < ns; ++s) {
    const std::size_t i = order[s];
    Packed<D>& q = packed[s];
    for (int k = 0; k < D; ++k) {
      q.v[k] = p.vel[i][k];
      sx[k][s] = p.pos[i][k];
    }
    q.rho = p.rho[i];
    q.press = out.press[i];
    q.inv_rho = out.inv_rho[i];
    q.tensile = out.tensile[i];
    q.mass = p.mass[i];
    q.fluid = is_fluid(p.kind[i]) ? 1.0 : 0.0;
  }

  const auto& opt = model.opt;
  const PassConstants c = pass_constants(model);
  const Vec<D> g = opt.gravity;
  const bool cubic = opt.kernel == Kernel::CubicSpline;
  const auto fluid_fn =
      pick_fluid_sums<D>(cubic, opt.viscosity == Viscosity::Laminar, opt.diffusion);
  const auto boundary_fn = cubic ? &boundary_sum<D, true> : &boundary_sum<D, false>;
  const bool periodic = grid.any_periodic();
  // Boundary particles only see fluid: runs of slots without fluid are skipped for them.
  std::vector<unsigned>& fluid_before = out.fluid_before;
  fluid_before.resize(n + 1);
  fluid_before[0] = 0;
  for (std::size_t s = 0; s < n; ++s)
    fluid_before[s + 1] = fluid_before[s] + (packed[s].fluid > 0 ? 1u : 0u);
  long interactions = 0;

#pragma omp parallel reduction(+ : interactions)
  {
    PairBuffer<D> buf;
    buf.reserve(512);
#pragma omp for schedule(static)
    for (std::ptrdiff_t si = 0; si < ns; ++si) {
      const std::size_t s_i = static_cast<std::size_t>(si);
      const std::size_t i = order[s_i];
      const Packed<D>& pi = packed[s_i];
      const bool fluid_i = pi.fluid > 0;
      Vec<D> xi;
      for (int k = 0; k < D; ++k)
        xi[k] = sx[k][s_i];
      auto slot_pos = [&](std::size_t s) {
        Vec<D> x;
        for (int k = 0; k < D; ++k)
          x[k] = sx[k][s];
        return x;
      };
      // 1. filter (squared distance; for boundary particles, fluid neighbours only): r^2 of a
      // run of slots (vectorised), then a branch-free compaction of the slots within 2h.
      std::size_t m = 0;
      grid.for_each_candidate_run(i, [&](std::size_t begin, std::size_t end) {
        if (!fluid_i && fluid_before[end] == fluid_before[begin])
          return;
        const std::size_t len = end - begin;
        buf.reserve(m + len);
        Real* cand = buf.cand.data();
        if (periodic) {
          for (std::size_t k = 0; k < len; ++k)
            cand[k] = grid.displacement(xi, slot_pos(begin + k)).squaredNorm();
        } else {
          const Real* x0 = sx[0].data() + begin;
          const Real* x1 = sx[1].data() + begin;
          const Real* x2 = sx[D - 1].data() + begin;
          const Real xi0 = xi[0], xi1 = xi[1], xi2 = xi[D - 1];
#pragma omp simd
          for (std::size_t k = 0; k < len; ++k) {
            const Real d0 = xi0 - x0[k], d1 = xi1 - x1[k];
            Real r2 = d0 * d0 + d1 * d1;
            if constexpr (D == 3) {
              const Real d2 = xi2 - x2[k];
              r2 += d2 * d2;
            }
            cand[k] = r2;
          }
        }
        std::size_t* jb = buf.j.data();
        Real* r2b = buf.r2.data();
        if (fluid_i) {
          for (std::size_t k = 0; k < len; ++k) {
            const std::size_t s = begin + k;
            jb[m] = s;
            r2b[m] = cand[k];
            m += ((cand[k] < c.support2) & (s != s_i)) ? 1 : 0;
          }
        } else {
          for (std::size_t k = 0; k < len; ++k) {
            const std::size_t s = begin + k;
            jb[m] = s;
            r2b[m] = cand[k];
            m += ((cand[k] < c.support2) & (fluid_before[s + 1] != fluid_before[s])) ? 1 : 0;
          }
        }
      });
      interactions += static_cast<long>(m);
      // 2. gather (x_ij recomputed exactly as in the filter)
      for (std::size_t k = 0; k < m; ++k) {
        const std::size_t s = buf.j[k];
        const Packed<D>& pj = packed[s];
        if (periodic) {
          const Vec<D> d = grid.displacement(xi, slot_pos(s));
          for (int a = 0; a < D; ++a)
            buf.x[a][k] = d[a];
        } else {
          for (int a = 0; a < D; ++a)
            buf.x[a][k] = xi[a] - sx[a][s];
        }
        for (int a = 0; a < D; ++a)
          buf.v[a][k] = pi.v[a] - pj.v[a];
        buf.m[k] = pj.mass;
        buf.rho[k] = pj.rho;
        buf.press[k] = pj.press;
        buf.inv_rho[k] = pj.inv_rho;
        buf.tensile[k] = pj.tensile;
        buf.fluid[k] = pj.fluid;
      }
      // 3. physics
      if (fluid_i) {
        Vec<D> acc = Vec<D>::Zero();
        Real drho = 0, visc = 0;
        fluid_fn(buf, m, c, g, pi.rho, pi.press, pi.inv_rho, pi.tensile, acc, drho, visc);
        out.acc[i] = acc + g;
        out.visc_max[i] = visc;
        out.drho[i] = drho;
      } else {
        out.drho[i] = boundary_fn(buf, m, c);
        if (p.kind[i] == ParticleKind::MovingBoundary) {
          // The fluid's force on i over m_i (Newton's third law: the momentum sum a fluid
          // particle uses, over fluid neighbours only, without gravity), for the coupling.
          Vec<D> acc = Vec<D>::Zero();
          Real unused_drho = 0, unused_visc = 0;
          fluid_fn(buf, m, c, g, pi.rho, pi.press, pi.inv_rho, pi.tensile, acc, unused_drho,
                   unused_visc);
          out.acc[i] = acc;
        }
      }
    }
  }
  out.interactions = interactions;
}

// ---- The default pass: each pair once, from a Verlet list with a skin ----

// Per-thread scratch of the pair-once rows: one row's listed candidates and kept pairs,
// structure of arrays.
template <int D>
struct RowBuffer {
  std::vector<Real> cand_r2;           // r^2 of each listed candidate (step 1a)
  std::vector<std::uint32_t> j;        // kept neighbours: list indices (step 1b), then padding
  std::array<std::vector<Real>, D> x;  // x_ij of the kept pairs (step 2; periodic rows: 1)
  std::array<std::vector<Real>, D> v;  // v_ij (step 2)
  std::vector<Real> m, rho, press, inv_rho, tensile, fluid;  // neighbour fields (step 2)
  std::vector<Real> r2;                                      // r^2 (Fourtakas fix-up)
  std::array<std::vector<Real>, D> t_f;  // per-pair terms for the neighbours (step 3)
  std::vector<Real> t_dj, t_xh;

  void reserve(std::size_t n) {
    if (j.size() >= n)
      return;
    n = std::max<std::size_t>(n, 2 * j.size());
    j.resize(n);
    for (int a = 0; a < D; ++a) {
      x[a].resize(n);
      v[a].resize(n);
      t_f[a].resize(n);
    }
    for (auto* u : {&cand_r2, &m, &rho, &press, &inv_rho, &tensile, &fluid, &r2, &t_dj, &t_xh})
      u->resize(n);
  }
};

// The row particle's sums over its row (acceleration, density rate, viscous maximum).
template <int D>
struct RowSums {
  Real acc[D];
  Real drho, visc;
};

// Per-particle constants of the row particle i of the pair-once map.
struct RowParticle {
  Real rho, press, inv_rho, tensile, mass, fluid;
};

// Squared norm of x_ij, in one fixed order, so that the filter (step 1) and the pair terms
// (step 3) get the same r^2 from the same x_ij.
template <int D>
KELP_SPH_INLINE Real squared_norm(Real x0, Real x1, Real x2) {
  Real r2 = x0 * x0 + x1 * x1;
  if constexpr (D == 3)
    r2 += x2 * x2;
  return r2;
}

// The kept pairs of a row are padded to a multiple of kLanes (one AVX-512 vector of doubles)
// with the pair (i, i), whose x_ij = v_ij = 0 give pair terms that are exactly zero (the
// scatter skips them): the gather works on whole groups of four, the map has no remainder.
constexpr std::size_t kLanes = 8;

// Vector types of the gather (GCC/Clang vector extensions, compiled for each clone's target).
using Double4 = Real __attribute__((vector_size(32)));
using Float8 = float __attribute__((vector_size(32)));

// Vector helpers; vectors pass by reference (by value, GCC warns that the ABI of 32-byte
// vectors differs without AVX, which the baseline clone is compiled for).
// One record (32 bytes) as one vector.
template <class V, class T>
KELP_SPH_INLINE void load_vector(const T* from, V& v) {
  static_assert(sizeof(V) == sizeof(T), "one record per vector");
  std::memcpy(&v, from, sizeof v);
}
KELP_SPH_INLINE void store(Real* to, const Double4& v) {
  std::memcpy(to, &v, sizeof v);
}
// Float lanes 0-3 (low) and 4-7 (high) of w, widened to double.
KELP_SPH_INLINE void widen(const Float8& w, Double4& low, Double4& high) {
  low = __builtin_convertvector(__builtin_shufflevector(w, w, 0, 1, 2, 3), Double4);
  high = __builtin_convertvector(__builtin_shufflevector(w, w, 4, 5, 6, 7), Double4);
}

// The position records (x, y, z, fluid) of four particles: 4 x 4 doubles transposed, col[a] =
// coordinate a of the four (col[3]: their fluid flags).
template <int D>
KELP_SPH_INLINE void load_positions(const PassRecord<D>* rec, std::uint32_t j0, std::uint32_t j1,
                                    std::uint32_t j2, std::uint32_t j3, Double4 (&col)[4]) {
  Double4 p0, p1, p2, p3;
  load_vector(&rec[j0].position, p0);
  load_vector(&rec[j1].position, p1);
  load_vector(&rec[j2].position, p2);
  load_vector(&rec[j3].position, p3);
  const Double4 even01 = __builtin_shufflevector(p0, p1, 0, 4, 2, 6);  // x0 x1 z0 z1
  const Double4 odd01 = __builtin_shufflevector(p0, p1, 1, 5, 3, 7);   // y0 y1 f0 f1
  const Double4 even23 = __builtin_shufflevector(p2, p3, 0, 4, 2, 6);
  const Double4 odd23 = __builtin_shufflevector(p2, p3, 1, 5, 3, 7);
  col[0] = __builtin_shufflevector(even01, even23, 0, 1, 4, 5);
  col[1] = __builtin_shufflevector(odd01, odd23, 0, 1, 4, 5);
  col[2] = __builtin_shufflevector(even01, even23, 2, 3, 6, 7);
  col[3] = __builtin_shufflevector(odd01, odd23, 2, 3, 6, 7);
}

// Step 2 of the pair-once rows: the kept neighbours' fields into structure-of-arrays double
// buffers, four neighbours at a time: one vector load per record (PositionRecord,
// CompactRecord), then a transpose (records in, one field per vector out, lane u =
// neighbour k + u). Scalar loads of each field instead cost ~2x the time (the AVX2 clone has
// no cheap gathers, and GCC emulates them element by element). x_ij = x_i - x_j from the double
// positions, exactly as in the filter (periodic rows: the filter stored the minimum-image x_ij). n:
// a multiple of kLanes.
template <int D, bool Periodic>
KELP_SPH_INLINE void gather_row(RowBuffer<D>& b, std::size_t n, const NeighbourList<D>& list,
                                const Real (&xi)[D], const Real (&vi)[D], Real rho0) {
  const std::uint32_t* __restrict jn = b.j.data();
  const PassRecord<D>* __restrict rec = list.record.data();
  for (std::size_t k = 0; k < n; k += 4) {
    const std::uint32_t j0 = jn[k], j1 = jn[k + 1], j2 = jn[k + 2], j3 = jn[k + 3];
    Double4 col[4];
    load_positions(rec, j0, j1, j2, j3, col);
    // Records (v0, v1, v2, rho_dev, press, inv_rho, tensile, mass): 4 x 8 floats transposed
    // within each half of the vector, w[f] = field f | field f + 4, widened to double.
    Float8 r0, r1, r2, r3;
    load_vector(&rec[j0].fields, r0);
    load_vector(&rec[j1].fields, r1);
    load_vector(&rec[j2].fields, r2);
    load_vector(&rec[j3].fields, r3);
    const Float8 u0 = __builtin_shufflevector(r0, r1, 0, 8, 1, 9, 4, 12, 5, 13);
    const Float8 u1 = __builtin_shufflevector(r0, r1, 2, 10, 3, 11, 6, 14, 7, 15);
    const Float8 u2 = __builtin_shufflevector(r2, r3, 0, 8, 1, 9, 4, 12, 5, 13);
    const Float8 u3 = __builtin_shufflevector(r2, r3, 2, 10, 3, 11, 6, 14, 7, 15);
    const Float8 w[4] = {__builtin_shufflevector(u0, u2, 0, 1, 8, 9, 4, 5, 12, 13),
                         __builtin_shufflevector(u0, u2, 2, 3, 10, 11, 6, 7, 14, 15),
                         __builtin_shufflevector(u1, u3, 0, 1, 8, 9, 4, 5, 12, 13),
                         __builtin_shufflevector(u1, u3, 2, 3, 10, 11, 6, 7, 14, 15)};
    Double4 field[8];  // v0, v1, v2, rho_dev, press, inv_rho, tensile, mass
    for (int f = 0; f < 4; ++f)
      widen(w[f], field[f], field[f + 4]);
    for (int a = 0; a < D; ++a) {
      if constexpr (!Periodic)
        store(b.x[a].data() + k, xi[a] - col[a]);
      store(b.v[a].data() + k, vi[a] - field[a]);
    }
    store(b.fluid.data() + k, col[3]);
    store(b.rho.data() + k, rho0 + field[3]);
    store(b.press.data() + k, field[4]);
    store(b.inv_rho.data() + k, field[5]);
    store(b.tensile.data() + k, field[6]);
    store(b.m.data() + k, field[7]);
  }
}

// Step 3: the terms of the n kept pairs (i, j) of one row, for both particles, as an
// element-wise map over the buffers of step 2 that the compiler vectorises: F = dv_i/dt per
// unit m_j (so a_i += m_j F, a_j -= m_i F) and t_dj (drho_j/dt) into buffers for the scatter;
// the row particle's sum of m_j F, its density rate and its viscous maximum max |v_ij.x_ij|/
// (r^2 + eta^2) as reductions of the map into `row` (lane order fixed by the code, so the
// same for any thread count; a scalar sum loop is latency-bound on the additions). Density
// diffusion acts in fluid-fluid pairs only. Returns whether a Fourtakas argument needs the
// exact pow (fixed up by the caller).
template <int D, bool Cubic, bool Laminar, DensityDiffusion Diff>
KELP_SPH_INLINE bool pair_once_terms(RowBuffer<D>& b, std::size_t n, const PassConstants c,
                                     const Vec<D> g, const RowParticle s, RowSums<D>& row) {
  const Real* __restrict bx0 = b.x[0].data();
  const Real* __restrict bx1 = b.x[1].data();
  const Real* __restrict bx2 = b.x[D - 1].data();
  const Real* __restrict bv0 = b.v[0].data();
  const Real* __restrict bv1 = b.v[1].data();
  const Real* __restrict bv2 = b.v[D - 1].data();
  const Real* __restrict ma = b.m.data();
  const Real* __restrict rhoa = b.rho.data();
  const Real* __restrict pa = b.press.data();
  const Real* __restrict ira = b.inv_rho.data();
  const Real* __restrict ta = b.tensile.data();
  const Real* __restrict fa = b.fluid.data();
  Real* __restrict t_r2 = b.r2.data();
  Real* __restrict t_dj = b.t_dj.data();
  Real* __restrict t_f0 = b.t_f[0].data();
  Real* __restrict t_f1 = b.t_f[1].data();
  Real* __restrict t_f2 = b.t_f[D - 1].data();
  Real* __restrict t_xh = b.t_xh.data();
  const Real g0 = g[0], g1 = g[1], g2 = g[D - 1];
  Real big = 0, vmax = 0, di_sum = 0, a0 = 0, a1 = 0, a2 = 0;
#pragma omp simd simdlen(8) reduction(max : big, vmax) reduction(+ : di_sum, a0, a1, a2)
  for (std::size_t k = 0; k < n; ++k) {
    const Real x0 = bx0[k], x1 = bx1[k], xd = D == 3 ? bx2[k] : 0.0;
    const Real v0 = bv0[k], v1 = bv1[k], vd = D == 3 ? bv2[k] : 0.0;
    const Real r2 = squared_norm<D>(x0, x1, xd);
    const Real r = std::sqrt(r2);
    const Real q = r * c.inv_h;
    const Real rho_j = rhoa[k];
    // One division for the three reciprocals 1/max(q, 1), 1/(r^2 + eta^2), 1/rhobar.
    const Real dq = Cubic ? std::max(q, Real(1)) : 1.0;
    const Real dr = r2 + c.eta2;
    const Real db = Laminar ? s.rho + rho_j : 0.5 * (s.rho + rho_j);
    const Real inv_all = 1.0 / (dq * dr * db);
    const Real inv_r2_eta2 = inv_all * (dq * db);
    const Real inv_db = inv_all * (dq * dr);
    Real f, w_over_wdp = 0;
    if constexpr (Cubic) {  // W and grad W together, both branches evaluated, then selected
      const Real bq = 2.0 - q;
      const bool near = q < 1.0;
      const Real f_near = c.alpha * (-3.0 + 2.25 * q) * c.inv_h2;
      const Real f_far = -0.75 * c.alpha * bq * bq * c.inv_h2 * (inv_all * (dr * db));
      f = near ? f_near : f_far;
      const Real w_near = c.alpha * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
      const Real w_far = 0.25 * c.alpha * bq * bq * bq;
      w_over_wdp = (near ? w_near : w_far) * c.inv_wdp;
    } else {
      const Real a = 1.0 - 0.5 * q;
      f = -5.0 * c.alpha * a * a * a * c.inv_h2;
    }
    const Real gx0 = f * x0, gx1 = f * x1, gx2 = f * xd;
    const Real m_j = ma[k];
    const Real vg = v0 * gx0 + v1 * gx1 + (D == 3 ? vd * gx2 : 0.0);
    Real di = m_j * vg, dj = s.mass * vg;
    const Real inv_rho_j = ira[k];
    if constexpr (Diff != DensityDiffusion::None) {
      const bool both_fluid = s.fluid * fa[k] > 0;
      Real rho_h_ji = 0, rho_h_ij = 0;
      if constexpr (Diff == DensityDiffusion::Fourtakas) {
        // Series branch of pair::hydrostatic_density_difference for x_ji and x_ij = -x_ji;
        // |x| >= the series limit is fixed up by the caller.
        const Real g_dot_xji = -(g0 * x0 + g1 * x1 + (D == 3 ? g2 * xd : 0.0));
        const Real xh = c.rho0_over_b * g_dot_xji;
        Real odd, even;
        c.series.parts(xh, odd, even);
        rho_h_ji = c.rho0 * (even + odd);
        rho_h_ij = c.rho0 * (even - odd);
        const Real xh_kept = both_fluid ? xh : 0.0;
        t_xh[k] = xh_kept;
        t_r2[k] = r2;
        big = std::max(big, std::abs(xh_kept));
      }
      // pair::density_diffusion for i and for j (x_ij . grad_j W_ji = x_ji . grad_i W_ij).
      const Real common = c.delta_h_c0 * 2.0 * (-f * r2) * inv_r2_eta2;
      const Real dd_i = common * (rho_j - s.rho - rho_h_ji) * (m_j * inv_rho_j);
      const Real dd_j = common * (s.rho - rho_j - rho_h_ij) * (s.mass * s.inv_rho);
      di += both_fluid ? dd_i : 0.0;
      dj += both_fluid ? dd_j : 0.0;
    }
    // dv_i/dt per unit m_j: -[(p_i + p_j)/(rho_i rho_j) + tensile + Pi_ij] grad W (+ laminar)
    Real coef = (s.press + pa[k]) * s.inv_rho * inv_rho_j;
    if constexpr (Cubic) {
      const Real f2 = w_over_wdp * w_over_wdp;
      coef += f2 * f2 * (s.tensile + ta[k]);
    }
    const Real vdotx = v0 * x0 + v1 * x1 + (D == 3 ? vd * xd : 0.0);
    Real l0 = 0, l1 = 0, l2 = 0;
    if constexpr (Laminar) {
      const Real lf = 4.0 * c.nu * (f * r2) * inv_r2_eta2 * inv_db;
      l0 = lf * v0;
      l1 = lf * v1;
      l2 = lf * vd;
    } else {
      const Real pi_ij = -c.alpha_c0_h * (vdotx * inv_r2_eta2) * inv_db;
      coef += vdotx < 0 ? pi_ij : 0.0;
    }
    di_sum += di;
    t_dj[k] = dj;
    const Real f0 = l0 - coef * gx0, f1 = l1 - coef * gx1, f2 = l2 - coef * gx2;
    t_f0[k] = f0;
    t_f1[k] = f1;
    a0 += m_j * f0;
    a1 += m_j * f1;
    if constexpr (D == 3) {
      t_f2[k] = f2;
      a2 += m_j * f2;
    }
    vmax = std::max(vmax, std::abs(vdotx) * inv_r2_eta2);
  }
  row.acc[0] = a0;
  row.acc[1] = a1;
  if constexpr (D == 3)
    row.acc[D - 1] = a2;
  row.drho = di_sum;
  row.visc = vmax;
  return Diff == DensityDiffusion::Fourtakas && !(big < pair::kHydrostaticSeriesLimit);
}

// One thread's sums: list indices [lo, reach) (its rows and the neighbours they reach), one
// record of D + 2 per list index (acceleration, density rate, viscous maximum), so that the
// scatter to a neighbour touches one cache line.
template <int D>
struct SumView {
  static constexpr std::size_t kStride = D + 2;
  Real* base;
  Real& acc(int a, std::size_t j) const { return base[j * kStride + static_cast<std::size_t>(a)]; }
  Real& drho(std::size_t j) const { return base[j * kStride + D]; }
  Real& visc(std::size_t j) const { return base[j * kStride + D + 1]; }
};

// Fourtakas pairs whose hydrostatic argument is too large for the series: the
// difference exact - series, added to both particles' density rates (density_diffusion is
// linear in rho_h).
template <int D, bool Cubic>
void fourtakas_fixup(const RowBuffer<D>& b, std::size_t n, const PassConstants c,
                     const RowParticle s, Real& drho_i, const SumView<D> out) {
  for (std::size_t k = 0; k < n; ++k) {
    const Real xh = b.t_xh[k];
    if (std::abs(xh) < pair::kHydrostaticSeriesLimit)
      continue;
    const Real q = std::sqrt(b.r2[k]) * c.inv_h;
    Real f;
    if constexpr (Cubic) {
      f = q < 1.0 ? c.alpha * (-3.0 + 2.25 * q) * c.inv_h2
                  : -0.75 * c.alpha * (2.0 - q) * (2.0 - q) * c.inv_h2 / q;
    } else {
      const Real a1q = 1.0 - 0.5 * q;
      f = -5.0 * c.alpha * a1q * a1q * a1q * c.inv_h2;
    }
    const Real inv_r2_eta2 = 1.0 / (b.r2[k] + c.eta2);
    for (const Real sign : {1.0, -1.0}) {  // x_ji for i, x_ij = -x_ji for j
      const Real x = sign * xh;
      const Real taylor = c.rho0 * c.series(x);
      const Real exact = c.rho0 * (std::pow(1.0 + x, c.inv_gamma) - 1.0);
      const Real m_over_rho = sign > 0 ? b.m[k] * b.inv_rho[k] : s.mass * s.inv_rho;
      const Real d = pair::density_diffusion(c.delta_h_c0, 0.0, 0.0, exact - taylor, m_over_rho,
                                             -f * b.r2[k], inv_r2_eta2);
      if (sign > 0) {
        drho_i += d;
      } else {
        out.drho(b.j[k]) += d;
      }
    }
  }
}

// The rows [row_lo, row_hi) of the list. Per row: (1) filter: r^2 of every listed candidate
// (1a, a distance pass into a contiguous array), then a branch-free compaction of the list
// indices of those within 2h (1b; writing x_ij there as well costs more than recomputing it in
// the gather) and the padding; (2) gather; (3) pair terms and the row particle's sums;
// (4) the neighbours' terms scattered into the thread's sums.
template <int D, bool Cubic, bool Laminar, DensityDiffusion Diff>
KELP_SPH_CLONES long pair_once_rows(std::size_t row_lo, std::size_t row_hi,
                                    const NeighbourList<D>& list, const PassConstants c,
                                    const Vec<D> g, bool periodic, RowBuffer<D>& buf,
                                    SumView<D> out) {
  long kept = 0;
  const CellGrid<D>& grid = *list.grid;
  const PassRecord<D>* __restrict rec = list.record.data();
  for (std::size_t i = row_lo; i < row_hi; ++i) {
    const std::size_t e0 = list.start[i], e1 = list.start[i + 1];
    if (e0 == e1)
      continue;
    const std::size_t len = e1 - e0;
    buf.reserve(len + kLanes);
    Real xi[D];
    for (int a = 0; a < D; ++a)
      xi[a] = rec[i].position.x[a];
    // 1. filter: r^2 of the listed candidates, compaction of the list indices within 2h
    std::size_t m = 0;
    std::uint32_t* __restrict jn = buf.j.data();
    const std::uint32_t* __restrict nb = list.nbr.data() + e0;
    if (periodic) {  // minimum image: x_ij kept for the map
      Vec<D> xv;
      for (int a = 0; a < D; ++a)
        xv[a] = xi[a];
      for (std::size_t e = 0; e < len; ++e) {
        const std::size_t j = nb[e];
        Vec<D> xj;
        for (int a = 0; a < D; ++a)
          xj[a] = rec[j].position.x[a];
        const Vec<D> d = grid.displacement(xv, xj);
        for (int a = 0; a < D; ++a)
          buf.x[a][m] = d[a];
        jn[m] = nb[e];
        m += squared_norm<D>(d[0], d[1], d[D - 1]) < c.support2 ? 1 : 0;
      }
    } else {
      // 1a. distance pass over all candidates, four at a time (one vector load per position
      // record, transposed), into a contiguous array
      Real* __restrict cand = buf.cand_r2.data();
      const Real xi0 = xi[0], xi1 = xi[1], xi2 = xi[D - 1];
      std::size_t e = 0;
      for (; e + 4 <= len; e += 4) {
        Double4 col[4];
        load_positions(rec, nb[e], nb[e + 1], nb[e + 2], nb[e + 3], col);
        const Double4 d0 = xi0 - col[0], d1 = xi1 - col[1], d2 = xi2 - col[2];
        Double4 r2 = d0 * d0 + d1 * d1;
        if constexpr (D == 3)
          r2 += d2 * d2;
        store(cand + e, r2);
      }
      for (; e < len; ++e) {
        const std::size_t j = nb[e];
        const Real d0 = xi0 - rec[j].position.x[0];
        const Real d1 = xi1 - rec[j].position.x[1];
        const Real d2 = D == 3 ? xi2 - rec[j].position.x[D - 1] : 0.0;
        cand[e] = squared_norm<D>(d0, d1, d2);
      }
      // 1b. branch-free compaction of the kept list indices
      for (std::size_t u = 0; u < len; ++u) {
        jn[m] = nb[u];
        m += cand[u] < c.support2 ? 1 : 0;
      }
    }
    if (m == 0)
      continue;
    kept += static_cast<long>(m);
    // 2. gather, 3. pair terms
    const CompactRecord<D>& pi = rec[i].fields;
    Real vi[D];
    for (int a = 0; a < D; ++a)
      vi[a] = pi.v[a];
    const RowParticle s{c.rho0 + Real(pi.rho_dev), pi.press, pi.inv_rho, pi.tensile, pi.mass,
                        rec[i].position.fluid};
    // padding with (i, i) to a multiple of kLanes
    const std::size_t m_padded = (m + kLanes - 1) / kLanes * kLanes;
    for (std::size_t k = m; k < m_padded; ++k) {
      jn[k] = static_cast<std::uint32_t>(i);
      for (int a = 0; a < D; ++a)
        buf.x[a][k] = 0.0;  // periodic rows (the others get x_i - x_i = 0 from the gather)
    }
    if (periodic)
      gather_row<D, true>(buf, m_padded, list, xi, vi, c.rho0);
    else
      gather_row<D, false>(buf, m_padded, list, xi, vi, c.rho0);
    RowSums<D> row;
    const bool big = pair_once_terms<D, Cubic, Laminar, Diff>(buf, m_padded, c, g, s, row);
    // 4. sums: the neighbours' scattered (the row particle's were reduced in the map)
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t j = jn[k];
      for (int a = 0; a < D; ++a)
        out.acc(a, j) -= s.mass * buf.t_f[a][k];
      out.drho(j) += buf.t_dj[k];
    }
    if constexpr (Diff == DensityDiffusion::Fourtakas) {
      if (big)
        fourtakas_fixup<D, Cubic>(buf, m, c, s, row.drho, out);
    }
    for (int a = 0; a < D; ++a)
      out.acc(a, i) += row.acc[a];
    out.drho(i) += row.drho;
    out.visc(i) = row.visc > out.visc(i) ? row.visc : out.visc(i);
  }
  return kept;
}

template <int D, bool Cubic, bool Laminar>
auto pick_rows_diffusion(DensityDiffusion d) {
  switch (d) {
    case DensityDiffusion::None:
      return &pair_once_rows<D, Cubic, Laminar, DensityDiffusion::None>;
    case DensityDiffusion::Molteni:
      return &pair_once_rows<D, Cubic, Laminar, DensityDiffusion::Molteni>;
    default:
      return &pair_once_rows<D, Cubic, Laminar, DensityDiffusion::Fourtakas>;
  }
}

template <int D>
auto pick_rows(bool cubic, bool laminar, DensityDiffusion d) {
  if (cubic)
    return laminar ? pick_rows_diffusion<D, true, true>(d) : pick_rows_diffusion<D, true, false>(d);
  return laminar ? pick_rows_diffusion<D, false, true>(d) : pick_rows_diffusion<D, false, false>(d);
}

// The skin actually used: the option, reduced where a periodic axis is too short to hold
// 3 lengths of 2h + skin (the grid's rule).
template <int D>
Real effective_skin(const FluidModel<D>& model, const Domain<D>& dom) {
  const Real support = 2.0 * model.h;
  Real skin = model.opt.neighbour_skin * support;
  for (int k = 0; k < D; ++k) {
    if (dom.periodic[k])
      skin = std::min(skin, (1.0 - 1e-9) * (dom.hi[k] - dom.lo[k]) / 3.0 - support);
  }
  return std::max(skin, Real(0));
}

// (Re)builds the list on p: cell binning with cells >= radius/2, then per row the candidates
// of higher list index within the radius (no boundary-boundary pairs), ascending.
template <int D>
void build_neighbour_list(const ParticleSet<D>& p, const FluidModel<D>& model, const Domain<D>& dom,
                          NeighbourList<D>& list) {
  const std::size_t n = p.size();
  if (n >= std::size_t(0xffffffffu))
    throw std::length_error("neighbour list: more than 2^32 - 1 particles");
  const auto started = std::chrono::steady_clock::now();
  list.skin = effective_skin(model, dom);
  list.radius = 2.0 * model.h + list.skin;
  if (!list.grid || list.grid->cell_size(0) < 0.5 * list.radius ||
      list.grid->domain().lo != dom.lo || list.grid->domain().hi != dom.hi ||
      list.grid->domain().periodic != dom.periodic)
    list.grid.emplace(dom, list.radius, 2);
  CellGrid<D>& grid = *list.grid;
  grid.build(p.pos);
  const std::vector<std::size_t>& order = grid.order();
  list.slot = order;
  list.id.resize(n);
  list.kind.resize(n);
  list.pos.resize(n);
  const std::ptrdiff_t ns = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < ns; ++k) {
    const std::size_t s = order[k];
    list.id[k] = p.id[s];
    list.kind[k] = p.kind[s];
    list.pos[k] = p.pos[s];
  }
  const Real r2max = list.radius * list.radius;
  const bool periodic = grid.any_periodic();
  // Positions in list order (structure of arrays) and a prefix count of fluid, so that a
  // boundary row skips runs without fluid.
  std::array<std::vector<Real>, D> bx;
  for (int a = 0; a < D; ++a)
    bx[a].resize(n);
  std::vector<std::uint32_t> fluid_before(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    for (int a = 0; a < D; ++a)
      bx[a][k] = list.pos[k][a];
    fluid_before[k + 1] = fluid_before[k] + (is_fluid(list.kind[k]) ? 1u : 0u);
  }
  list.start.assign(n + 1, 0);
  std::vector<std::vector<std::uint32_t>>& parts = list.parts;
#pragma omp parallel
  {
    const int nt = omp_get_num_threads();
    const int t = omp_get_thread_num();
#pragma omp single
    {
      parts.resize(static_cast<std::size_t>(nt));
      list.part_size.assign(static_cast<std::size_t>(nt), 0);
    }
    std::vector<std::uint32_t>& mine = parts[static_cast<std::size_t>(t)];
    std::size_t used = 0;
    std::vector<Real> cand;
    const std::size_t lo = n * static_cast<std::size_t>(t) / static_cast<std::size_t>(nt);
    const std::size_t hi = n * static_cast<std::size_t>(t + 1) / static_cast<std::size_t>(nt);
    if (mine.size() < 64 * (hi - lo))
      mine.resize(std::max<std::size_t>(1024, 64 * (hi - lo)));
    for (std::size_t k = lo; k < hi; ++k) {
      const bool fluid_k = is_fluid(list.kind[k]);
      const std::size_t row0 = used;
      Real xk[D];
      for (int a = 0; a < D; ++a)
        xk[a] = bx[a][k];
      grid.for_each_candidate_run(order[k], [&](std::size_t begin, std::size_t end) {
        begin = std::max(begin, k + 1);  // pairs (k, s > k) only
        if (begin >= end || (!fluid_k && fluid_before[end] == fluid_before[begin]))
          return;
        const std::size_t len = end - begin;
        if (cand.size() < len)
          cand.resize(2 * len);
        if (mine.size() < used + len)
          mine.resize(2 * (used + len));
        Real* cr = cand.data();
        if (periodic) {
          Vec<D> xv, xs;
          for (int a = 0; a < D; ++a)
            xv[a] = xk[a];
          for (std::size_t u = 0; u < len; ++u) {
            for (int a = 0; a < D; ++a)
              xs[a] = bx[a][begin + u];
            cr[u] = grid.displacement(xv, xs).squaredNorm();
          }
        } else {
          const Real* x0 = bx[0].data() + begin;
          const Real* x1 = bx[1].data() + begin;
          const Real* x2 = bx[D - 1].data() + begin;
#pragma omp simd
          for (std::size_t u = 0; u < len; ++u) {
            const Real d0 = xk[0] - x0[u], d1 = xk[1] - x1[u];
            Real r2 = d0 * d0 + d1 * d1;
            if constexpr (D == 3) {
              const Real d2 = xk[D - 1] - x2[u];
              r2 += d2 * d2;
            }
            cr[u] = r2;
          }
        }
        std::uint32_t* out = mine.data();
        const std::uint32_t* fb = fluid_before.data();
        for (std::size_t u = 0; u < len; ++u) {
          const std::size_t sidx = begin + u;
          out[used] = static_cast<std::uint32_t>(sidx);
          const bool partner = fluid_k || fb[sidx + 1] != fb[sidx];
          used += ((cr[u] < r2max) & partner) ? 1 : 0;
        }
      });
      // Runs come in ascending order except across a periodic wrap (checked: the pass
      // relies on the last entry of a row being its largest).
      if (!std::is_sorted(mine.begin() + static_cast<std::ptrdiff_t>(row0),
                          mine.begin() + static_cast<std::ptrdiff_t>(used)))
        std::sort(mine.begin() + static_cast<std::ptrdiff_t>(row0),
                  mine.begin() + static_cast<std::ptrdiff_t>(used));
      list.start[k + 1] = used - row0;
    }
    list.part_size[static_cast<std::size_t>(t)] = used;
  }
  for (std::size_t k = 0; k < n; ++k)
    list.start[k + 1] += list.start[k];
  list.nbr.resize(list.start[n]);
  std::size_t offset = 0;
  for (std::size_t t = 0; t < parts.size(); ++t) {
    const auto b = parts[t].begin();
    std::copy(b, b + static_cast<std::ptrdiff_t>(list.part_size[t]),
              list.nbr.begin() + static_cast<std::ptrdiff_t>(offset));
    offset += list.part_size[t];
  }
  ++list.builds;
  list.build_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
}

// Share of the move towards the speed-balanced split taken per evaluation (damps the
// response to one evaluation's timing noise).
constexpr double kSplitRelaxation = 0.5;

// list.row_split for nt threads (thread t: rows row_split[t] .. row_split[t + 1]). After a
// list build or a change of thread count: equal shares of the listed candidates. Then each
// evaluation moves the split towards shares proportional to each thread's speed (candidates
// per second of its rows on the previous evaluation): the cores of a virtual machine run at
// different and changing speeds (measured: one of the two 25-40 % slower at times, alone or
// not), which a fixed split turns into waiting at the barrier. The split changes only which
// thread sums which pairs: results change by round-off (the deterministic pass is bitwise).
template <int D>
void split_rows(NeighbourList<D>& list, std::size_t nt) {
  const std::size_t n = list.start.size() - 1;
  const auto total = static_cast<double>(list.start[n]);
  auto row_at = [&](double target) {
    const auto t = static_cast<std::size_t>(std::max(0.0, target));
    return static_cast<std::size_t>(std::lower_bound(list.start.begin(), list.start.end() - 1, t) -
                                    list.start.begin());
  };
  const bool fresh = list.split_build != list.builds || list.row_split.size() != nt + 1 ||
                     list.row_seconds.size() != nt;
  std::vector<double> share(nt, 1.0 / static_cast<double>(nt));
  if (!fresh) {
    double speed_sum = 0.0;
    std::vector<double> speed(nt, 0.0);
    for (std::size_t t = 0; t < nt; ++t) {
      const auto work =
          static_cast<double>(list.start[list.row_split[t + 1]] - list.start[list.row_split[t]]);
      speed[t] = list.row_seconds[t] > 0.0 ? work / list.row_seconds[t] : 0.0;
      speed_sum += speed[t];
    }
    for (std::size_t t = 0; t < nt && speed_sum > 0.0; ++t) {
      const double now =
          static_cast<double>(list.start[list.row_split[t + 1]] - list.start[list.row_split[t]]) /
          std::max(total, 1.0);
      share[t] = now + kSplitRelaxation * (speed[t] / speed_sum - now);
    }
  }
  list.row_split.assign(nt + 1, n);
  list.row_split[0] = 0;
  double cumulative = 0.0;
  for (std::size_t t = 1; t < nt; ++t) {
    cumulative += share[t - 1];
    list.row_split[t] = std::max(list.row_split[t - 1], row_at(cumulative * total));
  }
  list.row_seconds.assign(nt, 0.0);
  list.split_build = list.builds;
}

template <int D>
void compute_rates_pair_once(const ParticleSet<D>& p, const Domain<D>& dom,
                             const FluidModel<D>& model, Rates<D>& out) {
  const std::size_t n = p.size();
  const std::ptrdiff_t ns = static_cast<std::ptrdiff_t>(n);
  out.acc.resize(n);
  out.drho.resize(n);
  out.press.resize(n);
  out.inv_rho.resize(n);
  out.tensile.resize(n);
  out.visc_max.resize(n);
  NeighbourList<D>& list = out.list;
  if (!neighbour_list_reusable(p, model, out))
    build_neighbour_list(p, model, dom, list);
  // Records and positions in list order (list index k holds particle slot list.slot[k]).
  list.record.resize(n);
  const Real rho0 = model.eos.rho0;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < ns; ++k) {
    const std::size_t i = list.slot[k];
    const Real press = model.eos.pressure(p.rho[i]);
    const Real inv_rho = 1.0 / p.rho[i];
    out.press[i] = press;
    out.inv_rho[i] = inv_rho;
    out.tensile[i] = pair::tensile_coefficient(press, inv_rho);
    CompactRecord<D>& q = list.record[static_cast<std::size_t>(k)].fields;
    PositionRecord<D>& x = list.record[static_cast<std::size_t>(k)].position;
    for (int a = 0; a < 3; ++a) {
      x.x[a] = a < D ? p.pos[i][std::min(a, D - 1)] : 0.0;
      q.v[a] = a < D ? static_cast<float>(p.vel[i][std::min(a, D - 1)]) : 0.0f;
    }
    x.fluid = is_fluid(p.kind[i]) ? 1.0 : 0.0;
    q.rho_dev = static_cast<float>(p.rho[i] - rho0);
    q.press = static_cast<float>(press);
    q.inv_rho = static_cast<float>(inv_rho);
    q.tensile = static_cast<float>(out.tensile[i]);
    q.mass = static_cast<float>(p.mass[i]);
  }
  const auto& opt = model.opt;
  const PassConstants c = pass_constants(model);
  const Vec<D> g = opt.gravity;
  const auto rows_fn = pick_rows<D>(opt.kernel == Kernel::CubicSpline,
                                    opt.viscosity == Viscosity::Laminar, opt.diffusion);
  const bool periodic = list.grid->any_periodic();
  const std::size_t stride = static_cast<std::size_t>(D + 2) * n;
  long interactions = 0;
  std::vector<std::size_t> lo, reach;  // per thread: the list indices its sums cover
#pragma omp parallel reduction(+ : interactions)
  {
    const int nt = omp_get_num_threads();
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    {
      list.sums.resize(static_cast<std::size_t>(nt));
      lo.assign(static_cast<std::size_t>(nt) + 1, n);
      reach.assign(static_cast<std::size_t>(nt), 0);
    }
    // Rows split between the threads by listed candidates, equal shares after a list build,
    // then adapted to the speed each thread showed on the previous evaluation (split_rows).
#pragma omp single
    split_rows(list, static_cast<std::size_t>(nt));
    const std::size_t r0 = list.row_split[t];
    const std::size_t r1 = list.row_split[t + 1];
    std::size_t r_reach = r1;
    for (std::size_t k = r0; k < r1; ++k) {
      if (list.start[k + 1] > list.start[k])
        r_reach = std::max<std::size_t>(r_reach, list.nbr[list.start[k + 1] - 1] + 1);
    }
    lo[t] = r0;
    reach[t] = r_reach;
    std::vector<Real>& sums = list.sums[t];
    if (sums.size() < stride)
      sums.resize(stride);
    const SumView<D> view{sums.data()};
    std::fill(sums.begin() + static_cast<std::ptrdiff_t>(r0 * SumView<D>::kStride),
              sums.begin() + static_cast<std::ptrdiff_t>(r_reach * SumView<D>::kStride), 0.0);
    RowBuffer<D> buf;
    buf.reserve(512);
    const double rows_start = omp_get_wtime();
    interactions += 2 * rows_fn(r0, r1, list, c, g, periodic, buf, view);
    list.row_seconds[t] = omp_get_wtime() - rows_start;
#pragma omp barrier
    // Reduction in thread order, then out in slot order (gravity for fluid; the fluid's force
    // per unit mass for moving boundaries; nothing for fixed boundaries).
#pragma omp for schedule(static)
    for (std::ptrdiff_t kk = 0; kk < ns; ++kk) {
      const std::size_t k = static_cast<std::size_t>(kk);
      Vec<D> acc = Vec<D>::Zero();
      Real drho = 0, visc = 0;
      for (std::size_t u = 0; u < static_cast<std::size_t>(nt); ++u) {
        if (k < lo[u] || k >= reach[u])
          continue;
        const Real* su = list.sums[u].data() + k * SumView<D>::kStride;
        for (int a = 0; a < D; ++a)
          acc[a] += su[a];
        drho += su[D];
        visc = std::max(visc, su[D + 1]);
      }
      const std::size_t i = list.slot[k];
      const ParticleKind kind = p.kind[i];
      out.acc[i] = kind == ParticleKind::Fluid
                       ? Vec<D>(acc + g)
                       : (kind == ParticleKind::MovingBoundary ? acc : Vec<D>::Zero());
      out.drho[i] = drho;
      out.visc_max[i] = visc;
    }
  }
  out.interactions = interactions;
}

}  // namespace

template <int D>
bool neighbour_list_reusable(const ParticleSet<D>& p, const FluidModel<D>& model,
                             const Rates<D>& r) {
  const NeighbourList<D>& list = r.list;
  if (model.opt.deterministic || !list.grid || list.slot.size() != p.size() ||
      std::abs(list.radius - list.skin - 2.0 * model.h) > 1e-12 * model.h)
    return false;
  const CellGrid<D>& grid = *list.grid;
  const std::ptrdiff_t ns = static_cast<std::ptrdiff_t>(p.size());
  const Real limit2 = 0.25 * list.skin * list.skin;
  int changed = 0;
  Real max2 = 0;
#pragma omp parallel for schedule(static) reduction(max : max2) reduction(| : changed)
  for (std::ptrdiff_t k = 0; k < ns; ++k) {
    const std::size_t s = list.slot[k];
    changed |= (p.id[s] != list.id[k] || p.kind[s] != list.kind[k]) ? 1 : 0;
    max2 = std::max(max2, grid.displacement(p.pos[s], list.pos[k]).squaredNorm());
  }
  return changed == 0 && max2 <= limit2;
}

template <int D>
void compute_rates(const ParticleSet<D>& p, const CellGrid<D>& grid, const FluidModel<D>& model,
                   Rates<D>& out) {
  if (model.opt.deterministic) {
    compute_rates_per_particle(p, grid, model, out);
  } else {
    compute_rates_pair_once(p, grid.domain(), model, out);
  }
}

template void compute_rates<2>(const ParticleSet<2>&, const CellGrid<2>&, const FluidModel<2>&,
                               Rates<2>&);
template void compute_rates<3>(const ParticleSet<3>&, const CellGrid<3>&, const FluidModel<3>&,
                               Rates<3>&);
template bool neighbour_list_reusable<2>(const ParticleSet<2>&, const FluidModel<2>&,
                                         const Rates<2>&);
template bool neighbour_list_reusable<3>(const ParticleSet<3>&, const FluidModel<3>&,
                                         const Rates<3>&);

}  // namespace kelp::sph
