// Attaching coupled stems to a 3D fluid scene (coupling/coupled_stem.hpp).
#include "coupling/coupled_stem.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sph/neighbour_grid.hpp"

namespace kelp::coupling {

namespace {

// Density of every particle of a stem in its chain's current state: that of the nearest fluid
// particle within dp (the displaced water, hydrostatic where the scene is), rho0 where none is.
std::vector<double> displaced_densities(const sph::ParticleSet<3>& p, const StemToAttach& stem,
                                        double dp, double rho0) {
  const mb::ChainState state = stem.chain->state();
  std::vector<Eigen::Vector3d> x;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  for (const StemParticle& sp : stem.parts.geometry.particles) {
    x.push_back(world_position(state, sp));
    lo = lo.cwiseMin(x.back());
    hi = hi.cwiseMax(x.back());
  }
  lo.array() -= dp;
  hi.array() += dp;
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector3d xi = p.pos[i].cast<double>();
    if (p.kind[i] == sph::ParticleKind::Fluid && (xi.array() >= lo.array()).all() &&
        (xi.array() <= hi.array()).all())
      near.push_back(i);
  }
  std::vector<double> rho(x.size(), rho0);
  for (std::size_t k = 0; k < x.size(); ++k) {
    double best = dp * dp;
    for (std::size_t i : near) {
      const double d2 = (p.pos[i].cast<double>() - x[k]).squaredNorm();
      if (d2 <= best) {
        best = d2;
        rho[k] = p.rho[i];
      }
    }
  }
  return rho;
}

// The options a scene does not admit for a stem.
void check_options(const CouplingOptions& o, const sph::FluidModel<3>& fluid) {
  if (fluid.opt.boundary == sph::BoundaryMethod::Mdbc && o.density == StemDensity::FluidAverage) {
    throw std::invalid_argument(
        "density=\"fluid_average\" with the fluid's boundary=\"mdbc\": both set the stem "
        "particles' density; allowed: density=\"continuity\" with mdbc (the stem mirrors its "
        "ghost nodes), or boundary=\"dbc\"");
  }
  if (o.hydrostatic == StemHydrostatics::Exact) {
    const sph::Vec<3> g = fluid.opt.gravity;
    if (!(g.z() < 0.0) || g.head<2>().norm() > 1e-12 * std::abs(g.z())) {
      throw std::invalid_argument(
          "hydrostatic=\"exact\" needs gravity along -z; the fluid's "
          "gravity is (" +
          std::to_string(g.x()) + ", " + std::to_string(g.y()) + ", " + std::to_string(g.z()) +
          ") m/s^2");
    }
  }
}

}  // namespace

CoupledStemParts prepare_coupled_stem(mb::ChainModel& model, const CouplingOptions& options,
                                      const sph::FluidModel<3>& fluid) {
  check_options(options, fluid);
  CoupledStemParts parts;
  StemParticleOptions po = options.particles;
  po.dp = fluid.opt.dp;
  parts.geometry = make_stem_geometry(model, po);
  const double c = options.added_mass_coefficient;
  if (c > 0.0) {
    const double rho0 = fluid.opt.rho0;
    const double area = parts.geometry.section_area();
    std::vector<Eigen::Vector3d> rotational;
    if (options.rotational_added_inertia) {
      rotational = envelope_rotational_inertia(model, c, rho0, area, parts.geometry.diameter);
      add_rotational_inertia(model, rotational);
    }
    std::vector<double> m(model.segments.size());
    for (std::size_t j = 0; j < m.size(); ++j)
      m[j] = c * rho0 * area * model.segments[j].length;
    parts.added_mass = std::make_shared<ArtificialAddedMass>(m);
    parts.added_mass->set_rotational_inertia(rotational);
  }
  return parts;
}

std::vector<AttachedStem> attach_stems(sph::ParticleSet<3>& p, const sph::FluidModel<3>& fluid,
                                       const sph::Domain<3>& domain,
                                       const std::vector<StemToAttach>& stems) {
  const double dp = fluid.opt.dp;
  const double rho0 = fluid.opt.rho0;
  std::vector<std::vector<double>> rho;
  for (const StemToAttach& s : stems) {
    check_options(s.options, fluid);
    rho.push_back(displaced_densities(p, s, dp, rho0));
  }
  std::vector<AttachedStem> out(stems.size());
  for (std::size_t k = 0; k < stems.size(); ++k) {
    const StemToAttach& s = stems[k];
    out[k].fluid_removed = remove_fluid_inside(p, s.parts.geometry, s.chain->model(),
                                               s.chain->state(), s.options.clearance);
  }
  for (std::size_t k = 0; k < stems.size(); ++k) {
    const StemToAttach& s = stems[k];
    const std::size_t start = p.size();
    const std::int64_t first =
        add_stem_particles(p, s.parts.geometry, s.chain->state(), s.group, rho0);
    for (std::size_t i = start; i < p.size(); ++i)
      p.rho[i] = static_cast<sph::Real>(rho[k][i - start]);
    auto driver =
        std::make_shared<StemDriver>(s.chain, s.parts.geometry, first, s.group, s.options.stages);
    driver->set_added_mass(s.parts.added_mass, s.options.added_mass_filter_time);
    driver->held = s.options.held;
    // mDBC: the stem particles mirror across the stem's (envelope's) surface, offsets kept in
    // the segment frames (StemDriver::enable_mdbc_ghosts).
    if (fluid.opt.boundary == sph::BoundaryMethod::Mdbc)
      driver->enable_mdbc_ghosts(2.0 * fluid.h, p);
    if (s.options.density == StemDensity::FluidAverage) {
      driver->enable_fluid_averaged_density(fluid.kernel, domain, fluid.eos,
                                            fluid.opt.gravity.cast<double>());
    }
    if (s.options.hydrostatic == StemHydrostatics::Exact) {
      driver->enable_hydrostatic_split(fluid.kernel, domain,
                                       {rho0, -fluid.opt.gravity.z(), fluid.opt.h_swl});
    }
    out[k].driver = std::move(driver);
  }
  return out;
}

}  // namespace kelp::coupling
