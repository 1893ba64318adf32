// The coupled reference stem in a tank of still water: fluid force on the stem
// against hydrostatics, the clamp's reaction, the stem staying upright, momentum exchanged
// between fluid and stem, and the extremes of stem density and stiffness.
//
// Reference. The stem's particles stand on the bed's particles, so no fluid reaches its base:
// the pressure acts on the sides and the top only, and the vertical force is
// F_z = -rho0 g (h - L) A (down), not Archimedes' rho0 g A L (up). A is the section the
// particles realise (n dp^2 on the Cartesian lattice, docs/COUPLING.md): with the stem and the
// fluid on one lattice, the SPH sum over all neighbours of a stem particle is the pressure
// gradient, so the fluid's force equals rho0 g V minus the bed particles' share, which is the
// pressure at the bed on the n columns of the section.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "coupling/stem_tank.hpp"
#include "tests/coupling/mean_force.hpp"

namespace kelp::coupling {
namespace {

constexpr double kWidth = 0.08;       // [m] tank, 4 envelope diameters at dp = D
constexpr double kDepth = 0.35;       // [m] the study's water depth
constexpr double kLongFilter = 0.05;  // [s] added-mass filter that holds the light stems

struct HydrostaticResult {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // time-averaged fluid force [N]
  double sealed = 0.0;                              // -rho0 g (h - L) A [N]
  double archimedes = 0.0;                          // rho0 g A L [N]
  double weight = 0.0;                              // stem's own weight m g [N]
  Eigen::Vector3d base_reaction = Eigen::Vector3d::Zero();
  double tip_moved = 0.0;  // [m]
  double wall = 0.0;       // [s]
};

HydrostaticResult run_hydrostatic(double dp, double t_end, double average_from,
                                  double density = 0.0, double youngs_modulus = 0.0) {
  StemTankSpec spec = reference_stem_tank(dp, 10);
  spec.width = kWidth;
  spec.depth = kDepth;
  if (density > 0)
    spec.rod.density = density;
  if (youngs_modulus > 0) {
    spec.rod.youngs_modulus = youngs_modulus;
    spec.rod.shear_modulus = youngs_modulus / 3.0;  // Poisson ratio 0.5
  }
  StemTank tank = make_stem_tank(spec);
  const auto t0 = std::chrono::steady_clock::now();
  HydrostaticResult r;
  tank.sim->advance_to(average_from);
  const std::size_t first_record = tank.driver->records().size();
  tank.sim->advance_to(t_end);
  r.force = test::mean_force(tank.driver->records(), first_record);
  const double A = tank.driver->geometry().section_area();
  const double L = spec.rod.length;
  r.sealed = -spec.fluid.rho0 * tank.g * (kDepth - L) * A;
  r.archimedes = spec.fluid.rho0 * tank.g * A * L;
  r.weight = tank.chain->model().total_mass() * tank.g;
  r.base_reaction = tank.chain->base_reaction_force();
  r.tip_moved = (tank.chain->tip() - Eigen::Vector3d(0, 0, L)).norm();
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "dp %.4g m (envelope %.4g m, section %.4g m^2): mean force over [%.3g, %.3g] s "
      "(%.4g, %.4g, %.5g) N; sealed-base reference %.5g N (error %+.2f %%); "
      "Archimedes %.4g N; clamp reaction z %.5g N (expected %.5g); tip moved %.3g m; "
      "%zu particles, %ld steps, wall %.1f s\n",
      dp, tank.driver->geometry().diameter, A, average_from, t_end, r.force.x(), r.force.y(),
      r.force.z(), r.sealed, 100 * (r.force.z() - r.sealed) / -r.sealed, r.archimedes,
      r.base_reaction.z(), -(r.force.z() - r.weight), r.tip_moved, tank.sim->particles().size(),
      tank.sim->steps(), r.wall);
  return r;
}

void expect_hydrostatic(const HydrostaticResult& r) {
  const double L = 0.25;
  EXPECT_LT(std::abs(r.force.z() - r.sealed), 0.02 * std::abs(r.sealed));
  EXPECT_LT(r.force.head<2>().norm(), 0.01 * std::abs(r.sealed));
  EXPECT_LT(r.tip_moved, 0.01 * L);
  // The clamp holds the stem against the fluid's push and its own weight (static balance).
  EXPECT_NEAR(r.base_reaction.z(), -(r.force.z() - r.weight), 0.02 * std::abs(r.sealed));
}

// dp = D with the envelope max(D, 2 dp) = 2D: 2 x 2 particles per layer.
TEST(HydrostaticTank, ForceOnTheStemIsThePressureOnItsTop) {
  const HydrostaticResult r = run_hydrostatic(0.01, 0.08, 0.04);
  expect_hydrostatic(r);
}

// dp = D/2 (no envelope needed: D = 2 dp), about 10 times the work.
TEST(HydrostaticTankValidation, FinerResolution) {
  const HydrostaticResult r = run_hydrostatic(0.005, 0.1, 0.05);
  expect_hydrostatic(r);
}

// Momentum: the fluid's momentum changes by its weight's impulse minus the impulses it gives
// the walls and the stem; with all boundaries moving (walls held still) every force is known.
// CorrectorOnly: the stem receives exactly dt F^{n+1/2}, the fluid loses exactly that: the
// balance closes to round-off. EachStage: off by sum (F^{n+1/2} - F^n) dt/2, bounded.
double momentum_imbalance(StageCoupling stages, double* stem_impulse, double* weight_impulse) {
  StemTankSpec spec = reference_stem_tank(0.01, 10);
  spec.width = kWidth;
  spec.depth = kDepth;
  spec.moving_walls = true;
  spec.stages = stages;
  StemTank tank = make_stem_tank(spec);
  auto fluid_momentum = [&]() {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    const auto& p = tank.sim->particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == sph::ParticleKind::Fluid)
        m += p.mass[i] * p.vel[i];
    }
    return m;
  };
  double fluid_mass = 0.0;
  {
    const auto& p = tank.sim->particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      fluid_mass += p.kind[i] == sph::ParticleKind::Fluid ? p.mass[i] : 0.0;
  }
  const Eigen::Vector3d p0 = fluid_momentum();
  Eigen::Vector3d wall_impulse = Eigen::Vector3d::Zero();
  for (int n = 0; n < 60; ++n) {
    const double t_before = tank.sim->time();
    tank.sim->step();
    const double dt = tank.sim->time() - t_before;
    const auto& p = tank.sim->particles();
    const auto& rates = tank.sim->rates();  // mid-step evaluation (symplectic)
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == sph::ParticleKind::MovingBoundary && p.group[i] == spec.wall_group)
        wall_impulse += dt * p.mass[i] * rates.acc[i];
    }
  }
  const double T = tank.sim->time();
  const Eigen::Vector3d gravity_impulse = fluid_mass * T * spec.fluid.gravity;
  const Eigen::Vector3d change = fluid_momentum() - p0;
  const Eigen::Vector3d balance = gravity_impulse - wall_impulse - tank.driver->impulse();
  *stem_impulse = tank.driver->impulse().norm();
  *weight_impulse = gravity_impulse.norm();
  std::printf(
      "stages %s: fluid momentum change %.6g N s, weight %.6g, walls %.6g, stem %.6g "
      "N s (z); imbalance %.3g N s\n",
      stages == StageCoupling::CorrectorOnly ? "corrector_only" : "each_stage", change.z(),
      gravity_impulse.z(), -wall_impulse.z(), -tank.driver->impulse().z(),
      (change - balance).norm());
  return (change - balance).norm();
}

