// Damping zone: progressive velocity reduction of fluid particles (see damping_zone.hpp).
#include "sph/damping_zone.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace kelp::sph {

template <int D>
DampingZone<D>::DampingZone(const DampingZoneSpec& spec) : spec_(spec) {
  if (!(spec.end != spec.start)) {
    throw std::invalid_argument("damping zone: start and end must differ (both " +
                                std::to_string(spec.start) + " m)");
  }
  if (!(spec.beta >= 0)) {
    throw std::invalid_argument("damping zone: beta must be >= 0 1/s (got " +
                                std::to_string(spec.beta) + ")");
  }
  if (spec.axis < 0 || spec.axis >= D) {
    throw std::invalid_argument("damping zone: axis must be in [0, " + std::to_string(D) +
                                ") (got " + std::to_string(spec.axis) + ")");
  }
}

template <int D>
Real DampingZone<D>::factor(Real s) const {
  const Real xi = (s - spec_.start) / (spec_.end - spec_.start);
  if (xi <= 0)
    return 0;
  if (xi >= 1)
    return 1;
  return xi * xi;
}

template <int D>
void DampingZone<D>::after_step(Real, Real dt, ParticleSet<D>& p) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (!is_fluid(p.kind[i]))
      continue;
    const Real f = factor(p.pos[i][spec_.axis]);
    if (f > 0)
      p.vel[i] *= std::max(Real(0), 1 - dt * spec_.beta * f);
  }
}

template class DampingZone<2>;
template class DampingZone<3>;

}  // namespace kelp::sph
