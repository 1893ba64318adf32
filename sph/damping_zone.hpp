// Damping zone ("numerical beach"): a StepModifier that absorbs waves by reducing the fluid
// velocity progressively over a length, as DualSPHysics' damping zones do.
//
// After every step, for fluid particles with coordinate s = x[axis]:
//   xi = (s - start) / (end - start)    (end < start: a zone facing the other way)
//   f  = 0 for xi <= 0,  xi^2 for 0 < xi < 1,  1 for xi >= 1   (smooth start, full at end)
//   v *= max(0, 1 - dt * beta * f)
// so a particle that stays at f = 1 loses its velocity like exp(-beta t). Defaults: beta =
// 10 1/s (DualSPHysics' redumax); the zone should be 1-2 wavelengths long (docs/WAVES.md:
// reflection below 10 % for 1 wavelength at beta = 10 1/s in the reference flume).
#pragma once

#include "sph/simulation.hpp"

namespace kelp::sph {

struct DampingZoneSpec {
  Real start = 0;    // [m] coordinate where damping begins (f = 0)
  Real end = 1;      // [m] coordinate where it reaches full strength (f = 1), held beyond
  Real beta = 10.0;  // [1/s] damping rate at full strength
  int axis = 0;      // coordinate axis the zone runs along (0 = x)
};

template <int D>
class DampingZone : public StepModifier<D> {
 public:
  // Throws std::invalid_argument for start == end, beta < 0 or an axis outside [0, D).
  explicit DampingZone(const DampingZoneSpec& spec);

  // f(s) in [0, 1] at coordinate s.
  Real factor(Real s) const;
  void after_step(Real t_new, Real dt, ParticleSet<D>& p) override;
  const DampingZoneSpec& spec() const { return spec_; }

 private:
  DampingZoneSpec spec_;
};

}  // namespace kelp::sph
