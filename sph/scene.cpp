// Scene building: FluidSceneSpec -> particles on the global lattice (plus cylinder rings),
// options, domain and gauges, with the checks that name the element and line of a problem.
#include "sph/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>

#include <Eigen/Geometry>

#include "sph/geometry.hpp"
#include "sph/mdbc.hpp"
#include "sph/wave_flume.hpp"

namespace kelp::sph {

namespace {

constexpr Real kPi = 3.14159265358979323846;
constexpr Real kLatticeSlack = 1e-6;  // relative tolerance of "a whole number of dp"
// A 3D wave window at least this many smoothing lengths wide (a particle's support, 2h, and its
// periodic image's stay apart by one support).
constexpr Real kMinWindowWidthInH = 6.0;

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

template <int D>
std::string point_text(const Vec<D>& x) {
  const Eigen::Vector3d w = to_world<D>(x);
  return "(" + num(w.x()) + ", " + num(w.y()) + ", " + num(w.z()) + ") m";
}

std::string vec_text(const Eigen::Vector3d& v) {
  return "\"" + num(v.x()) + " " + num(v.y()) + " " + num(v.z()) + "\"";
}

const char* axis_name(int dimension, int axis) {
  if (dimension == 2)
    return axis == 0 ? "x" : "z";
  return axis == 0 ? "x" : (axis == 1 ? "y" : "z");
}

std::string tag(const std::string& element, const std::string& name) {
  return "<" + element + (name.empty() ? "" : " name=\"" + name + "\"") + ">";
}

// One particle before the scene is assembled; `part` indexes Scene::parts.
template <int D>
struct Staged {
  ParticleKind kind;
  Vec<D> pos;
  Vec<D> vel;
  std::size_t part;
};

template <int D>
class Builder {
 public:
  explicit Builder(const FluidSceneSpec& spec) : spec_(spec) {}

  Scene<D> build();

 private:
  [[noreturn]] void fail(int line, const std::string& element_tag, const std::string& msg) const {
    std::string where = spec_.file;
    if (line > 0)
      where += ":" + std::to_string(line);
    throw SceneError(where + ": " + element_tag + ": " + msg);
  }

