// The SPH fluid run driver: scene -> Simulation<D>, the time loop with snapshots at the output
// interval (landing exactly on each output time, as Simulation::advance_to does), gauges after
// every step, the progress line, and the failure path; plus `kelp info`.
#include "tools/sph_driver.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <memory>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "casefile/parser.hpp"
#include "casefile/schema.hpp"
#include "coupling/added_mass.hpp"
#include "coupling/stem_driver.hpp"
#include "coupling/stem_particles.hpp"
#include "io/run_output.hpp"
#include "io/sph_output.hpp"
#include "sph/damping_zone.hpp"
#include "sph/gauges.hpp"
#include "sph/guards.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "sph/wavemaker_driver.hpp"

namespace kelp::app {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kProgressEverySeconds = 1.0;  // wall time between progress lines
constexpr double kMiB = 1024.0 * 1024.0;

// Stems in a fluid case are coupled to it (3D; the parser refuses stems in a 2D fluid).
const casefile::CaseSpec& require_fluid(const casefile::CaseSpec& spec) {
  if (!spec.fluid)
    throw casefile::CaseError(spec.file + ": the case has no <fluid> scene");
  return spec;
}

template <int D>
sph::Scene<D> build(const casefile::CaseSpec& spec) {
  try {
    return sph::build_scene<D>(*spec.fluid);
  } catch (const sph::SceneError& e) {
    throw casefile::CaseError(e.what());
  }
}

// A "KEY: N kB" line of a Linux /proc file, in bytes (0 when unknown).
double proc_bytes(const char* file, const std::string& key) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) == 0) {
      std::istringstream s(line.substr(key.size() + 1));
      double kib = 0;
      s >> kib;
      return kib * 1024.0;
    }
  }
  return 0;
}

// Peak resident memory of this process [bytes] (Linux VmHWM; 0 when unknown).
double peak_memory_bytes() {
  return proc_bytes("/proc/self/status", "VmHWM");
}

// Rough memory of a run [bytes]: the particle arrays, the rates and scratch of the interaction
// pass, the integrator's copies, the cell grid and the neighbour list (pairs within 2h stored
// once, 4 bytes each, with a skin). Calibrated against VmHWM of runs (docs/SPH.md).
template <int D>
double memory_estimate_bytes(double n, double h, double dp) {
  constexpr double kPi = 3.14159265358979323846;
  const double r = 2.0 * h / dp;  // search radius in dp
  const double neighbours = D == 2 ? kPi * r * r : 4.0 / 3.0 * kPi * r * r * r;
  const double per_particle = (D == 2 ? 450.0 : 560.0) + 0.5 * neighbours * 4.0 * 1.5;
  return n * per_particle;
}

// Most particles a fluid scene may have whatever the memory (10^9 particles need about 0.5 TB).
constexpr double kMaxParticles = 1e9;
constexpr double kGiB = 1024.0 * kMiB;
// Most cells of the neighbour grids over the domain, and their memory [bytes per cell] (the
// cell offsets of the grid and of the neighbour list's own grid).
constexpr double kMaxCells = 1e9;
constexpr double kBytesPerCell = 16.0;

// Memory the system can still give without swapping (/proc/meminfo MemAvailable) [bytes];
// 0 when unknown.
double available_memory_bytes() {
  return proc_bytes("/proc/meminfo", "MemAvailable");
}

// Refuses, before anything is allocated, a scene whose particle estimate (the parts' lattice
// volumes / dp^D, coupled stems included) exceeds kMaxParticles or whose memory estimate exceeds
// the memory available: a CaseError naming <fluid> dp and the dp that would fit.
template <int D>
void check_scene_size(const casefile::CaseSpec& spec) {
  constexpr double kPi = 3.14159265358979323846;
  const sph::FluidSceneSpec& fs = *spec.fluid;
  const double dp = fs.dp;
  double n = sph::estimate_particles(fs);
  for (const casefile::StemCaseSpec& stem : spec.stems) {
    const double d =
        std::max(stem.rod.section.diameter, stem.coupling.envelope ? *stem.coupling.envelope : 0.0);
    n += kPi * d * d / 4.0 * stem.rod.length / (dp * dp * dp);
  }
  const double h = fs.coefh * std::sqrt(static_cast<double>(D)) * dp;
  const double bytes = memory_estimate_bytes<D>(n, h, dp);
  const double available = available_memory_bytes();
  // The neighbour grids: cells of h over the domain (sph::CellGrid, sub = 2), an offset each.
  auto check_domain_cells = [&](const auto& shown) {
    double cells = 1;
    for (int k = 0; k < 3; ++k) {
      if (D == 3 || k != 1)
        cells *= std::max(1.0, std::floor((fs.domain_hi[k] - fs.domain_lo[k]) / h));
    }
    const double cell_bytes = cells * kBytesPerCell;
    if (cells <= kMaxCells && (available <= 0 || cell_bytes + bytes <= available))
      return;
    std::ostringstream m;
    m << fs.file << ":" << fs.domain_line << ": <domain>: attributes 'lo' and 'hi' span "
      << shown(cells) << " neighbour-grid cells of h = " << shown(h) << " m ("
      << shown(cell_bytes / kGiB) << " GiB), more than ";
    if (!(cells <= kMaxCells))
      m << "the limit of " << shown(kMaxCells) << " cells";
    else
      m << "the memory available with the particles (MemAvailable " << shown(available / kGiB)
        << " GiB)";
    m << "; allowed: a domain that just encloses the scene (it may extend a few h beyond it)";
    throw casefile::CaseError(m.str());
  };
  auto shown = [](double v) {  // three digits
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", v);
    return casefile::format_real(std::strtod(text, nullptr));
  };
  const bool too_many = !(n <= kMaxParticles);
  const bool too_big = available > 0 && !(bytes <= available);
  if (!too_many && !too_big) {
    check_domain_cells(shown);
    return;
  }
  // Particles and bytes scale as dp^-D.
  const double excess =
      std::max(too_many ? n / kMaxParticles : 0.0, too_big ? bytes / available : 0.0);
  std::ostringstream m;
  m << fs.file << ":" << fs.line << ": <fluid>: attribute 'dp' = '" << casefile::format_real(dp)
    << "' m gives about " << shown(n) << " particles (the parts' lattice volumes / dp^" << D
    << ") and about " << shown(bytes / kGiB) << " GiB of memory, more than ";
  if (too_many)
    m << "the limit of " << shown(kMaxParticles) << " particles" << (too_big ? " and " : "");
  if (too_big)
    m << "the memory available (MemAvailable " << shown(available / kGiB) << " GiB)";
  m << "; allowed: dp >= " << shown(dp * std::pow(excess, 1.0 / D) * 1.01) << " m for this scene";
  throw casefile::CaseError(m.str());
}

