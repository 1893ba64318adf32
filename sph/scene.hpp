// A fluid scene as plain data (FluidSceneSpec, filled by the case-file parser from <fluid>) and
// the builder that turns it into particles, options, a domain and gauges for Simulation<D>,
// with clear errors for geometry outside the domain, overlapping parts and features finer
// than dp. World vectors are 3D "x y z"; a 2D scene lies in the x-z plane (y = 0), so that the
// last axis is vertical in both dimensions. Format: docs/FORMAT.md; behaviour: docs/SPH.md.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hydro/morison_load.hpp"
#include "hydro/wavemaker.hpp"
#include "sph/damping_zone.hpp"
#include "sph/gauges.hpp"
#include "sph/model.hpp"
#include "sph/neighbour_grid.hpp"
#include "sph/particles.hpp"
#include "sph/vegetation_zone.hpp"
#include "sph/wave_window.hpp"
#include "sph/wavemaker_driver.hpp"

namespace kelp::sph {

// A block of fluid on the lattice, strictly inside [lo, hi].
struct FluidBoxSpec {
  std::string name;  // optional; used in messages
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();                          // [m/s]
  bool hydrostatic = true;        // initial density rho0 (1 + rho0 |g| (surface - z)/B)^(1/gamma)
  std::optional<double> surface;  // [m] level of the hydrostatic profile; absent: hi's z
  int line = 0;
};

// Open-top tank: `layers` layers of fixed boundary particles under the inner region [lo, hi]
// and outside its side walls, up to hi's z; no walls on periodic axes.
struct TankSpec {
  std::string name;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // inner [m]
  int layers = 3;
  int line = 0;
};

// A solid block of fixed boundary particles strictly inside [lo, hi].
struct BoundaryBoxSpec {
  std::string name;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // [m]
  int line = 0;
};

// A cylinder of fixed boundary particles: rings of spacing dp on the radii radius - (k + 1/2) dp
// (k < layers, or down to the axis when filled), stacked every dp along the axis from base over
// `length`. In 2D a circle in the x-z plane (axis must be y, length unused). Fluid particles
// closer than radius + dp/2 to the axis (within the length) are removed: the cylinder displaces
// the water it stands in.
struct BoundaryCylinderSpec {
  std::string name;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  // [m] centre of the base
  std::optional<Eigen::Vector3d> axis;             // absent: z (3D), y (2D)
  double radius = 0.0;                             // [m]
  std::optional<double> length;                    // [m]; required in 3D
  bool filled = false;
  int layers = 3;
  int line = 0;
};

struct GaugeSceneSpec {
  std::string name;
  GaugeQuantity quantity = GaugeQuantity::Pressure;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // [m]
  double interval = 0.0;                            // [s]; 0: every step
  int line = 0;
};

// A nesting record (<nesting_record>, docs/WAVES.md "Nested windows"): the free surface and
// the velocity on an x-z grid, sampled by app/ and written to DIR/<name>.h5 for a finer
// window to follow.
struct NestingRecordSceneSpec {
  std::string name;
  double start = 0.0, end = 0.0;  // [m] the columns' x range
  double spacing = 0.0;           // [m] between columns and between levels
  std::optional<double> y;        // [m] 3D: the plane; absent: the domain's middle
  double interval = 0.0;          // [s] between samples
  int line = 0;
};

// Snapshot output of the fluid (HDF5 + XDMF): which particles a snapshot holds.
enum class SnapshotParticles { All, Fluid };
constexpr std::array<OptionWord<SnapshotParticles>, 2> option_words(SnapshotParticles) {
  return {{{SnapshotParticles::All, "all"}, {SnapshotParticles::Fluid, "fluid"}}};
}
struct FluidOutputSpec {
  std::optional<double> interval;  // [s]; absent: the <run> output_interval
  bool boundary_particles = true;  // false: fluid particles only
  int line = 0;
};

// A piston wavemaker (<wavemaker>, docs/WAVES.md): a paddle of `layers` layers of moving
// boundary particles behind the face x, across the <tank> it stands in (its full inner width
// and from its bed to the top of its walls), driven by a regular (Biesel 1st order; 2nd order
// with the complete or Madsen's paddle term) or JONSWAP (1st order) motion.
enum class WaveKind { Regular, Jonswap };
enum class PaddleAbsorption { None, Active };  // Active: ActiveAbsorption at the paddle
constexpr std::array<OptionWord<PaddleAbsorption>, 2> option_words(PaddleAbsorption) {
  return {{{PaddleAbsorption::None, "none"}, {PaddleAbsorption::Active, "active"}}};
}
constexpr std::array<OptionWord<WaveKind>, 2> option_words(WaveKind) {
  return {{{WaveKind::Regular, "regular"}, {WaveKind::Jonswap, "jonswap"}}};
}
struct WavemakerSceneSpec {
  WaveKind wave = WaveKind::Regular;
  hydro::WaveOrder order = hydro::WaveOrder::Second;
  hydro::SecondOrderTheory second_order = hydro::SecondOrderTheory::Complete;
  double height = 0.0;          // [m] regular
  double period = 0.0;          // [s] regular
  std::optional<double> depth;  // [m] absent: h_swl
  double ramp_periods = 2.0;    // ramp-up time in (peak) periods
  hydro::JonswapSpec jonswap;   // hs, tp, gamma, seed, components
  double x = 0.0;               // [m] rest position of the paddle face
  int layers = 3;
  double record_interval = 0.01;            // [s] paddle.csv
  bool active_absorption = false;           // ActiveAbsorption at the paddle
  std::optional<double> absorption_offset;  // [m] gauge in front of the face; absent: 2h + dp
  double absorption_drift_time = 5.0;       // [s] ActiveAbsorption::drift_time
  int line = 0;
};

// A damping zone along x (sph/damping_zone.hpp).
struct DampingZoneSceneSpec {
  double start = 0.0, end = 1.0;         // [m]
  double beta = DampingZoneSpec{}.beta;  // [1/s]
  int line = 0;
};

// A canopy drag region (<vegetation_zone>, sph/vegetation_zone.hpp, docs/CANOPY.md): a box
// on the bed (lo's z is the bed, hi's z the canopy top; 2D: y is not used).
struct VegetationZoneSceneSpec {
  std::string name;  // optional; used in messages
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();  // [m]
  double diameter = 0.0;                                                       // D [m]
  double density = 0.0;                                                        // N [stems/m^2]
  hydro::MorisonParams::DragLaw drag = hydro::MorisonParams::DragLaw::Constant;
  double cd = hydro::MorisonParams{}.cd;  // drag = constant
  std::optional<double> kc;  // drag = luhar_nepf: Keulegan-Carpenter number; absent: steady
  double ca = hydro::MorisonParams{}.ca;  // added-mass coefficient C_A
  int line = 0;
};

// A wave window (<wave_window>, docs/WAVES.md "Wave window"): fluid under the target wave's
// surface eta(x, t0 = 0) filling the inner region of the scene's one <tank>, with its velocity
// and pressure, and a relaxation zone of `zone` at each end of the tank's inner x range.
enum class WindowEnds { Walls, Periodic, Pistons };
enum class WindowRelaxation { Velocity, VelocityDensity };
// What the window follows: a Stokes wave, or a coarser run's nesting record
// (sph/window_target.hpp, docs/WAVES.md "Nested windows").
enum class WindowSource { Stokes, Jonswap, Record };
// The case-file words of the options (casefile/schema.cpp lists them from here).
constexpr std::array<OptionWord<WindowSource>, 3> option_words(WindowSource) {
  return {{{WindowSource::Stokes, "stokes"},
           {WindowSource::Jonswap, "jonswap"},
           {WindowSource::Record, "record"}}};
}
constexpr std::array<OptionWord<WindowEnds>, 3> option_words(WindowEnds) {
  return {{{WindowEnds::Pistons, "pistons"},
           {WindowEnds::Walls, "walls"},
           {WindowEnds::Periodic, "periodic"}}};
}
constexpr std::array<OptionWord<WindowRelaxation>, 2> option_words(WindowRelaxation) {
  return {{{WindowRelaxation::Velocity, "velocity"},
           {WindowRelaxation::VelocityDensity, "velocity_density"}}};
}
struct WaveWindowSceneSpec {
  WindowSource source = WindowSource::Stokes;
  // source = record: the record's path as given (relative to the case file's folder), the
  // record time at window time 0 [s], and the record itself (read by the caller of
  // build_scene, e.g. app/, which owns files).
  std::string record_path;
  double record_start = 0.0;
  std::optional<double> piston_cutoff;  // [Hz] absent: 1.5 x the flux's peak frequency
  std::shared_ptr<const RecordedWindowTarget> record;
  hydro::JonswapSpec jonswap;  // source = jonswap
  WindowWaveOrder order = WindowWaveOrder::Second;
  double height = 0.0;          // [m]
  double period = 0.0;          // [s]
  std::optional<double> depth;  // [m] absent: the <fluid> h_swl
  double phase = 0.0;           // [rad] theta = k (x - x0) - omega t + phase
  std::optional<double> x0;     // [m] absent: the window's centre
  // [m] the window's fluid x range (ends="pistons": the pistons' faces at rest); absent: the
  // tank's inner x range.
  std::optional<double> start, end;
  int piston_layers = 3;
  double zone = 0.0;                         // [m] length of each relaxation zone
  double rate = RelaxationZonesSpec{}.rate;  // [1/s]
  WindowRelaxation relax = WindowRelaxation::Velocity;
  WindowEnds ends = WindowEnds::Pistons;
  int line = 0;
};

// The domain's periodic axes (<domain periodic>; y only in 3D).
enum class PeriodicAxes { None, X, Y, XY };
constexpr std::array<OptionWord<PeriodicAxes>, 4> option_words(PeriodicAxes) {
  return {{{PeriodicAxes::None, "none"},
           {PeriodicAxes::X, "x"},
           {PeriodicAxes::Y, "y"},
           {PeriodicAxes::XY, "xy"}}};
}
constexpr bool wraps_x(PeriodicAxes a) {
  return a == PeriodicAxes::X || a == PeriodicAxes::XY;
}
constexpr bool wraps_y(PeriodicAxes a) {
  return a == PeriodicAxes::Y || a == PeriodicAxes::XY;
}

struct FluidSceneSpec {
  std::string file;  // case file, for messages
  int line = 0;      // of <fluid>
  int dimension = 2;
  // Options (defaults: FluidOptions).
  double dp = 0.0;
  Kernel kernel = Kernel::Wendland;
  double coefh = 1.0;
  double rho0 = 1000.0;
  double gamma = 7.0;
  double coefsound = 20.0;
  std::optional<double> c0;
  std::optional<double> h_swl;  // absent: height of the fluid at t = 0 (max z - min z + dp)
  Viscosity viscosity = Viscosity::Artificial;
  double alpha = 0.01;
  double nu = 1.0e-6;
  Turbulence turbulence = Turbulence::None;  // FluidOptions::turbulence
  DensityDiffusion diffusion = DensityDiffusion::Fourtakas;
  double delta = 0.1;
  TimeScheme scheme = TimeScheme::Symplectic;
  int verlet_euler_every = 40;
  double cfl = 0.2;
  BoundaryMethod boundary = BoundaryMethod::Dbc;
  bool deterministic = false;                         // FluidOptions::deterministic
  double neighbour_skin = 0.1;                        // FluidOptions::neighbour_skin
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  // [m/s^2] from the case's <gravity>
  // Domain.
  Eigen::Vector3d domain_lo = Eigen::Vector3d::Zero(), domain_hi = Eigen::Vector3d::Zero();
  bool periodic_x = false, periodic_y = false;
  Outflow outflow = Outflow::Stop;     // FluidOptions::outflow
  double max_removed_fraction = 0.01;  // FluidOptions::max_removed_fraction
  int domain_line = 0;
  // Parts, in file order within each kind.
  std::vector<FluidBoxSpec> fluid_boxes;
  std::vector<TankSpec> tanks;
  std::vector<BoundaryBoxSpec> boundary_boxes;
  std::vector<BoundaryCylinderSpec> cylinders;
  std::vector<GaugeSceneSpec> gauges;
  std::vector<NestingRecordSceneSpec> nesting_records;
  FluidOutputSpec output;
  std::optional<WavemakerSceneSpec> wavemaker;
  std::vector<DampingZoneSceneSpec> damping_zones;
  std::vector<VegetationZoneSceneSpec> vegetation_zones;
  std::optional<WaveWindowSceneSpec> wave_window;
};

// A scene-building error: "FILE:LINE: <element>: what; allowed: ...".
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What one element of the scene contributed.
struct ScenePart {
  std::string element;  // "fluid_box", "tank", ...
  std::string name;
  int line = 0;
  ParticleKind kind = ParticleKind::Fluid;
  std::size_t particles = 0;  // after carving (fluid boxes)
};

template <int D>
struct Scene {
  ParticleSet<D> particles;
  // The fluid model (options + derived h, c0, EOS, kernel), compiled once here and handed to
  // the Simulation and the coupling.
  FluidModel<D> model;
  Domain<D> domain;
  std::vector<GaugeSpec<D>> gauges;
  std::vector<ScenePart> parts;
  // Wave flume parts (empty without <wavemaker> / <damping_zone>).
  std::shared_ptr<const hydro::PaddleMotion> paddle_motion;
  std::shared_ptr<const hydro::RegularPistonWavemaker> regular_wave;  // when wave="regular"
  int paddle_group = 1;
  double paddle_record_interval = 0.01;           // [s]
  double paddle_max_excursion = 0.0;              // [m] largest |X(t)|
  std::optional<ActiveAbsorption<D>> absorption;  // <wavemaker absorption="active">
  // boundary="mdbc" with a <wavemaker>: the walls under the paddle follow its face
  // (PistonWavemakerDriver::follow_wall_ghosts); the scene's offsets are those at rest.
  std::optional<PaddleWallGhosts<D>> paddle_wall_ghosts;
  std::vector<std::string> wave_warnings;
  std::vector<DampingZoneSpec> damping_zones;
  std::vector<VegetationZoneSpec> vegetation_zones;  // VegetationZone<D> after every step
  // <wave_window>: its target wave and relaxation zones (RelaxationZones<D> after every step).
  std::shared_ptr<const WindowTarget> window_target;
  std::optional<RelaxationZonesSpec> relaxation_zones;
  // ends="pistons": the two pistons (MovingBoundary groups kWindowPistonGroups), driven by
  // PistonWavemakerDriver.
  struct WindowPiston {
    std::string side;  // "start" or "end"
    int group = 0;
    std::shared_ptr<const WindowPistonMotion> motion;
  };
  std::vector<WindowPiston> window_pistons;
};

// Particle groups of a wave window's pistons (start, end); the wavemaker's paddle is group 1.
constexpr int kWindowPistonGroups[2] = {2, 3};

// World (x, y, z) -> solver coordinates: 3D unchanged, 2D (x, z).
template <int D>
Vec<D> to_solver(const Eigen::Vector3d& x);
// Solver coordinates -> world: 2D (x, 0, z).
template <int D>
Eigen::Vector3d to_world(const Vec<D>& x);

// About how many particles the scene's parts make, from their sizes alone (lattice volumes /
// dp^dimension: fluid boxes, boundary boxes, tank walls, cylinders, the paddle), without
// building anything; a real number so that a tiny dp cannot overflow it (it may be inf).
double estimate_particles(const FluidSceneSpec& spec);

// Builds the scene: particles of every part on the global lattice (fluid boxes, tanks,
// boundary boxes, cylinders), hydrostatic initial density of hydrostatic fluid boxes and of the
// boundary particles within 2h of them, the automatic h_swl, the domain and the gauges.
// Throws SceneError (element, line, values, what is allowed).
template <int D>
Scene<D> build_scene(const FluidSceneSpec& spec);

}  // namespace kelp::sph