  void make_domain();
  void check_box(const ScenePart& part, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
  std::size_t add_part(const std::string& element, const std::string& name, int line,
                       ParticleKind kind);
  void stage(const ParticleSet<D>& p, std::size_t part, const Vec<D>& velocity);
  void add_cylinder(const BoundaryCylinderSpec& c);
  void check_inside_domain() const;
  void check_overlaps() const;
  void carve_cylinders();
  void set_densities(const FluidModel<D>& model);
  void assign_mdbc_ghosts(Real h);
  void follow_paddle_with_wall_ghosts(Real h);
  void add_paddle(const WavemakerSceneSpec& w);
  void make_waves(const WavemakerSceneSpec& w, Real g, Real h);
  void add_damping_zones();
  void add_vegetation_zones();
  void add_wave_window(const WaveWindowSceneSpec& w);
  Real check_window_scene(const WaveWindowSceneSpec& w);
  void check_window_ends(const WaveWindowSceneSpec& w, const hydro::StokesWave* stokes,
                         Real length);
  std::shared_ptr<const WindowTarget> make_window_target(const WaveWindowSceneSpec& w, Real depth,
                                                         Real start, Real end);
  void add_window_pistons(const WaveWindowSceneSpec& w,
                          const std::shared_ptr<const WindowTarget>& target, Real start, Real end);
  std::size_t add_window_fluid(const WaveWindowSceneSpec& w, const WindowTarget& target, Real start,
                               Real end, Real depth, Real crest);
  void set_window_densities(const FluidModel<D>& model);

  const FluidSceneSpec& spec_;
  std::optional<std::size_t> paddle_part_;
  const TankSpec* paddle_tank_ = nullptr;
  Scene<D> scene_;
  std::vector<Staged<D>> staged_;
  std::vector<std::optional<Real>> part_surface_;    // hydrostatic surface of fluid-box parts
  std::size_t lattice_end_ = 0;                      // staged_[0, lattice_end_) is on the lattice
  std::optional<std::size_t> window_part_;           // <wave_window>'s fluid
  std::unordered_map<std::size_t, int> part_group_;  // moving-boundary group of a part
  Real window_depth_ = 0;                            // [m] its still-water depth
};

template <int D>
std::size_t Builder<D>::add_part(const std::string& element, const std::string& name, int line,
                                 ParticleKind kind) {
  ScenePart part;
  part.element = element;
  part.name = name;
  part.line = line;
  part.kind = kind;
  scene_.parts.push_back(part);
  part_surface_.emplace_back();
  return scene_.parts.size() - 1;
}

template <int D>
void Builder<D>::stage(const ParticleSet<D>& p, std::size_t part, const Vec<D>& velocity) {
  for (std::size_t i = 0; i < p.size(); ++i)
    staged_.push_back({p.kind[i], p.pos[i], velocity, part});
}

template <int D>
void Builder<D>::make_domain() {
  Domain<D>& dom = scene_.domain;
  dom.lo = to_solver<D>(spec_.domain_lo);
  dom.hi = to_solver<D>(spec_.domain_hi);
  const std::string where = "<domain>";
  for (int k = 0; k < D; ++k) {
    if (!(dom.lo[k] < dom.hi[k])) {
      fail(spec_.domain_line, where,
           "'lo' = " + vec_text(spec_.domain_lo) +
               " is not below 'hi' = " + vec_text(spec_.domain_hi) + " on axis " + axis_name(D, k) +
               "; allowed: lo < hi on every axis");
    }
  }
  if (D == 2 && spec_.periodic_y) {
    fail(spec_.domain_line, where,
         "periodic in y is not possible in a 2D scene (the x-z plane); allowed: "
         "periodic=\"x\" or \"none\"");
  }
  dom.periodic[0] = spec_.periodic_x;
  if (D == 3)
    dom.periodic[1] = spec_.periodic_y;
  const Real dp = spec_.dp;
  for (int k = 0; k < D; ++k) {
    if (!dom.periodic[k])
      continue;
    const Real cells = (dom.hi[k] - dom.lo[k]) / dp;
    if (std::abs(cells - std::round(cells)) > kLatticeSlack * cells) {
      fail(spec_.domain_line, where,
           "the periodic length along " + std::string(axis_name(D, k)) + " is " +
               num(dom.hi[k] - dom.lo[k]) + " m = " + num(cells) + " dp; allowed: a whole " +
               "number of dp = " + num(dp) + " m (so that the lattice closes across the seam)");
    }
  }
}

template <int D>
void Builder<D>::check_box(const ScenePart& part, const Eigen::Vector3d& lo,
                           const Eigen::Vector3d& hi) {
  const Vec<D> a = to_solver<D>(lo), b = to_solver<D>(hi);
  for (int k = 0; k < D; ++k) {
    if (!(a[k] < b[k])) {
      fail(part.line, tag(part.element, part.name),
           "'lo' = " + vec_text(lo) + " is not below 'hi' = " + vec_text(hi) + " on axis " +
               axis_name(D, k) + "; allowed: lo < hi on every axis");
    }
    if (b[k] - a[k] < spec_.dp * (1 - kLatticeSlack)) {
      fail(part.line, tag(part.element, part.name),
           "the box is " + num(b[k] - a[k]) + " m thick along " + axis_name(D, k) +
               ", less than dp = " + num(spec_.dp) +
               " m: dp is too coarse for it; allowed: at least dp on every axis");
    }
  }
}

template <int D>
void Builder<D>::add_cylinder(const BoundaryCylinderSpec& c) {
  const std::size_t part =
      add_part("boundary_cylinder", c.name, c.line, ParticleKind::FixedBoundary);
  const std::string where = tag("boundary_cylinder", c.name);
  const Real dp = spec_.dp;
  if (c.radius < dp) {
    fail(c.line, where,
         "radius " + num(c.radius) + " m is smaller than dp = " + num(dp) +
             " m: dp is too coarse for the cylinder; allowed: radius >= dp");
  }
  Eigen::Vector3d axis = c.axis ? *c.axis : Eigen::Vector3d::UnitZ();
  if (D == 2) {
    if (c.axis && std::abs(std::abs(c.axis->normalized().y()) - 1.0) > 1e-9) {
      fail(c.line, where,
           "'axis' = " + vec_text(*c.axis) +
               " is not out of the plane: a 2D scene lies in the x-z plane, where a cylinder is "
               "the circle of its section; allowed: axis=\"0 1 0\" or no axis");
    }
    if (c.length) {
      fail(c.line, where,
           "'length' is given in a 2D scene, where a cylinder is a circle in the x-z plane; "
           "allowed: no length in 2D");
    }
  } else if (!c.length) {
    fail(c.line, where, "missing attribute 'length' [m]; allowed: real >= dp, required in 3D");
  } else if (*c.length < dp) {
    fail(c.line, where,
         "length " + num(*c.length) + " m is smaller than dp = " + num(dp) +
             " m; allowed: length >= dp");
  }
  axis.normalize();
  const int max_rings = static_cast<int>(std::floor(c.radius / dp + kLatticeSlack));
  const int rings = c.filled ? max_rings : std::min(c.layers, max_rings);
  std::vector<Eigen::Vector2d> section;  // in the plane perpendicular to the axis
  for (int k = 0; k < rings; ++k) {
    const Real r = c.radius - (k + 0.5) * dp;
    const int n = std::max(3, static_cast<int>(std::lround(2 * kPi * r / dp)));
    const Real offset = (k % 2) * 0.5;  // stagger successive rings
    for (int j = 0; j < n; ++j) {
      const Real phi = 2 * kPi * (j + offset) / n;
      section.emplace_back(r * std::cos(phi), r * std::sin(phi));
    }
  }
  if (rings == max_rings && c.radius - (rings - 0.5) * dp >= dp)
    section.emplace_back(0.0, 0.0);  // the hole inside the innermost ring is >= dp/2 wide
  const Vec<D> zero = Vec<D>::Zero();
  if (D == 2) {
    for (const Eigen::Vector2d& s : section) {
      const Eigen::Vector3d x = c.base + Eigen::Vector3d(s.x(), 0.0, s.y());
      staged_.push_back({ParticleKind::FixedBoundary, to_solver<D>(x), zero, part});
    }
    return;
  }
  Eigen::Index least = 0;  // the world axis least aligned with the cylinder's
  axis.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d e1 = axis.cross(Eigen::Vector3d(Eigen::Vector3d::Unit(least))).normalized();
  const Eigen::Vector3d e2 = axis.cross(e1);
  const int slices = std::max(1, static_cast<int>(std::lround(*c.length / dp)));
  const Real dl = *c.length / slices;
  for (int s = 0; s < slices; ++s) {
    const Eigen::Vector3d centre = c.base + (s + 0.5) * dl * axis;
    for (const Eigen::Vector2d& q : section) {
      const Eigen::Vector3d x = centre + q.x() * e1 + q.y() * e2;
      staged_.push_back({ParticleKind::FixedBoundary, to_solver<D>(x), zero, part});
    }
  }
}

// The paddle stands in the tank whose inner x range holds its face, across that tank's inner
// width, from its bed to the top of its walls (sph/wave_flume.hpp add_piston_paddle).
template <int D>
void Builder<D>::add_paddle(const WavemakerSceneSpec& w) {
  const std::string where = "<wavemaker>";
  const Real dp = spec_.dp;
  for (const TankSpec& t : spec_.tanks) {
    if (t.lo.x() < w.x && w.x < t.hi.x()) {
      paddle_tank_ = &t;
      break;
    }
  }
  if (paddle_tank_ == nullptr) {
    std::string ranges;
    for (const TankSpec& t : spec_.tanks)
      ranges += (ranges.empty() ? "" : ", ") + std::string("(") + num(t.lo.x()) + ", " +
                num(t.hi.x()) + ") m (line " + std::to_string(t.line) + ")";
    fail(w.line, where,
         "attribute 'x' = " + num(w.x) + " m: the paddle face is not inside a <tank>" +
             (ranges.empty() ? " (the scene has none)" : " (inner x ranges " + ranges + ")") +
             "; allowed: x strictly inside the inner x range of a <tank>");
  }
  if (w.x - w.layers * dp <= paddle_tank_->lo.x()) {
    fail(w.line, where,
         "attribute 'x' = " + num(w.x) + " m with layers=\"" + std::to_string(w.layers) +
             "\": the paddle's back face " + num(w.x - w.layers * dp) +
             " m is not inside the <tank> at line " + std::to_string(paddle_tank_->line) +
             " (inner x from " + num(paddle_tank_->lo.x()) +
             " m); allowed: x - layers dp above the tank's lo x, with room for the stroke");
  }
  const std::size_t part = add_part("wavemaker", "", w.line, ParticleKind::MovingBoundary);
  paddle_part_ = part;
  LatticeBox<D> span{to_solver<D>(paddle_tank_->lo), to_solver<D>(paddle_tank_->hi)};
  ParticleSet<D> p;
  add_piston_paddle<D>(p, w.x, span, w.layers, dp, spec_.rho0, scene_.paddle_group);
  stage(p, part, Vec<D>::Zero());
}

// The paddle motion and its checks: the paddle must keep clear of the tank's back wall and of
// the domain over its whole excursion.
template <int D>
void Builder<D>::make_waves(const WavemakerSceneSpec& w, Real g, Real h) {
  const std::string where = "<wavemaker>";
  if (!(g > 0)) {
    fail(w.line, where,
         "a wavemaker needs gravity, and the case has none; allowed: a <gravity> element, e.g. "
         "acceleration=\"0 0 -9.81\"");
  }
  const Real depth = w.depth ? *w.depth : scene_.model.opt.h_swl;
  const Real dp = spec_.dp;
  const Real wall_height = paddle_tank_->hi.z() - paddle_tank_->lo.z();
  if (!(depth > 0 && depth <= wall_height)) {
    fail(w.line, where,
         std::string("the water depth ") + (w.depth ? "'depth'" : "(the <fluid> h_swl)") + " = " +
             num(depth) + " m is not within the paddle's <tank> at line " +
             std::to_string(paddle_tank_->line) + " (walls " + num(wall_height) +
             " m high); allowed: 0 < depth <= " + num(wall_height) + " m");
  }
  try {
    if (w.wave == WaveKind::Regular) {
      auto regular = std::make_shared<hydro::RegularPistonWavemaker>(
          w.height, w.period, depth, w.order, w.ramp_periods, g, w.x, w.second_order);
      scene_.paddle_max_excursion = regular->max_excursion();
      scene_.wave_warnings = regular->warnings();
      scene_.regular_wave = regular;
      scene_.paddle_motion = regular;
    } else {
      hydro::JonswapSea sea(w.jonswap, depth, g, w.x);
      auto irregular =
          std::make_shared<hydro::IrregularPistonWavemaker>(sea, w.ramp_periods * w.jonswap.tp);
      // Largest |X| over one repeat period 1/df of the record, sampled at Tp/100.
      const Real repeat = 1.0 / sea.df(), step = w.jonswap.tp / 100.0;
      Real largest = 0;
      for (Real t = 0; t < repeat; t += step)
        largest = std::max(largest, std::abs(irregular->displacement(t)));
      scene_.paddle_max_excursion = largest;
      scene_.paddle_motion = irregular;
    }
  } catch (const std::invalid_argument& e) {
    fail(w.line, where, e.what());
  }
  scene_.paddle_record_interval = w.record_interval;
  const Real back = w.x - w.layers * dp - scene_.paddle_max_excursion;
  if (back < paddle_tank_->lo.x()) {
    fail(w.line, where,
         "attribute 'x' = " + num(w.x) + " m: the paddle's back face travels to " + num(back) +
             " m (x - layers dp - largest excursion " + num(scene_.paddle_max_excursion) +
             " m), behind the inner wall of the <tank> at line " +
             std::to_string(paddle_tank_->line) + " at " + num(paddle_tank_->lo.x()) +
             " m; allowed: x >= " +
             num(paddle_tank_->lo.x() + w.layers * dp + scene_.paddle_max_excursion) +
             " m, or a tank lo x further back");
  }
  const Real front = w.x + scene_.paddle_max_excursion;
  if (!scene_.domain.periodic[0] && front > scene_.domain.hi[0]) {
    fail(w.line, where,
         "attribute 'x' = " + num(w.x) + " m: the paddle face travels to " + num(front) +
             " m, outside the <domain> (line " + std::to_string(spec_.domain_line) +
             "); allowed: a paddle inside the domain over its whole stroke");
  }
  if (w.active_absorption) {
    ActiveAbsorption<D> a;
    a.face_x = w.x;
    a.depth = depth;
    a.still_level = paddle_tank_->lo.z() + depth;
    a.gauge_offset = w.absorption_offset ? *w.absorption_offset : 2 * h + dp;
    a.gauge_y = 0.5 * (paddle_tank_->lo.y() + paddle_tank_->hi.y());
    a.drift_time = w.absorption_drift_time;
    a.max_correction = back - paddle_tank_->lo.x();  // room behind the paddle's design stroke
    scene_.absorption = a;
  }
}

// Damping zones along x, inside the inner x range of a tank (or the domain without tanks).
// Canopy drag regions: a box inside the domain (x, and y in 3D), lo below hi, the canopy's
// solid fraction below 1; C_D from the zone's drag law (hydro::luhar_nepf_drag).
template <int D>
void Builder<D>::add_vegetation_zones() {
  for (const VegetationZoneSceneSpec& z : spec_.vegetation_zones) {
    const std::string where = tag("vegetation_zone", z.name);
    if (spec_.scheme != TimeScheme::Symplectic) {
      // Verlet's two leapfrog sequences would each see the after-step drag every other step.
      fail(z.line, where,
           "the <fluid> (line " + std::to_string(spec_.line) +
               ") has scheme=\"verlet\"; allowed: scheme=\"symplectic\" (Verlet's two leapfrog "
               "sequences would each feel the zone every other step, at half strength)");
    }
    const Vec<D> lo = to_solver<D>(z.lo), hi = to_solver<D>(z.hi);
    const char* axes = D == 2 ? "xz" : "xyz";
    for (int k = 0; k < D; ++k) {
      const std::string axis(1, axes[k]);
      if (!(hi[k] > lo[k])) {
        fail(z.line, where,
             "attribute 'hi' has " + axis + " = " + num(hi[k]) + " m, not above lo's " +
                 num(lo[k]) + " m; allowed: hi above lo in every coordinate" +
                 (D == 2 ? " but y" : ""));
      }
      const bool vertical = k == D - 1;
      if (lo[k] < scene_.domain.lo[k] - kLatticeSlack * spec_.dp ||
          (!vertical && hi[k] > scene_.domain.hi[k] + kLatticeSlack * spec_.dp)) {
        fail(z.line, where,
             "the box's " + axis + " range [" + num(lo[k]) + ", " + num(hi[k]) +
                 "] m leaves the <domain> (line " + std::to_string(spec_.domain_line) +
                 "), whose " + axis + " range is [" + num(scene_.domain.lo[k]) + ", " +
                 num(scene_.domain.hi[k]) + "] m; allowed: a zone inside the domain");
      }
    }
    const double phi = z.density * 3.14159265358979323846 * z.diameter * z.diameter / 4.0;
    if (!(phi < 0.5)) {
      fail(z.line, where,
           "attributes 'density' = " + num(z.density) + " stems/m^2 and 'diameter' = " +
               num(z.diameter) + " m give a solid fraction N pi D^2/4 = " + num(phi) +
               "; allowed: below 0.5 (a canopy of separate stems)");
    }
    VegetationZoneSpec v;
    for (int k = 0; k < D; ++k) {
      v.lo.push_back(lo[k]);
      v.hi.push_back(hi[k]);
    }
    v.diameter = z.diameter;
    v.density = z.density;
    v.cd = z.drag == hydro::MorisonParams::DragLaw::Constant
               ? z.cd
               : hydro::luhar_nepf_drag(z.kc ? *z.kc : 0.0);
    v.ca = z.ca;
    scene_.vegetation_zones.push_back(v);
  }
}

template <int D>
void Builder<D>::add_damping_zones() {
  for (const DampingZoneSceneSpec& z : spec_.damping_zones) {
    const std::string where = "<damping_zone>";
    Real lo = scene_.domain.lo[0], hi = scene_.domain.hi[0];
    std::string what = "the <domain> (line " + std::to_string(spec_.domain_line) + ")";
    for (const TankSpec& t : spec_.tanks) {
      if (t.lo.x() <= std::min(z.start, z.end) + kLatticeSlack * spec_.dp) {
        lo = t.lo.x();
        hi = t.hi.x();
        what = "the <tank> at line " + std::to_string(t.line);
        break;
      }
    }
    for (const char* attr : {"start", "end"}) {
      const Real v = std::string(attr) == "start" ? z.start : z.end;
      if (v < lo - kLatticeSlack * spec_.dp || v > hi + kLatticeSlack * spec_.dp) {
        fail(z.line, where,
             "attribute '" + std::string(attr) + "' = " + num(v) + " m lies outside " + what +
                 ", whose inner x range is [" + num(lo) + ", " + num(hi) +
                 "] m; allowed: start and end inside it");
      }
    }
    if (z.start == z.end) {
      fail(z.line, where,
           "attributes 'start' and 'end' are both " + num(z.start) +
               " m; allowed: a zone of nonzero length (end > start: damping towards +x)");
    }
    DampingZoneSpec d;
    d.start = z.start;
    d.end = z.end;
    d.beta = z.beta;
    d.axis = 0;
    scene_.damping_zones.push_back(d);
  }
}

template <int D>
void Builder<D>::check_inside_domain() const {
  const Domain<D>& dom = scene_.domain;
  for (const Staged<D>& s : staged_) {
    for (int k = 0; k < D; ++k) {
      const Real x = s.pos[k];
      const bool out =
          dom.periodic[k] ? (x < dom.lo[k] || x >= dom.hi[k]) : (x < dom.lo[k] || x > dom.hi[k]);
      if (!out)
        continue;
      const ScenePart& part = scene_.parts[s.part];
      std::string why;
      if (part.element == "tank")
        why = " (its walls are 'layers' dp thick, outside lo and hi on the sides and below lo)";
      fail(part.line, tag(part.element, part.name),
           "a particle at " + point_text<D>(s.pos) + " lies outside the <domain> (line " +
               std::to_string(spec_.domain_line) + ") on axis " + axis_name(D, k) + ": " + num(x) +
               " m not in [" + num(dom.lo[k]) + ", " + num(dom.hi[k]) + "] m" + why +
               "; allowed: every part inside the domain");
    }
  }
}

template <int D>
struct LatticeKeyHash {
  std::size_t operator()(const std::array<long, D>& k) const {
    std::size_t h = 1469598103934665603ull;
    for (long v : k)
      h = (h ^ static_cast<std::size_t>(v)) * 1099511628211ull;
    return h;
  }
};

template <int D>
void Builder<D>::check_overlaps() const {
  std::unordered_map<std::array<long, D>, std::size_t, LatticeKeyHash<D>> owner;
  owner.reserve(lattice_end_);
  for (std::size_t i = 0; i < lattice_end_; ++i) {
    std::array<long, D> key{};
    for (int k = 0; k < D; ++k)
      key[k] = std::lround(staged_[i].pos[k] / spec_.dp - 0.5);
    const auto [it, fresh] = owner.emplace(key, i);
    if (fresh)
      continue;
    const ScenePart& first = scene_.parts[staged_[it->second].part];
    const ScenePart& second = scene_.parts[staged_[i].part];
    std::string hint = "parts that share no lattice point";
    if (first.kind == ParticleKind::Fluid || second.kind == ParticleKind::Fluid)
      hint += " (fluid inside a tank's inner region, not in its walls or in a boundary box)";
    fail(second.line, tag(second.element, second.name),
         "overlaps the " + tag(first.element, first.name) + " at line " +
             std::to_string(first.line) + ": both put a particle at " +
             point_text<D>(staged_[i].pos) + "; allowed: " + hint);
  }
}

template <int D>
void Builder<D>::carve_cylinders() {
  const Real dp = spec_.dp;
  std::vector<Staged<D>> kept;
  kept.reserve(staged_.size());
  for (const Staged<D>& s : staged_) {
    bool inside = false;
    if (s.kind == ParticleKind::Fluid) {
      const Eigen::Vector3d x = to_world<D>(s.pos);
      for (const BoundaryCylinderSpec& c : spec_.cylinders) {
        const Real reach = c.radius + 0.5 * dp;
        if (D == 2) {
          const Eigen::Vector3d d = x - c.base;
          inside = inside || (d.x() * d.x() + d.z() * d.z() < reach * reach);
          continue;
        }
        const Eigen::Vector3d a = (c.axis ? *c.axis : Eigen::Vector3d::UnitZ()).normalized();
        const Real t = (x - c.base).dot(a);
        const Real radial = (x - c.base - t * a).norm();
        inside = inside || (t > -0.5 * dp && t < *c.length + 0.5 * dp && radial < reach);
      }
    }
    if (!inside)
      kept.push_back(s);
  }
  staged_.swap(kept);
}

template <int D>
void Builder<D>::set_densities(const FluidModel<D>& model) {
  ParticleSet<D>& p = scene_.particles;
  const Real g = model.opt.gravity.norm();
  auto hydrostatic = [&](Real surface, Real z) {
    const Real depth = surface - z;
    return depth > 0 ? model.eos.density(model.opt.rho0 * g * depth) : model.opt.rho0;
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::optional<Real>& surface = part_surface_[staged_[i].part];
    if (p.kind[i] == ParticleKind::Fluid && surface)
      p.rho[i] = hydrostatic(*surface, p.pos[i][D - 1]);
  }
  // Boundary particles within 2h of a hydrostatic fluid particle take the hydrostatic density
  // of that particle's box (the nearest such particle decides), so that DBC walls balance the
  // water's pressure at t = 0.
  CellGrid<D> grid(scene_.domain, 2 * model.h, 1);
  grid.build(p.pos);
  const Real r2max = 4 * model.h * model.h;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i]))
      continue;
    Real best = r2max;
    std::optional<Real> surface;
    grid.for_each_candidate(i, p.pos, [&](std::size_t j, const Vec<D>&, Real r2) {
      if (!is_fluid(p.kind[j]) || r2 >= best)
        return;
      const std::optional<Real>& s = part_surface_[staged_[j].part];
      if (!s)
        return;
      best = r2;
      surface = s;
    });
    if (surface)
      p.rho[i] = hydrostatic(*surface, p.pos[i][D - 1]);
  }
}

