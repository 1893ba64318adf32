// The particle-interaction pass, in two versions (FluidOptions::deterministic).
//
// Default: each pair once. A Verlet list (pairs k < j within 2h + skin, no boundary-boundary
// pairs, rows in cell order) is built with its own cell grid and reused while no particle has
// moved more than skin/2. Per row: filter r^2 < 4h^2 with branch-free compaction, gather the
// kept neighbours' single-precision records (CompactRecord; positions stay double) into double
// structure-of-arrays buffers, the pair terms for both particles as a branch-free element-wise
// map (vectorised; AVX2 clone on CPUs that have it), then the row's sums and the neighbours'
// scattered into per-thread accumulators, reduced in thread order: results depend on the
// thread count at round-off level only.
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
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "sph/pair_terms.hpp"

// The pair-once rows are compiled twice, for x86-64-v3 (AVX2, FMA) and the baseline, and the
// loader picks one by the CPU (GCC function multiversioning): vector width without
// instruction-set flags in the build. Results then differ between CPU kinds at round-off
// level; all threads of a run use the same clone.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(KELP_SPH_NO_CLONES)
#define KELP_SPH_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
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

// Per-particle constants of the row particle i of the pair-once map.
struct RowParticle {
  Real rho, press, inv_rho, tensile, mass, fluid;
};

