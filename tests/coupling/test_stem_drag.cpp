// Coupling consistency: a rigid (very stiff) stem coupled two-way in a steady
// uniform current feels the same drag as a fixed boundary cylinder of the same particles in
// the same flow.
//
// Scene (make_stem_tank, StemTankSpec::periodic): a channel periodic in x and y over a bed of 3
// DBC layers, dp = D = 0.01 m (the envelope max(D, 2 dp) = 2 cm: 2 x 2 particles per layer),
// the stem clamped upright at the centre and fully submerged, every fluid particle started at
// U = 0.1 m/s along x. No body force: bed friction and the stem's drag slow the current by
// ~9 % over the run, the same in both runs (asserted), and the drag coefficient below uses the
// bulk speed over the averaging window.
//   A: the stem with E = 1 GPa, two-way coupled through the StemDriver;
//   B: the same scene with the driver held (StemDriver::held): the same particles as
//      MovingBoundary, never moved, at rest, their fluid force m_i acc_i (mid-step evaluation)
//      summed and logged by the same code as A's.
// Both start from the same state and share the flow, including its unsteadiness (the start-up
// water hammer, up to 1 N in the first 10 ms, and a swing of the drag by about +-35 % with a
// period of ~0.1 s: the same at U = 0.15 m/s and at twice c0, so neither the passage of the
// lattice's rows nor an acoustic mode; not identified), so the window means are compared
// directly.
//
// The stem (the reference stem's section and density, multibody/reference_stem.hpp):
// - shortened to L = 0.1 m (4 segments, the reference's 2.5 cm each) under 5 dp of water (the
//   tip beyond the kernel's reach 2h = 3.5 dp of the surface), for cost (two runs of ~5 s), and
//   because the reference length is not rigid at E = 1 GPa here: its first mode (with the
//   envelope's artificial and real added mass, ~44 rad/s; it swings with a period of ~0.14 s)
//   lies below the drag's ~60 rad/s swing, and rung by the start-up it swings by 1-2 mm with
//   tip speeds of 2-6 cm/s, its mean drag over 0.2-0.6 s 6.4 % below the fixed cylinder's
//   (measured at depth 0.35 m with the damping below; without it the guard stops the run
//   at 0.34 s). At L = 0.1 m the first mode is ~270 rad/s: the stem follows the drag
//   quasi-statically (tip ~1e-5 m = 0.1 % dp);
// - Kelvin-Voigt damping of 1 ms (RodSpec::damping_time, c = beta k): without it the stiff
//   stem's second bending mode (~350 Hz, omega dt ~ 0.6 at the fluid's step) grows in the
//   explicit exchange (its force amplitude x2 per 0.05 s, the guard not tripped by 0.3 s;
//   slower but still growing with a 0.5 s added-mass filter). With it that mode is damped
//   (zeta = beta omega / 2 ~ 1), the first lightly (0.14); the damper carries no load at rest,
//   so the static response to the drag is unchanged;
// - the added-mass filter of 0.05 s, the value docs/COUPLING.md holds stiff stems with.
//
// Tolerance. The fixed cylinder and the rigid stem differ only by the stem's motion. Asserted:
// tip deflection <= 1 % dp and segment speeds <= 1 % U over the window. A displacement d of the
// particles changes the drag at most to first order in d / D_env (<= 0.5 %), a stem speed v
// the relative velocity by v / U (<= 1 %, and its mean effect is second order for an
// oscillation): 1 % on the window means, twice the geometric bound. Measured: +0.003 %
// (0.00-0.02 % with 4 or 10 segments and filters of 0.05 or 0.5 s).
// The drag must point downstream and be plausible: C_d = F / (1/2 rho0 D_env L U^2) in
// [0.5, 5], broad for SPH at dp = D (Re = U D_env / nu ~ 9 with the artificial viscosity's
// nu ~ alpha h c0 / 10, where an unconfined cylinder has C_d ~ 3; blockage D_env / width = 1/6;
// the bed's boundary layer; a square 2 x 2-particle section; measured 4.3, and 7.0 at twice c0,
// Re 4.4: the artificial viscosity sets Re). The tip must bend downstream by no more than the
// cantilever's tip-load bound F L^3 / (3 EI) for the mean drag (any load along the stem
// deflects the tip less than the same load at the tip).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include <gtest/gtest.h>

