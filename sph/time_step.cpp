// Variable time step from the CFL condition: force, viscous/acoustic and laminar criteria.
#include "sph/time_step.hpp"

#include <cmath>
#include <limits>

namespace kelp::sph {

const char* to_string(DtCriterion c) {
  switch (c) {
    case DtCriterion::Force:
      return "force criterion sqrt(h/|a|)";
    case DtCriterion::ViscousAcoustic:
      return "viscous/acoustic criterion h/(c_max + h max|v.x|/(r^2+eta^2))";
    case DtCriterion::LaminarViscosity:
      return "laminar viscosity criterion 0.125 h^2/nu";
  }
  return "?";
}

template <int D>
DtChoice choose_dt(const ParticleSet<D>& p, const Rates<D>& r, const FluidModel<D>& model) {
  const Real inf = std::numeric_limits<Real>::infinity();
  const Real h = model.h;
  Real amax = 0, cmax = model.c0, vmax = 0;
  std::size_t ia = 0, ic = 0, iv = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (r.visc_max[i] > vmax) {  // every particle: see Rates::visc_max
      vmax = r.visc_max[i];
      iv = i;
    }
    if (!is_fluid(p.kind[i]))
      continue;
    const Real a = r.acc[i].norm();
    if (a > amax || std::isnan(a)) {
      amax = a;
      ia = i;
    }
    const Real c = model.eos.sound_speed(p.rho[i]);
    if (c > cmax) {
      cmax = c;
      ic = i;
    }
  }
  DtChoice d;
  d.dt_force = amax > 0 ? std::sqrt(h / amax) : inf;
  if (std::isnan(amax))
    d.dt_force = std::numeric_limits<Real>::quiet_NaN();
  d.dt_cv = h / (cmax + h * vmax);
  d.dt_laminar = (model.opt.viscosity == Viscosity::Laminar && model.opt.nu > 0)
                     ? 0.125 * h * h / model.opt.nu
                     : inf;
  Real best = d.dt_cv;
  d.limit = DtCriterion::ViscousAcoustic;
  d.slot = h * vmax > cmax - model.c0 ? iv : ic;
  if (!(d.dt_force >= best)) {  // also taken when NaN
    best = d.dt_force;
    d.limit = DtCriterion::Force;
    d.slot = ia;
  }
  if (d.dt_laminar < best) {
    best = d.dt_laminar;
    d.limit = DtCriterion::LaminarViscosity;
    d.slot = 0;
  }
  d.dt = model.opt.cfl * best;
  return d;
}

template DtChoice choose_dt<2>(const ParticleSet<2>&, const Rates<2>&, const FluidModel<2>&);
template DtChoice choose_dt<3>(const ParticleSet<3>&, const Rates<3>&, const FluidModel<3>&);

}  // namespace kelp::sph