std::string seconds_text(double s) {
  std::ostringstream o;
  if (s < 60)
    o << std::fixed << std::setprecision(1) << s << " s";
  else if (s < 3600)
    o << std::fixed << std::setprecision(1) << s / 60 << " min";
  else
    o << std::fixed << std::setprecision(2) << s / 3600 << " h";
  return o.str();
}

// The written particles (all, or fluid only) in id order, and the snapshot of a state.
template <int D>
struct FrameMaker {
  std::vector<std::int64_t> ids;  // written ids, ascending
  std::vector<long> index_of_id;  // id -> row in the frame, -1 when not written

  FrameMaker(const sph::ParticleSet<D>& p, bool boundaries) {
    index_of_id.assign(p.size(), -1);
    std::vector<std::int64_t> all(p.id);
    std::vector<bool> keep(p.size(), false);
    for (std::size_t i = 0; i < p.size(); ++i)
      keep[static_cast<std::size_t>(p.id[i])] = boundaries || sph::is_fluid(p.kind[i]);
    for (std::size_t id = 0; id < p.size(); ++id) {
      if (keep[id]) {
        index_of_id[id] = static_cast<long>(ids.size());
        ids.push_back(static_cast<std::int64_t>(id));
      }
    }
  }

  io::SphOutputInfo info(const sph::ParticleSet<D>& p) const {
    io::SphOutputInfo out;
    out.dimension = D;
    out.id = ids;
    out.kind.assign(ids.size(), 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const long row = index_of_id[static_cast<std::size_t>(p.id[i])];
      if (row >= 0)
        out.kind[static_cast<std::size_t>(row)] = static_cast<std::uint8_t>(p.kind[i]);
    }
    return out;
  }

  io::SphFrame frame(const sph::Simulation<D>& sim) const {
    const sph::ParticleSet<D>& p = sim.particles();
    const std::vector<sph::Real> press = sim.pressures();
    io::SphFrame f;
    const std::size_t n = ids.size();
    f.position.assign(3 * n, 0.0);
    f.velocity.assign(3 * n, 0.0);
    f.density.assign(n, 0.0);
    f.pressure.assign(n, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const long row = index_of_id[static_cast<std::size_t>(p.id[i])];
      if (row < 0)
        continue;
      const auto r = static_cast<std::size_t>(row);
      const Eigen::Vector3d x = sph::to_world<D>(p.pos[i]);
      const Eigen::Vector3d v = sph::to_world<D>(p.vel[i]);
      for (int k = 0; k < 3; ++k) {
        f.position[3 * r + static_cast<std::size_t>(k)] = x[k];
        f.velocity[3 * r + static_cast<std::size_t>(k)] = v[k];
      }
      f.density[r] = p.rho[i];
      f.pressure[r] = press[i];
    }
    // outflow="remove": a removed particle keeps its row with its state when it left.
    for (const sph::RemovedParticle<D>& q : sim.removed()) {
      const long row = index_of_id[static_cast<std::size_t>(q.id)];
      if (row < 0)
        continue;
      const auto r = static_cast<std::size_t>(row);
      const Eigen::Vector3d x = sph::to_world<D>(q.pos);
      const Eigen::Vector3d v = sph::to_world<D>(q.vel);
      for (int k = 0; k < 3; ++k) {
        f.position[3 * r + static_cast<std::size_t>(k)] = x[k];
        f.velocity[3 * r + static_cast<std::size_t>(k)] = v[k];
      }
      f.density[r] = q.rho;
      f.pressure[r] = sim.model().eos.pressure(q.rho);
    }
    return f;
  }

  // Per written row: when the particle was removed (NaN: never).
  std::vector<double> removal_times(const sph::Simulation<D>& sim) const {
    std::vector<double> t(ids.size(), std::numeric_limits<double>::quiet_NaN());
    for (const sph::RemovedParticle<D>& q : sim.removed()) {
      const long row = index_of_id[static_cast<std::size_t>(q.id)];
      if (row >= 0)
        t[static_cast<std::size_t>(row)] = q.time;
    }
    return t;
  }
};

void print_progress(std::ostream& out, double t, double end, double dt, long steps, double wall,
                    const std::string& extra = "") {
  const double eta = t > 0.0 ? wall * (end - t) / t : 0.0;
  out << std::fixed << std::setprecision(4) << "  t = " << t << " / " << end << " s   dt "
      << std::scientific << std::setprecision(2) << dt << " s   step " << steps << "   wall "
      << std::fixed << std::setprecision(1) << wall << " s   ETA " << seconds_text(eta) << extra
      << "\n"
      << std::defaultfloat << std::flush;
}

