// Stem boundary particles on a cylindrical lattice in the segments' body frames.
#include "coupling/stem_particles.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kelp::coupling {

namespace {
constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void refuse(const std::string& what, double value, const std::string& allowed) {
  throw std::invalid_argument("stem particles: " + what + " = " + std::to_string(value) +
                              " is not allowed; " + allowed);
}
}  // namespace

double envelope_diameter(double structural_diameter, double dp) {
  return std::max(structural_diameter, 2.0 * dp);
}

double StemGeometry::nominal_area() const {
  return 0.25 * kPi * diameter * diameter;
}

double StemGeometry::volume() const {
  double v = 0.0;
  for (const auto& q : particles)
    v += q.volume;
  return v;
}

StemGeometry make_stem_geometry(const mb::ChainModel& model, const StemParticleOptions& options) {
  const double structural = model.rod.section.diameter;
  if (!(options.dp > 0.0) || !std::isfinite(options.dp))
    refuse("dp", options.dp, "it must be a positive spacing in metres");
  if (!(options.envelope_diameter >= 0.0) || !std::isfinite(options.envelope_diameter))
    refuse("envelope_diameter", options.envelope_diameter, "use 0 (the structural D) or >= D");
  if (options.envelope_diameter > 0.0 && options.envelope_diameter < structural * (1 - 1e-12)) {
    refuse("envelope_diameter", options.envelope_diameter,
           "an envelope must enclose the structural section (D = " + std::to_string(structural) +
               " m)");
  }
  if (options.fill == StemFill::Shell && options.shell_rings < 1)
    refuse("shell_rings", options.shell_rings, "a shell needs at least 1 ring");
  if (model.size() < 1)
    refuse("segments", model.size(), "the chain needs at least one segment");

  StemGeometry g;
  g.diameter = options.envelope_diameter > 0.0 ? options.envelope_diameter : structural;
  g.length = model.rod.length;
  const double radius = 0.5 * g.diameter;
  g.layers = std::max(1, static_cast<int>(std::lround(g.length / options.dp)));
  g.layer_spacing = g.length / g.layers;
  g.rings = std::max(1, static_cast<int>(std::lround(radius / options.dp)));
  const double dr = radius / g.rings;

  // Segment start along the axis (segments may in principle differ in length).
  std::vector<double> seg_start(model.size() + 1, 0.0);
  for (int j = 0; j < model.size(); ++j)
    seg_start[j + 1] = seg_start[j] + model.segments[j].length;

  const int first_ring =
      options.fill == StemFill::Shell ? std::max(0, g.rings - options.shell_rings) : 0;
  const int solid_cap_layers = options.fill == StemFill::Shell ? options.shell_rings : g.layers;
  for (int k = 0; k < g.layers; ++k) {
    const double s = (k + 0.5) * g.layer_spacing;
    const int seg = static_cast<int>(std::min<std::ptrdiff_t>(
        model.size() - 1,
        std::upper_bound(seg_start.begin() + 1, seg_start.end() - 1, s) - (seg_start.begin() + 1)));
    const double z_body = s - 0.5 * (seg_start[seg] + seg_start[seg + 1]);
    const bool cap = k >= g.layers - solid_cap_layers;
    if (options.lattice == StemLattice::Cartesian) {
      const double dp = options.dp;
      const int half = static_cast<int>(std::ceil(radius / dp)) + 1;
      const double inner = cap ? -1.0 : radius - options.shell_rings * dp;
      for (int a = -half; a < half; ++a) {
        for (int b = -half; b < half; ++b) {
          const double x = (a + 0.5) * dp, y = (b + 0.5) * dp;
          const double r = std::hypot(x, y);
          if (r >= radius || (options.fill == StemFill::Shell && r < inner))
            continue;
          StemParticle q;
          q.segment = seg;
          q.body = Eigen::Vector3d(x, y, z_body);
          q.volume = dp * dp * g.layer_spacing;
          g.particles.push_back(q);
        }
      }
      continue;
    }
    for (int i = cap ? 0 : first_ring; i < g.rings; ++i) {
      const double r = (i + 0.5) * dr;
      const int count = std::max(1, static_cast<int>(std::lround(2.0 * kPi * r / dr)));
      const double cell_volume = 2.0 * kPi * r * dr * g.layer_spacing / count;
      const double phase = (k % 2 == 0) ? 0.0 : kPi / count;
      for (int m = 0; m < count; ++m) {
        const double theta = phase + 2.0 * kPi * m / count;
        StemParticle q;
        q.segment = seg;
        q.body = Eigen::Vector3d(r * std::cos(theta), r * std::sin(theta), z_body);
        q.volume = cell_volume;
        g.particles.push_back(q);
      }
    }
  }
  return g;
}

Eigen::Vector3d world_position(const mb::ChainState& state, const StemParticle& particle) {
  const int j = particle.segment;
  return state.position[j] + state.orientation[j].normalized() * particle.body;
}

Eigen::Vector3d world_velocity(const mb::ChainState& state, const StemParticle& particle) {
  const int j = particle.segment;
  const Eigen::Vector3d arm = state.orientation[j].normalized() * particle.body;
  return state.velocity[j] + state.angular_velocity[j].cross(arm);
}

std::size_t remove_fluid_inside(sph::ParticleSet<3>& p, const StemGeometry& geometry,
                                const mb::ChainModel& model, const mb::ChainState& state,
                                double clearance) {
  const double reach = 0.5 * geometry.diameter + clearance;
  const int n = model.size();
  auto inside = [&](const Eigen::Vector3d& x) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d b =
          state.orientation[j].normalized().conjugate() * (x - state.position[j]);
      const double half = 0.5 * model.segments[j].length;
      const double z_hi = (j == n - 1) ? half + clearance : half;
      if (b.z() >= -half && b.z() <= z_hi && std::hypot(b.x(), b.y()) < reach)
        return true;
    }
    return false;
  };
  sph::ParticleSet<3> kept;
  std::size_t removed = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == sph::ParticleKind::Fluid && inside(p.pos[i])) {
      ++removed;
      continue;
    }
    kept.add(p.kind[i], p.pos[i], p.vel[i], p.rho[i], p.mass[i], p.group[i]);
    kept.pos0.back() = p.pos0[i];
  }
  p = std::move(kept);
  return removed;
}

std::int64_t add_stem_particles(sph::ParticleSet<3>& p, const StemGeometry& geometry,
                                const mb::ChainState& state, int group, double rho0) {
  const auto first = static_cast<std::int64_t>(p.size());
  for (const auto& q : geometry.particles) {
    p.add(sph::ParticleKind::MovingBoundary, world_position(state, q), world_velocity(state, q),
          rho0, rho0 * q.volume, group);
  }
  return first;
}

}  // namespace kelp::coupling
