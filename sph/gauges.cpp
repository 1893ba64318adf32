// Gauges: the fluid particles of a set handed to a FieldSampler (velocity, pressure, fluid
// fraction, free surface).
#include "sph/gauges.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kelp::sph {

// --- sampler -------------------------------------------------------------------------------

template <int D>
GaugeSampler<D>::GaugeSampler(const FluidModel<D>& model, const Domain<D>& domain)
    : model_(model), field_(model.kernel, model.opt.dp, domain) {}

template <int D>
void GaugeSampler<D>::bind(const ParticleSet<D>& p) {
  std::vector<Vec<D>> pos, vel;
  std::vector<Real> vol, press;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_fluid(p.kind[i]))
      continue;
    pos.push_back(p.pos[i]);
    vel.push_back(p.vel[i]);
    vol.push_back(p.mass[i] / p.rho[i]);
    press.push_back(model_.eos.pressure(p.rho[i]));
  }
  field_.bind(std::move(pos), std::move(vel), std::move(vol), std::move(press));
  p_ = &p;
}

template <int D>
const FieldSampler<D>& GaugeSampler<D>::field() const {
  if (p_ == nullptr)
    throw std::logic_error("GaugeSampler: bind() a particle set before sampling");
  return field_;
}

template <int D>
Real GaugeSampler<D>::fluid_fraction(const Vec<D>& x) const {
  return field().fluid_fraction(x);
}

template <int D>
Vec<D> GaugeSampler<D>::velocity(const Vec<D>& x) const {
  return field().velocity(x);
}

template <int D>
Real GaugeSampler<D>::pressure(const Vec<D>& x) const {
  return field().pressure(x);
}

template <int D>
Real GaugeSampler<D>::elevation(const Vec<D>& x) const {
  return field().elevation(x);
}

template class GaugeSampler<2>;
template class GaugeSampler<3>;

}  // namespace kelp::sph
