// LocalFluidGrid: the fluid particles near a handful of points (a stem's boundary particles),
// binned into cells of the kernel support over the points' bounding box grown by the support,
// each at its periodic image nearest the box. Used by the stem's per-particle fluid sums
// (the hydrostatic split's reference forces, the fluid-averaged boundary pressure) so that they
// cost one scan of the particle set plus the fluid near the stem, not a global neighbour list.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"

namespace kelp::coupling {

class LocalFluidGrid {
 public:
  // `points`: unwrapped positions [m] the sums will be taken at; `support` [m]: the kernel's
  // 2h. Throws std::runtime_error (naming `who`) when the box spans a periodic axis's length
  // (then a fluid particle could have two images in it).
  LocalFluidGrid(const sph::ParticleSet<3>& p, const std::vector<Eigen::Vector3d>& points,
                 double support, const sph::Domain<3>& domain, const std::string& who);

  // Calls f(slot, x_ab, r) for every fluid particle within the support of x (one of the
  // points, or any point in the box): slot its index in the particle set, x_ab = x - x_b with
  // x_b its image in the box, r = |x_ab| < support.
  template <typename F>
  void for_each_near(const Eigen::Vector3d& x, F&& f) const {
    const int ci = cell_of(x, 0), cj = cell_of(x, 1), ck = cell_of(x, 2);
    for (int k = std::max(0, ck - 1); k <= std::min(cells_[2] - 1, ck + 1); ++k) {
      for (int j = std::max(0, cj - 1); j <= std::min(cells_[1] - 1, cj + 1); ++j) {
        for (int i = std::max(0, ci - 1); i <= std::min(cells_[0] - 1, ci + 1); ++i) {
          const std::size_t c = linear(i, j, k);
          for (std::size_t e = start_[c]; e < start_[c + 1]; ++e) {
            const Near& b = near_[member_[e]];
            const Eigen::Vector3d x_ab = x - b.x;
            const double r2 = x_ab.squaredNorm();
            if (r2 < support2_)
              f(b.slot, x_ab, std::sqrt(r2));
          }
        }
      }
    }
  }

 private:
  struct Near {
    Eigen::Vector3d x;  // the image in the box [m]
    std::size_t slot;
  };
  int cell_of(const Eigen::Vector3d& x, int a) const;
  std::size_t linear(int i, int j, int k) const {
    return static_cast<std::size_t>(i + cells_[0] * (j + cells_[1] * k));
  }

  double support_ = 0.0;
  double support2_ = 0.0;
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  std::array<int, 3> cells_{1, 1, 1};
  std::vector<Near> near_;
  std::vector<std::size_t> start_, member_;
};

}  // namespace kelp::coupling