TEST(CouplingMomentum, FluidAndStemExchangeEqualAndOppositeImpulses) {
  double stem = 0.0, weight = 0.0;
  const double corrector_only = momentum_imbalance(StageCoupling::CorrectorOnly, &stem, &weight);
  ASSERT_GT(stem, 1e-3);  // the stem takes a real share (0.39 N over 60 steps)
  EXPECT_LT(corrector_only, 1e-12 * weight);
  const double each_stage = momentum_imbalance(StageCoupling::EachStage, &stem, &weight);
  EXPECT_LT(each_stage, 0.01 * stem);
}

// Extremes in still water at dp = D: very light and heavy, very stiff and very soft stems.
// All four are expected to stay stable (artificial added mass, coupling/added_mass.hpp); the
// light one without it grows the added-mass instability (docs/COUPLING.md).
TEST(HydrostaticTankValidation, ExtremeStemsStayStable) {
  for (double rho : {50.0, 3000.0}) {
    const HydrostaticResult r = run_hydrostatic(0.01, 0.06, 0.03, rho);
    expect_hydrostatic(r);
  }
  for (double e : {1e9, 5e4}) {
    const HydrostaticResult r = run_hydrostatic(0.01, 0.06, 0.03, 0.0, e);
    expect_hydrostatic(r);
  }
}

