// Programmatic scene: a 3D tank of still water with one stem clamped upright at the centre of
// the bed, two-way coupled (the scene of xmlcases/hydrostatic_tank.xml, built in C++ for
// tests/coupling and bench/coupled_step.cpp).
#pragma once

#include <memory>

#include "coupling/stem_driver.hpp"
#include "coupling/stem_particles.hpp"
#include "multibody/chain_system.hpp"
#include "sph/simulation.hpp"

namespace kelp::coupling {

struct StemTankSpec {
  double width = 0.1;   // [m] inner width of the square tank (a multiple of 2 dp)
  double depth = 0.35;  // [m] still-water depth
  int wall_layers = 3;
  // A channel periodic in x and y instead of the walled tank: the same square of `width`
  // (then also the periodic length, >= 6h) over a bed of wall_layers layers, no side walls.
  bool periodic = false;
  // [m/s] initial velocity of every fluid particle (e.g. a uniform current in the periodic
  // channel); the stem and the boundaries start at rest.
  Eigen::Vector3d fluid_velocity = Eigen::Vector3d::Zero();
  // The stem held fixed (StemDriver::held): a fixed boundary cylinder of the same particles,
  // whose fluid force is logged as the coupled stem's (for comparisons with it).
  bool held_stem = false;
  mb::RodSpec rod;                // base and direction are set to the bed centre, +z
  StemParticleOptions particles;  // particles.dp is the fluid's dp
  sph::FluidOptions<3> fluid;     // dp and h_swl are set from particles.dp and depth
  mb::ChainOptions chain;
  StageCoupling stages = StageCoupling::CorrectorOnly;
  double clearance = 0.0;  // [m] fluid removed within this distance of the stem surface
  int stem_group = 1;
  // Tank walls as MovingBoundary particles held still (group wall_group), so that the fluid's
  // force on them is computed too (momentum bookkeeping); otherwise FixedBoundary.
  bool moving_walls = false;
  // Initial first-mode swing of the stem (mb::set_first_mode_velocity along +x) [m/s]; 0: rest.
  double initial_tip_speed = 0.0;
  int wall_group = 2;
  // Artificial added mass per segment, as a multiple of the fluid mass the envelope displaces
  // (rho0 A_section l), transverse to the segment; 0 switches it off (coupling/added_mass.hpp).
  double added_mass_coefficient = 1.0;
  double added_mass_filter_time = 0.005;  // [s] tau of the a* filter (<< wave period)
  // Also a rotational added inertia (envelope_rotational_inertia, same coefficient), added to
  // the segments' inertia and compensated with the filtered angular acceleration.
  bool rotational_added_inertia = true;
  // The hydrostatic split (StemDriver::enable_hydrostatic_split) with the still-water
  // reference of the tank (surface at z = depth).
  bool hydrostatic_split = false;
  // The stem particles' density averaged from the fluid (StemDriver::
  // enable_fluid_averaged_density) instead of the DBC continuity update.
  bool fluid_averaged_density = false;
};

struct StemTank {
  std::shared_ptr<mb::ChainSystem> chain;
  std::shared_ptr<StemDriver> driver;
  std::unique_ptr<sph::Simulation<3>> sim;
  std::size_t fluid_removed = 0;  // fluid lattice points carved out for the stem
  double g = 9.81;                // [m/s^2]
};

// Builds the tank (fluid with hydrostatic density, DBC walls), the stem's chain (with its own
// weight, GravityLoad; buoyancy comes from the fluid pressure) started at rest, and the
// coupled driver added to the simulation.
StemTank make_stem_tank(StemTankSpec spec);

// The reference stem of the study (multibody/reference_stem.hpp), `segments` segments.
StemTankSpec reference_stem_tank(double dp, int segments);

}  // namespace kelp::coupling
