// Flume building blocks without waves: the damping-zone profile and decay, the piston driver
// (follows its motion, records it, measures the hydrostatic force on a paddle at rest).
#include <gtest/gtest.h>

#include <cmath>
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
TEST(FlumeUnits, Narrow3DFlumeIsPeriodicAndRuns) {
  auto motion =
      std::make_shared<hydro::RegularPistonWavemaker>(0.02, 0.5, 0.1, hydro::WaveOrder::First, 1.0);
  WaveFlumeSpec<3> spec;
  spec.depth = 0.1;
  spec.length = 0.3;
  spec.width = 0.12;  // 12 dp >= 3 * 2h = 0.104 m
  spec.freeboard = 0.03;
  spec.fluid.dp = 0.01;
  spec.fluid.coefsound = 10;
  spec.fluid.scheme = TimeScheme::Verlet;
  spec.beach = {0.15, 0.3, 10.0, 0};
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

}  // namespace
}  // namespace kelp::sph
