// Flume building blocks without waves: the damping-zone profile and decay, the piston driver
// (follows its motion, records it, measures the hydrostatic force on a paddle at rest), the
// narrow 3D flume with DBC and with mDBC.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "sph/damping_zone.hpp"
#include "sph/geometry.hpp"
#include "sph/wave_flume.hpp"
#include "sph/wavemaker_driver.hpp"

namespace kelp::sph {
namespace {

TEST(FlumeUnits, DampingFactorMonotoneAndZeroOutside) {
  const DampingZone<2> zone({2.0, 4.0, 10.0, 0});
  EXPECT_EQ(zone.factor(-1.0), 0.0);
  EXPECT_EQ(zone.factor(2.0), 0.0);
  EXPECT_EQ(zone.factor(4.0), 1.0);
  EXPECT_EQ(zone.factor(9.0), 1.0);
  EXPECT_DOUBLE_EQ(zone.factor(3.0), 0.25);  // xi^2 at mid-zone
  Real prev = 0;
  for (Real x = 1.9; x < 4.2; x += 0.01) {
    const Real f = zone.factor(x);
    EXPECT_GE(f, prev);
    EXPECT_LE(f, 1.0);
    // Smooth start: the slope at the zone start is zero (f <= xi^2 ~ 0 near it).
    prev = f;
  }
  // Reversed zone (waves travelling towards -x).
  const DampingZone<2> left({1.0, 0.0, 10.0, 0});
  EXPECT_EQ(left.factor(1.5), 0.0);
  EXPECT_EQ(left.factor(-0.5), 1.0);
  EXPECT_DOUBLE_EQ(left.factor(0.5), 0.25);
  EXPECT_THROW(DampingZone<2>({1.0, 1.0, 10.0, 0}), std::invalid_argument);
  EXPECT_THROW(DampingZone<2>({0.0, 1.0, -1.0, 0}), std::invalid_argument);
  EXPECT_THROW(DampingZone<3>({0.0, 1.0, 1.0, 3}), std::invalid_argument);
}

TEST(FlumeUnits, DampingZoneDecaysFluidVelocityOnly) {
  ParticleSet<2> p;
  p.add(ParticleKind::Fluid, Vec<2>(5.0, 0.1), Vec<2>(1.0, -0.5), 1000, 1);  // full zone
  p.add(ParticleKind::Fluid, Vec<2>(1.0, 0.1), Vec<2>(1.0, -0.5), 1000, 1);  // outside
  p.add(ParticleKind::Fluid, Vec<2>(3.0, 0.1), Vec<2>(1.0, 0.0), 1000, 1);   // f = 1/4
  p.add(ParticleKind::MovingBoundary, Vec<2>(5.0, 0.1), Vec<2>(1.0, 0), 1000, 1, 1);
  DampingZone<2> zone({2.0, 4.0, 10.0, 0});
  const Real dt = 1e-4;
  const int n = 5000;  // 0.5 s
  for (int k = 0; k < n; ++k)
    zone.after_step(k * dt, dt, p);
  // (1 - beta dt f)^n -> exp(-beta f t): relative difference ~ n (beta f dt)^2 / 2 = 2.5e-3.
  EXPECT_NEAR(p.vel[0][0] / std::exp(-10.0 * 0.5), 1.0, 3e-3);
  EXPECT_NEAR(p.vel[0][1] / p.vel[0][0], -0.5, 1e-12);  // all components alike
  EXPECT_EQ(p.vel[1][0], 1.0);
  EXPECT_NEAR(p.vel[2][0] / std::exp(-2.5 * 0.5), 1.0, 1e-3);
  EXPECT_EQ(p.vel[3][0], 1.0);  // boundaries are not damped
}

// A paddle held at rest in a 2D tank of still water carries the hydrostatic thrust
// rho g h^2 / 2 (per metre of width), pointing away from the water (-x).
TEST(FlumeUnits, PaddleAtRestCarriesHydrostaticThrust) {
  struct Still : hydro::PaddleMotion {
    double displacement(double) const override { return 0; }
    double velocity(double) const override { return 0; }
    double target_elevation(double, double) const override { return 0; }
  };
  WaveFlumeSpec<2> spec;
  spec.depth = 0.2;
  spec.length = 0.3;
  spec.freeboard = 0.05;
  spec.fluid.dp = 0.01;
  spec.fluid.coefsound = 10;
  spec.beach = {0.29, 0.3, 0.0, 0};  // no damping
  spec.record_interval = 0.0;
  auto flume = make_wave_flume<2>(spec, std::make_shared<Still>(), 0.0);
  flume.sim->advance_to(0.4);
  Real fx = 0;
  int n = 0;
  for (const auto& s : flume.paddle->record()) {
    if (s.force_time >= 0.2) {
      fx += s.force[0];
      ++n;
    }
    EXPECT_EQ(s.displacement, 0.0);
  }
  ASSERT_GT(n, 100);
  fx /= n;
  const Real thrust = 1000 * 9.81 * 0.2 * 0.2 / 2;  // 196.2 N/m
  std::printf("paddle at rest: mean force %.2f N/m, hydrostatic %.2f N/m\n", fx, -thrust);
  // The DBC wall's effective face lies within dp/2 of the lattice face: (1 +- dp/(2h))^2
  // brackets the thrust to +-5 % at h/dp = 20.
  EXPECT_NEAR(fx / -thrust, 1.0, 0.05);
  for (std::size_t i = 0; i < flume.sim->particles().size(); ++i) {
    const auto& q = flume.sim->particles();
    if (q.kind[i] == ParticleKind::MovingBoundary) {
      EXPECT_EQ(q.pos[i], q.pos0[i]);
    }
  }
}

TEST(FlumeUnits, PaddleFollowsRegularMotionAndRecordsIt) {
  auto motion = std::make_shared<hydro::RegularPistonWavemaker>(0.02, 0.5, 0.1,
                                                                hydro::WaveOrder::Second, 1.0);
  WaveFlumeSpec<2> spec;
  spec.depth = 0.1;
  spec.length = 0.4;
  spec.freeboard = 0.05;
  spec.fluid.dp = 0.01;
  spec.fluid.coefsound = 10;
  spec.beach = {0.2, 0.4, 10.0, 0};
  spec.record_interval = 0.01;
  auto flume = make_wave_flume<2>(spec, motion, motion->max_excursion());
  flume.sim->advance_to(0.3);
  const auto& q = flume.sim->particles();
  const Real x = motion->displacement(0.3), v = motion->velocity(0.3);
  int moved = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.kind[i] != ParticleKind::MovingBoundary)
      continue;
    EXPECT_NEAR(q.pos[i][0] - q.pos0[i][0], x, 1e-14);
    EXPECT_EQ(q.pos[i][1], q.pos0[i][1]);
    EXPECT_EQ(q.vel[i][0], v);
    ++moved;
  }
  EXPECT_EQ(moved, 3 * 15);  // 3 layers x (0.15 m / dp)
  const auto& rec = flume.paddle->record();
  ASSERT_GE(rec.size(), 30u);
  for (std::size_t k = 1; k < rec.size(); ++k) {
    EXPECT_GE(rec[k].t - rec[k - 1].t, 0.01 - 1e-3);  // one sample per interval
    EXPECT_EQ(rec[k].displacement, motion->displacement(rec[k].t));
    EXPECT_LT(rec[k].force_time, rec[k].t);
  }
  EXPECT_EQ(flume.sim->particles().count(ParticleKind::Fluid), flume.fluid_count);
}

