// The coupled still-water tank with one clamped stem.
#include "coupling/stem_tank.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "coupling/coupled_stem.hpp"
#include "multibody/reference_stem.hpp"
#include "sph/geometry.hpp"

namespace kelp::coupling {

namespace {
constexpr double kCoupledRtol = 1e-4;  // [-] IDA relative tolerance of a coupled stem
}  // namespace

StemTankSpec reference_stem_tank(double dp, int segments) {
  StemTankSpec spec;
  spec.rod = mb::reference_stem::rod(segments);
  spec.particles.dp = dp;
  spec.particles.envelope_diameter = envelope_diameter(spec.rod.section.diameter, dp);
  // rtol 1e-4 (positions to ~1e-5 m, far below dp): the fluid's wrench changes every step,
  // and at 1e-6 IDA's Newton fails on ~1.6 of every advance's steps (bench/RESULTS.md).
  spec.chain.integrator.rtol = kCoupledRtol;
  spec.chain.atol_position = 1e-9;
  return spec;
}

StemTank make_stem_tank(StemTankSpec spec) {
  const double dp = spec.particles.dp;
  const double half_cells = spec.width / (2.0 * dp);
  if (!(dp > 0.0) || std::abs(half_cells - std::round(half_cells)) > 1e-6) {
    throw std::invalid_argument("stem tank: width = " + std::to_string(spec.width) +
                                " m must be a multiple of 2 dp = " + std::to_string(2 * dp) +
                                " m (the stem stands on a lattice corner at the centre)");
  }
  if (!(spec.depth > spec.rod.length)) {
    throw std::invalid_argument("stem tank: depth = " + std::to_string(spec.depth) +
                                " m must exceed the stem length " +
                                std::to_string(spec.rod.length) + " m (a submerged stem)");
  }
  spec.fluid.dp = dp;
  spec.fluid.h_swl = spec.depth;
  const double g = -spec.fluid.gravity.z();
  spec.rod.base = Eigen::Vector3d::Zero();
  spec.rod.direction = Eigen::Vector3d::UnitZ();

  StemTank tank;
  tank.g = g;
  mb::ChainModel model = mb::discretise(spec.rod);
  mb::ChainState rest = mb::rest_state(model);
  if (spec.initial_tip_speed != 0.0)
    mb::set_first_mode_velocity(model, spec.initial_tip_speed, Eigen::Vector3d::UnitX(), rest);

  using sph::Vec;
  const double w = 0.5 * spec.width;
  sph::ParticleSet<3> p;
  sph::add_box<3>(p, sph::ParticleKind::Fluid, {Vec<3>(-w, -w, 0.0), Vec<3>(w, w, spec.depth)}, dp,
                  spec.fluid.rho0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == sph::ParticleKind::Fluid)
      p.vel[i] = spec.fluid_velocity;
  }
  const bool periodic[3] = {spec.periodic, spec.periodic, false};
  sph::add_tank<3>(p, {Vec<3>(-w, -w, 0.0), Vec<3>(w, w, spec.depth + 4 * dp)}, dp, spec.fluid.rho0,
                   spec.wall_layers, periodic);
  if (spec.moving_walls) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == sph::ParticleKind::FixedBoundary) {
        p.kind[i] = sph::ParticleKind::MovingBoundary;
        p.group[i] = spec.wall_group;
      }
    }
  }
  const sph::FluidModel<3> fluid = sph::make_fluid_model(spec.fluid);
  for (auto kind : {sph::ParticleKind::Fluid, sph::ParticleKind::FixedBoundary,
                    sph::ParticleKind::MovingBoundary}) {
    sph::set_hydrostatic_density<3>(p, kind, spec.depth, spec.fluid.rho0, spec.fluid.gamma,
                                    fluid.c0, g);
  }
  sph::Domain<3> dom;
  const double pad = (spec.wall_layers + 1) * dp;
  dom.lo = Vec<3>(-w - pad, -w - pad, -pad);
  dom.hi = Vec<3>(w + pad, w + pad, 1.5 * spec.depth + pad);
  if (spec.periodic) {
    // The periodic length is the width: the fluid lattice closes across the seam.
    for (int k = 0; k < 2; ++k) {
      dom.lo[k] = -w;
      dom.hi[k] = w;
      dom.periodic[static_cast<std::size_t>(k)] = true;
    }
  }

  // The stem, attached as the case-file driver attaches one (coupling/coupled_stem.hpp).
  CouplingOptions coupling;
  coupling.particles = spec.particles;
  coupling.stages = spec.stages;
  coupling.added_mass_coefficient = spec.added_mass_coefficient;
  coupling.added_mass_filter_time = spec.added_mass_filter_time;
  coupling.rotational_added_inertia = spec.rotational_added_inertia;
  coupling.hydrostatic =
      spec.hydrostatic_split ? StemHydrostatics::Exact : StemHydrostatics::Particles;
  coupling.density =
      spec.fluid_averaged_density ? StemDensity::FluidAverage : StemDensity::Continuity;
  coupling.clearance = spec.clearance;
  coupling.held = spec.held_stem;
  StemToAttach stem;
  stem.parts = prepare_coupled_stem(model, coupling, fluid);
  stem.options = coupling;
  stem.group = spec.stem_group;
  tank.chain = std::make_shared<mb::ChainSystem>(model, spec.chain);
  tank.chain->add_load(std::make_shared<mb::GravityLoad>(spec.fluid.gravity));
  if (stem.parts.added_mass)
    tank.chain->add_load(stem.parts.added_mass);
  tank.chain->start(rest, 0.0);
  stem.chain = tank.chain;
  const AttachedStem attached = attach_stems(p, fluid, dom, {stem}).front();
  tank.fluid_removed = attached.fluid_removed;
  tank.driver = attached.driver;
  tank.sim = std::make_unique<sph::Simulation<3>>(std::move(p), fluid, dom);
  if (spec.moving_walls) {
    sph::ImposedMotion<3> still;
    still.displacement = [](sph::Real) { return Vec<3>::Zero().eval(); };
    still.velocity = [](sph::Real) { return Vec<3>::Zero().eval(); };
    tank.sim->set_motion(spec.wall_group, still);
  }
  tank.sim->add_driver(tank.driver);
  return tank;
}

}  // namespace kelp::coupling
