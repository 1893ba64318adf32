// A case's fluid scene with its coupled stems (app/fluid_scene.hpp).
#include "app/fluid_scene.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "casefile/parser.hpp"
#include "casefile/schema.hpp"

namespace kelp::app {

namespace {

// A coupled stem whose segments are shorter than this many dp carries one layer of particles
// per segment, and the fluid holds its rocking poorly (docs/COUPLING.md, "Stem in waves").
constexpr double kMinSegmentLayers = 2.0;

std::string coupling_where(const casefile::CaseSpec& spec, const casefile::StemCaseSpec& stem) {
  const int line = stem.coupling.line > 0 ? stem.coupling.line : stem.line;
  return spec.file + ":" + std::to_string(line) + ": " +
         (stem.coupling.line > 0 ? "<coupling> in " : "") + "<stem name=\"" + stem.rod.name +
         "\">: ";
}

// The case's <coupling> as the coupling library's options.
coupling::CouplingOptions coupling_options(const casefile::StemCouplingSpec& k) {
  using casefile::StemCouplingSpec;
  coupling::CouplingOptions o;
  o.particles.envelope_diameter = k.envelope ? *k.envelope : 0.0;
  o.particles.lattice = k.lattice == StemCouplingSpec::Lattice::Cylindrical
                            ? coupling::StemLattice::Cylindrical
                            : coupling::StemLattice::Cartesian;
  o.particles.fill = k.fill == StemCouplingSpec::Fill::Shell ? coupling::StemFill::Shell
                                                             : coupling::StemFill::Solid;
  o.particles.shell_rings = k.shell_rings;
  o.stages = k.stages == StemCouplingSpec::Stages::EachStage
                 ? coupling::StageCoupling::EachStage
                 : coupling::StageCoupling::CorrectorOnly;
  o.added_mass_coefficient = k.added_mass;
  o.added_mass_filter_time = k.filter_time;
  o.rotational_added_inertia = true;
  o.hydrostatic_split = k.hydrostatic == StemCouplingSpec::Hydrostatic::Exact;
  o.fluid_averaged_density = k.density == StemCouplingSpec::Density::FluidAverage;
  return o;
}

template <int D>
sph::Scene<D> build(const casefile::CaseSpec& spec) {
  if (!spec.fluid)
    throw casefile::CaseError(spec.file + ": the case has no <fluid> scene");
  try {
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
            spec.file + ":" + std::to_string(stem.line) + ": <stem name=\"" + stem.rod.name +
            "\">: attribute 'base' has x = " + casefile::format_real(x) +
            " m, outside the wave window's free interior [" + casefile::format_real(lo) + ", " +
            casefile::format_real(hi) + "] m (the <wave_window> at line " +
            std::to_string(spec.fluid->wave_window->line) +
            " without its relaxation zones); allowed: a base x in that range");
      }
    }
    CaseStem c;
    coupling::StemToAttach a;
    a.options = coupling_options(stem.coupling);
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
  for (std::size_t k = 0; k < stems.size(); ++k) {
    stems[k].driver = attached[k].driver;
    stems[k].fluid_removed = attached[k].fluid_removed;
  }
  return stems;
}

}  // namespace

template <int D>
FluidAssembly<D> assemble_fluid(const casefile::CaseSpec& spec) {
  FluidAssembly<D> a{build<D>(spec), {}};
  if constexpr (D == 3)
    a.stems = attach_case_stems(spec, a.scene);
  return a;
}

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
        << "holds its rocking poorly (at dp = 0.025 m the 10-segment reference stem folds in "
           "waves, 5 segments do not; docs/COUPLING.md); use segments <= "
        << static_cast<int>(std::floor(stem.rod.length / (kMinSegmentLayers * dp) + 1e-9));
      out.push_back(w.str());
    }
  }
  return out;
}

template FluidAssembly<2> assemble_fluid<2>(const casefile::CaseSpec&);
template FluidAssembly<3> assemble_fluid<3>(const casefile::CaseSpec&);

}  // namespace kelp::app
