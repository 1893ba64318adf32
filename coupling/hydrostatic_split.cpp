// Hydrostatic split of the stem's fluid force: the exact still-water wrench of each segment and
// the SPH sum of the same reference pressure on the stem's particles (docs/COUPLING.md).
#include "coupling/hydrostatic_split.hpp"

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
  const double support = kernel.support();
  Eigen::Vector3d lo = positions.front(), hi = positions.front();
  for (const Eigen::Vector3d& x : positions) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  lo.array() -= support;
  hi.array() += support;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  Eigen::Vector3d period = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) {
    if (!domain.periodic[static_cast<std::size_t>(a)])
      continue;
    period[a] = domain.hi[a] - domain.lo[a];
    // Each fluid particle has one image in a box shorter than the period (the one within 2h of
    // a stem particle, when there is one), so the nearest image to the centre is that one.
    if (hi[a] - lo[a] >= period[a]) {
      throw std::runtime_error("hydrostatic split: the stem's particles plus 2h span " +
                               std::to_string(hi[a] - lo[a]) + " m along periodic axis " +
                               std::to_string(a) + " of length " + std::to_string(period[a]) +
                               " m; allowed: less than the period (one image in the box)");
    }
  }
  // The fluid within the box, at its image nearest the box centre, binned into cells of 2h.
  struct Near {
    Eigen::Vector3d x;
    double volume;    // m_b / rho_b [m^3]
    double pressure;  // p_ref(z_b) [Pa]
  };
  std::vector<Near> near;
  for (std::size_t b = 0; b < p.size(); ++b) {
    if (!sph::is_fluid(p.kind[b]))
      continue;
    Eigen::Vector3d d = p.pos[b] - centre;
    for (int a = 0; a < 3; ++a) {
      if (period[a] > 0.0)
        d[a] -= period[a] * std::round(d[a] / period[a]);
    }
    const Eigen::Vector3d x = centre + d;
    if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any())
      continue;
    near.push_back({x, p.mass[b] / p.rho[b], reference.pressure(x.z())});
  }
  std::array<int, 3> cells{};
  for (int a = 0; a < 3; ++a)
    cells[static_cast<std::size_t>(a)] =
        std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / support)));
  auto cell_of = [&](const Eigen::Vector3d& x, int a) {
    return std::clamp(static_cast<int>((x[a] - lo[a]) / support), 0,
                      cells[static_cast<std::size_t>(a)] - 1);
  };
  auto linear = [&](int i, int j, int k) {
    return static_cast<std::size_t>(i + cells[0] * (j + cells[1] * k));
  };
  const std::size_t ncell = linear(0, 0, cells[2]);
  std::vector<std::size_t> start(ncell + 1, 0), member(near.size());
  std::vector<std::size_t> cell(near.size());
  for (std::size_t b = 0; b < near.size(); ++b) {
    cell[b] = linear(cell_of(near[b].x, 0), cell_of(near[b].x, 1), cell_of(near[b].x, 2));
    ++start[cell[b] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c)
    start[c + 1] += start[c];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t b = 0; b < near.size(); ++b)
    member[fill[cell[b]]++] = b;

  const double support2 = support * support;
  for (std::size_t s = 0; s < slots.size(); ++s) {
    const std::size_t a_slot = slots[s];
    const Eigen::Vector3d& xa = positions[s];
    const double pa = reference.pressure(xa.z());
    const double inv_rho_a = 1.0 / p.rho[a_slot];
    const int ci = cell_of(xa, 0), cj = cell_of(xa, 1), ck = cell_of(xa, 2);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int k = std::max(0, ck - 1); k <= std::min(cells[2] - 1, ck + 1); ++k) {
      for (int j = std::max(0, cj - 1); j <= std::min(cells[1] - 1, cj + 1); ++j) {
        for (int i = std::max(0, ci - 1); i <= std::min(cells[0] - 1, ci + 1); ++i) {
          const std::size_t c = linear(i, j, k);
          for (std::size_t e = start[c]; e < start[c + 1]; ++e) {
            const Near& b = near[member[e]];
            const Eigen::Vector3d x_ab = xa - b.x;
            const double r2 = x_ab.squaredNorm();
            if (!(r2 < support2))
              continue;
            sum += (pa + b.pressure) * b.volume * kernel.grad_factor(std::sqrt(r2)) * x_ab;
          }
        }
      }
    }
    // m_b (p_a + p_b) / (rho_a rho_b) = (m_b / rho_b) (p_a + p_b) / rho_a
    out[s] = -p.mass[a_slot] * inv_rho_a * sum;
  }
  return out;
}

}  // namespace kelp::coupling