#include "coupling/stem_tank.hpp"

namespace kelp::coupling {
namespace {

constexpr double kDp = 0.01;             // [m] = the stem's D
constexpr double kStemLength = 0.1;      // [m] (the reference stem's 0.25 m shortened, above)
constexpr int kSegments = 4;             // 2.5 cm each, as the reference stem's 10
constexpr double kDepth = 0.15;          // [m] still water: 5 dp above the tip
constexpr double kWidth = 0.12;          // [m] periodic length in x and y: 12 dp >= 6h
constexpr double kSpeed = 0.1;           // [m/s] initial current along x
constexpr double kStiffModulus = 1e9;    // [Pa] E of the rigid stem
constexpr double kDampingTime = 1e-3;    // [s] Kelvin-Voigt beta of the stem (above)
constexpr double kFilterTime = 0.05;     // [s] added-mass filter for stiff stems
constexpr double kCoefSound = 10.0;      // [-] c0 = 10 sqrt(g h) = 12.1 m/s (Mach 0.008)
constexpr double kEnd = 0.3;             // [s]
constexpr double kAverageFrom = 0.1;     // [s] after the start-up transient
constexpr double kDragTolerance = 0.01;  // [-] relative, A against B (above)
constexpr double kMaxTipDeflection = 0.01 * kDp;  // [m] over the window
constexpr double kMaxStemSpeed = 0.01 * kSpeed;   // [m/s] fastest segment over the window
constexpr double kCdLow = 0.5, kCdHigh = 5.0;     // [-] plausible drag coefficients

struct DragRun {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // [N] time-averaged fluid force on the stem
  double speed = 0.0;           // [m/s] time-averaged bulk (mean fluid) velocity along x
  double tip_x = 0.0;           // [m] time-averaged tip displacement along x
  double tip_max = 0.0;         // [m] largest tip displacement
  double stem_speed_max = 0.0;  // [m/s] fastest segment
  double moved_max = 0.0;       // [m] largest displacement of a stem particle (held: 0)
  double drag_coefficient = 0.0;
  double envelope = 0.0;  // [m] the diameter the fluid sees
  double ei = 0.0;        // [N m^2] the stem's bending stiffness
  double wall = 0.0;      // [s]
};

DragRun run_drag(bool held) {
  const auto t0 = std::chrono::steady_clock::now();
  StemTankSpec spec = reference_stem_tank(kDp, kSegments);
  spec.rod.length = kStemLength;
  spec.rod.youngs_modulus = kStiffModulus;
  spec.rod.shear_modulus = kStiffModulus / 3.0;  // Poisson ratio 0.5, as the reference stem
  spec.rod.damping_time = kDampingTime;
  spec.width = kWidth;
  spec.depth = kDepth;
  spec.periodic = true;
  spec.fluid_velocity = Eigen::Vector3d(kSpeed, 0.0, 0.0);
  spec.fluid.coefsound = kCoefSound;
  spec.added_mass_filter_time = kFilterTime;
  spec.held_stem = held;
  StemTank tank = make_stem_tank(spec);

  const int group = spec.stem_group;
  auto stem_positions = [&]() {
    std::map<std::int64_t, Eigen::Vector3d> x;
    const auto& p = tank.sim->particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == sph::ParticleKind::MovingBoundary && p.group[i] == group)
        x[p.id[i]] = p.pos[i];
    }
    return x;
  };
  const std::map<std::int64_t, Eigen::Vector3d> start = stem_positions();
  const Eigen::Vector3d tip0 = tank.chain->tip();

