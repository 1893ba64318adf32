// A case's fluid scene assembled: the SPH scene of its <fluid> (sph/scene.hpp, the fluid model
// compiled once there) with every <stem> of the case attached as a two-way coupled stem
// (coupling/coupled_stem.hpp). Used by `kelp run` (app/fluid_run) and `kelp info`
// (app/fluid_info) alike.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/stem_chain.hpp"
#include "casefile/case_spec.hpp"
#include "coupling/coupled_stem.hpp"
#include "coupling/morison_stem.hpp"
#include "sph/scene.hpp"

namespace kelp::app {

// One coupled stem of a case: resolved by particles (driver, a BoundaryDriver) or a
// sub-resolution Morison stem (morison, a StepModifier); exactly one of the two is set.
struct CaseStem {
  StemChain stem;
  coupling::CoupledStemParts parts;  // empty for a Morison stem
  std::shared_ptr<coupling::StemDriver> driver;
  std::shared_ptr<coupling::MorisonStem> morison;
  std::size_t fluid_removed = 0;

  const std::vector<coupling::CouplingRecord>& records() const {
    return driver ? driver->records() : morison->records();
  }
  Eigen::Vector3d last_force() const {
    return driver ? driver->last_force() : morison->last_force();
  }
  Eigen::Vector3d impulse() const { return driver ? driver->impulse() : morison->impulse(); }
  double work() const { return driver ? driver->work() : morison->work(); }
};

template <int D>
struct FluidAssembly {
  sph::Scene<D> scene;
  std::vector<CaseStem> stems;  // 3D only (the parser refuses stems in a 2D fluid)
};

// Rough memory of a run of n particles [bytes]: the particle arrays, the rates and scratch of
// the interaction pass, the integrator's copies, the cell grid and the neighbour list (pairs
// within 2h stored once, 4 bytes each, with a skin). Calibrated against VmHWM of runs
// (docs/SPH.md).
template <int D>
double memory_estimate_bytes(double n, double h, double dp);

// Builds the case's fluid scene and attaches its stems, after refusing, before anything is
// allocated, a scene whose particle or memory estimate exceeds what this machine can hold
// (a CaseError naming <fluid> dp and the dp that would fit, or <domain> lo/hi). Throws
// casefile::CaseError naming the file, line, element and attribute of a problem.
template <int D>
FluidAssembly<D> assemble_fluid(const casefile::CaseSpec& spec);

// Warnings about the coupled stems of a 3D fluid case (printed by kelp run and kelp info):
// segments too short for the particles, and a stem that starts at rest where a wave window's
// target moves the water across it (`window`: the scene's window target, if any).
std::vector<std::string> coupled_stem_warnings(const casefile::CaseSpec& spec,
                                               const sph::WindowTarget* window);

// Particle group of coupled stem k.
constexpr int kStemGroupBase = 1000;

}  // namespace kelp::app
