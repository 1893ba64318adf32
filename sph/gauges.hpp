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

// Kernel interpolation over the fluid particles of a bound ParticleSet.
//   S(x)          = sum_j V_j W(x - x_j)                     (fluid fraction; V_j = m_j / rho_j)
//   velocity(x)   = sum_j V_j v_j W(x - x_j) / S(x)          (Shepard-normalised)
//   pressure(x)   = sum_j V_j p_j W(x - x_j) / S(x),  p_j = Tait EOS of rho_j
//   elevation(x)  = the free-surface height z_s on the vertical line through x's horizontal
//                   position: starting at the bottom of the domain, z rises in steps of dp/4
//                   until S >= 1/2 (the water column is reached), then on until S < 1/2; z_s
//                   is that crossing of S = 1/2, refined by bisection to 1e-6 dp. Spray or
//                   droplets detached above the first surface are ignored (DualSPHysics'
//                   GaugeSwl reads the same way, from its point0 upward).
// Boundary particles are not summed, so within 2h of a wall S is short of the fluid beyond
// the wall and the elevation reads low: place elevation gauges >= 2h from walls. Where no fluid
// particle is within 2h (S = 0) velocity and pressure are NaN; elevation is NaN when the line meets
// no fluid, and the top of the domain when the fluid reaches it. Periodic axes use the nearest
// image.
template <int D>
class GaugeSampler {
 public:
  GaugeSampler(const FluidModel<D>& model, const Domain<D>& domain);

  // Bins p's fluid particles on the current positions (own cell grid of 2h cells) and computes
  // their volumes and EOS pressures. Keeps a pointer to p: rebind after p changes.
  void bind(const ParticleSet<D>& p);

  Vec<D> velocity(const Vec<D>& x) const;
  Real pressure(const Vec<D>& x) const;
  Real elevation(const Vec<D>& x) const;
  Real fluid_fraction(const Vec<D>& x) const;  // S(x)

  const ParticleSet<D>* bound() const { return p_; }

 private:
  // Calls f(k, w) for every bound fluid particle k (index into the packed arrays) within 2h
  // of x, w = W(|x - x_k|).
  template <class F>
  void for_each_near(const Vec<D>& x, F&& f) const;
  Vec<D> nearest_image(const Vec<D>& d) const;

  FluidModel<D> model_;
  Domain<D> domain_;
  std::array<int, D> ncell_{};
  Vec<D> csize_;
  Vec<D> length_;
  const ParticleSet<D>* p_ = nullptr;
  std::vector<std::size_t> start_;  // cell -> first packed index, size ncells + 1
  std::vector<Vec<D>> pos_;         // packed fluid data in cell order
  std::vector<Vec<D>> vel_;
  std::vector<Real> vol_;
  std::vector<Real> press_;
};

}  // namespace kelp::sph
