// Fluid options (defaults as in DualSPHysics) and the immutable model derived from them.
#pragma once

#include <cmath>
#include <optional>

#include "sph/kernel.hpp"
#include "sph/types.hpp"

namespace kelp::sph {

template <int D>
Vec<D> default_gravity() {
  Vec<D> g = Vec<D>::Zero();
  g[D - 1] = -9.81;
  return g;
}

// Sub-particle-scale turbulence model on top of the viscosity: None, or Sps (Dalrymple &
// Rogers 2006, DualSPHysics' Laminar+SPS; sph/sps.hpp).
enum class Turbulence { None, Sps };
constexpr std::array<OptionWord<Turbulence>, 2> option_words(Turbulence) {
  return {{{Turbulence::None, "none"}, {Turbulence::Sps, "sps"}}};
}

// What the user chooses. SI units throughout.
template <int D>
struct FluidOptions {
  Real dp = 0.01;  // [m] initial particle spacing
  Kernel kernel = Kernel::Wendland;
  Real coefh = 1.0;                       // h = coefh * sqrt(D) * dp
  Real rho0 = 1000.0;                     // [kg/m^3] reference density
  Real gamma = 7.0;                       // Tait exponent
  Real coefsound = 20.0;                  // c0 = coefsound * sqrt(|g| h_swl) unless c0 is given
  Real h_swl = 0.0;                       // [m] still-water depth (needed unless c0 is given)
  std::optional<Real> c0;                 // [m/s] reference speed of sound (overrides coefsound)
  Vec<D> gravity = default_gravity<D>();  // [m/s^2]
  DensityDiffusion diffusion = DensityDiffusion::Fourtakas;
  Real delta = 0.1;  // density diffusion coefficient
  Viscosity viscosity = Viscosity::Artificial;
  Real alpha = 0.01;  // artificial viscosity coefficient
  Real nu = 1.0e-6;   // [m^2/s] kinematic viscosity (Viscosity::Laminar)
  // Sps: eddy viscosity nu_t = (C_s dp)^2 |S| and the SPS stress added after the interaction
  // pass (sph/sps.hpp), with either viscosity (DualSPHysics pairs it with laminar).
  Turbulence turbulence = Turbulence::None;
  TimeScheme scheme = TimeScheme::Symplectic;
  int verlet_euler_every = 40;  // Verlet: every n-th step is an Euler step
  Real cfl = 0.2;               // CFL number
  // Delta t floor: the run throws when dt < dt_floor_fraction * cfl * h / c0 (the acoustic
  // step of fluid at rest), or below dt_min if that is larger.
  Real dt_floor_fraction = 1.0e-3;
  Real dt_min = 0.0;      // [s] absolute floor
  int reorder_every = 1;  // reorder particles by cell every n steps
  // Dbc or Mdbc (sph/mdbc.hpp; boundary particles need ghost offsets, ParticleSet::ghost).
  BoundaryMethod boundary = BoundaryMethod::Dbc;
  // Interaction pass (sph/interaction.hpp). false (default): each pair is evaluated once from a
  // neighbour list reused over several steps, with per-thread sums: results depend on the
  // thread count at round-off level only. true: each particle sums its own pairs in a fixed
  // order (every pair evaluated from both sides, candidates from the cell grid): bitwise
  // identical for any thread count, about 2x slower.
  bool deterministic = false;
  // Skin of the neighbour list, as a fraction of the support radius 2h: the list holds pairs
  // within 2h (1 + neighbour_skin) and is rebuilt (and the particles reordered by cell) when a
  // particle has moved more than half the skin since the last build. 0: rebuilt every
  // evaluation. The pairs summed are those within 2h either way.
  Real neighbour_skin = 0.1;
  // Fluid leaving the domain on a non-periodic axis (sph/types.hpp Outflow). With Remove the
  // run stops once the removed mass exceeds max_removed_fraction of the initial fluid mass.
  Outflow outflow = Outflow::Stop;
  Real max_removed_fraction = 0.01;  // [-]
};

// Tait equation of state p = B ((rho/rho0)^gamma - 1), B = c0^2 rho0 / gamma.
struct TaitEos {
  Real rho0;
  Real gamma;
  Real c0;
  Real b;

  Real pressure(Real rho) const {
    const Real r = rho / rho0;
    if (gamma == 7.0) {  // the default: multiplications instead of pow
      const Real r2 = r * r;
      return b * (r2 * r2 * r2 * r - 1.0);
    }
    return b * (std::pow(r, gamma) - 1.0);
  }
  // c = c0 (rho/rho0)^((gamma-1)/2) = (dp/drho)^(1/2)
  Real sound_speed(Real rho) const {
    const Real r = rho / rho0;
    if (gamma == 7.0)
      return c0 * r * r * r;
    return c0 * std::pow(r, 0.5 * (gamma - 1.0));
  }
  // Density at which the EOS gives the pressure p.
  Real density(Real p) const { return rho0 * std::pow(1.0 + p / b, 1.0 / gamma); }
};

// Everything fixed for a run: options plus derived constants.
template <int D>
struct FluidModel {
  FluidOptions<D> opt;
  Real h = 0;   // [m] smoothing length
  Real c0 = 0;  // [m/s]
  TaitEos eos{};
  Real eta2 = 0;                                  // 0.01 h^2, regularises 1/r^2
  Real dt_floor = 0;                              // [s]
  KernelFunction<D> kernel{Kernel::Wendland, 1};  // replaced by make_fluid_model
};

// Validates the options (std::invalid_argument naming the option) and derives the model.
template <int D>
FluidModel<D> make_fluid_model(const FluidOptions<D>& opt);

}  // namespace kelp::sph
