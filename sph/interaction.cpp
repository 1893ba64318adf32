// The particle-interaction pass (OpenMP over particles; full neighbour loops, no atomics).
//
// Positions and a packed per-particle record are first copied into cell order (slot s holds
// particle order()[s]). Then, per particle i, three tight loops instead of one branchy one:
//  1. filter: r^2 of each run of candidate slots of the stencil (contiguous, vectorised), then
//     a branch-free compaction of the slots within 2h into a small per-thread buffer;
//     boundary particles skip runs that hold no fluid;
//  2. gather: the kept neighbours' x_ij and fields (velocity, rho, p, 1/rho, tensile R, mass,
//     fluid flag) into structure-of-arrays buffers;
//  3. physics: the pair terms of sph/pair_terms.hpp, written branch-free (selects instead of
//     ifs) as an element-wise map that the compiler vectorises, then summed in neighbour
//     order.
// The summation order of each particle's sums is fixed by the code (candidate order), so
// results do not depend on the thread count.
#include "sph/interaction.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "sph/pair_terms.hpp"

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
  std::vector<Real> t_drho, t_vr, t_xh;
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
    for (auto* a :
         {&r2, &m, &rho, &press, &inv_rho, &tensile, &fluid, &t_drho, &t_vr, &t_xh, &cand})
      a->resize(n);
  }
};

// Constants of one evaluation.
struct PassConstants {
  Real support2, eta2, inv_h, alpha, inv_h2, inv_wdp;
  Real delta_h_c0, alpha_c0_h, inv_gamma, rho0, b, nu;
  Real rho0_over_b, taylor_c2, taylor_c3;  // Fourtakas: rho0/B, (a-1)/2, (a-2)/3 (a = 1/gamma)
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
        // Taylor branch of pair::hydrostatic_density_difference; |x| >= 0.01 is fixed up in 3b.
        const Real g_dot_xji = -(g0 * x0[k] + g1 * x1[k] + (D == 3 ? g2 * xd : 0.0));
        const Real xh = c.rho0_over_b * g_dot_xji;
        rho_h = c.rho0 * xh * c.inv_gamma * (1.0 + xh * c.taylor_c2 * (1.0 + xh * c.taylor_c3));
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
  for (std::size_t k = 0; k < n; ++k) {
    drho += t_drho[k];
    a0 += t_a0[k];
    a1 += t_a1[k];
    if constexpr (D == 3)
      a2 += t_a2[k];
    visc = t_vr[k] > visc ? t_vr[k] : visc;
    if constexpr (Diff == DensityDiffusion::Fourtakas)
      big = big || !(std::abs(t_xh[k]) < 0.01);
  }
  if constexpr (Diff == DensityDiffusion::Fourtakas) {
    if (big) {  // exact pow where the Taylor series is not accurate enough
      for (std::size_t k = 0; k < n; ++k) {
        const Real xh = t_xh[k];
        if (std::abs(xh) < 0.01)
          continue;
        const Real taylor =
            c.rho0 * xh * c.inv_gamma * (1.0 + xh * c.taylor_c2 * (1.0 + xh * c.taylor_c3));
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

}  // namespace

template <int D>
void compute_rates(const ParticleSet<D>& p, const CellGrid<D>& grid, const FluidModel<D>& model,
                   Rates<D>& out) {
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
  c.taylor_c2 = (c.inv_gamma - 1.0) * 0.5;
  c.taylor_c3 = (c.inv_gamma - 2.0) / 3.0;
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
      }
    }
  }
  out.interactions = interactions;
}

template void compute_rates<2>(const ParticleSet<2>&, const CellGrid<2>&, const FluidModel<2>&,
                               Rates<2>&);
template void compute_rates<3>(const ParticleSet<3>&, const CellGrid<3>&, const FluidModel<3>&,
                               Rates<3>&);

}  // namespace kelp::sph
