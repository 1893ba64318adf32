// Kernel interpolation of a particle field at arbitrary points over the cell grid of sph/:
// the fluid fraction, Shepard-normalised velocity and pressure, the velocity gradient and
// vorticity by a linearly corrected kernel gradient, and the free-surface elevation on a
// vertical (S = 1/2). The in-run gauges (sph/gauges.hpp) and `kelp sample` (app/) use it.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <utility>
#include <vector>

#include "sph/kernel.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/types.hpp"

namespace kelp::sph {

// Over the bound particles j (positions x_j, velocities v_j, volumes V_j, pressures p_j):
//   S(x)         = sum_j V_j W(x - x_j)                       (fluid fraction)
//   velocity(x)  = sum_j V_j v_j W(x - x_j) / S(x)           (Shepard-normalised)
//   pressure(x)  = sum_j V_j p_j W(x - x_j) / S(x)
//   velocity_gradient(x): G = du/dx (G(k, l) = du_k/dx_l) from the fit u_j = a + G (x_j - x)
//                 that satisfies both the Shepard sum and the kernel-gradient sum,
//                   sum V_j W_j u_j       = a S + G sum V_j W_j (x_j - x)
//                   sum V_j u_j grad W_j  = a sum V_j grad W_j + G sum V_j (x_j - x) grad W_j^T
//                 (grad W_j = grad_x W(x - x_j)); exact for every linear field, at a free
//                 surface too; NaN where that (D+1)^2 system is singular (too few particles).
//   vorticity(x): curl of the velocity (3D); 2D (x-z plane): (0, du_x/dz - du_z/dx, 0).
//   elevation(x): the free-surface height on the vertical through x's horizontal position,
//                 where S crosses 1/2, found in steps of dp/4 and refined by bisection to
//                 1e-6 dp. FromBottom: z rises from the bottom of the domain until S >= 1/2
//                 (the water column), then on until S < 1/2: spray above the first surface is
//                 ignored (DualSPHysics' GaugeSwl reads the same way), but a hole in the water
//                 (a body whose particles are not bound, e.g. a stem) ends the column.
//                 FromTop: z falls from the top of the domain to the first S >= 1/2: holes
//                 below the surface are ignored, spray dense enough for S >= 1/2 is surface.
//                 NaN when the line meets no fluid, the top of the domain when the fluid
//                 reaches it.
// Where no particle is within 2h (S = 0) velocity, pressure and the gradient are NaN.
// Periodic axes of the domain use the nearest image.
enum class SurfaceScan { FromBottom, FromTop };

template <int D>
class FieldSampler {
 public:
  using Matrix = Eigen::Matrix<Real, D, D>;

  // The domain bounds the search (cells of >= 2h); points outside it see only the particles
  // near its edge, which is right when every particle lies inside.
  FieldSampler(const KernelFunction<D>& kernel, Real dp, const Domain<D>& domain);

  // Takes the particles (equal lengths; std::invalid_argument otherwise) and bins them.
  void bind(std::vector<Vec<D>> pos, std::vector<Vec<D>> vel, std::vector<Real> vol,
            std::vector<Real> press);

  Real fluid_fraction(const Vec<D>& x) const;
  Vec<D> velocity(const Vec<D>& x) const;
  Real pressure(const Vec<D>& x) const;
  // velocity(x) and pressure(x) from one search, with S(x) (both NaN where S = 0).
  struct Sample {
    Vec<D> velocity;
    Real pressure;
    Real fluid_fraction;
  };
  Sample velocity_and_pressure(const Vec<D>& x) const;
  // The same values from the linearly corrected fit of velocity_gradient (its constant term),
  // limited per component to the range of the values within 2h: exact for linear fields, also
  // where the support is one-sided (a bed, a free surface, the edge of the bound particles),
  // and bounded as the Shepard values are; the Shepard values where that system is singular.
  Sample corrected_velocity_and_pressure(const Vec<D>& x) const;
  Matrix velocity_gradient(const Vec<D>& x) const;
  Eigen::Vector3d vorticity(const Vec<D>& x) const;
  Real elevation(const Vec<D>& x, SurfaceScan scan = SurfaceScan::FromBottom) const;
  // The Shepard weights at x: (index of a bound particle, V_j W(x - x_j) / S(x)) for every
  // bound particle within 2h, summing to 1 (velocity(x) = sum w_j v_j); empty where S = 0.
  void shepard_weights(const Vec<D>& x, std::vector<std::pair<std::size_t, Real>>& out) const;

  std::size_t size() const { return pos_.size(); }
  const KernelFunction<D>& kernel() const { return kernel_; }
  const Domain<D>& domain() const { return grid_.domain(); }

 private:
  // The linearly corrected fit at x of C values per particle (values(j): a 1 x C row): rows
  // [a; h G^T] of value and gradient, nullopt where the system is singular.
  template <int C, class Values>
  std::optional<Eigen::Matrix<Real, D + 1, C>> linear_fit(const Vec<D>& x, Values values) const;
  // Calls f(j, d = x - x_j, r = |d|) for every bound particle within 2h of x.
  template <class F>
  void for_each_near(const Vec<D>& x, F&& f) const;

  KernelFunction<D> kernel_;
  Real dp_;
  CellGrid<D> grid_;
  std::vector<Vec<D>> pos_, vel_;
  std::vector<Real> vol_, press_;
};

}  // namespace kelp::sph
