// Variable time step from the CFL condition (DualSPHysics criteria) and the limiting criterion.
#pragma once

#include <cstddef>

#include "sph/interaction.hpp"

namespace kelp::sph {

enum class DtCriterion { Force, ViscousAcoustic, LaminarViscosity };
const char* to_string(DtCriterion c);

struct DtChoice {
  Real dt = 0;  // [s] cfl * min(criteria)
  DtCriterion limit = DtCriterion::ViscousAcoustic;
  std::size_t slot = 0;  // particle that sets the limiting criterion
  Real dt_force = 0;     // min_i sqrt(h / |a_i|)
  Real dt_cv = 0;        // h / (c_max + h max_i visc_i)
  Real dt_laminar = 0;   // 0.125 h^2 / nu (laminar only; +inf otherwise)
};

// dt_f = min_i sqrt(h/|a_i|), dt_cv = h/(c_max + h max_ij |v_ij.x_ij|/(r^2+eta^2)) over fluid
// particles (c from the EOS), dt = cfl * min(dt_f, dt_cv[, 0.125 h^2/nu]).
template <int D>
DtChoice choose_dt(const ParticleSet<D>& p, const Rates<D>& r, const FluidModel<D>& model);

}  // namespace kelp::sph