// --- stems coupled to a 3D fluid (docs/COUPLING.md) -----------------------------------------

constexpr int kStemGroupBase = 1000;  // particle group of coupled stem k: kStemGroupBase + k

struct CoupledStem {
  StemChain stem;
  coupling::StemGeometry geometry;
  std::shared_ptr<coupling::ArtificialAddedMass> added_mass;
  std::shared_ptr<coupling::StemDriver> driver;
  coupling::StageCoupling stages = coupling::StageCoupling::CorrectorOnly;
  double filter_time = 0.0;             // [s] of the added mass's acceleration filter
  bool hydrostatic_split = false;       // <coupling hydrostatic="exact">
  bool fluid_averaged_density = false;  // <coupling density="fluid_average">
  std::string where;                    // file:line: <coupling> in <stem ...>: (for errors)
  std::size_t fluid_removed = 0;
  std::size_t written_records = 0;  // rows of driver->records() in the coupling CSV
  std::ofstream csv;                // <stem>_coupling.csv
};

std::string coupling_where(const casefile::CaseSpec& spec, const casefile::StemCaseSpec& stem) {
  const int line = stem.coupling.line > 0 ? stem.coupling.line : stem.line;
  return spec.file + ":" + std::to_string(line) + ": " +
         (stem.coupling.line > 0 ? "<coupling> in " : "") + "<stem name=\"" + stem.rod.name +
         "\">: ";
}

// The stem's chain (the loads of a multibody run; buoyancy and hydrodynamics come from the
// fluid, which the schema enforces) with the artificial added mass, and its particles' geometry.
std::unique_ptr<CoupledStem> make_coupled_stem(const casefile::CaseSpec& spec,
                                               const casefile::StemCaseSpec& stem,
                                               const sph::FluidOptions<3>& fluid) {
  auto c = std::make_unique<CoupledStem>();
  const casefile::StemCouplingSpec& k = stem.coupling;
  coupling::StemParticleOptions po;
  po.dp = fluid.dp;
  po.envelope_diameter = k.envelope ? *k.envelope : 0.0;
  po.lattice = k.lattice == casefile::StemCouplingSpec::Lattice::Cylindrical
                   ? coupling::StemLattice::Cylindrical
                   : coupling::StemLattice::Cartesian;
  po.fill = k.fill == casefile::StemCouplingSpec::Fill::Shell ? coupling::StemFill::Shell
                                                              : coupling::StemFill::Solid;
  po.shell_rings = k.shell_rings;
  c->stages = k.stages == casefile::StemCouplingSpec::Stages::EachStage
                  ? coupling::StageCoupling::EachStage
                  : coupling::StageCoupling::CorrectorOnly;
  c->filter_time = k.filter_time;
  c->hydrostatic_split = k.hydrostatic == casefile::StemCouplingSpec::Hydrostatic::Exact;
  c->fluid_averaged_density = k.density == casefile::StemCouplingSpec::Density::FluidAverage;
  c->where = coupling_where(spec, stem);
  // The particles' geometry from the discretised model; with an added mass also the rotational
  // added inertia of the envelope, added to the segments' inertia (docs/COUPLING.md).
  std::vector<Eigen::Vector3d> rotational;
  auto adjust_model = [&](mb::ChainModel& model) {
    try {
      c->geometry = coupling::make_stem_geometry(model, po);
    } catch (const std::invalid_argument& e) {
      throw casefile::CaseError(coupling_where(spec, stem) + e.what());
    }
    if (k.added_mass > 0.0) {
      rotational = coupling::envelope_rotational_inertia(
          model, k.added_mass, fluid.rho0, c->geometry.section_area(), c->geometry.diameter);
      coupling::add_rotational_inertia(model, rotational);
    }
  };
  c->stem = build_stem_chain(
      spec, stem, nullptr,
      [&](mb::ChainSystem& chain) {
        if (k.added_mass > 0.0) {
          std::vector<double> m(chain.model().segments.size());
          for (std::size_t j = 0; j < m.size(); ++j) {
            m[j] = k.added_mass * fluid.rho0 * c->geometry.section_area() *
                   chain.model().segments[j].length;
          }
          c->added_mass = std::make_shared<coupling::ArtificialAddedMass>(m);
          c->added_mass->set_rotational_inertia(rotational);
          chain.add_load(c->added_mass);
        }
      },
      adjust_model);
  return c;
}

