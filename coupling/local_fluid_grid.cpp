// LocalFluidGrid: the fluid near a stem's particles, binned for per-particle sums.
#include "coupling/local_fluid_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace kelp::coupling {

LocalFluidGrid::LocalFluidGrid(const sph::ParticleSet<3>& p,
                               const std::vector<Eigen::Vector3d>& points, double support,
                               const sph::Domain<3>& domain, const std::string& who)
    : support_(support), support2_(support * support) {
  if (points.empty())
    return;
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const Eigen::Vector3d& x : points) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  lo.array() -= support;
  hi.array() += support;
  lo_ = lo;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  Eigen::Vector3d period = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) {
    if (!domain.periodic[static_cast<std::size_t>(a)])
      continue;
    period[a] = domain.hi[a] - domain.lo[a];
    // Each fluid particle has one image in a box shorter than the period (the one within 2h of
    // a point, when there is one), so the nearest image to the centre is that one.
    if (hi[a] - lo[a] >= period[a]) {
      throw std::runtime_error(who + ": the stem's particles plus 2h span " +
                               std::to_string(hi[a] - lo[a]) + " m along periodic axis " +
                               std::to_string(a) + " of length " + std::to_string(period[a]) +
                               " m; allowed: less than the period (one image in the box)");
    }
  }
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
    near_.push_back({x, b});
  }
  for (int a = 0; a < 3; ++a)
    cells_[static_cast<std::size_t>(a)] =
        std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / support)));
  const std::size_t ncell = linear(0, 0, cells_[2]);
  start_.assign(ncell + 1, 0);
  member_.resize(near_.size());
  std::vector<std::size_t> cell(near_.size());
  for (std::size_t b = 0; b < near_.size(); ++b) {
    cell[b] = linear(cell_of(near_[b].x, 0), cell_of(near_[b].x, 1), cell_of(near_[b].x, 2));
    ++start_[cell[b] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c)
    start_[c + 1] += start_[c];
  std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t b = 0; b < near_.size(); ++b)
    member_[fill[cell[b]]++] = b;
}

int LocalFluidGrid::cell_of(const Eigen::Vector3d& x, int a) const {
  return std::clamp(static_cast<int>((x[a] - lo_[a]) / support_), 0,
                    cells_[static_cast<std::size_t>(a)] - 1);
}

}  // namespace kelp::coupling