// The terms of the n kept pairs (i, j) of one row, for both particles (loop 3 of the pair-once
// pass), as an element-wise map the compiler vectorises: F = dv_i/dt per unit m_j (so
// a_i += m_j F, a_j -= m_i F), t_drho (i) and t_drho_j (j), t_vr = |v_ij.x_ij|/(r^2 + eta^2).
// Density diffusion acts in fluid-fluid pairs only. Returns whether a Fourtakas argument
// needs the exact pow (fixed up by the caller).
template <int D, bool Cubic, bool Laminar, DensityDiffusion Diff>
KELP_SPH_INLINE bool pair_once_terms(PairBuffer<D>& b, std::size_t n, const PassConstants c,
                                     const Vec<D> g, const RowParticle s) {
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
  Real* __restrict t_di = b.t_drho.data();
  Real* __restrict t_dj = b.t_drho_j.data();
  Real* __restrict t_f0 = b.t_a[0].data();
  Real* __restrict t_f1 = b.t_a[1].data();
  Real* __restrict t_f2 = b.t_a[D - 1].data();
  Real* __restrict t_vr = b.t_vr.data();
  Real* __restrict t_xh = b.t_xh.data();
  const Real g0 = g[0], g1 = g[1], g2 = g[D - 1];
  Real big = 0;
#pragma omp simd reduction(max : big)
  for (std::size_t k = 0; k < n; ++k) {
    const Real r2 = r2a[k];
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
    const Real xd = D == 3 ? x2[k] : 0.0;
    const Real vd = D == 3 ? v2[k] : 0.0;
    const Real gx0 = f * x0[k], gx1 = f * x1[k], gx2 = f * xd;
    const Real m_j = ma[k];
    const Real vg = v0[k] * gx0 + v1[k] * gx1 + (D == 3 ? vd * gx2 : 0.0);
    Real di = m_j * vg, dj = s.mass * vg;
    const Real inv_rho_j = ira[k];
    if constexpr (Diff != DensityDiffusion::None) {
      const bool both_fluid = s.fluid * fa[k] > 0;
      Real rho_h_ji = 0, rho_h_ij = 0;
      if constexpr (Diff == DensityDiffusion::Fourtakas) {
        // Series branch of pair::hydrostatic_density_difference for x_ji and x_ij = -x_ji;
        // |x| >= the series limit is fixed up by the caller.
        const Real g_dot_xji = -(g0 * x0[k] + g1 * x1[k] + (D == 3 ? g2 * xd : 0.0));
        const Real xh = c.rho0_over_b * g_dot_xji;
        Real odd, even;
        c.series.parts(xh, odd, even);
        rho_h_ji = c.rho0 * (even + odd);
        rho_h_ij = c.rho0 * (even - odd);
        const Real xh_kept = both_fluid ? xh : 0.0;
        t_xh[k] = xh_kept;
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
    const Real vdotx = v0[k] * x0[k] + v1[k] * x1[k] + (D == 3 ? vd * xd : 0.0);
    Real l0 = 0, l1 = 0, l2 = 0;
    if constexpr (Laminar) {
      const Real lf = 4.0 * c.nu * (f * r2) * inv_r2_eta2 * inv_db;
      l0 = lf * v0[k];
      l1 = lf * v1[k];
      l2 = lf * vd;
    } else {
      const Real pi_ij = -c.alpha_c0_h * (vdotx * inv_r2_eta2) * inv_db;
      coef += vdotx < 0 ? pi_ij : 0.0;
    }
    t_di[k] = di;
    t_dj[k] = dj;
    t_f0[k] = l0 - coef * gx0;
    t_f1[k] = l1 - coef * gx1;
    if constexpr (D == 3)
      t_f2[k] = l2 - coef * gx2;
    t_vr[k] = std::abs(vdotx) * inv_r2_eta2;
  }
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
void fourtakas_fixup(const PairBuffer<D>& b, std::size_t n, const PassConstants c,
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

// The rows [row_lo, row_hi) of the list: filter (r^2 < 4h^2 of the listed pairs), gather,
// pair terms, then the sums for the row particle and the scattered sums for its neighbours.
template <int D, bool Cubic, bool Laminar, DensityDiffusion Diff>
KELP_SPH_CLONES long pair_once_rows(std::size_t row_lo, std::size_t row_hi,
                                    const NeighbourList<D>& list, const PassConstants c,
                                    const Vec<D> g, bool periodic, PairBuffer<D>& buf,
                                    SumView<D> out) {
  long kept = 0;
  const CellGrid<D>& grid = *list.grid;
  for (std::size_t i = row_lo; i < row_hi; ++i) {
    const std::size_t e0 = list.start[i], e1 = list.start[i + 1];
    if (e0 == e1)
      continue;
    buf.reserve(e1 - e0);
    const Real* xs = list.pos_flat.data();
    const CompactRecord<D>* rec = list.compact.data();
    Real xi[D];
    for (int a = 0; a < D; ++a)
      xi[a] = xs[D * i + static_cast<std::size_t>(a)];
    // 1. filter: x_ij, r^2 of the listed pairs, branch-free compaction of those within 2h
    std::size_t m = 0;
    std::size_t* jb = buf.j.data();
    Real* r2b = buf.r2.data();
    const std::uint32_t* nb = list.nbr.data();
    if (periodic) {
      Vec<D> xv;
      for (int a = 0; a < D; ++a)
        xv[a] = xi[a];
      for (std::size_t e = e0; e < e1; ++e) {
        const std::size_t j = nb[e];
        Vec<D> xj;
        for (int a = 0; a < D; ++a)
          xj[a] = xs[D * j + static_cast<std::size_t>(a)];
        const Vec<D> d = grid.displacement(xv, xj);
        for (int a = 0; a < D; ++a)
          buf.x[a][m] = d[a];
        jb[m] = j;
        r2b[m] = d.squaredNorm();
        m += r2b[m] < c.support2 ? 1 : 0;
      }
    } else {
      for (std::size_t e = e0; e < e1; ++e) {
        const std::size_t j = nb[e];
        Real r2 = 0;
        for (int a = 0; a < D; ++a) {
          const Real d = xi[a] - xs[D * j + static_cast<std::size_t>(a)];
          buf.x[a][m] = d;
          r2 += d * d;
        }
        jb[m] = j;
        r2b[m] = r2;
        m += r2 < c.support2 ? 1 : 0;
      }
    }
    if (m == 0)
      continue;
    kept += static_cast<long>(m);
    // 2. gather the kept neighbours' fields (single-precision records, widened to double)
    const CompactRecord<D>& pi = rec[i];
    Real v_row[D];
    for (int a = 0; a < D; ++a)
      v_row[a] = pi.v[a];
    for (std::size_t k = 0; k < m; ++k) {
      const CompactRecord<D>& pj = rec[jb[k]];
      for (int a = 0; a < D; ++a)
        buf.v[a][k] = v_row[a] - Real(pj.v[a]);
      buf.m[k] = pj.mass;
      buf.rho[k] = c.rho0 + Real(pj.rho_dev);
      buf.press[k] = pj.press;
      buf.inv_rho[k] = pj.inv_rho;
      buf.tensile[k] = pj.tensile;
      buf.fluid[k] = pj.fluid;
    }
    // 3. pair terms, then the sums: row particle in neighbour order, neighbours scattered
    const RowParticle s{
        c.rho0 + Real(pi.rho_dev), pi.press, pi.inv_rho, pi.tensile, pi.mass, pi.fluid};
    const bool big = pair_once_terms<D, Cubic, Laminar, Diff>(buf, m, c, g, s);
    Real ai[D] = {};
    Real di = 0, vi = 0;
    // The row's viscous maximum as its own reduction: inside the sums loop the select chains
    // every pair on the previous one (a ~7-cycle dependency per pair).
    const Real* __restrict t_vr = buf.t_vr.data();
#pragma omp simd reduction(max : vi)
    for (std::size_t k = 0; k < m; ++k)
      vi = std::max(vi, t_vr[k]);
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t j = jb[k];
      const Real mj = buf.m[k];
      for (int a = 0; a < D; ++a) {
        const Real fk = buf.t_a[a][k];
        ai[a] += mj * fk;
        out.acc(a, j) -= s.mass * fk;
      }
      di += buf.t_drho[k];
      out.drho(j) += buf.t_drho_j[k];
    }
    if constexpr (Diff == DensityDiffusion::Fourtakas) {
      if (big)
        fourtakas_fixup<D, Cubic>(buf, m, c, s, di, out);
    }
    for (int a = 0; a < D; ++a)
      out.acc(a, i) += ai[a];
    out.drho(i) += di;
    out.visc(i) = vi > out.visc(i) ? vi : out.visc(i);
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
  list.pos_flat.resize(static_cast<std::size_t>(D) * n);
  list.compact.resize(n);
  const Real rho0 = model.eos.rho0;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t k = 0; k < ns; ++k) {
    const std::size_t i = list.slot[k];
    const Real press = model.eos.pressure(p.rho[i]);
    const Real inv_rho = 1.0 / p.rho[i];
    out.press[i] = press;
    out.inv_rho[i] = inv_rho;
    out.tensile[i] = pair::tensile_coefficient(press, inv_rho);
    CompactRecord<D>& q = list.compact[static_cast<std::size_t>(k)];
    for (int a = 0; a < D; ++a) {
      list.pos_flat[static_cast<std::size_t>(D * k + a)] = p.pos[i][a];
      q.v[a] = static_cast<float>(p.vel[i][a]);
    }
    q.rho_dev = static_cast<float>(p.rho[i] - rho0);
    q.press = static_cast<float>(press);
    q.inv_rho = static_cast<float>(inv_rho);
    q.tensile = static_cast<float>(out.tensile[i]);
    q.mass = static_cast<float>(p.mass[i]);
    q.fluid = is_fluid(p.kind[i]) ? 1.0f : 0.0f;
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
    // Rows split by pair count (balanced; fixed for a given thread count).
    const std::size_t total = list.start[n];
    auto row_at = [&](std::size_t part) {
      const std::size_t target = total * part / static_cast<std::size_t>(nt);
      return static_cast<std::size_t>(
          std::lower_bound(list.start.begin(), list.start.end() - 1, target) - list.start.begin());
    };
    const std::size_t r0 = t == 0 ? 0 : row_at(t);
    const std::size_t r1 = t + 1 == static_cast<std::size_t>(nt) ? n : row_at(t + 1);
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
    PairBuffer<D> buf;
    buf.reserve(512);
    interactions += 2 * rows_fn(r0, r1, list, c, g, periodic, buf, view);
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