// Initial density of stem particles: that of the nearest fluid particle within dp of each
// (the displaced water, hydrostatic where the scene is), rho0 above the water. Call before
// carving. Returns one density per particle of the geometry.
std::vector<double> stem_densities(const sph::ParticleSet<3>& p, const CoupledStem& c, double dp,
                                   double rho0) {
  const mb::ChainState state = c.stem.chain->state();
  std::vector<Eigen::Vector3d> x;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  for (const coupling::StemParticle& sp : c.geometry.particles) {
    x.push_back(coupling::world_position(state, sp));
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

// A coupled stem whose segments are shorter than this many dp carries one layer of particles
// per segment (docs/COUPLING.md, "Stem in waves": such a coarse stem folded in waves).
constexpr double kMinSegmentLayers = 2.0;

// Warnings about the coupled stems of a 3D fluid case (printed by kelp run and kelp info).
std::vector<std::string> coupled_stem_warnings(const casefile::CaseSpec& spec) {
  std::vector<std::string> out;
  if (!spec.fluid || spec.fluid->dimension != 3)
    return out;
  const double dp = spec.fluid->dp;
  for (const casefile::StemCaseSpec& stem : spec.stems) {
    const double segment = stem.rod.length / stem.rod.segments;
    if (segment < kMinSegmentLayers * dp * (1.0 - 1e-9)) {
      std::ostringstream w;
      w << "<stem name=\"" << stem.rod.name << "\"> (line " << stem.line << "): segments of "
        << segment << " m are shorter than " << kMinSegmentLayers
        << " dp = " << kMinSegmentLayers * dp
        << " m, so each carries one layer of particles and the fluid "
        << "holds its rocking poorly (at dp = 0.025 m the 10-segment reference stem folded in "
           "waves, 5 segments did not; docs/COUPLING.md); use segments <= "
        << static_cast<int>(std::floor(stem.rod.length / (kMinSegmentLayers * dp) + 1e-9));
      out.push_back(w.str());
    }
  }
  return out;
}

// Carves the fluid of every stem, then adds the stems' particles (ids stay valid: carving
// renumbers) with their densities, and makes the drivers.
void add_coupled_stems(sph::Scene<3>& scene, std::vector<std::unique_ptr<CoupledStem>>& stems) {
  sph::ParticleSet<3>& p = scene.particles;
  const double dp = scene.options.dp;
  const double rho0 = scene.options.rho0;
  std::vector<std::vector<double>> rho;
  for (const auto& c : stems)
    rho.push_back(stem_densities(p, *c, dp, rho0));
  for (auto& c : stems) {
    c->fluid_removed = coupling::remove_fluid_inside(p, c->geometry, c->stem.chain->model(),
                                                     c->stem.chain->state(), 0.0);
  }
  for (std::size_t k = 0; k < stems.size(); ++k) {
    CoupledStem& c = *stems[k];
    const int group = kStemGroupBase + static_cast<int>(k);
    const std::size_t start = p.size();
    const std::int64_t first =
        coupling::add_stem_particles(p, c.geometry, c.stem.chain->state(), group, rho0);
    for (std::size_t i = start; i < p.size(); ++i)
      p.rho[i] = static_cast<sph::Real>(rho[k][i - start]);
    c.driver = std::make_shared<coupling::StemDriver>(c.stem.chain, c.geometry, first, group,
                                                      scene.options.scheme, c.stages);
    c.driver->set_added_mass(c.added_mass, c.filter_time);
    // mDBC: the stem particles mirror across the stem's (envelope's) surface; offsets kept in
    // the segment frames (coupling::StemDriver::enable_mdbc_ghosts).
    if (scene.options.boundary == sph::BoundaryMethod::Mdbc) {
      if (c.fluid_averaged_density) {
        throw casefile::CaseError(c.where +
                                  "density=\"fluid_average\" with the fluid's boundary=\"mdbc\": "
                                  "both set the stem particles' density; allowed: "
                                  "density=\"continuity\" with mdbc (the stem mirrors its ghost "
                                  "nodes), or boundary=\"dbc\"");
      }
      c.driver->enable_mdbc_ghosts(2 * sph::smoothing_length<3>(scene.options.coefh, dp), p);
    }
    if (c.fluid_averaged_density) {
      const sph::FluidModel<3> fm = sph::make_fluid_model(scene.options);
      c.driver->enable_fluid_averaged_density(fm.kernel, scene.domain, fm.eos,
                                              scene.options.gravity.cast<double>());
    }
    if (c.hydrostatic_split) {
      const sph::Vec<3> g = scene.options.gravity;
      if (!(g.z() < 0.0) || g.head<2>().norm() > 1e-12 * std::abs(g.z())) {
        throw casefile::CaseError(c.where + "hydrostatic=\"exact\" needs gravity along -z; " +
                                  "the fluid's gravity is (" + std::to_string(g.x()) + ", " +
                                  std::to_string(g.y()) + ", " + std::to_string(g.z()) + ") m/s^2");
      }
      const sph::KernelFunction<3> kernel(scene.options.kernel,
                                          sph::smoothing_length<3>(scene.options.coefh, dp));
      c.driver->enable_hydrostatic_split(kernel, scene.domain, {rho0, -g.z(), scene.options.h_swl});
    }
  }
}

// Runs after every step: samples the due gauges and prints the progress line now and then.
template <int D>
class AfterStep : public sph::StepModifier<D> {
 public:
  AfterStep(sph::GaugeRecorder<D>& gauges, std::ostream* log, double end,
            std::function<double()> wall)
      : gauges_(gauges), log_(log), end_(end), wall_(std::move(wall)) {}

  void after_step(sph::Real t_new, sph::Real dt, sph::ParticleSet<D>& p) override {
    ++steps_;
    record(t_new, p);
    if (log_ != nullptr && wall_() - last_print_ >= kProgressEverySeconds) {
      last_print_ = wall_();
      printed_step_ = steps_;
      print_progress(*log_, t_new, end_, dt, steps_, last_print_, extra ? extra() : "");
    }
  }
  std::function<std::string()> extra;  // appended to the progress line (coupled stems)
  long printed_step() const { return printed_step_; }
  void record(sph::Real t, const sph::ParticleSet<D>& p) { gauges_.record(t, p); }

 private:
  sph::GaugeRecorder<D>& gauges_;
  std::ostream* log_;
  double end_;
  std::function<double()> wall_;
  double last_print_ = 0.0;
  long steps_ = 0;
  long printed_step_ = -1;
};

// The case's stems coupled into the scene (3D; a 2D case has none: the parser refuses them).
template <int D>
std::vector<std::unique_ptr<CoupledStem>> couple_stems(const casefile::CaseSpec& spec,
                                                       sph::Scene<D>& scene) {
  std::vector<std::unique_ptr<CoupledStem>> stems;
  if constexpr (D == 3) {
    for (const casefile::StemCaseSpec& stem : spec.stems)
      stems.push_back(make_coupled_stem(spec, stem, scene.options));
    add_coupled_stems(scene, stems);
  } else {
    (void)spec;
    (void)scene;
  }
  return stems;
}

template <int D>
RunSummary run_fluid(const casefile::CaseSpec& spec, const RunOptions& options) {
  const auto wall_start = Clock::now();
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - wall_start).count(); };
  std::ostream* log = options.progress;
  const sph::FluidSceneSpec& fs = *spec.fluid;

  check_scene_size<D>(spec);
  sph::Scene<D> scene = build<D>(spec);
  std::vector<std::unique_ptr<CoupledStem>> stems = couple_stems(spec, scene);
  std::unique_ptr<sph::Simulation<D>> sim_ptr;
  try {
    sim_ptr = std::make_unique<sph::Simulation<D>>(std::move(scene.particles), scene.options,
                                                   scene.domain);
  } catch (const std::invalid_argument& e) {
    throw casefile::CaseError(fs.file + ":" + std::to_string(fs.domain_line) +
                              ": <domain>: " + e.what());
  }
  sph::Simulation<D>& sim = *sim_ptr;
  const sph::FluidModel<D>& model = sim.model();
  if constexpr (D == 3) {
    for (const auto& c : stems)
      sim.add_driver(c->driver);
  }
  // Wave flume: the piston paddle (paddle.csv) and the damping zones.
  std::shared_ptr<sph::PistonWavemakerDriver<D>> paddle;
  if (scene.paddle_motion) {
    paddle = std::make_shared<sph::PistonWavemakerDriver<D>>(
        scene.paddle_group, scene.paddle_motion, scene.paddle_record_interval);
    if (scene.absorption)
      paddle->enable_absorption(*scene.absorption, sim.model(), sim.domain());
    if (scene.paddle_wall_ghosts)
      paddle->follow_wall_ghosts(*scene.paddle_wall_ghosts);
    sim.add_driver(paddle);
  }
  for (const sph::DampingZoneSpec& z : scene.damping_zones)
    sim.add_modifier(std::make_shared<sph::DampingZone<D>>(z));
  auto write_paddle = [&] {
    if (!paddle)
      return;
    try {
      paddle->write_csv(options.output_dir + "/paddle.csv");
    } catch (const std::runtime_error& e) {
      throw io::OutputError(e.what());
    }
  };

  const FrameMaker<D> frames(sim.particles(), fs.output.boundary_particles);
  io::SphOutputInfo info = frames.info(sim.particles());
  info.attributes = {{"dp", model.opt.dp},       {"h", model.h},
                     {"c0", model.c0},           {"rho0", model.opt.rho0},
                     {"gamma", model.opt.gamma}, {"h_swl", model.opt.h_swl},
                     {"cfl", model.opt.cfl}};
  info.text_attributes = {{"kernel", sph::to_string(model.opt.kernel)},
                          {"scheme", sph::to_string(model.opt.scheme)},
                          {"viscosity", sph::to_string(model.opt.viscosity)},
                          {"turbulence", sph::to_string(model.opt.turbulence)},
                          {"diffusion", sph::to_string(model.opt.diffusion)},
                          {"outflow", sph::to_string(model.opt.outflow)},
                          {"case_file", spec.file}};
  io::SphOutput output(options.output_dir, spec.name, info);
  std::unique_ptr<sph::GaugeRecorder<D>> gauges;
  try {
    gauges = std::make_unique<sph::GaugeRecorder<D>>(options.output_dir, scene.gauges, model,
                                                     sim.domain());
  } catch (const sph::GaugeOutputError& e) {
    throw io::OutputError(e.what());
  }

  // Coupled stems: results.h5 / <stem>_tip.csv (io/RunOutput) and <stem>_coupling.csv.
  std::unique_ptr<io::RunOutput> stem_output;
  if (!stems.empty()) {
    std::vector<io::StemOutputInfo> infos;
    for (const casefile::StemCaseSpec& stem : spec.stems)
      infos.push_back(stem_output_info(stem));
    stem_output = std::make_unique<io::RunOutput>(options.output_dir, spec.name, infos);
    for (auto& c : stems) {
      const std::string path = options.output_dir + "/" + c->stem.name + "_coupling.csv";
      c->csv.open(path);
      if (!c->csv)
        throw io::OutputError("cannot write " + path);
      c->csv
          << "time_s,dt_s,Fx_N,Fy_N,Fz_N,Mx_base_Nm,My_base_Nm,Mz_base_Nm,power_W,work_J,"
             "Rx_clamp_N,Ry_clamp_N,Rz_clamp_N,MRx_clamp_Nm,MRy_clamp_Nm,MRz_clamp_Nm,ida_steps\n";
      c->csv << std::setprecision(10);
    }
  }
  auto write_stems = [&](double t) {
    if (!stem_output)
      return;
    std::vector<io::StemFrame> stem_frames;
    for (auto& c : stems) {
      stem_frames.push_back(stem_frame(*c->stem.chain));
      const auto& records = c->driver->records();
      for (; c->written_records < records.size(); ++c->written_records) {
        const coupling::CouplingRecord& r = records[c->written_records];
        c->csv << r.time << "," << r.dt << "," << r.force.x() << "," << r.force.y() << ","
               << r.force.z() << "," << r.moment.x() << "," << r.moment.y() << "," << r.moment.z()
               << "," << r.power << "," << r.work << "," << r.base_force.x() << ","
               << r.base_force.y() << "," << r.base_force.z() << "," << r.base_moment.x() << ","
               << r.base_moment.y() << "," << r.base_moment.z() << "," << r.ida_steps << "\n";
      }
      c->csv.flush();
    }
    stem_output->write_frame(t, stem_frames);
    for (auto& c : stems) {
      const std::string bad = non_finite_state(c->stem, t);
      if (!bad.empty())
        throw mb::IntegrationError(bad, t, 0);
    }
  };
  auto stem_progress = [&]() {
    std::ostringstream o;
    o << std::setprecision(4);
    for (const auto& c : stems) {
      const Eigen::Vector3d tip = c->stem.chain->tip();
      const Eigen::Vector3d f = c->driver->last_force();
      o << "   " << c->stem.name << ": tip (" << tip.x() << ", " << tip.y() << ", " << tip.z()
        << ") m, F (" << f.x() << ", " << f.y() << ", " << f.z() << ") N";
    }
    return o.str();
  };

  const double end = spec.run.end_time;
  const double interval = fs.output.interval ? *fs.output.interval : spec.run.output_interval;
  const std::size_t n = sim.particles().size();
  if (log) {
    *log << "kelp: case '" << spec.name << "' (" << spec.file << "), SPH fluid " << D << "D, " << n
         << " particles (" << sim.particles().count(sph::ParticleKind::Fluid)
         << " fluid), h = " << model.h << " m, c0 = " << model.c0 << " m/s, end time " << end
         << " s, snapshots every " << interval << " s, " << omp_get_max_threads() << " thread(s)\n";
    for (const std::string& w : scene.wave_warnings)
      *log << "kelp: warning: <wavemaker>: " << w << "\n";
    for (const auto& c : stems) {
      *log << "  stem '" << c->stem.name << "' coupled: " << c->geometry.particles.size()
           << " particles (envelope " << c->geometry.diameter << " m, section "
           << c->geometry.section_area() << " m^2), " << c->fluid_removed
           << " fluid particles carved\n";
    }
    for (const std::string& w : coupled_stem_warnings(spec))
      *log << "kelp: warning: " << w << "\n";
    *log << std::flush;
  }

  RunSummary summary;
  const bool removes = model.opt.outflow == sph::Outflow::Remove;
  auto count_removed = [&] {
    summary.removed_particles = sim.removed().size();
    summary.removed_mass = sim.removed_mass();
    summary.removed_fraction =
        sim.initial_fluid_mass() > 0 ? sim.removed_mass() / sim.initial_fluid_mass() : 0.0;
    if (!removes)
      return;
    output.set_attribute("max_removed_fraction", model.opt.max_removed_fraction);
    output.set_attribute("removed_particles", static_cast<double>(summary.removed_particles));
    output.set_attribute("removed_mass", summary.removed_mass);
    output.set_attribute("removed_mass_fraction", summary.removed_fraction);
  };
  auto snapshot = [&] {
    output.write_frame(sim.time(), frames.frame(sim));
    count_removed();
    write_stems(sim.time());
    ++summary.frames;
  };
  // Gauges and the progress line after every step (a StepModifier that reads only).
  auto after_step = std::make_shared<AfterStep<D>>(*gauges, log, end, wall);
  if (!stems.empty())
    after_step->extra = stem_progress;
  sim.add_modifier(after_step);

  try {
    snapshot();
    after_step->record(0.0, sim.particles());
    for (long k = 1; sim.time() < end * (1.0 - 1e-12); ++k) {
      sim.advance_to(std::min(end, static_cast<double>(k) * interval));
      snapshot();
    }
    if (log && after_step->printed_step() != sim.steps())
      print_progress(*log, sim.time(), end, sim.last_dt().dt, sim.steps(), wall(),
                     stems.empty() ? "" : stem_progress());
  } catch (const sph::SphError& e) {
    summary.status = RunStatus::Failed;
    summary.diagnosis = e.what();
    output.write_diagnostic(sim.time(), frames.frame(sim), summary.diagnosis);
  } catch (const mb::IntegrationError& e) {
    summary.status = RunStatus::Failed;
    summary.diagnosis = std::string("coupled stem: ") + e.what();
    output.write_diagnostic(sim.time(), frames.frame(sim), summary.diagnosis);
  } catch (const sph::GaugeOutputError& e) {
    throw io::OutputError(e.what());
  }

  count_removed();
  if (removes)
    output.write_removal_times(frames.removal_times(sim));
  write_paddle();
  summary.end_time = sim.time();
  output.set_status(summary.status == RunStatus::Completed ? "completed"
                                                           : "failed: " + summary.diagnosis);
  output.close();
  for (const auto& c : stems)
    summary.stems.push_back(stem_summary(c->stem));
  if (stem_output) {
    stem_output->set_status(
        summary.status == RunStatus::Completed ? "completed" : "failed: " + summary.diagnosis);
    stem_output->close();
  }
  summary.wall_seconds = wall();

  if (log) {
    const double steps_per_s =
        summary.wall_seconds > 0 ? static_cast<double>(sim.steps()) / summary.wall_seconds : 0;
    if (summary.status == RunStatus::Completed) {
      *log << std::setprecision(6) << "kelp: completed at t = " << sim.time() << " s in "
           << std::setprecision(3) << summary.wall_seconds << " s wall, " << sim.steps()
           << " steps (" << steps_per_s << " steps/s, " << static_cast<double>(n) * steps_per_s
           << " particle-steps/s), " << summary.frames << " snapshots, peak memory "
           << std::setprecision(4) << peak_memory_bytes() / kMiB << " MiB\n";
    } else {
      *log << "kelp: FAILED: " << summary.diagnosis << "\n"
           << "kelp: " << summary.frames << " complete snapshot(s) up to the failure are kept; "
           << "the state at the failure is in /diagnostic (fluid_diagnostic.xmf)\n";
    }
    if (removes) {
      *log << std::setprecision(4) << "kelp: outflow: " << summary.removed_particles
           << " fluid particles left the domain and were removed, mass " << summary.removed_mass
           << (D == 2 ? " kg/m" : " kg") << " = " << 100.0 * summary.removed_fraction
           << " % of the initial fluid mass (limit " << 100.0 * model.opt.max_removed_fraction
           << " %)\n";
    }
    for (std::size_t k = 0; k < stems.size(); ++k) {
      print_stem_summary(*log, summary.stems[k]);
      const coupling::StemDriver& d = *stems[k]->driver;
      const Eigen::Vector3d f = d.last_force();
      *log << std::setprecision(6) << "    fluid force (" << f.x() << ", " << f.y() << ", " << f.z()
           << ") N (last step), impulse (" << d.impulse().x() << ", " << d.impulse().y() << ", "
           << d.impulse().z() << ") N s, work " << d.work() << " J; coupling "
           << std::setprecision(3) << d.chain_seconds() + d.exchange_seconds() << " s wall (chain "
           << d.chain_seconds() << " s)\n";
    }
    *log << "kelp: results in " << options.output_dir << "/ (fluid.h5, fluid.xmf, gauge_<name>.csv"
         << (paddle ? ", paddle.csv" : "")
         << (stems.empty() ? "" : ", results.h5, results.xmf, <stem>_tip.csv, <stem>_coupling.csv")
         << ")\n";
  }
  return summary;
}

