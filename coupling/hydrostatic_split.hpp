// Hydrostatic split of the fluid force on a coupled stem: the force the chain receives is the
// SPH force of the pressure's departure from a still-water reference, p - p_ref, plus the exact
// integral of p_ref over each segment's wetted faces (docs/COUPLING.md, "Hydrostatic split").
// At a coarse dp the particle sums miss the pressure on the kinks between rigid segments, which
// carries the stem's buoyancy ("effective tension"): the sealed-base stem then feels only the
// compression of the pressure on its top and buckles. The exact part restores it.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "multibody/chain_model.hpp"
#include "multibody/loads.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"

namespace kelp::coupling {

// The still-water pressure p_ref(z) = rho0 g (surface_z - z) below the surface, 0 above it,
// for gravity along -z. Any such field gives an exact split (F = SPH(p - p_ref) + exact(p_ref));
// the closer it is to the fluid's pressure, the smaller the part the particles carry.
struct HydrostaticReference {
  double rho0 = 1000.0;    // [kg/m^3]
  double gravity = 9.81;   // [m/s^2] magnitude, along -z
  double surface_z = 0.0;  // [m] still-water surface
  double pressure(double z) const { return z < surface_z ? rho0 * gravity * (surface_z - z) : 0.0; }
};

// Exact wrench of p_ref on each segment (about its centre, state.position) of a stem of
// cross-section `area` [m^2] along each segment's body z axis, the stem being the kinked tube
// whose segments meet in the planes bisecting their axes: the wetted faces are the sides, and
// for the last segment the tip face; the base face stands on the bed (sealed) and the faces
// between segments are closed. By the divergence theorem that is the buoyancy of the segment's
// submerged volume (on `slices` slices along the axis, each submerged by the fraction of its
// vertical extent below the surface; the mitres' shift of the centre of buoyancy is neglected)
// minus the pressure that the closed faces would carry: -p_ref A n at each face's centre (n its
// outward normal: the bisector at a joint, the axis at the base) with the torque of the
// pressure's variation across it (second moment of the disc of that area). The faces of two
// segments at a joint cancel in the sum: the whole stem feels its buoyancy minus p_ref(bed) A
// along its base axis, and the part above any joint the moment of its buoyancy (the restoring
// "effective tension" a bent stem keeps), whatever the bend.
std::vector<mb::Wrench> exact_hydrostatic_wrenches(const mb::ChainModel& model,
                                                   const mb::ChainState& state, double area,
                                                   const HydrostaticReference& reference,
                                                   int slices = 64);

// The Archimedes potential of the segments' submerged volumes, -sum rho0 g dV_sub z over the
// same slices [J]: the potential of the buoyancy part of exact_hydrostatic_wrenches (the closed
// faces' pair forces at the joints are left out), for energy bookkeeping (the stem's guard).
double buoyancy_potential(const mb::ChainModel& model, const mb::ChainState& state, double area,
                          const HydrostaticReference& reference, int slices = 64);

// The momentum-equation pressure force of p_ref on boundary particles, as the SPH pass would
// compute it from the fluid's neighbours if every pressure were p_ref at the particle's height:
// f_a = -m_a sum_b m_b (p_ref(z_a) + p_ref(z_b)) / (rho_a rho_b) grad_a W_ab over the fluid
// particles b within 2h (nearest periodic image). `positions` are the boundary particles'
// unwrapped positions (their slots in `p` give mass and density). A local cell grid over the
// particles' bounding box keeps the cost to the fluid near them (plus one scan of p).
std::vector<Eigen::Vector3d> reference_particle_forces(
    const sph::ParticleSet<3>& p, const std::vector<std::size_t>& slots,
    const std::vector<Eigen::Vector3d>& positions, const sph::KernelFunction<3>& kernel,
    const sph::Domain<3>& domain, const HydrostaticReference& reference);

}  // namespace kelp::coupling
