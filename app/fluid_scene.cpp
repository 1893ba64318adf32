// A case's fluid scene with its coupled stems (app/fluid_scene.hpp).
#include "app/fluid_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "casefile/parser.hpp"
#include "casefile/schema.hpp"
#include "io/nesting_record.hpp"

namespace kelp::app {

namespace {

// A coupled stem whose segments are shorter than this many dp carries one layer of particles
// per segment, and the fluid holds its rocking poorly (docs/COUPLING.md, "Stem in waves").
constexpr double kMinSegmentLayers = 2.0;
// A coupled stem starting at rest in a wave window warns when the wave's horizontal velocity
// across it at t = 0 exceeds this fraction of its amplitude there.
constexpr double kMaxStartFlowFraction = 0.2;

std::string coupling_where(const casefile::CaseSpec& spec, const casefile::StemCaseSpec& stem) {
  const int line = stem.coupling.line > 0 ? stem.coupling.line : stem.line;
  return spec.file + ":" + std::to_string(line) + ": " +
         (stem.coupling.line > 0 ? "<coupling> in " : "") + casefile::stem_label(stem) + ": ";
}

constexpr const char* kAllowedRecord =
    "; allowed: the <name>.h5 of a coarser run's <nesting_record>, relative to the case file's "
    "folder or absolute";

// A window with source="record": its record read (io/ owns the file), checked against the
// run's end time.
std::shared_ptr<const sph::RecordedWindowTarget> read_window_record(
    const casefile::CaseSpec& spec, const sph::WaveWindowSceneSpec& w) {
  const std::string where = spec.file + ":" + std::to_string(w.line) + ": <wave_window>: ";
  std::shared_ptr<const sph::RecordedWindowTarget> target;
  try {
    target = std::make_shared<sph::RecordedWindowTarget>(
        io::read_nesting_record(w.record_path), w.record_start, w.piston_cutoff.value_or(0.0));
  } catch (const io::OutputError& e) {
    throw casefile::CaseError(where + "attribute 'record': " + e.what() + kAllowedRecord);
  } catch (const std::invalid_argument& e) {
    throw casefile::CaseError(where + "attribute 'record': '" + w.record_path + "': " + e.what() +
                              kAllowedRecord);
  }
  const double end_time = spec.run.end_time;
  if (end_time > target->last_time() + 1e-9) {
    std::ostringstream m;
    m << where << "the record '" << w.record_path << "' ends at " << target->samples().t.back()
      << " s, window time " << target->last_time() << " s with record_start = " << w.record_start
      << " s, before the <run>'s end_time " << end_time
      << " s; allowed: end_time <= " << target->last_time() << " s, or a longer record";
    throw casefile::CaseError(m.str());
  }
  return target;
}

template <int D>
sph::Scene<D> build(const casefile::CaseSpec& spec) {
  if (!spec.fluid)
    throw casefile::CaseError(spec.file + ": the case has no <fluid> scene");
  try {
    if (spec.fluid->wave_window && spec.fluid->wave_window->source == sph::WindowSource::Record) {
      sph::FluidSceneSpec fluid = *spec.fluid;
      fluid.wave_window->record = read_window_record(spec, *fluid.wave_window);
      return sph::build_scene<D>(fluid);
    }
    return sph::build_scene<D>(*spec.fluid);
  } catch (const sph::SceneError& e) {
    throw casefile::CaseError(e.what());
  }
}

// The case's stems attached to a 3D scene: the chain of each with its case's loads (buoyancy
// and hydrodynamics come from the fluid, which the schema enforces) and the added mass.
std::vector<CaseStem> attach_case_stems(const casefile::CaseSpec& spec, sph::Scene<3>& scene) {
  std::vector<CaseStem> stems;
  std::vector<coupling::StemToAttach> attach;
  for (std::size_t k = 0; k < spec.stems.size(); ++k) {
    const casefile::StemCaseSpec& stem = spec.stems[k];
    const std::string where = coupling_where(spec, stem);
    if (scene.relaxation_zones) {  // a wave window: the stem stands in its free interior
      const sph::RelaxationZonesSpec& z = *scene.relaxation_zones;
      const double lo = z.start + z.zone, hi = z.end - z.zone, x = stem.rod.base.x();
      if (x < lo || x > hi) {
        throw casefile::CaseError(
            spec.file + ":" + std::to_string(stem.line) + ": " + casefile::stem_label(stem) +
            ": attribute 'base' has x = " + casefile::format_real(x) +
            " m, outside the wave window's free interior [" + casefile::format_real(lo) + ", " +
            casefile::format_real(hi) + "] m (the <wave_window> at line " +
            std::to_string(spec.fluid->wave_window->line) +
            " without its relaxation zones); allowed: a base x in that range");
      }
    }
    CaseStem c;
    if (stem.coupling.options.model == coupling::StemCouplingModel::Morison) {
      if (scene.model.opt.scheme != sph::TimeScheme::Symplectic) {
        throw casefile::CaseError(
            where +
            "attribute 'model' = 'morison' needs <fluid scheme=\"symplectic\"> (with "
            "Verlet's two leapfrog sequences each would receive every other impulse); "
            "allowed: model=\"particles\" or scheme=\"symplectic\"");
      }
      c.stem = build_stem_chain(spec, stem, nullptr);
      coupling::MorisonStemOptions o = stem.coupling.options.morison;
      o.morison.fluid_density = scene.model.opt.rho0;
      o.morison.gravity = scene.model.opt.gravity;
      o.held = stem.coupling.options.held;
      // The still water level: the bed (the lowest fluid particle's lattice cell) + h_swl.
      double bed = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < scene.particles.size(); ++i) {
        if (sph::is_fluid(scene.particles.kind[i]))
          bed = std::min(bed, scene.particles.pos[i].z() - 0.5 * scene.model.opt.dp);
      }
      o.still_level = bed + scene.model.opt.h_swl;
      try {
        c.morison =
            std::make_shared<coupling::MorisonStem>(c.stem.chain, o, scene.model, scene.domain);
      } catch (const std::invalid_argument& e) {
        throw casefile::CaseError(where + e.what());
      }
      stems.push_back(std::move(c));
      continue;
    }
    coupling::StemToAttach a;
    a.options = stem.coupling.options;
    a.group = kStemGroupBase + static_cast<int>(k);
    c.stem = build_stem_chain(
        spec, stem, nullptr,
        [&](mb::ChainSystem& chain) {
          if (c.parts.added_mass)
            chain.add_load(c.parts.added_mass);
        },
        [&](mb::ChainModel& model) {
          try {
            c.parts = coupling::prepare_coupled_stem(model, a.options, scene.model);
          } catch (const std::invalid_argument& e) {
            throw casefile::CaseError(where + e.what());
          }
        });
    a.chain = c.stem.chain;
    a.parts = c.parts;
    stems.push_back(std::move(c));
    attach.push_back(std::move(a));
  }
  std::vector<coupling::AttachedStem> attached;
  try {
    attached = coupling::attach_stems(scene.particles, scene.model, scene.domain, attach);
  } catch (const std::invalid_argument& e) {
    throw casefile::CaseError(spec.file + ": coupled stems: " + e.what());
  }
  std::size_t next = 0;  // attached[] holds the particle stems in order
  for (CaseStem& c : stems) {
    if (c.morison)
      continue;
    c.driver = attached[next].driver;
    c.fluid_removed = attached[next].fluid_removed;
    ++next;
  }
  return stems;
}

// Most particles a fluid scene may have whatever the memory (10^9 particles need ~0.5 TB).
constexpr double kMaxParticles = 1e9;
constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
// Most cells of the neighbour grids over the domain, and their memory [bytes per cell] (the
// cell offsets of the grid and of the neighbour list's own grid).
constexpr double kMaxCells = 1e9;
constexpr double kBytesPerCell = 16.0;

// A number with three significant digits, as the case file writes it.
std::string shown(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return casefile::format_real(std::strtod(text, nullptr));
}

// Refuses a scene too large for this machine by its estimate (assemble_fluid).
template <int D>
void check_scene_size(const casefile::CaseSpec& spec) {
  constexpr double kPi = 3.14159265358979323846;
  const sph::FluidSceneSpec& fs = *spec.fluid;
  const double dp = fs.dp;
  double n = sph::estimate_particles(fs);
  for (const casefile::StemCaseSpec& stem : spec.stems) {
    if (stem.coupling.options.model == coupling::StemCouplingModel::Morison)
      continue;  // no particles
    const double d =
        std::max(stem.rod.section.diameter, stem.coupling.options.particles.envelope_diameter);
    n += kPi * d * d / 4.0 * stem.rod.length / (dp * dp * dp);
  }
  const double h = fs.coefh * std::sqrt(static_cast<double>(D)) * dp;
  const double bytes = memory_estimate_bytes<D>(n, h, dp);
  const double available = available_memory_bytes();
  const bool too_many = !(n <= kMaxParticles);
  const bool too_big = available > 0 && !(bytes <= available);
  if (too_many || too_big) {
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
  // The neighbour grids: cells of h over the domain (sph::CellGrid, sub = 2), an offset each.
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
}

}  // namespace

template <int D>
double memory_estimate_bytes(double n, double h, double dp) {
  constexpr double kPi = 3.14159265358979323846;
  const double r = 2.0 * h / dp;  // search radius in dp
  const double neighbours = D == 2 ? kPi * r * r : 4.0 / 3.0 * kPi * r * r * r;
  const double per_particle = (D == 2 ? 450.0 : 560.0) + 0.5 * neighbours * 4.0 * 1.5;
  return n * per_particle;
}

template <int D>
FluidAssembly<D> assemble_fluid(const casefile::CaseSpec& spec) {
  if (!spec.fluid)
    throw casefile::CaseError(spec.file + ": the case has no <fluid> scene");
  check_scene_size<D>(spec);
  FluidAssembly<D> a{build<D>(spec), {}};
  if constexpr (D == 3)
    a.stems = attach_case_stems(spec, a.scene);
  return a;
}

std::vector<std::string> coupled_stem_warnings(const casefile::CaseSpec& spec,
                                               const sph::WindowTarget* window) {
  std::vector<std::string> out;
  if (!spec.fluid || spec.fluid->dimension != 3)
    return out;
  const double dp = spec.fluid->dp;
  for (const casefile::StemCaseSpec& stem : spec.stems) {
    if (stem.coupling.options.model == coupling::StemCouplingModel::Morison)
      continue;  // no particles
    const double segment = stem.rod.length / stem.rod.segments;
    if (segment < kMinSegmentLayers * dp * (1.0 - 1e-9)) {
      std::ostringstream w;
      w << casefile::stem_label(stem) << " (line " << stem.line << "): segments of " << segment
        << " m are shorter than " << kMinSegmentLayers << " dp = " << kMinSegmentLayers * dp
        << " m, so each carries one layer of particles and the fluid "
        << "holds its rocking poorly (at dp = 0.025 m the 10-segment reference stem folds in "
           "waves, 5 segments do not; docs/COUPLING.md); use segments <= "
        << static_cast<int>(std::floor(stem.rod.length / (kMinSegmentLayers * dp) + 1e-9));
      out.push_back(w.str());
    }
    if (window) {
      // The target's horizontal velocity across the stem at t = 0 against its amplitude there.
      const double x = stem.rod.base.x();
      const double z = std::min(stem.rod.base.z() + 0.5 * stem.rod.length, window->depth());
      const double u0 = window->u(x, z, 0.0), amplitude = window->u_amplitude(x, z);
      if (std::abs(u0) > kMaxStartFlowFraction * amplitude) {
        std::ostringstream w;
        w << std::setprecision(4) << casefile::stem_label(stem) << " (line " << stem.line
          << ") starts at rest where the <wave_window>'s water moves at u = " << u0
          << " m/s at mid-stem (amplitude " << amplitude
          << " m/s): an impulsive start, whose fluid force in the first steps is many times the "
             "wave's (docs/WAVES.md, \"A coupled stem in a window\")";
        if (const hydro::StokesWave* wave = window->stokes_wave()) {
          // theta(x, 0) = pi/2: the phase that puts a zero up-crossing (u = 0) at the stem.
          const double quiet_phase = std::remainder(
              spec.fluid->wave_window->phase + 0.5 * M_PI - wave->phase(x, 0.0), 2 * M_PI);
          w << "; phase=\"" << quiet_phase << "\" starts the wave with u = 0 at the stem";
        } else {
          w << "; a record_start where u is near 0 at the stem starts it quietly";
        }
        out.push_back(w.str());
      }
    }
  }
  return out;
}

template double memory_estimate_bytes<2>(double, double, double);
template double memory_estimate_bytes<3>(double, double, double);
template FluidAssembly<2> assemble_fluid<2>(const casefile::CaseSpec&);
template FluidAssembly<3> assemble_fluid<3>(const casefile::CaseSpec&);

}  // namespace kelp::app