// --- kelp info -----------------------------------------------------------------------------

// The wave flume's figures: the target wave (k, wavelength, kh, Ursell number), the paddle
// stroke, the resolution ratios and the validity warnings.
template <int D>
void print_scene_extras(const casefile::CaseSpec& spec, const sph::Scene<D>& scene,
                        std::ostream& out) {
  const sph::FluidSceneSpec& fs = *spec.fluid;
  const double dp = fs.dp;
  if (fs.wavemaker) {
    const sph::WavemakerSceneSpec& w = *fs.wavemaker;
    out << std::setprecision(5) << "  wavemaker: piston paddle at x = " << w.x << " m, " << w.layers
        << " layers, largest excursion " << scene.paddle_max_excursion << " m -> paddle.csv every "
        << w.record_interval << " s\n";
    if (scene.regular_wave) {
      const hydro::RegularPistonWavemaker& r = *scene.regular_wave;
      const hydro::StokesWave& t = r.target();
      const double h = t.depth();
      out << "    regular wave H = " << t.height() << " m, T = " << t.period() << " s, h = " << h
          << " m, order " << (r.order() == hydro::WaveOrder::Second ? 2 : 1) << ", ramp "
          << r.ramp_time() << " s\n";
      out << "    k = " << t.k() << " 1/m, lambda = " << t.wavelength() << " m, kh = " << t.k() * h
          << ", H/lambda = " << t.height() / t.wavelength() << ", Ursell HL^2/h^3 = " << t.ursell()
          << " (2nd-order limit " << hydro::kUrsellSecondOrderLimit << ")\n";
      out << "    Biesel H/S0 = " << r.transfer() << ", stroke S0 = " << r.stroke()
          << " m (peak to peak)";
      if (r.order() == hydro::WaveOrder::Second) {
        out << ", 2nd-order paddle term (" << hydro::to_string(r.second_order_theory())
            << ") X2 = " << r.second_order_sin_amplitude() << " sin 2wt + "
            << r.second_order_cos_amplitude() << " cos 2wt m";
      }
      out << "\n";
      out << "    resolution: H/dp = " << t.height() / dp << ", h/dp = " << h / dp
          << ", lambda/dp = " << t.wavelength() / dp << "\n";
    } else {
      const hydro::JonswapSpec& j = w.jonswap;
      const double h = w.depth ? *w.depth : scene.options.h_swl;
      out << "    JONSWAP sea Hs = " << j.hs << " m, Tp = " << j.tp << " s, gamma = " << j.gamma
          << ", " << j.components << " components, seed " << j.seed << ", h = " << h << " m\n";
      out << "    resolution: Hs/dp = " << j.hs / dp << ", h/dp = " << h / dp << "\n";
    }
    for (const std::string& warning : scene.wave_warnings)
      out << "  warning: <wavemaker>: " << warning << "\n";
  }
  for (const sph::DampingZoneSpec& z : scene.damping_zones) {
    out << std::setprecision(5) << "  damping zone: x from " << z.start << " m to " << z.end
        << " m, beta = " << z.beta << " 1/s\n";
  }
  for (const std::string& w : coupled_stem_warnings(spec))
    out << "  warning: " << w << "\n";
}