// The narrow 3D flume: periodic along y (no side walls), the paddle spans the width and moves
// the fluid; every particle stays in the periodic strip and none is lost.
// The narrow 3D flume of these tests: h 0.1 m, 0.3 m long, 0.12 m = 12 dp wide (>= 3 * 2h =
// 0.104 m), beach 0.15-0.3 m; its paddle makes H 0.02 m, T 0.5 s (1st order, ramp 1 period).
WaveFlumeSpec<3> narrow_3d_flume() {
  WaveFlumeSpec<3> spec;
  spec.depth = 0.1;
  spec.length = 0.3;
  spec.width = 0.12;
  spec.freeboard = 0.03;
  spec.fluid.dp = 0.01;
  spec.fluid.coefsound = 10;
  spec.beach = {0.15, 0.3, 10.0, 0};
  return spec;
}
std::shared_ptr<hydro::RegularPistonWavemaker> narrow_3d_flume_motion() {
  return std::make_shared<hydro::RegularPistonWavemaker>(0.02, 0.5, 0.1, hydro::WaveOrder::First,
                                                         1.0);
}

TEST(FlumeUnits, Narrow3DFlumeIsPeriodicAndRuns) {
  auto motion = narrow_3d_flume_motion();
  WaveFlumeSpec<3> spec = narrow_3d_flume();
  spec.fluid.scheme = TimeScheme::Verlet;
  auto flume = make_wave_flume<3>(spec, motion, motion->max_excursion());
  const auto& p0 = flume.sim->particles();
  for (std::size_t i = 0; i < p0.size(); ++i) {
    ASSERT_GE(p0.pos[i][1], 0.0);  // no side walls outside the strip
    ASSERT_LT(p0.pos[i][1], 0.12);
  }
  EXPECT_EQ(flume.fluid_count, 30u * 12u * 10u);
  flume.sim->advance_to(0.1);
  const auto& q = flume.sim->particles();
  Real paddle_dx = 0, fluid_u = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    EXPECT_GE(q.pos[i][1], 0.0);
    EXPECT_LT(q.pos[i][1], 0.12);
    if (q.kind[i] == ParticleKind::MovingBoundary)
      paddle_dx = q.pos[i][0] - q.pos0[i][0];
    if (is_fluid(q.kind[i]) && q.pos[i][0] < 0.03)
      fluid_u = std::max(fluid_u, q.vel[i][0]);
  }
  EXPECT_NEAR(paddle_dx, motion->displacement(0.1), 1e-14);
  EXPECT_GT(motion->velocity(0.1), 0.0);
  EXPECT_GT(fluid_u, 0.5 * motion->velocity(0.1));  // the paddle pushes the water
  EXPECT_EQ(q.count(ParticleKind::Fluid), flume.fluid_count);
}

