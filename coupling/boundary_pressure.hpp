// The pressure of a moving body's boundary particles averaged from the fluid around them
// (Adami, Hu & Adams 2012, "A generalized wall boundary condition for smoothed particle
// hydrodynamics", J. Comput. Phys. 231, eq. 27), instead of the DBC continuity update:
//   p_w = (sum_f p_f W_wf + (g - a_w) . sum_f rho_f (x_w - x_f) W_wf) / sum_f W_wf,
// the Shepard average of the fluid's pressure plus the hydrostatic and inertial pressure
// difference across x_w - x_f. Why a stem needs it: a DBC particle's density is the time
// integral of its continuity rate and nothing ties it back to the fluid's, and the floor at
// rho0 (DBC never attracts fluid) rectifies its fluctuations. On a stem that sways through the
// fluid its particles drift: in the coarse stem in waves they reached 13 kPa above the
// surrounding pressure, and the stem's near-bed particles sat at rho0 under 3.3 kPa of water,
// a spurious force that folded the stem (docs/COUPLING.md). The average cannot drift.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "sph/kernel.hpp"
#include "sph/model.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"

namespace kelp::coupling {

// p_w [Pa] of each boundary particle slots[s] at the unwrapped position positions[s] with the
// acceleration accelerations[s] [m/s^2] (world), from the fluid within 2h (nearest periodic
// image) with pressures eos.pressure(rho_f); `gravity` [m/s^2] the body force. A particle with
// no fluid within 2h gets 0 (the free surface's pressure).
std::vector<double> fluid_averaged_pressures(const sph::ParticleSet<3>& p,
                                             const std::vector<std::size_t>& slots,
                                             const std::vector<Eigen::Vector3d>& positions,
                                             const std::vector<Eigen::Vector3d>& accelerations,
                                             const sph::KernelFunction<3>& kernel,
                                             const sph::Domain<3>& domain, const sph::TaitEos& eos,
                                             const Eigen::Vector3d& gravity);

}  // namespace kelp::coupling
