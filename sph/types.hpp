// Basic types of the SPH solver: the scalar/vector aliases and the option enums (named by words).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "common/option_words.hpp"

namespace kelp::sph {

// Scalar of particle fields. double today; the alias is the single place to change when
// float positions/fields become an optimisation.
using Real = double;

// Position/velocity of one particle in D = 2 or 3 dimensions (fixed size, no heap).
template <int D>
using Vec = Eigen::Matrix<Real, D, 1>;

enum class Kernel { Wendland, CubicSpline };
enum class DensityDiffusion { None, Molteni, Fourtakas };
enum class Viscosity { Artificial, Laminar };
enum class TimeScheme { Symplectic, Verlet };
// Boundary density: Dbc = continuity over fluid neighbours (Crespo et al. 2007); Mdbc =
// first-order extrapolation from a ghost node mirrored into the fluid (English et al. 2022).
enum class BoundaryMethod { Dbc, Mdbc };
// A fluid particle that leaves the domain on a non-periodic axis: Stop ends the run with a
// diagnosis; Remove takes it out of the simulation and counts it (as DualSPHysics does), up to
// a limit on the removed fraction of the fluid mass (FluidOptions::max_removed_fraction).
enum class Outflow { Stop, Remove };

// Fluid particles move by the momentum equation; boundary particles (DBC) only evolve their
// density. Fixed boundaries stay where they are; moving ones follow an imposed motion.
enum class ParticleKind : std::uint8_t { Fluid, FixedBoundary, MovingBoundary };

inline bool is_fluid(ParticleKind k) {
  return k == ParticleKind::Fluid;
}

// The case file's words of the options (common/option_words.hpp: word_of, value_of).
constexpr std::array<OptionWord<Kernel>, 2> option_words(Kernel) {
  return {{{Kernel::Wendland, "wendland"}, {Kernel::CubicSpline, "cubic_spline"}}};
}
constexpr std::array<OptionWord<DensityDiffusion>, 3> option_words(DensityDiffusion) {
  return {{{DensityDiffusion::Fourtakas, "fourtakas"},
           {DensityDiffusion::Molteni, "molteni"},
           {DensityDiffusion::None, "none"}}};
}
constexpr std::array<OptionWord<Viscosity>, 2> option_words(Viscosity) {
  return {{{Viscosity::Artificial, "artificial"}, {Viscosity::Laminar, "laminar"}}};
}
constexpr std::array<OptionWord<TimeScheme>, 2> option_words(TimeScheme) {
  return {{{TimeScheme::Symplectic, "symplectic"}, {TimeScheme::Verlet, "verlet"}}};
}
constexpr std::array<OptionWord<BoundaryMethod>, 2> option_words(BoundaryMethod) {
  return {{{BoundaryMethod::Dbc, "dbc"}, {BoundaryMethod::Mdbc, "mdbc"}}};
}

constexpr std::array<OptionWord<Outflow>, 2> option_words(Outflow) {
  return {{{Outflow::Stop, "stop"}, {Outflow::Remove, "remove"}}};
}

const char* to_string(ParticleKind k);

}  // namespace kelp::sph