// mDBC in the narrow 3D flume: the bed under the paddle mirrors through the face's lower edge
// (PaddleWallGhosts), so its particles carry the corner's pressure and the bottom row of fluid
// stays in front of the paddle. With the bed mirrored across its top alone their ghost nodes lay
// inside the paddle (no fluid: rho0, zero pressure) and the corner row slipped under the paddle's
// lower edge into the bed (the case file's 3D flume: 12 particles by t = 0.18 s; this flume:
// 2 mm behind the face and 1.3 mm into the bed by t = 0.2 s).
TEST(FlumeUnits, Narrow3DFlumeWithMdbcKeepsTheFluidInFrontOfThePaddle) {
  auto motion = narrow_3d_flume_motion();
  WaveFlumeSpec<3> spec = narrow_3d_flume();
  spec.fluid.scheme = TimeScheme::Symplectic;
  spec.fluid.boundary = BoundaryMethod::Mdbc;
  auto flume = make_wave_flume<3>(spec, motion, motion->max_excursion());
  // At rest: the bed just behind the face mirrors through the edge (x = 0, z = 0) into the fluid.
  {
    const auto& p = flume.sim->particles();
    int checked = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != ParticleKind::FixedBoundary || p.pos[i][0] > 0 || p.pos[i][0] < -0.02 ||
          p.pos[i][2] > 0 || p.pos[i][2] < -0.02)
        continue;
      const Vec<3> node = p.pos[i] + p.ghost[i];
      EXPECT_NEAR(node[0], -p.pos[i][0], 1e-12);
      EXPECT_NEAR(node[2], -p.pos[i][2], 1e-12);
      EXPECT_NEAR(node[1], p.pos[i][1], 1e-12);
      ++checked;
    }
    EXPECT_EQ(checked, 2 * 2 * 12);
  }
  for (const Real t : {0.1, 0.2}) {
    flume.sim->advance_to(t);
    const Real face = motion->displacement(t);
    const auto& q = flume.sim->particles();
    int behind = 0, below = 0;
    Real x_min = 1e9, z_min = 1e9;
    for (std::size_t i = 0; i < q.size(); ++i) {
      if (!is_fluid(q.kind[i]))
        continue;
      behind += q.pos[i][0] < face ? 1 : 0;
      below += q.pos[i][2] < 0 ? 1 : 0;
      x_min = std::min(x_min, q.pos[i][0] - face);
      z_min = std::min(z_min, q.pos[i][2]);
    }
    std::printf("t = %.1f s: face at %+.5f m, fluid from %+.5f m in front of it, lowest z %.5f m\n",
                t, face, x_min, z_min);
    EXPECT_EQ(behind, 0) << "fluid particles behind the paddle face at t = " << t << " s";
    EXPECT_EQ(below, 0) << "fluid particles below the bed at t = " << t << " s";
  }
}

}  // namespace
}  // namespace kelp::sph
