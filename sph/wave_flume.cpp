// Wave flume assembly: fluid block, tank, piston paddle, damping zone (see wave_flume.hpp).
#include "sph/wave_flume.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "sph/geometry.hpp"
#include "sph/mdbc.hpp"

namespace kelp::sph {

namespace {
void require_multiple(const char* what, Real v, Real dp) {
  const Real n = v / dp;
  if (!(v > 0) || std::abs(n - std::round(n)) > 1e-6) {
    throw std::invalid_argument(std::string("wave flume: ") + what + " = " + std::to_string(v) +
                                " m must be a positive multiple of dp = " + std::to_string(dp) +
                                " m");
  }
}
}  // namespace

template <int D>
std::size_t add_piston_paddle(ParticleSet<D>& p, Real x_face, const LatticeBox<D>& span, int layers,
                              Real dp, Real rho0, int group) {
  LatticeBox<D> box = span;
  box.lo[0] = x_face - layers * dp;
  box.hi[0] = x_face;
  return add_box<D>(p, ParticleKind::MovingBoundary, box, dp, rho0, group);
}

template <int D>
WaveFlume<D> make_wave_flume(const WaveFlumeSpec<D>& spec,
                             std::shared_ptr<const hydro::PaddleMotion> motion,
                             Real max_excursion) {
  FluidOptions<D> opt = spec.fluid;
  opt.h_swl = spec.depth;
  const Real dp = opt.dp;
  require_multiple("depth", spec.depth, dp);
  require_multiple("length", spec.length, dp);
  if (D == 3)
    require_multiple("width", spec.width, dp);
  constexpr int up = D - 1;
  const Real top = spec.depth + spec.freeboard;
  const Real paddle_thick = spec.layers * dp;
  // Room behind the paddle: its back face travels to -paddle_thick - max_excursion.
  const Real back = -paddle_thick - dp * std::ceil(max_excursion / dp + 2.0);

  ParticleSet<D> p;
  Vec<D> lo = Vec<D>::Zero(), hi = Vec<D>::Zero();
  hi[0] = spec.length;
  hi[up] = spec.depth;
  if (D == 3)
    hi[1] = spec.width;
  add_box<D>(p, ParticleKind::Fluid, {lo, hi}, dp, opt.rho0);

  const std::size_t paddle_first = p.size();
  Vec<D> phi = hi;
  phi[up] = top;
  add_piston_paddle<D>(p, 0.0, {lo, phi}, spec.layers, dp, opt.rho0, spec.paddle_group);

  const std::size_t tank_first = p.size();
  Vec<D> tlo = lo, thi = hi;
  tlo[0] = back;
  thi[up] = top;
  bool periodic[D] = {};
  if (D == 3)
    periodic[1] = true;
  add_tank<D>(p, {tlo, thi}, dp, opt.rho0, spec.layers, periodic);
  std::optional<PaddleWallGhosts<D>> wall_ghosts;
  if (opt.boundary == BoundaryMethod::Mdbc) {
    // Ghost nodes mirror across the paddle's front face (the paddle as a solid reaching
    // through the bed and back to -infinity: no mirror across its back or bottom) and across
    // the tank walls. The offsets are relative, so they ride along with the rigid paddle.
    const Real inf = std::numeric_limits<Real>::infinity();
    Vec<D> slo = Vec<D>::Constant(-inf), shi = Vec<D>::Constant(inf);
    shi[0] = 0;
    const Real depth_max = 2.0 * std::sqrt(Real(D)) * opt.coefh * dp;  // 2h
    assign_ghost_offsets<D>(p, solid_box<D>({slo, shi}), dp, paddle_first, tank_first, depth_max);
    assign_ghost_offsets<D>(p, tank_walls<D>({tlo, thi}, periodic), dp, tank_first, p.size(),
                            depth_max);
    // The bed under the paddle mirrors through the face's lower edge (PaddleWallGhosts).
    PaddleWallGhosts<D> g;
    g.tank = {tlo, thi};
    for (int a = 0; a < D; ++a)
      g.periodic[a] = periodic[a];
    g.face_x = 0;
    g.band_hi = max_excursion + dp;
    g.max_depth = depth_max;
    g.dp = dp;
    assign_paddle_wall_ghosts<D>(p, g, 0);
    wall_ghosts = g;
  }

  const FluidModel<D> m = make_fluid_model(opt);
  const Real g = std::abs(opt.gravity[up]);
  set_hydrostatic_density<D>(p, ParticleKind::Fluid, spec.depth, opt.rho0, opt.gamma, m.c0, g);
  set_hydrostatic_density<D>(p, ParticleKind::FixedBoundary, spec.depth, opt.rho0, opt.gamma, m.c0,
                             g);
  set_hydrostatic_density<D>(p, ParticleKind::MovingBoundary, spec.depth, opt.rho0, opt.gamma, m.c0,
                             g);

  Domain<D> dom;
  const Real margin = (spec.layers + 2) * dp;
  dom.lo = Vec<D>::Zero();
  dom.hi = Vec<D>::Zero();
  dom.lo[0] = back - margin;
  dom.hi[0] = spec.length + margin;
  dom.lo[up] = -margin;
  dom.hi[up] = spec.depth + 2.0 * top;  // room for crests and splash above the walls
  if (D == 3) {
    dom.lo[1] = 0;
    dom.hi[1] = spec.width;
    dom.periodic[1] = true;
  }

  WaveFlume<D> f;
  f.fluid_count = p.count(ParticleKind::Fluid);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i]))
      f.fluid_mass += p.mass[i];
  }
  f.sim = std::make_unique<Simulation<D>>(std::move(p), opt, dom);
  f.paddle = std::make_shared<PistonWavemakerDriver<D>>(spec.paddle_group, std::move(motion),
                                                        spec.record_interval);
  if (wall_ghosts)
    f.paddle->follow_wall_ghosts(*wall_ghosts);
  f.sim->add_driver(f.paddle);
  f.beach = std::make_shared<DampingZone<D>>(spec.beach);
  f.sim->add_modifier(f.beach);
  return f;
}

template std::size_t add_piston_paddle<2>(ParticleSet<2>&, Real, const LatticeBox<2>&, int, Real,
                                          Real, int);
template std::size_t add_piston_paddle<3>(ParticleSet<3>&, Real, const LatticeBox<3>&, int, Real,
                                          Real, int);
template WaveFlume<2> make_wave_flume<2>(const WaveFlumeSpec<2>&,
                                         std::shared_ptr<const hydro::PaddleMotion>, Real);
template WaveFlume<3> make_wave_flume<3>(const WaveFlumeSpec<3>&,
                                         std::shared_ptr<const hydro::PaddleMotion>, Real);

}  // namespace kelp::sph