  DragRun r;
  tank.sim->advance_to(kAverageFrom);
  const std::size_t first_record = tank.driver->records().size();
  double window = 0.0;
  while (tank.sim->time() < kEnd) {
    const double before = tank.sim->time();
    tank.sim->step(kEnd - before);
    const double dt = tank.sim->time() - before;
    const auto& p = tank.sim->particles();
    double u = 0.0;
    double n = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == sph::ParticleKind::Fluid) {
        u += p.vel[i].x();
        n += 1.0;
      }
    }
    const Eigen::Vector3d tip = tank.chain->tip() - tip0;
    r.speed += dt * u / n;
    r.tip_x += dt * tip.x();
    window += dt;
    r.tip_max = std::max(r.tip_max, tip.norm());
    for (const Eigen::Vector3d& v : tank.chain->state().velocity)
      r.stem_speed_max = std::max(r.stem_speed_max, v.norm());
  }
  const auto& records = tank.driver->records();
  double record_time = 0.0;
  for (std::size_t k = first_record; k < records.size(); ++k) {
    r.force += records[k].dt * records[k].force;
    record_time += records[k].dt;
  }
  r.force /= record_time;
  r.speed /= window;
  r.tip_x /= window;
  for (const auto& [id, x] : stem_positions())
    r.moved_max = std::max(r.moved_max, (x - start.at(id)).norm());

  r.envelope = tank.driver->geometry().diameter;
  r.ei = spec.rod.youngs_modulus * spec.rod.section.second_moment();
  const double rho0 = spec.fluid.rho0;
  r.drag_coefficient = r.force.x() / (0.5 * rho0 * r.envelope * kStemLength * r.speed * r.speed);
  const sph::FluidModel<3>& fm = tank.sim->model();
  const double nu = spec.fluid.alpha * fm.h * fm.c0 / 10.0;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "%s stem: mean fluid force over [%.3g, %.3g] s (%.5g, %.3g, %.5g) N, bulk speed %.4g m/s, "
      "C_d %.3g (D_env %.3g m, Re %.3g); tip: mean x %.3g m, max %.3g m; fastest segment "
      "%.3g m/s; particles moved %.3g m; %zu particles, %ld steps, wall %.1f s\n",
      held ? "held" : "coupled", kAverageFrom, kEnd, r.force.x(), r.force.y(), r.force.z(), r.speed,
      r.drag_coefficient, r.envelope, r.speed * r.envelope / nu, r.tip_x, r.tip_max,
      r.stem_speed_max, r.moved_max, tank.sim->particles().size(), tank.sim->steps(), r.wall);
  return r;
}

TEST(StemDrag, StiffStemFeelsTheDragOfAFixedCylinder) {
  const DragRun fixed = run_drag(true);
  const DragRun stem = run_drag(false);
  std::printf("coupled / fixed drag - 1 = %+.3f %%; wall %.1f s for both runs\n",
              100.0 * (stem.force.x() / fixed.force.x() - 1.0), fixed.wall + stem.wall);

  // Both runs saw the same flow.
  EXPECT_NEAR(stem.speed, fixed.speed, 1e-3 * kSpeed);

  // Drag along the flow, of a plausible size; no side force in the symmetric scene.
  for (const DragRun* r : {&fixed, &stem}) {
    EXPECT_GT(r->force.x(), 0.0);
    EXPECT_GT(r->drag_coefficient, kCdLow);
    EXPECT_LT(r->drag_coefficient, kCdHigh);
    EXPECT_LT(std::abs(r->force.y()), 1e-3 * r->force.x());
  }

  // The coupled stem is rigid at the scale the fluid resolves, bent downstream by the drag.
  EXPECT_LT(stem.tip_max, kMaxTipDeflection);
  EXPECT_LT(stem.stem_speed_max, kMaxStemSpeed);
  EXPECT_GT(stem.tip_x, 0.0);
  EXPECT_LT(stem.tip_x, stem.force.x() * std::pow(kStemLength, 3) / (3.0 * stem.ei));

  // The same drag.
  EXPECT_NEAR(stem.force.x(), fixed.force.x(), kDragTolerance * fixed.force.x());
}

}  // namespace
}  // namespace kelp::coupling