template <int D>
Scene<D> Builder<D>::build() {
  const Real dp = spec_.dp;
  const std::string fluid_tag = "<fluid>";
  if (!(dp > 0))
    fail(spec_.line, fluid_tag, "dp = " + num(dp) + " m; allowed: dp > 0");
  make_domain();
  FluidOptions<D> opt;
  opt.dp = dp;
  opt.kernel = spec_.kernel;
  opt.coefh = spec_.coefh;
  opt.rho0 = spec_.rho0;
  opt.gamma = spec_.gamma;
  opt.coefsound = spec_.coefsound;
  opt.c0 = spec_.c0;
  opt.gravity = to_solver<D>(spec_.gravity);
  opt.diffusion = spec_.diffusion;
  opt.delta = spec_.delta;
  opt.viscosity = spec_.viscosity;
  opt.alpha = spec_.alpha;
  opt.nu = spec_.nu;
  opt.turbulence = spec_.turbulence;
  opt.scheme = spec_.scheme;
  opt.verlet_euler_every = spec_.verlet_euler_every;
  opt.cfl = spec_.cfl;
  opt.boundary = spec_.boundary;
  opt.deterministic = spec_.deterministic;
  opt.neighbour_skin = spec_.neighbour_skin;
  opt.outflow = spec_.outflow;
  opt.max_removed_fraction = spec_.max_removed_fraction;

  const Vec<D> zero = Vec<D>::Zero();
  const bool periodic[3] = {scene_.domain.periodic[0], D == 3 && scene_.domain.periodic[D - 2],
                            false};
  for (const FluidBoxSpec& b : spec_.fluid_boxes) {
    const std::size_t part = add_part("fluid_box", b.name, b.line, ParticleKind::Fluid);
    check_box(scene_.parts[part], b.lo, b.hi);
    ParticleSet<D> p;
    add_box<D>(p, ParticleKind::Fluid, {to_solver<D>(b.lo), to_solver<D>(b.hi)}, dp, spec_.rho0);
    stage(p, part, to_solver<D>(b.velocity));
    if (b.hydrostatic)
      part_surface_[part] = b.surface ? *b.surface : b.hi.z();
  }
  for (const TankSpec& t : spec_.tanks) {
    const std::size_t part = add_part("tank", t.name, t.line, ParticleKind::FixedBoundary);
    check_box(scene_.parts[part], t.lo, t.hi);
    ParticleSet<D> p;
    add_tank<D>(p, {to_solver<D>(t.lo), to_solver<D>(t.hi)}, dp, spec_.rho0, t.layers, periodic);
    stage(p, part, zero);
  }
  for (const BoundaryBoxSpec& b : spec_.boundary_boxes) {
    const std::size_t part = add_part("boundary_box", b.name, b.line, ParticleKind::FixedBoundary);
    check_box(scene_.parts[part], b.lo, b.hi);
    ParticleSet<D> p;
    add_box<D>(p, ParticleKind::FixedBoundary, {to_solver<D>(b.lo), to_solver<D>(b.hi)}, dp,
               spec_.rho0);
    stage(p, part, zero);
  }
  if (spec_.wavemaker)
    add_paddle(*spec_.wavemaker);
  if (spec_.wave_window)
    add_wave_window(*spec_.wave_window);
  lattice_end_ = staged_.size();
  for (const BoundaryCylinderSpec& c : spec_.cylinders)
    add_cylinder(c);

  check_inside_domain();
  check_overlaps();
  carve_cylinders();

  // Assemble: ids are the final insertion order (fluid boxes, tanks, boundary boxes,
  // cylinders, each in file order).
  const Real mass = spec_.rho0 * std::pow(dp, D);
  Real z_min = 0, z_max = 0;
  bool any_fluid = false;
  for (const Staged<D>& s : staged_) {
    const auto group = part_group_.find(s.part);
    scene_.particles.add(s.kind, s.pos, s.vel, spec_.rho0, mass,
                         paddle_part_ && s.part == *paddle_part_ ? scene_.paddle_group
                         : group != part_group_.end()            ? group->second
                                                                 : 0);
    ++scene_.parts[s.part].particles;
    if (is_fluid(s.kind)) {
      const Real z = s.pos[D - 1];
      z_min = any_fluid ? std::min(z_min, z) : z;
      z_max = any_fluid ? std::max(z_max, z) : z;
      any_fluid = true;
    }
  }
  if (!any_fluid) {
    fail(spec_.line, fluid_tag,
         "the scene has no fluid particles; allowed: at least one <fluid_box> with particles");
  }
  opt.h_swl = spec_.h_swl ? *spec_.h_swl : window_part_ ? window_depth_ : (z_max - z_min + dp);
  scene_.model = [&] {
    try {
      return make_fluid_model(opt);
    } catch (const std::invalid_argument& e) {
      fail(spec_.line, fluid_tag, e.what());
    }
  }();
  const FluidModel<D>& model = scene_.model;
  set_densities(model);
  if (window_part_)
    set_window_densities(model);
  if (spec_.boundary == BoundaryMethod::Mdbc)
    assign_mdbc_ghosts(model.h);
  if (spec_.wavemaker)
    make_waves(*spec_.wavemaker, model.opt.gravity.norm(), model.h);
  if (spec_.wavemaker && spec_.boundary == BoundaryMethod::Mdbc)
    follow_paddle_with_wall_ghosts(model.h);
  add_damping_zones();
  add_vegetation_zones();

  for (const GaugeSceneSpec& g : spec_.gauges) {
    GaugeSpec<D> gs;
    gs.name = g.name;
    gs.quantity = g.quantity;
    gs.point = to_solver<D>(g.point);
    gs.interval = g.interval;
    for (int k = 0; k < D; ++k) {
      if (g.quantity == GaugeQuantity::Elevation && k == D - 1)
        continue;  // the height of an elevation gauge is not used
      if (gs.point[k] < scene_.domain.lo[k] || gs.point[k] > scene_.domain.hi[k]) {
        fail(g.line, tag("gauge", g.name),
             "'point' = " + vec_text(g.point) + " lies outside the <domain> (line " +
                 std::to_string(spec_.domain_line) + ") on axis " + axis_name(D, k) +
                 "; allowed: a point inside the domain");
      }
    }
    scene_.gauges.push_back(gs);
  }
  return std::move(scene_);
}

