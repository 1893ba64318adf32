// The wave window's target wave and relaxation zones (see wave_window.hpp).
#include "sph/wave_window.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kelp::sph {

namespace {
// Jacobsen et al. (2012)'s exponent of the relaxation weight.
constexpr Real kJacobsenExponent = 3.5;
const Real kEMinusOne = std::exp(Real(1)) - 1;
}  // namespace

double WindowWave::eta(double x, double t) const {
  if (order_ == WindowWaveOrder::Second)
    return wave_.eta(x, t);
  return 0.5 * wave_.height() * std::cos(wave_.phase(x, t));
}

double WindowWave::u(double x, double z, double t) const {
  if (order_ == WindowWaveOrder::Second)
    return wave_.u(x, z, t);
  return wave_.u_amplitude(z) * std::cos(wave_.phase(x, t));
}

double WindowWave::w(double x, double z, double t) const {
  if (order_ == WindowWaveOrder::Second)
    return wave_.w(x, z, t);
  const double k = wave_.k(), h = wave_.depth();
  return 0.5 * wave_.height() * wave_.omega() * std::sinh(k * z) / std::sinh(k * h) *
         std::sin(wave_.phase(x, t));
}

double WindowWave::pressure(double x, double z, double t, double rho0, double g) const {
  const double k = wave_.k(), h = wave_.depth();
  const double eta1 = 0.5 * wave_.height() * std::cos(wave_.phase(x, t));
  const double p = rho0 * g * ((h - z) + eta1 * std::cosh(k * std::min(z, h)) / std::cosh(k * h));
  return std::max(0.0, p);
}

double WindowWave::piston_flux(double x, double t) const {
  return 0.5 * wave_.height() * wave_.omega() / wave_.k() * std::cos(wave_.phase(x, t));
}

double WindowWave::piston_volume(double x, double t) const {
  return 0.5 * wave_.height() / wave_.k() *
         (std::sin(wave_.phase(x, 0.0)) - std::sin(wave_.phase(x, t)));
}

std::pair<double, double> WindowWave::piston_travel(double x) const {
  const double a = 0.5 * wave_.height() / (wave_.k() * wave_.depth());
  const double s0 = std::sin(wave_.phase(x, 0.0));
  return {a * (s0 - 1), a * (s0 + 1)};
}

double WindowWave::highest_crest(double /*x0*/, double /*x1*/) const {
  double crest = 0;
  const int samples = 256;
  for (int k = 0; k < samples; ++k)
    crest = std::max(crest, eta(wave_.wavelength() * k / samples, 0.0));
  return crest;
}

double WindowPistonMotion::displacement(double t) const {
  return target_->piston_volume(x_face_, t) / target_->depth();
}

double WindowPistonMotion::velocity(double t) const {
  return target_->piston_flux(x_face_, t) / target_->depth();
}

std::pair<double, double> WindowPistonMotion::travel() const {
  return target_->piston_travel(x_face_);
}

Real jacobsen_weight(Real xi) {
  if (xi <= 0)
    return 0;
  if (xi >= 1)
    return 1;
  return (std::exp(std::pow(xi, kJacobsenExponent)) - 1) / kEMinusOne;
}

template <int D>
RelaxationZones<D>::RelaxationZones(const RelaxationZonesSpec& spec,
                                    std::shared_ptr<const WindowTarget> target, const TaitEos& eos,
                                    Real g)
    : spec_(spec), target_(std::move(target)), eos_(eos), g_(g) {
  if (!(spec.zone > 0)) {
    throw std::invalid_argument("relaxation zones: the zone length must be > 0 m (got " +
                                std::to_string(spec.zone) + ")");
  }
  if (!(2 * spec.zone < spec.end - spec.start)) {
    throw std::invalid_argument("relaxation zones: two zones of " + std::to_string(spec.zone) +
                                " m do not fit in the window of " +
                                std::to_string(spec.end - spec.start) + " m");
  }
  if (!(spec.rate >= 0)) {
    throw std::invalid_argument("relaxation zones: the rate must be >= 0 1/s (got " +
                                std::to_string(spec.rate) + ")");
  }
}

template <int D>
Real RelaxationZones<D>::weight(Real x) const {
  const Real length = spec_.end - spec_.start;
  Real from_start = x - spec_.start, from_end = spec_.end - x;
  if (spec_.periodic) {  // distance to the seam, either way round
    from_start = std::fmod(std::fmod(from_start, length) + length, length);
    from_end = length - from_start;
  }
  const Real inside = std::min(from_start, from_end);  // distance from the nearer end
  return jacobsen_weight((spec_.zone - inside) / spec_.zone);
}

template <int D>
void RelaxationZones<D>::after_step(Real t_new, Real dt, ParticleSet<D>& p) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    if (!is_fluid(p.kind[i]))
      continue;
    const Real x = p.pos[i][0];
    const Real w = weight(x);
    if (w <= 0)
      continue;
    const Real f = 1 - std::exp(-spec_.rate * dt * w);
    const Real z = p.pos[i][D - 1] - spec_.bed;
    Vec<D> target = Vec<D>::Zero();
    const auto [u, w_target] = target_->velocity(x, z, t_new);
    target[0] = static_cast<Real>(u);
    target[D - 1] = static_cast<Real>(w_target);
    p.vel[i] += f * (target - p.vel[i]);
    if (spec_.density) {
      const Real rho =
          eos_.density(static_cast<Real>(target_->pressure(x, z, t_new, eos_.rho0, g_)));
      p.rho[i] += f * (rho - p.rho[i]);
    }
  }
}

template class RelaxationZones<2>;
template class RelaxationZones<3>;

}  // namespace kelp::sph
