// Hydrostatic split of the stem's fluid force: the exact still-water wrench of each segment and
// the SPH sum of the same reference pressure on the stem's particles (docs/COUPLING.md).
#include "coupling/hydrostatic_split.hpp"

#include "coupling/local_fluid_grid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kelp::coupling {

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_section(double area, int slices) {
  if (!(area > 0.0) || slices < 1)
    throw std::invalid_argument("hydrostatic split: area = " + std::to_string(area) +
                                " m^2, slices = " + std::to_string(slices) +
                                "; allowed: area > 0, slices >= 1");
}

// Calls f(s, x, dV_submerged) for `slices` slices of segment j: s the axial offset from the
// centre, x the slice centre; each slice is submerged by the fraction of its vertical extent
// below the surface (the extent of the disc of the same area: the section's shape only matters
// for the slice that the surface cuts).
template <typename F>
void for_each_slice(const mb::ChainModel& model, const mb::ChainState& state, std::size_t j,
                    double area, const HydrostaticReference& reference, int slices, F&& f) {
  const double radius = std::sqrt(area / kPi);
  const double l = model.segments[j].length;
  const Eigen::Vector3d axis = state.orientation[j].normalized() * Eigen::Vector3d::UnitZ();
  const double ds = l / slices;
  const double tilt = std::sqrt(std::max(0.0, 1.0 - axis.z() * axis.z()));
  const double half_extent = radius * tilt + 0.5 * ds * std::abs(axis.z());
  for (int k = 0; k < slices; ++k) {
    const double s = -0.5 * l + (k + 0.5) * ds;
    const Eigen::Vector3d x = state.position[j] + s * axis;
    const double fraction =
        half_extent > 0.0
            ? std::clamp((reference.surface_z - (x.z() - half_extent)) / (2.0 * half_extent), 0.0,
                         1.0)
            : (x.z() < reference.surface_z ? 1.0 : 0.0);
    f(s, x, area * ds * fraction);
  }
}

// The pressure's force on a plane face (outward normal n, area A, centroid c_f) and its torque
// about the centroid: F = -p(c_f) A n, T = -(J grad p) x n with J = A^2/(4 pi) (I - n n^T),
// the second moment of the disc of area A (p linear over the face; the side of the surface of
// the centroid decides).
struct ClosedFace {
  Eigen::Vector3d force, torque;
};
ClosedFace face_wrench(const Eigen::Vector3d& centroid, const Eigen::Vector3d& normal, double area,
                       const HydrostaticReference& reference) {
  const double p = reference.pressure(centroid.z());
  const Eigen::Vector3d grad_p =
      p > 0.0 ? Eigen::Vector3d(0.0, 0.0, -reference.rho0 * reference.gravity)
              : Eigen::Vector3d::Zero();
  const Eigen::Matrix3d J =
      area * area / (4.0 * kPi) * (Eigen::Matrix3d::Identity() - normal * normal.transpose());
  return {-p * area * normal, -(J * grad_p).cross(normal)};
}

}  // namespace

std::vector<mb::Wrench> exact_hydrostatic_wrenches(const mb::ChainModel& model,
                                                   const mb::ChainState& state, double area,
                                                   const HydrostaticReference& reference,
                                                   int slices) {
  check_section(area, slices);
  const std::size_t n = model.segments.size();
  std::vector<mb::Wrench> out(n);
  const double rho_g = reference.rho0 * reference.gravity;
  std::vector<Eigen::Vector3d> axes(n);
  for (std::size_t j = 0; j < n; ++j)
    axes[j] = state.orientation[j].normalized() * Eigen::Vector3d::UnitZ();
  for (std::size_t j = 0; j < n; ++j) {
    const double l = model.segments[j].length;
    const Eigen::Vector3d c = state.position[j];
    const Eigen::Vector3d& axis = axes[j];
    mb::Wrench& w = out[j];
    for_each_slice(model, state, j, area, reference, slices,
                   [&](double s, const Eigen::Vector3d&, double volume) {
                     const Eigen::Vector3d f = rho_g * volume * Eigen::Vector3d::UnitZ();
                     w.force += f;
                     w.torque += (s * axis).cross(f);
                   });
    // The closed faces: what their pressure would have pushed, taken away. A face between two
    // segments lies in the plane that bisects their axes (the mitre of a kinked tube), so the
    // two segments' faces at a joint cancel in the sum and the stem as a whole feels its
    // buoyancy minus the bed's pressure on its base, bent or not.
    auto remove_face = [&](const Eigen::Vector3d& centroid, const Eigen::Vector3d& normal) {
      const ClosedFace face = face_wrench(centroid, normal, area, reference);
      w.force -= face.force;
      w.torque -= face.torque + (centroid - c).cross(face.force);
    };
    const Eigen::Vector3d below =
        j == 0 ? axis
               : (axes[j - 1] + axis).normalized();  // the base: on the bed, normal to the axis
    remove_face(c - 0.5 * l * axis, -below);
    if (j + 1 < n)
      remove_face(c + 0.5 * l * axis, (axis + axes[j + 1]).normalized());
  }
  return out;
}

double buoyancy_potential(const mb::ChainModel& model, const mb::ChainState& state, double area,
                          const HydrostaticReference& reference, int slices) {
  check_section(area, slices);
  double u = 0.0;
  for (std::size_t j = 0; j < model.segments.size(); ++j) {
    for_each_slice(model, state, j, area, reference, slices,
                   [&](double, const Eigen::Vector3d& x, double volume) {
                     u -= reference.rho0 * reference.gravity * volume * x.z();
                   });
  }
  return u;
}

std::vector<Eigen::Vector3d> reference_particle_forces(
    const sph::ParticleSet<3>& p, const std::vector<std::size_t>& slots,
    const std::vector<Eigen::Vector3d>& positions, const sph::KernelFunction<3>& kernel,
    const sph::Domain<3>& domain, const HydrostaticReference& reference) {
  std::vector<Eigen::Vector3d> out(slots.size(), Eigen::Vector3d::Zero());
  if (slots.empty())
    return out;
  const LocalFluidGrid grid(p, positions, kernel.support(), domain, "hydrostatic split");
  for (std::size_t s = 0; s < slots.size(); ++s) {
    const std::size_t a_slot = slots[s];
    const Eigen::Vector3d& xa = positions[s];
    const double pa = reference.pressure(xa.z());
    const double inv_rho_a = 1.0 / p.rho[a_slot];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    grid.for_each_near(xa, [&](std::size_t b, const Eigen::Vector3d& x_ab, double r) {
      const double volume = p.mass[b] / p.rho[b];
      sum += (pa + reference.pressure(xa.z() - x_ab.z())) * volume * kernel.grad_factor(r) * x_ab;
    });
    // m_b (p_a + p_b) / (rho_a rho_b) = (m_b / rho_b) (p_a + p_b) / rho_a
    out[s] = -p.mass[a_slot] * inv_rho_a * sum;
  }
  return out;
}

}  // namespace kelp::coupling