// The wave window (sph/wave_window.hpp): the fluid of the scene's one tank under the target
// wave's surface at t = 0, with the target's velocity; the target and the relaxation zones.
// The scene around a window: gravity, no paddle, one tank, no other fluid, a depth; returns
// the depth.
template <int D>
Real Builder<D>::check_window_scene(const WaveWindowSceneSpec& w) {
  const std::string where = "<wave_window>";
  const Real g = spec_.gravity.norm();
  if (!(g > 0)) {
    fail(w.line, where,
         "a wave window needs gravity, and the case has none; allowed: a <gravity> element, "
         "e.g. acceleration=\"0 0 -9.81\"");
  }
  if (spec_.wavemaker) {
    fail(w.line, where,
         "the window carries its wave without a paddle, and the scene has a <wavemaker> (line " +
             std::to_string(spec_.wavemaker->line) +
             "); allowed: a <wave_window> or a <wavemaker>, not both");
  }
  if (spec_.tanks.size() != 1) {
    fail(w.line, where,
         "the window fills the inner region of the scene's one <tank>, and the scene has " +
             std::to_string(spec_.tanks.size()) + "; allowed: exactly one <tank>");
  }
  if (!spec_.fluid_boxes.empty()) {
    fail(w.line, where,
         "the window makes its own fluid, and the scene has a <fluid_box> (line " +
             std::to_string(spec_.fluid_boxes.front().line) +
             "); allowed: no <fluid_box> with a <wave_window>");
  }
  const TankSpec& t = spec_.tanks.front();
  const std::string tank_where = "the <tank> at line " + std::to_string(t.line);
  if (!w.depth && !spec_.h_swl) {
    fail(w.line, where,
         "missing attribute 'depth' [m], and the <fluid> has no h_swl to take it from; "
         "allowed: depth > 0, or h_swl on <fluid>");
  }
  return w.depth ? *w.depth : *spec_.h_swl;
}

