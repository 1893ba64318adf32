// The particle-interaction pass (OpenMP over particles; full neighbour loops, no atomics).
#include "sph/interaction.hpp"

#include <cstddef>

#include "sph/pair_terms.hpp"

namespace kelp::sph {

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

#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < ns; ++i) {
    out.press[i] = model.eos.pressure(p.rho[i]);
    out.inv_rho[i] = 1.0 / p.rho[i];
    out.tensile[i] = pair::tensile_coefficient(out.press[i], out.inv_rho[i]);
  }

  const auto& opt = model.opt;
  const KernelFunction<D>& kernel = model.kernel;
  const Real h = model.h;
  const Real support2 = 4.0 * h * h;
  const Real eta2 = model.eta2;
  const Real delta_h_c0 = opt.delta * h * model.c0;
  const Real alpha_c0_h = opt.alpha * model.c0 * h;
  const Real inv_gamma = 1.0 / model.eos.gamma;
  const Real rho0 = model.eos.rho0;
  const Real b = model.eos.b;
  const bool diffusion = opt.diffusion != DensityDiffusion::None;
  const bool fourtakas = opt.diffusion == DensityDiffusion::Fourtakas;
  const bool laminar = opt.viscosity == Viscosity::Laminar;
  const Vec<D> g = opt.gravity;
  const bool cubic = opt.kernel == Kernel::CubicSpline;
  const Real inv_wdp = 1.0 / kernel.w(opt.dp);
  long interactions = 0;

#pragma omp parallel for schedule(static) reduction(+ : interactions)
  for (std::ptrdiff_t ii = 0; ii < ns; ++ii) {
    const std::size_t i = static_cast<std::size_t>(ii);
    const bool fluid_i = is_fluid(p.kind[i]);
    const Vec<D>& vi = p.vel[i];
    const Real rho_i = p.rho[i];
    const Real p_i = out.press[i];
    const Real inv_rho_i = out.inv_rho[i];
    const Real tensile_i = out.tensile[i];
    Vec<D> acc = Vec<D>::Zero();
    Real drho = 0;
    Real visc = 0;
    long count = 0;
    grid.for_each_candidate(i, p.pos, [&](std::size_t j, const Vec<D>& x_ij, Real r2) {
      if (r2 >= support2 || j == i) {
        return;
      }
      const bool fluid_j = is_fluid(p.kind[j]);
      if (!fluid_i && !fluid_j) {
        return;  // DBC: boundary particles only see fluid
      }
      ++count;
      const Real r = std::sqrt(r2);
      const Real f = kernel.grad_factor(r);
      const Vec<D> grad_w = f * x_ij;
      const Vec<D> v_ij = vi - p.vel[j];
      const Real m_j = p.mass[j];
      drho += pair::continuity<D>(m_j, v_ij, grad_w);
      if (!fluid_i) {
        return;
      }
      const Real rho_j = p.rho[j];
      const Real inv_rho_j = out.inv_rho[j];
      const Real inv_r2_eta2 = 1.0 / (r2 + eta2);
      if (diffusion && fluid_j) {
        const Real rho_h =
            fourtakas ? pair::hydrostatic_density_difference(rho0, b, inv_gamma, -g.dot(x_ij))
                      : 0.0;
        drho += pair::density_diffusion(delta_h_c0, rho_i, rho_j, rho_h, m_j * inv_rho_j, -f * r2,
                                        inv_r2_eta2);
      }
      Real factor = pair::pressure_factor(m_j, p_i, out.press[j], inv_rho_i, inv_rho_j);
      if (cubic) {
        factor -= m_j * pair::cubic_tensile_term(kernel.w(r) * inv_wdp, tensile_i, out.tensile[j]);
      }
      const Real vdotx = v_ij.dot(x_ij);
      if (laminar) {
        acc +=
            pair::laminar_viscosity_factor(m_j, opt.nu, f * r2, rho_i, rho_j, inv_r2_eta2) * v_ij;
      } else {
        factor +=
            pair::artificial_viscosity_factor(m_j, alpha_c0_h, vdotx, inv_r2_eta2, rho_i, rho_j);
      }
      acc += factor * grad_w;
      const Real vr = std::abs(vdotx) * inv_r2_eta2;
      if (vr > visc) {
        visc = vr;
      }
    });
    if (fluid_i) {
      out.acc[i] = acc + g;
      out.visc_max[i] = visc;
    }
    out.drho[i] = drho;
    interactions += count;
  }
  out.interactions = interactions;
}

template void compute_rates<2>(const ParticleSet<2>&, const CellGrid<2>&, const FluidModel<2>&,
                               Rates<2>&);
template void compute_rates<3>(const ParticleSet<3>&, const CellGrid<3>&, const FluidModel<3>&,
                               Rates<3>&);

}  // namespace kelp::sph
