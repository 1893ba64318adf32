// Option validation and the derived fluid model (h, c0, B, floors); enum names.
#include "sph/model.hpp"

#include <cstring>
#include <sstream>
#include <stdexcept>

namespace kelp::sph {

const char* to_string(ParticleKind k) {
  switch (k) {
    case ParticleKind::Fluid:
      return "fluid";
    case ParticleKind::FixedBoundary:
      return "fixed boundary";
    case ParticleKind::MovingBoundary:
      return "moving boundary";
  }
  return "?";
}

namespace {
void require(bool ok, const char* option, Real value, const char* rule) {
  if (ok)
    return;
  std::ostringstream msg;
  msg << "SPH option " << option << " = " << value << " is invalid: " << rule;
  throw std::invalid_argument(msg.str());
}
}  // namespace

template <int D>
FluidModel<D> make_fluid_model(const FluidOptions<D>& opt) {
  require(opt.dp > 0, "dp", opt.dp, "must be > 0");
  require(opt.coefh > 0, "coefh", opt.coefh, "must be > 0");
  require(opt.rho0 > 0, "rho0", opt.rho0, "must be > 0");
  require(opt.gamma >= 1, "gamma", opt.gamma, "must be >= 1");
  require(opt.delta >= 0, "delta", opt.delta, "must be >= 0");
  require(opt.alpha >= 0, "alpha", opt.alpha, "must be >= 0");
  require(opt.nu >= 0, "nu", opt.nu, "must be >= 0");
  require(opt.cfl > 0 && opt.cfl <= 1, "cfl", opt.cfl, "must be in (0, 1]");
  require(opt.verlet_euler_every >= 1, "verlet_euler_every", opt.verlet_euler_every,
          "must be >= 1");
  require(opt.boundary == BoundaryMethod::Dbc || opt.boundary == BoundaryMethod::Mdbc, "boundary",
          static_cast<Real>(static_cast<int>(opt.boundary)), "must be Dbc or Mdbc");
  require(opt.reorder_every >= 1, "reorder_every", opt.reorder_every, "must be >= 1");
  require(opt.neighbour_skin >= 0 && opt.neighbour_skin <= 1, "neighbour_skin", opt.neighbour_skin,
          "must be in [0, 1] (fraction of the support radius 2h)");
  require(opt.max_removed_fraction > 0 && opt.max_removed_fraction <= 1, "max_removed_fraction",
          opt.max_removed_fraction, "must be in (0, 1]");
  require(opt.dt_floor_fraction >= 0, "dt_floor_fraction", opt.dt_floor_fraction, "must be >= 0");
  Real c0 = 0;
  if (opt.c0) {
    c0 = *opt.c0;
    require(c0 > 0, "c0", c0, "must be > 0");
  } else {
    require(opt.h_swl > 0, "h_swl", opt.h_swl, "must be > 0 when c0 is not given");
    require(opt.gravity.norm() > 0, "|gravity|", opt.gravity.norm(),
            "must be > 0 when c0 is not given (c0 = coefsound sqrt(g h_swl))");
    c0 = opt.coefsound * std::sqrt(opt.gravity.norm() * opt.h_swl);
  }
  const Real h = smoothing_length<D>(opt.coefh, opt.dp);
  TaitEos eos{opt.rho0, opt.gamma, c0, c0 * c0 * opt.rho0 / opt.gamma};
  const Real floor_rel = opt.dt_floor_fraction * opt.cfl * h / c0;
  return FluidModel<D>{opt,
                       h,
                       c0,
                       eos,
                       0.01 * h * h,
                       std::max(floor_rel, opt.dt_min),
                       KernelFunction<D>(opt.kernel, h)};
}

template FluidModel<2> make_fluid_model<2>(const FluidOptions<2>&);
template FluidModel<3> make_fluid_model<3>(const FluidOptions<3>&);

}  // namespace kelp::sph
