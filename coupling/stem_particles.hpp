// Stem boundary particles: a cylinder of DBC particles generated from a stem's chain model,
// each particle assigned to one segment and stored in that segment's body frame, so that the
// coupling can move it rigidly with its segment (docs/COUPLING.md).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "common/option_words.hpp"
#include "multibody/chain_model.hpp"
#include "sph/particles.hpp"

namespace kelp::coupling {

// How the cross-section is filled: every ring (a solid cylinder), or only the outer rings
// (a shell; the tip cap stays solid over as many layers as the shell has rings).
enum class StemFill { Solid, Shell };
constexpr std::array<OptionWord<StemFill>, 2> option_words(StemFill) {
  return {{{StemFill::Solid, "filled"}, {StemFill::Shell, "shell"}}};
}

// Where the particles of a cross-section sit.
enum class StemLattice {
  // The fluid's lattice (k + 1/2) dp in the section plane, relative to the stem axis: the
  // points within the envelope radius. With the axis on a lattice corner (x = k dp) the stem
  // at rest occupies exactly the fluid lattice points it displaces, so the fluid and the
  // stem together form one complete lattice (no gap, no overlap, the kernel sums stay
  // consistent), and the section is symmetric under the lattice's quarter turns. The section
  // realised is n dp^2 (a staircase circle). The default.
  Cartesian,
  // Concentric rings (see StemGeometry): the cells tile the circle, area pi R^2 exactly, but
  // they do not match the fluid lattice: a gap of up to dp/2 around the stem, and sections
  // with 3 particles per ring are not symmetric (a spurious side force at D ~ 2 dp).
  Cylindrical,
};
constexpr std::array<OptionWord<StemLattice>, 2> option_words(StemLattice) {
  return {{{StemLattice::Cartesian, "cartesian"}, {StemLattice::Cylindrical, "cylindrical"}}};
}

struct StemParticleOptions {
  double dp = 0.0;  // [m] particle spacing (the fluid's dp)
  // [m] diameter of the surface the fluid sees. 0: the structural diameter D. Thin stems
  // (D < 2 dp) need an envelope, e.g. envelope_diameter(D, dp) = max(D, 2 dp); the chain's
  // EI and mass stay those of the structural section, the buoyancy is that of the envelope.
  double envelope_diameter = 0.0;
  StemLattice lattice = StemLattice::Cartesian;
  StemFill fill = StemFill::Solid;
  int shell_rings = 3;  // rings (Cartesian: layers of dp) kept by StemFill::Shell (>= 1)
};

// The default envelope of a coupled stem: max(D, 2 dp), at least two particles across.
double envelope_diameter(double structural_diameter, double dp);

struct StemParticle {
  int segment = 0;                                 // owning segment
  Eigen::Vector3d body = Eigen::Vector3d::Zero();  // position in the segment's body frame [m]
  double volume = 0.0;                             // [m^3] (cylindrical-lattice cell)
};

// Particles in the stem's own frame: n_z = round(L/dp) layers at s = (k + 1/2) L/n_z along
// the axis, each layer owned by the segment that contains s. In a layer:
// - Cartesian: the points ((i + 1/2) dp, (k + 1/2) dp) with radius < R, cell dp^2 dz;
// - Cylindrical: n_r = max(1, round(R/dp)) rings of radius (i + 1/2) R/n_r holding
//   round(2 pi r_i / dr) particles each (alternate layers rotated by half a spacing); the
//   cells tile the cylinder exactly (volumes sum to pi R^2 L for any dp).
struct StemGeometry {
  std::vector<StemParticle> particles;
  double diameter = 0.0;       // [m] the surface the fluid sees (envelope or D)
  double length = 0.0;         // [m]
  double layer_spacing = 0.0;  // [m]
  int layers = 0;
  int rings = 0;
  double nominal_area() const;  // pi diameter^2 / 4 [m^2]
  double volume() const;        // sum of the particle volumes [m^3]
  // Section the particles realise, volume() / length [m^2]: n dp^2 on the Cartesian lattice,
  // pi diameter^2 / 4 on the cylindrical one. The fluid's pressure acts on this section.
  double section_area() const { return volume() / length; }
};

// Throws std::invalid_argument naming the option, its value and what is allowed.
StemGeometry make_stem_geometry(const mb::ChainModel& model, const StemParticleOptions& options);

// World position of a particle in a chain state: x = r_j + R(q_j) x_body.
Eigen::Vector3d world_position(const mb::ChainState& state, const StemParticle& particle);
// Rigid-body velocity of that point: v_j + omega_j x (x - r_j).
Eigen::Vector3d world_velocity(const mb::ChainState& state, const StemParticle& particle);

// Removes the fluid particles whose centre lies within `clearance` of the stem's solid
// (radius diameter/2 around each segment's axis, from the base to the tip) in `state`;
// the other particles keep their order and get ids 0..n-1 again (call before adding the
// stem). Returns the number removed.
std::size_t remove_fluid_inside(sph::ParticleSet<3>& p, const StemGeometry& geometry,
                                const mb::ChainModel& model, const mb::ChainState& state,
                                double clearance);

// Appends the stem's particles as MovingBoundary of `group` at their positions and
// velocities in `state`, mass rho0 * volume, density rho0. Returns the id of the first one
// (ids are consecutive, in the order of geometry.particles).
std::int64_t add_stem_particles(sph::ParticleSet<3>& p, const StemGeometry& geometry,
                                const mb::ChainState& state, int group, double rho0);

}  // namespace kelp::coupling