// The window's ends against the domain: walls need it closed in x, periodic ends a periodic
// domain a whole number of wavelengths long; a 3D window periodic sides at least 6 h apart.
template <int D>
void Builder<D>::check_window_ends(const WaveWindowSceneSpec& w, const hydro::StokesWave* stokes,
                                   Real length) {
  const std::string where = "<wave_window>";
  const Real dp = spec_.dp;
  const TankSpec& t = spec_.tanks.front();
  const std::string tank_where = "the <tank> at line " + std::to_string(t.line);
  const bool periodic_x = scene_.domain.periodic[0];
  if (w.ends == WindowEnds::Walls && periodic_x) {
    fail(w.line, where,
         "ends=\"walls\" but the <domain> (line " + std::to_string(spec_.domain_line) +
             ") is periodic in x; allowed: ends=\"periodic\", or a domain not periodic in x");
  }
  if (w.ends == WindowEnds::Periodic) {
    if (!periodic_x) {
      fail(w.line, where,
           "ends=\"periodic\" but the <domain> (line " + std::to_string(spec_.domain_line) +
               ") is not periodic in x; allowed: periodic=\"x\" or \"xy\" on the domain, or "
               "ends=\"walls\"");
    }
    const Real domain_length = scene_.domain.hi[0] - scene_.domain.lo[0];
    if (std::abs(domain_length - length) > 0.5 * dp) {
      fail(w.line, where,
           "ends=\"periodic\": the inner x range of " + tank_where + " (" + num(length) +
               " m) is not the <domain>'s periodic length " + num(domain_length) +
               " m; allowed: the tank spanning the domain along x");
    }
    // A recorded target has pistons (make_window_target): only a Stokes wave has a length.
    const Real lambda = stokes ? stokes->wavelength() : length;
    const Real waves = std::max(Real(1), std::round(length / lambda));
    if (std::abs(length - waves * lambda) > dp) {
      fail(w.line, where,
           "ends=\"periodic\": the window's length " + num(length) + " m is not a whole " +
               "number of wavelengths (lambda = " + num(lambda) + " m); allowed: length " +
               "within dp = " + num(dp) + " m of n lambda, e.g. " + num(waves * lambda) + " m");
    }
  }
  if constexpr (D == 3) {
    if (!scene_.domain.periodic[1]) {
      fail(w.line, where,
           "a 3D window has periodic sides in y, and the <domain> (line " +
               std::to_string(spec_.domain_line) +
               ") is not periodic in y; allowed: periodic=\"y\" or \"xy\"");
    }
    const Real h = spec_.coefh * std::sqrt(Real(D)) * dp;
    const Real width = t.hi.y() - t.lo.y();
    if (width < kMinWindowWidthInH * h * (1 - kLatticeSlack)) {
      fail(w.line, where,
           "the window's width (the y extent of " + tank_where + ") is " + num(width) +
               " m, under " + num(kMinWindowWidthInH) + " h = " + num(kMinWindowWidthInH * h) +
               " m (h = coefh sqrt(3) dp): a particle would see its own periodic image "
               "within a few kernel supports; allowed: width >= " +
               num(kMinWindowWidthInH * h) + " m");
    }
  }
}

