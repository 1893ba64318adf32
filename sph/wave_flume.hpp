// A numerical wave flume assembled with the SPH API: still water of depth h over a flat bed,
// a piston paddle (MovingBoundary group) at x = 0 driven by a hydro::PaddleMotion, a damping
// zone in front of the far wall, walls of `layers` boundary layers; 3D: a narrow flume with
// periodic side (y) boundaries. Used by the flume tests, bench/sph_flume and the XML driver.
#pragma once

#include <memory>

#include "sph/damping_zone.hpp"
#include "sph/geometry.hpp"
#include "sph/wavemaker_driver.hpp"

namespace kelp::sph {

template <int D>
struct WaveFlumeSpec {
  Real depth = 0.35;     // still water depth h [m] (a multiple of dp)
  Real length = 5.0;     // paddle rest face (x = 0) to the far wall [m] (a multiple of dp)
  Real width = 0.0;      // 3D: periodic width along y [m] (multiple of dp, >= 3 * 2h)
  Real freeboard = 0.2;  // walls and paddle reach depth + freeboard [m]
  int layers = 3;        // boundary layers of walls, bed and paddle
  int paddle_group = 1;
  Real record_interval = 0.01;  // paddle record [s]
  DampingZoneSpec beach;        // along x; beach.end at or before `length`
  FluidOptions<D> fluid;        // dp, coefsound, ...; h_swl is set to depth
};

template <int D>
struct WaveFlume {
  std::unique_ptr<Simulation<D>> sim;
  std::shared_ptr<PistonWavemakerDriver<D>> paddle;
  std::shared_ptr<DampingZone<D>> beach;
  Real fluid_mass = 0;  // initial total fluid mass [kg] (2D: kg/m)
  std::size_t fluid_count = 0;
};

// The piston paddle of a flume: `layers` layers of MovingBoundary particles of `group` on the
// lattice behind the face x = x_face, spanning `span` on the other axes (its x is not used).
// Used by make_wave_flume and by the case file's <wavemaker> (sph/scene.cpp). Returns the
// number of particles added.
template <int D>
std::size_t add_piston_paddle(ParticleSet<D>& p, Real x_face, const LatticeBox<D>& span, int layers,
                              Real dp, Real rho0, int group);

// Builds the flume (hydrostatic initial density) and attaches paddle driver and beach.
// `max_excursion` is the largest |X(t)| of the paddle (the tank leaves room behind it).
// Throws std::invalid_argument for depth/length/width not multiples of dp.
template <int D>
WaveFlume<D> make_wave_flume(const WaveFlumeSpec<D>& spec,
                             std::shared_ptr<const hydro::PaddleMotion> motion, Real max_excursion);

}  // namespace kelp::sph
