// Fluid-averaged pressure of a moving body's boundary particles (Adami et al. 2012).
#include "coupling/boundary_pressure.hpp"

#include <stdexcept>
#include <string>

#include "coupling/local_fluid_grid.hpp"

namespace kelp::coupling {

std::vector<double> fluid_averaged_pressures(const sph::ParticleSet<3>& p,
                                             const std::vector<std::size_t>& slots,
                                             const std::vector<Eigen::Vector3d>& positions,
                                             const std::vector<Eigen::Vector3d>& accelerations,
                                             const sph::KernelFunction<3>& kernel,
                                             const sph::Domain<3>& domain, const sph::TaitEos& eos,
                                             const Eigen::Vector3d& gravity) {
  if (positions.size() != slots.size() || accelerations.size() != slots.size()) {
    throw std::invalid_argument("fluid_averaged_pressures: " + std::to_string(slots.size()) +
                                " slots, " + std::to_string(positions.size()) + " positions, " +
                                std::to_string(accelerations.size()) +
                                " accelerations; allowed: one of each per particle");
  }
  std::vector<double> out(slots.size(), 0.0);
  if (slots.empty())
    return out;
  const LocalFluidGrid grid(p, positions, kernel.support(), domain, "fluid-averaged pressure");
  for (std::size_t s = 0; s < slots.size(); ++s) {
    const Eigen::Vector3d body = gravity - accelerations[s];
    double weight = 0.0, pressure = 0.0;
    grid.for_each_near(positions[s], [&](std::size_t b, const Eigen::Vector3d& x_wf, double r) {
      const double w = kernel.w(r);
      weight += w;
      pressure += (eos.pressure(p.rho[b]) + p.rho[b] * body.dot(x_wf)) * w;
    });
    if (weight > 0.0)
      out[s] = pressure / weight;
  }
  return out;
}

}  // namespace kelp::coupling