// A flux-following piston at each end of the window, `piston_layers` thick behind its face.
template <int D>
void Builder<D>::add_window_pistons(const WaveWindowSceneSpec& w,
                                    const std::shared_ptr<const WindowTarget>& target, Real start,
                                    Real end) {
  const std::string where = "<wave_window>";
  const Real dp = spec_.dp;
  const TankSpec& t = spec_.tanks.front();
  const std::string tank_where = "the <tank> at line " + std::to_string(t.line);
  const Real thick = w.piston_layers * dp;
  for (int side = 0; side < 2; ++side) {
    const Real face = side == 0 ? start : end;
    auto motion = std::make_shared<WindowPistonMotion>(target, face);
    const auto [lowest, highest] = motion->travel();
    const Real back = side == 0 ? face - thick + lowest : face + thick + highest;
    const Real wall = side == 0 ? t.lo.x() : t.hi.x();
    if (side == 0 ? back < wall : back > wall) {
      const char* attr = side == 0 ? "start" : "end";
      fail(w.line, where,
           std::string("attribute '") + attr + "' = " + num(face) + " m: the piston's back " +
               "face travels to " + num(back) + " m (" + std::to_string(w.piston_layers) +
               " layers of dp and a travel of " + num(lowest) + " ... " + num(highest) +
               " m), beyond the inner " + "wall of " + tank_where + " at " + num(wall) +
               " m; allowed: " + attr + (side == 0 ? " >= " : " <= ") + num(face + wall - back) +
               " m, or a longer tank");
    }
    const Real cells = face / dp;
    if (std::abs(cells - std::round(cells)) > kLatticeSlack * std::max(Real(1), std::abs(cells))) {
      fail(w.line, where,
           std::string("attribute '") + (side == 0 ? "start" : "end") + "' = " + num(face) +
               " m is not a whole number of dp = " + num(dp) +
               " m; allowed: a multiple of dp (the piston's face on the lattice)");
    }
    const std::size_t piston_part =
        add_part("wave_window", side == 0 ? "piston at start" : "piston at end", w.line,
                 ParticleKind::MovingBoundary);
    const int group = kWindowPistonGroups[side];
    part_group_[piston_part] = group;
    Eigen::Vector3d lo = t.lo, hi = t.hi;
    lo.x() = side == 0 ? face - thick : face;
    hi.x() = side == 0 ? face : face + thick;
    ParticleSet<D> pp;
    add_box<D>(pp, ParticleKind::MovingBoundary, {to_solver<D>(lo), to_solver<D>(hi)}, dp,
               spec_.rho0, group);
    stage(pp, piston_part, Vec<D>::Zero());
    scene_.window_pistons.push_back({side == 0 ? "start" : "end", group, motion});
  }
}

// The window's fluid: the lattice points between start and end under eta(x, 0), with the
// target's velocity; returns its part.
template <int D>
std::size_t Builder<D>::add_window_fluid(const WaveWindowSceneSpec& w, const WindowTarget& target,
                                         Real start, Real end, Real depth, Real crest) {
  const Real dp = spec_.dp;
  const TankSpec& t = spec_.tanks.front();
  const Real bed = t.lo.z();
  const std::size_t part = add_part("wave_window", "", w.line, ParticleKind::Fluid);
  window_part_ = part;
  window_depth_ = depth;
  Eigen::Vector3d hi = t.hi;
  hi.z() = bed + depth + crest + dp;
  ParticleSet<D> p;
  add_box<D>(p, ParticleKind::Fluid, {to_solver<D>(t.lo), to_solver<D>(hi)}, dp, spec_.rho0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Real x = p.pos[i][0], z = p.pos[i][D - 1] - bed;
    if (x <= start || x >= end || z >= depth + target.eta(x, 0.0))
      continue;
    Vec<D> v = Vec<D>::Zero();
    v[0] = static_cast<Real>(target.u(x, z, 0.0));
    v[D - 1] = static_cast<Real>(target.w(x, z, 0.0));
    staged_.push_back({ParticleKind::Fluid, p.pos[i], v, part});
  }
  return part;
}