// A stem set swinging in its first mode (tip 0.02 m/s along x) in still water: a stable
// exchange only loses energy to the fluid (no source: the stem's kinetic + elastic energy must
// fall), the fluid stays slow (still water's spurious currents are ~0.014 m/s here) and the
// stem stays near upright. An unstable exchange grows the energy until the driver's guard
// (StemGuardOptions) stops the run with a CouplingInstabilityError.
struct SwingCase {
  double dp = 0.01;           // [m]
  double width = kWidth;      // [m] tank
  double density = 0.0;       // [kg/m^3]; 0: the reference stem's 290
  double youngs_modulus = 0;  // [Pa]; 0: the reference stem's 0.82 MPa
  double filter_time = 0.0;   // [s] added-mass filter; 0: StemTankSpec's default
  bool laminar = false;       // laminar viscosity instead of the artificial one
  bool rotational = true;     // rotational added inertia too (StemTankSpec)
  double end = 0.06;          // [s]
};

struct SwingResult {
  double e0 = 0.0, e1 = 0.0;  // [J] stem kinetic + elastic energy at the start and the end
  double max_tip = 0.0;       // [m] largest |tip x - base x|
  double max_fluid = 0.0;     // [m/s] fastest fluid particle at the end
  bool stopped = false;       // the guard stopped the run
  std::string diagnosis;      // its message
  double stop_time = 0.0;     // [s]
};

SwingResult swing(const SwingCase& c) {
  StemTankSpec spec = reference_stem_tank(c.dp, 10);
  if (c.filter_time > 0)
    spec.added_mass_filter_time = c.filter_time;
  if (c.laminar)
    spec.fluid.viscosity = sph::Viscosity::Laminar;
  spec.rotational_added_inertia = c.rotational;
  spec.width = c.width;
  spec.depth = kDepth;
  spec.initial_tip_speed = 0.02;
  if (c.density > 0)
    spec.rod.density = c.density;
  if (c.youngs_modulus > 0) {
    spec.rod.youngs_modulus = c.youngs_modulus;
    spec.rod.shear_modulus = c.youngs_modulus / 3.0;
  }
  StemTank tank = make_stem_tank(spec);
  SwingResult r;
  r.e0 = tank.chain->kinetic_energy() + tank.chain->elastic_energy();
  try {
    while (tank.sim->time() < c.end) {
      tank.sim->step();
      r.max_tip = std::max(r.max_tip, std::abs(tank.chain->tip().x()));
    }
  } catch (const CouplingInstabilityError& e) {
    r.stopped = true;
    r.diagnosis = e.what();
    r.stop_time = e.time();
  }
  const auto& p = tank.sim->particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == sph::ParticleKind::Fluid)
      r.max_fluid = std::max(r.max_fluid, p.vel[i].norm());
  }
  r.e1 = tank.chain->kinetic_energy() + tank.chain->elastic_energy();
  std::printf(
      "dp %.3g, rho_s %.0f, E %.3g, filter %.3g s%s: max tip x %.3g m, max fluid |v| %.3g m/s, "
      "stem energy %.3g -> %.3g J, work by the fluid %.3g J%s%s\n",
      c.dp, spec.rod.density, spec.rod.youngs_modulus, spec.added_mass_filter_time,
      c.laminar ? ", laminar" : "", r.max_tip, r.max_fluid, r.e0, r.e1, tank.driver->work(),
      r.stopped ? "; STOPPED: " : "", r.diagnosis.c_str());
  return r;
}

void expect_swing_decays(const SwingCase& c) {
  const SwingResult r = swing(c);
  EXPECT_FALSE(r.stopped) << r.diagnosis;
  EXPECT_LT(r.e1, r.e0);
  EXPECT_LT(r.max_fluid, 0.1);
  EXPECT_LT(r.max_tip, 0.01 * 0.25);
}

// The guard's diagnosis names the stem, the quantity and its growth, the time, the likely
// cause and the remedy.
void expect_stopped_with_diagnosis(const SwingCase& c) {
  const SwingResult r = swing(c);
  ASSERT_TRUE(r.stopped) << "energy " << r.e0 << " -> " << r.e1 << " J";
  EXPECT_LT(r.stop_time, c.end);
  for (const char* word : {"stem 'reference' unstable at t = ", "kinetic + elastic energy grew",
                           "added-mass instability", "filter_time"}) {
    EXPECT_NE(r.diagnosis.find(word), std::string::npos) << word << " in: " << r.diagnosis;
  }
}

