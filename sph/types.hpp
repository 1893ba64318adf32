// Basic types of the SPH solver: the scalar/vector aliases and the option enums (named by words).
#pragma once

#include <cstdint>

#include <Eigen/Core>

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

const char* to_string(Kernel k);
const char* to_string(DensityDiffusion d);
const char* to_string(Viscosity v);
const char* to_string(TimeScheme s);
const char* to_string(BoundaryMethod b);
const char* to_string(ParticleKind k);
// "stop", "remove" (the words of the case file).
const char* to_string(Outflow o);
// The Outflow named `word`; false when none is.
bool outflow_from_word(const char* word, Outflow& out);

}  // namespace kelp::sph