template <int D>
void fluid_info(const casefile::CaseSpec& spec, std::ostream& out) {
  const sph::FluidSceneSpec& fs = *spec.fluid;
  check_scene_size<D>(spec);
  sph::Scene<D> scene = build<D>(spec);
  std::vector<std::unique_ptr<CoupledStem>> stems = couple_stems(spec, scene);
  sph::FluidModel<D> model = [&] {
    try {
      return sph::make_fluid_model(scene.options);
    } catch (const std::invalid_argument& e) {
      throw casefile::CaseError(fs.file + ":" + std::to_string(fs.line) + ": <fluid>: " + e.what());
    }
  }();
  const sph::ParticleSet<D>& p = scene.particles;
  const std::size_t n = p.size();
  const std::size_t nf = p.count(sph::ParticleKind::Fluid);
  const std::size_t nb = p.count(sph::ParticleKind::FixedBoundary);
  const std::size_t nm = p.count(sph::ParticleKind::MovingBoundary);
  out << "kelp info: case '" << spec.name << "' (" << spec.file << "): SPH fluid scene, " << D
      << "D\n";
  out << "  particles: " << n << " (fluid " << nf << ", fixed boundary " << nb
      << ", moving boundary " << nm << ")\n";
  for (const sph::ScenePart& part : scene.parts) {
    out << "    <" << part.element << (part.name.empty() ? "" : " name=\"" + part.name + "\"")
        << "> line " << part.line << ": " << part.particles << " " << sph::to_string(part.kind)
        << "\n";
  }
  for (const auto& c : stems) {
    out << "    <stem name=\"" << c->stem.name << "\">: " << c->geometry.particles.size()
        << " moving boundary (coupled; envelope " << c->geometry.diameter << " m, section "
        << c->geometry.section_area() << " m^2), " << c->fluid_removed
        << " fluid particles carved -> " << c->stem.name << "_coupling.csv\n";
  }
  const double g = model.opt.gravity.norm();
  out << std::setprecision(6) << "  dp = " << model.opt.dp << " m, h = " << model.h << " m (coefh "
      << model.opt.coefh << ", h/dp = " << model.h / model.opt.dp << "), kernel "
      << (model.opt.kernel == sph::Kernel::Wendland ? "wendland" : "cubic_spline") << "\n";
  out << "  c0 = " << model.c0 << " m/s ("
      << (model.opt.c0
              ? "given"
              : "coefsound " + casefile::format_real(model.opt.coefsound) + " x sqrt(|g| h_swl)")
      << "), h_swl = " << model.opt.h_swl << " m" << (fs.h_swl ? "" : " (fluid height at t = 0)")
      << ", rho0 = " << model.opt.rho0 << " kg/m^3, |g| = " << g << " m/s^2\n";
  const double dt_acoustic = model.opt.cfl * model.h / model.c0;
  const double dt_force =
      g > 0 ? model.opt.cfl * std::sqrt(model.h / g) : std::numeric_limits<double>::infinity();
  double dt = std::min(dt_acoustic, dt_force);
  std::string limit = dt_acoustic <= dt_force ? "acoustic" : "force";
  out << "  dt estimate (fluid at rest): acoustic cfl h/c0 = " << dt_acoustic
      << " s, force cfl sqrt(h/|g|) = " << dt_force << " s";
  if (model.opt.viscosity == sph::Viscosity::Laminar && model.opt.nu > 0) {
    const double dt_nu = model.opt.cfl * 0.125 * model.h * model.h / model.opt.nu;
    out << ", laminar cfl 0.125 h^2/nu = " << dt_nu << " s";
    if (dt_nu < dt) {
      dt = dt_nu;
      limit = "laminar";
    }
  }
  const double steps = spec.run.end_time / dt;
  out << "\n    -> dt ~ " << dt << " s (" << limit << "), about " << std::setprecision(3) << steps
      << " steps to end_time " << spec.run.end_time << " s"
      << " (moving water shortens dt: c_max grows with the density, and the viscous term adds)\n";
  const double mem = memory_estimate_bytes<D>(static_cast<double>(n), model.h, model.opt.dp);
  const double interval = fs.output.interval ? *fs.output.interval : spec.run.output_interval;
  const std::size_t written = fs.output.boundary_particles ? n : nf;
  const double frame_bytes = static_cast<double>(written) * 8.0 * 4.0;  // 8 float32 per particle
  const double frames = std::floor(spec.run.end_time / interval + 1e-9) + 1.0;
  out << std::setprecision(4) << "  memory estimate: " << mem / kMiB << " MiB ("
      << mem / static_cast<double>(n) << " bytes per particle)\n";
  out << "  snapshots: every " << interval << " s, " << frames << " frames of "
      << (fs.output.boundary_particles ? "all" : "fluid") << " particles, " << frame_bytes / kMiB
      << " MiB each, fluid.h5 ~ " << frames * frame_bytes / kMiB << " MiB\n";
  for (const sph::GaugeSpec<D>& gs : scene.gauges) {
    const Eigen::Vector3d x = sph::to_world<D>(gs.point);
    out << "  gauge '" << gs.name << "': " << sph::to_string(gs.quantity) << " at (" << x.x()
        << ", " << x.y() << ", " << x.z() << ") m, "
        << (gs.interval > 0 ? "every " + casefile::format_real(gs.interval) + " s"
                            : std::string("every step"))
        << " -> gauge_" << gs.name << ".csv\n";
  }
  print_scene_extras<D>(spec, scene, out);
}

}  // namespace

RunSummary run_fluid_case(const casefile::CaseSpec& spec, const RunOptions& options) {
  require_fluid(spec);
  return spec.fluid->dimension == 2 ? run_fluid<2>(spec, options) : run_fluid<3>(spec, options);
}

void print_fluid_info(const casefile::CaseSpec& spec, std::ostream& out) {
  require_fluid(spec);
  if (spec.fluid->dimension == 2)
    fluid_info<2>(spec, out);
  else
    fluid_info<3>(spec, out);
}

void set_threads(int n) {
  omp_set_num_threads(std::max(1, n));
}

}  // namespace kelp::app
