// In-run gauges of the SPH fluid: velocity and pressure at a point and the free-surface elevation
// on a vertical line, by kernel interpolation over the fluid particles (the run's recorder that
// writes them is app/gauge_recorder.hpp). Definitions: docs/SPH.md, "Gauges".
#pragma once

#include <array>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/field_sampler.hpp"
#include "sph/model.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"

namespace kelp::sph {

enum class GaugeQuantity { Velocity, Pressure, Elevation };

// "velocity", "pressure", "elevation" (the words of the case file).
constexpr std::array<OptionWord<GaugeQuantity>, 3> option_words(GaugeQuantity) {
  return {{{GaugeQuantity::Velocity, "velocity"},
           {GaugeQuantity::Pressure, "pressure"},
           {GaugeQuantity::Elevation, "elevation"}}};
}

// One gauge. 2D: point = (x, z), the last axis is vertical in both dimensions.
template <int D>
struct GaugeSpec {
  std::string name;  // used in the CSV file name gauge_<name>.csv
  GaugeQuantity quantity = GaugeQuantity::Pressure;
  Vec<D> point = Vec<D>::Zero();  // [m]; Elevation: only the horizontal coordinates are used
  Real interval = 0;              // [s] between samples; 0: after every time step
};

// Kernel interpolation over the fluid particles of a bound ParticleSet, by a FieldSampler
// (sph/field_sampler.hpp: the fluid fraction S, Shepard-normalised velocity and pressure, the
// free-surface elevation where S crosses 1/2 on the vertical, spray above it ignored) with the
// particles' volumes V_j = m_j / rho_j and Tait EOS pressures.
// Boundary particles are not summed, so within 2h of a wall S is short of the fluid beyond
// the wall and the elevation reads low: place elevation gauges >= 2h from walls. Where no fluid
// particle is within 2h (S = 0) velocity and pressure are NaN; elevation is NaN when the line meets
// no fluid, and the top of the domain when the fluid reaches it. Periodic axes use the nearest
// image.
template <int D>
class GaugeSampler {
 public:
  GaugeSampler(const FluidModel<D>& model, const Domain<D>& domain);

  // Bins p's fluid particles on the current positions and computes their volumes and EOS
  // pressures. Keeps a pointer to p: rebind after p changes.
  void bind(const ParticleSet<D>& p);

  Vec<D> velocity(const Vec<D>& x) const;
  Real pressure(const Vec<D>& x) const;
  Real elevation(const Vec<D>& x) const;
  Real fluid_fraction(const Vec<D>& x) const;  // S(x)

  const ParticleSet<D>* bound() const { return p_; }

 private:
  const FieldSampler<D>& field() const;

  FluidModel<D> model_;
  FieldSampler<D> field_;
  const ParticleSet<D>* p_ = nullptr;
};

}  // namespace kelp::sph
