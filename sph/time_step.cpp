// Variable time step from the CFL condition: force, viscous/acoustic and laminar criteria.
#include "sph/time_step.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <omp.h>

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

namespace {

// The maxima of one range of particles, with the first slot that holds each.
struct Extremes {
  Real amax = 0, cmax = 0, vmax = 0;
  std::size_t ia = 0, ic = 0, iv = 0;
  bool nan_acc = false;  // a non-finite |a| (then ia is the first such slot)
};

template <int D>
Extremes extremes(const ParticleSet<D>& p, const Rates<D>& r, const FluidModel<D>& model,
                  std::size_t lo, std::size_t hi) {
  Extremes e;
  e.cmax = model.c0;
  for (std::size_t i = lo; i < hi; ++i) {
    if (r.visc_max[i] > e.vmax) {  // every particle: see Rates::visc_max
      e.vmax = r.visc_max[i];
      e.iv = i;
    }
    if (!is_fluid(p.kind[i]))
      continue;
    const Real a = r.acc[i].norm();
    if (std::isnan(a)) {
      if (!e.nan_acc)
        e.ia = i;
      e.nan_acc = true;
    } else if (!e.nan_acc && a > e.amax) {
      e.amax = a;
      e.ia = i;
    }
    const Real c = model.eos.sound_speed(p.rho[i]);
    if (c > e.cmax) {
      e.cmax = c;
      e.ic = i;
    }
  }
  return e;
}

}  // namespace

template <int D>
DtChoice choose_dt(const ParticleSet<D>& p, const Rates<D>& r, const FluidModel<D>& model) {
  const Real inf = std::numeric_limits<Real>::infinity();
  const Real h = model.h;
  // Per-thread maxima over contiguous ranges, combined in range order (first slot on ties):
  // the same choice as one serial scan, whatever the thread count.
  std::vector<Extremes> parts;
#pragma omp parallel
  {
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    parts.resize(nt);
    const std::size_t n = p.size();
    parts[t] = extremes(p, r, model, n * t / nt, n * (t + 1) / nt);
  }
  Extremes e = parts.front();
  for (std::size_t k = 1; k < parts.size(); ++k) {
    const Extremes& q = parts[k];
    if (q.vmax > e.vmax) {
      e.vmax = q.vmax;
      e.iv = q.iv;
    }
    if (q.nan_acc && !e.nan_acc) {
      e.nan_acc = true;
      e.ia = q.ia;
    } else if (!e.nan_acc && q.amax > e.amax) {
      e.amax = q.amax;
      e.ia = q.ia;
    }
    if (q.cmax > e.cmax) {
      e.cmax = q.cmax;
      e.ic = q.ic;
    }
  }
  const Real amax = e.nan_acc ? std::numeric_limits<Real>::quiet_NaN() : e.amax;
  const Real cmax = e.cmax, vmax = e.vmax;
  const std::size_t ia = e.ia, ic = e.ic, iv = e.iv;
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