// The wave window (docs/WAVES.md, "Wave window"): its checks, its ends, its fluid started
// from the target wave, and the relaxation zones.
template <int D>
void Builder<D>::add_wave_window(const WaveWindowSceneSpec& w) {
  const std::string where = "<wave_window>";
  const Real depth = check_window_scene(w);
  const TankSpec& t = spec_.tanks.front();
  const std::string tank_where = "the <tank> at line " + std::to_string(t.line);
  const bool pistons = w.ends == WindowEnds::Pistons;
  if (!pistons && (w.start || w.end)) {
    fail(w.line, where,
         std::string("attribute '") + (w.start ? "start" : "end") + "' is given with ends=\"" +
             word_of(w.ends) + "\": the window is then the inner x range of " + tank_where +
             "; allowed: start and end only with ends=\"pistons\"");
  }
  if (pistons && spec_.boundary == BoundaryMethod::Mdbc) {
    fail(w.line, where,
         "ends=\"pistons\" with boundary=\"mdbc\": the ghost nodes of the pistons and of the "
         "bed they slide over are not done; allowed: boundary=\"dbc\" on <fluid>, or "
         "ends=\"walls\" / \"periodic\"");
  }
  const Real start = w.start ? *w.start : t.lo.x(), end = w.end ? *w.end : t.hi.x();
  const Real bed = t.lo.z();
  const Real length = end - start;
  if (!(start < end)) {
    fail(w.line, where,
         "attribute 'start' = " + num(start) + " m is not below 'end' = " + num(end) +
             " m; allowed: start < end");
  }
  if (!(2 * w.zone < length)) {
    fail(w.line, where,
         "attribute 'zone' = " + num(w.zone) + " m: the two relaxation zones (" + num(2 * w.zone) +
             " m) do not fit in the window's fluid length " + num(length) +
             " m (the inner x range [" + num(start) + ", " + num(end) + "] m of " + tank_where +
             "); allowed: zone < " + num(0.5 * length) + " m, or a longer tank");
  }
  const std::shared_ptr<const WindowTarget> target = make_window_target(w, depth, start, end);
  const Real crest = std::max(Real(0), static_cast<Real>(target->highest_crest(start, end)));
  if (bed + depth + crest > t.hi.z()) {
    fail(w.line, where,
         "the wave's crest reaches z = " + num(bed + depth + crest) + " m, above the walls of " +
             tank_where + " (top " + num(t.hi.z()) + " m); allowed: a tank whose hi z is at " +
             "least bed + depth + crest");
  }
  check_window_ends(w, target->stokes_wave(), length);
  if (pistons)
    add_window_pistons(w, target, start, end);
  const std::size_t part = add_window_fluid(w, *target, start, end, depth, crest);
  part_surface_[part] = bed + depth;  // the walls near it: hydrostatic to the still level
  scene_.window_target = target;
  RelaxationZonesSpec rz;
  rz.start = start;
  rz.end = end;
  rz.zone = w.zone;
  rz.rate = w.rate;
  rz.density = w.relax == WindowRelaxation::VelocityDensity;
  rz.periodic = w.ends == WindowEnds::Periodic;
  rz.bed = bed;
  scene_.relaxation_zones = rz;
}

// The window's target: the Stokes wave of its attributes, or the record its caller has read
// (covering the window's x range, the run's time span and the window's depth).
template <int D>
std::shared_ptr<const WindowTarget> Builder<D>::make_window_target(const WaveWindowSceneSpec& w,
                                                                   Real depth, Real start,
                                                                   Real end) {
  const std::string where = "<wave_window>";
  const Real g = spec_.gravity.norm();
  if (w.source != WindowSource::Stokes && w.ends != WindowEnds::Pistons) {
    fail(w.line, where,
         std::string("source=\"") + word_of(w.source) + "\" with ends=\"" + word_of(w.ends) +
             "\": the window follows its target's flux through its ends (a " + word_of(w.source) +
             " target is not periodic along the window); allowed: "
             "ends=\"pistons\"");
  }
  const Real x0 = w.x0 ? *w.x0 : 0.5 * (start + end);
  if (w.source == WindowSource::Jonswap) {
    std::optional<hydro::JonswapSea> sea;
    try {
      sea.emplace(w.jonswap, depth, g, x0);
    } catch (const std::invalid_argument& e) {
      fail(w.line, where, e.what());
    }
    scene_.wave_warnings = hydro::wave_validity_warnings(w.jonswap.hs, w.jonswap.tp, depth, g);
    return std::make_shared<JonswapWindowTarget>(std::move(*sea));
  }
  if (w.source == WindowSource::Record) {
    const std::string file = "the record '" + w.record_path + "'";
    if (!w.record)
      fail(w.line, where, "source=\"record\": " + file + " was not read");
    const WindowRecordSamples& r = w.record->samples();
    if (std::abs(r.depth - depth) > 0.5 * spec_.dp) {
      fail(w.line, where,
           file + " was recorded at the still water depth " + num(r.depth) +
               " m, and the window's depth is " + num(depth) +
               " m; allowed: depth (or the <fluid>'s h_swl) within dp/2 of the record's");
    }
    if (start < r.x.front() - kLatticeSlack * spec_.dp ||
        end > r.x.back() + kLatticeSlack * spec_.dp) {
      fail(w.line, where,
           file + " covers x from " + num(r.x.front()) + " to " + num(r.x.back()) +
               " m, and the window's fluid spans [" + num(start) + ", " + num(end) +
               "] m; allowed: a window inside the record's x range");
    }
    if (w.record->first_time() > 1e-9) {
      fail(w.line, where,
           "attribute 'record_start' = " + num(w.record_start) + " s is before the first sample " +
               "of " + file + " at " + num(r.t.front()) +
               " s; allowed: record_start >= " + num(r.t.front()) + " s");
    }
    return w.record;
  }
  std::optional<hydro::StokesWave> stokes;
  try {
    stokes.emplace(w.height, w.period, depth, g, x0, w.phase);
  } catch (const std::invalid_argument& e) {
    fail(w.line, where, e.what());
  }
  scene_.wave_warnings = hydro::wave_validity_warnings(w.height, w.period, depth, g);
  return std::make_shared<WindowWave>(*stokes, w.order);
}

// The window's fluid takes the target's hydrostatic-plus-dynamic pressure at t = 0.
template <int D>
void Builder<D>::set_window_densities(const FluidModel<D>& model) {
  ParticleSet<D>& p = scene_.particles;
  const Real g = model.opt.gravity.norm(), bed = scene_.relaxation_zones->bed;
  const WindowTarget& target = *scene_.window_target;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (staged_[i].part != *window_part_)
      continue;
    const Real pressure =
        target.pressure(p.pos[i][0], p.pos[i][D - 1] - bed, 0.0, model.opt.rho0, g);
    p.rho[i] = model.eos.density(pressure);
  }
}