SwingCase density_case(double rho, double filter) {
  SwingCase c;
  c.density = rho;
  c.filter_time = filter;
  return c;
}
SwingCase stiffness_case(double e, double filter) {
  SwingCase c;
  c.youngs_modulus = e;
  c.filter_time = filter;
  return c;
}

TEST(HydrostaticTankValidation, SwingingStemsLoseEnergyToTheFluid) {
  expect_swing_decays(SwingCase{});              // the reference stem
  expect_swing_decays(density_case(3000.0, 0));  // heavy
  expect_swing_decays(stiffness_case(5e4, 0));   // very soft
}

// The very light (50 kg/m^3) and very stiff (1 GPa) stems. The light one is unstable
// (energy x4000 in 0.06 s) without the rotational added inertia (the segments rocking, whose
// inertia the translational M_a does not raise): with it, it is stable even with the 5 ms
// filter (without it, the run crawls: IDA takes ever smaller steps). The stiff one (omega_1 = 124
// rad/s) is unstable with the 5 ms filter (the filter's lag makes M_a (a* - a) a negative damping
// M_a w^2 tau / (1 + w^2 tau^2), largest near w tau = 1) and the guard stops it; with a 50 ms
// filter both swing stably.
TEST(HydrostaticTankValidation, LightAndStiffStemsSwingStablyWithALongFilter) {
  expect_swing_decays(density_case(50.0, kLongFilter));
  expect_swing_decays(stiffness_case(1e9, kLongFilter));
}

TEST(HydrostaticTankValidation, LightStemIsStableWithTheRotationalAddedInertia) {
  expect_swing_decays(density_case(50.0, 0.005));
}

// Without the rotational added inertia the light stem's segments rock unstably. The energy
// guard does not see it (the growth is not sustained window after window); IDA instead needs
// ever more steps in isolated advances (15 per fluid step until 0.09 s, then single advances
// of 1 513, 1 124 and 10 432 steps while the median stays at 15-18), and without the crawl
// guard the run ends at t = 0.132 s in an IDA convergence failure (step 3e-17 s) after
// ~250 s. The crawl guard stops it at 0.113 s (a mean of 125 steps over the last 100 fluid
// steps), with the fluid force jumping by 4.7 N between steps and the fluid at 0.94 m/s.
TEST(StemCrawlGuard, LightStemWithoutRotationalAddedInertiaStopsWithADiagnosis) {
  SwingCase c = density_case(50.0, 0.005);
  c.rotational = false;
  c.end = 0.2;
  const SwingResult r = swing(c);
  ASSERT_TRUE(r.stopped) << "energy " << r.e0 << " -> " << r.e1 << " J";
  EXPECT_LT(r.stop_time, c.end);
  for (const char* word : {"stem 'reference' crawls at t = ", "IDA steps per fluid step",
                           "a mean of", "fastest segment", "damping_time"}) {
    EXPECT_NE(r.diagnosis.find(word), std::string::npos) << word << " in: " << r.diagnosis;
  }
}

TEST(HydrostaticTankValidation, StiffStemWithAShortFilterStopsWithADiagnosis) {
  SwingCase stiff = stiffness_case(1e9, 0.005);
  stiff.end = 0.3;
  expect_stopped_with_diagnosis(stiff);
}

// The coarsest dp (0.025 m = 2.5 D, the default of xmlcases/stem_in_waves.xml): the envelope
// of 2 dp = 5 D displaces 32 times the stem's volume, segment mass / artificial added mass =
// 0.009. With a 5 ms filter the exchange grows ~64 1/s and the guard stops it; with 50 ms the
// stem swings and loses its energy. A 0.2 m tank (8 x 8 x 14 fluid particles): CI size.
SwingCase coarsest(double filter) {
  SwingCase c;
  c.dp = 0.025;
  c.width = 0.2;
  c.filter_time = filter;
  c.end = 0.3;
  return c;
}

TEST(CoarsestStem, SwingsStablyWithALongFilter) {
  expect_swing_decays(coarsest(kLongFilter));
}

TEST(CoarsestStem, ShortFilterStopsWithADiagnosis) {
  expect_stopped_with_diagnosis(coarsest(0.005));
}

}  // namespace
}  // namespace kelp::coupling