// mDBC ghost offsets of every boundary particle from one solid: the union of the tanks' walls,
// the boundary boxes and the cylinders. A box or cylinder face that rests on a tank wall (within
// dp/2 of the tank's inner face) is extended through that wall, so that particles near the
// contact mirror across the free faces, not into the other solid (sph/mdbc.hpp).
// The wavemaker paddle is a solid of its own, as in make_wave_flume: the half space behind its
// front face (x < face, unbounded along the other axes), so that its particles mirror across
// the face only, not across its back or into the tank walls it spans, and only those within 2h
// of the face (`h` the smoothing length; the deeper ones never see fluid). Its offsets are
// relative to the particles and the paddle only translates, so they hold at every paddle
// position (the ghost node x + offset is the mirror image across the moved face).
template <int D>
void Builder<D>::assign_mdbc_ghosts(Real h) {
  const Real dp = spec_.dp;
  const Real inf = std::numeric_limits<Real>::infinity();
  const bool periodic[3] = {scene_.domain.periodic[0], D == 3 && scene_.domain.periodic[D - 2],
                            false};
  std::vector<LatticeBox<D>> tanks;
  std::vector<SolidShape<D>> solids;
  for (const TankSpec& t : spec_.tanks) {
    tanks.push_back({to_solver<D>(t.lo), to_solver<D>(t.hi)});
    solids.push_back(tank_walls<D>(tanks.back(), periodic));
  }
  // Extends [lo, hi] along axis k through any tank wall it rests on.
  auto extend = [&](Real& lo, Real& hi, int k) {
    for (const LatticeBox<D>& t : tanks) {
      if (lo <= t.lo[k] + 0.5 * dp)
        lo = -inf;
      if (k < D - 1 && !periodic[k] && hi >= t.hi[k] - 0.5 * dp)
        hi = inf;
    }
  };
  for (const BoundaryBoxSpec& b : spec_.boundary_boxes) {
    LatticeBox<D> box{to_solver<D>(b.lo), to_solver<D>(b.hi)};
    for (int k = 0; k < D; ++k)
      extend(box.lo[k], box.hi[k], k);
    solids.push_back(solid_box<D>(box));
  }
  for (const BoundaryCylinderSpec& c : spec_.cylinders) {
    const std::string where = tag("boundary_cylinder", c.name);
    if (D == 2) {
      solids.push_back(solid_cylinder<D>(to_solver<D>(c.base), 2, c.radius));
      continue;
    }
    const Eigen::Vector3d axis = (c.axis ? *c.axis : Eigen::Vector3d::UnitZ()).normalized();
    Eigen::Index k = 0;
    if (std::abs(axis.cwiseAbs().maxCoeff(&k) - 1.0) > 1e-9) {
      fail(c.line, where,
           "'axis' = " + vec_text(axis) +
               " is not along x, y or z: boundary=\"mdbc\" needs the ghost nodes of an "
               "axis-aligned cylinder; allowed: an axis along x, y or z, or boundary=\"dbc\"");
    }
    const int a = static_cast<int>(k);
    Real lo = static_cast<Real>(c.base[a]), hi = lo + static_cast<Real>(*c.length) * axis[a];
    if (hi < lo)
      std::swap(lo, hi);
    extend(lo, hi, a);
    solids.push_back(solid_cylinder<D>(to_solver<D>(c.base), a, c.radius, lo, hi));
  }
  if (solids.empty()) {
    fail(spec_.line, "<fluid>",
         "boundary=\"mdbc\" but the scene has no <tank>, <boundary_box> or "
         "<boundary_cylinder> to mirror across; allowed: boundary=\"dbc\", or add a wall");
  }
  ParticleSet<D>& p = scene_.particles;
  // The paddle's particles are one contiguous run of slots (staged after the boundary boxes).
  std::size_t paddle_first = p.size(), paddle_last = p.size();
  if (paddle_part_) {
    paddle_first = 0;
    while (paddle_first < p.size() && !(p.kind[paddle_first] == ParticleKind::MovingBoundary &&
                                        p.group[paddle_first] == scene_.paddle_group))
      ++paddle_first;
    paddle_last = paddle_first + scene_.parts[*paddle_part_].particles;
  }
  const SolidShape<D> walls = solid_union<D>(std::move(solids));
  assign_ghost_offsets(p, walls, dp, 0, paddle_first);
  assign_ghost_offsets(p, walls, dp, paddle_last, p.size());
  if (paddle_part_) {
    LatticeBox<D> behind_face{Vec<D>::Constant(-inf), Vec<D>::Constant(inf)};
    behind_face.hi[0] = spec_.wavemaker->x;
    assign_ghost_offsets(p, solid_box<D>(behind_face), dp, paddle_first, paddle_last, 2 * h);
  }
}

// mDBC under the paddle: the tank's walls it slides over mirror through the face's lower edge
// (sph/mdbc.hpp, PaddleWallGhosts), over the face's whole range of travel (its design stroke
// plus the room active absorption may use). Deeper than 2h they never see fluid.
template <int D>
void Builder<D>::follow_paddle_with_wall_ghosts(Real h) {
  const WavemakerSceneSpec& w = *spec_.wavemaker;
  PaddleWallGhosts<D> g;
  g.tank = {to_solver<D>(paddle_tank_->lo), to_solver<D>(paddle_tank_->hi)};
  g.periodic[0] = scene_.domain.periodic[0];
  if constexpr (D == 3)
    g.periodic[1] = scene_.domain.periodic[1];
  g.face_x = w.x;
  const Real absorption_room = scene_.absorption ? scene_.absorption->max_correction : Real(0);
  g.band_hi = w.x + scene_.paddle_max_excursion + absorption_room + spec_.dp;
  g.max_depth = 2 * h;
  g.dp = spec_.dp;
  assign_paddle_wall_ghosts(scene_.particles, g, g.face_x);
  scene_.paddle_wall_ghosts = g;
}

}  // namespace

template <int D>
Vec<D> to_solver(const Eigen::Vector3d& x) {
  if constexpr (D == 2) {
    return Vec<2>(x.x(), x.z());
  } else {
    return x.cast<Real>();
  }
}

template <int D>
Eigen::Vector3d to_world(const Vec<D>& x) {
  if constexpr (D == 2) {
    return Eigen::Vector3d(x[0], 0.0, x[1]);
  } else {
    return x.template cast<double>();
  }
}

double estimate_particles(const FluidSceneSpec& spec) {
  constexpr double kPi = 3.14159265358979323846;
  const int d = spec.dimension;
  const double dp = spec.dp;
  // Lattice points along [lo, hi] on axis k (x, y, z; y only in 3D).
  auto count = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int k) {
    return std::max(0.0, (hi[k] - lo[k]) / dp);
  };
  // Points of [lo, hi] grown by `pad` layers on both sides of the non-periodic horizontal
  // axes and under the bottom (tank walls).
  auto box = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double pad) {
    double n = (count(lo, hi, 0) + (spec.periodic_x ? 0 : 2 * pad)) * (count(lo, hi, 2) + pad);
    if (d == 3)
      n *= count(lo, hi, 1) + (spec.periodic_y ? 0 : 2 * pad);
    return n;
  };
  double n = 0;
  for (const FluidBoxSpec& b : spec.fluid_boxes)
    n += box(b.lo, b.hi, 0);
  for (const BoundaryBoxSpec& b : spec.boundary_boxes)
    n += box(b.lo, b.hi, 0);
  for (const TankSpec& t : spec.tanks)
    n += box(t.lo, t.hi, t.layers) - box(t.lo, t.hi, 0);
  for (const BoundaryCylinderSpec& c : spec.cylinders) {
    const double disc = kPi * c.radius * c.radius / (dp * dp);
    n += d == 3 ? disc * c.length.value_or(0.0) / dp : disc;
  }
  if (spec.wavemaker) {  // across the inner section of the tank it stands in
    for (const TankSpec& t : spec.tanks) {
      if (t.lo.x() <= spec.wavemaker->x && spec.wavemaker->x <= t.hi.x()) {
        n += spec.wavemaker->layers * count(t.lo, t.hi, 2) * (d == 3 ? count(t.lo, t.hi, 1) : 1);
        break;
      }
    }
  }
  return n;
}

template <int D>
Scene<D> build_scene(const FluidSceneSpec& spec) {
  if (spec.dimension != D)
    throw std::logic_error("build_scene<" + std::to_string(D) + "> called for a " +
                           std::to_string(spec.dimension) + "D scene");
  return Builder<D>(spec).build();
}

template Vec<2> to_solver<2>(const Eigen::Vector3d&);
template Vec<3> to_solver<3>(const Eigen::Vector3d&);
template Eigen::Vector3d to_world<2>(const Vec<2>&);
template Eigen::Vector3d to_world<3>(const Vec<3>&);
template Scene<2> build_scene<2>(const FluidSceneSpec&);
template Scene<3> build_scene<3>(const FluidSceneSpec&);

}  // namespace kelp::sph
