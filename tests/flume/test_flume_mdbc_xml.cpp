// The piston flume with boundary="mdbc" from a case file (inline XML): the scene builder mirrors
// the paddle's particles across its front face, the ghost nodes follow the moving paddle, and a
// paddle at rest carries the hydrostatic thrust rho0 g h^2 / 2 per metre of width (against the
// DBC figure of the same scene).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <unordered_map>

#include "casefile/parser.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "sph/wavemaker_driver.hpp"

namespace kelp::sph {
namespace {

constexpr Real kRho0 = 1000;  // [kg/m^3]
constexpr Real kG = 9.81;     // [m/s^2]

// Still water h = 0.2 m in front of the paddle face x = 0, a 0.3 m tank, dp = 0.01 m (h/dp =
// 20): the geometry of FlumeUnits.PaddleAtRestCarriesHydrostaticThrust (make_wave_flume) in
// XML. The wave attributes only have to be valid; the thrust run replaces the motion by rest.
std::string still_flume_xml(const std::string& boundary) {
  return R"(<kelp name="paddle_at_rest">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="0.4" output_interval="0.1"/>
  <fluid dimension="2" dp="0.01" h_swl="0.2" coefsound="10" boundary=")" +
         boundary + R"(">
    <domain lo="-0.1 0 -0.05" hi="0.35 0 0.7"/>
    <fluid_box name="water" lo="0 0 0" hi="0.3 0 0.2"/>
    <tank name="flume" lo="-0.05 0 0" hi="0.3 0 0.25" layers="3"/>
    <wavemaker wave="regular" order="2" height="0.001" period="1" x="0" layers="3"/>
  </fluid>
</kelp>
)";
}

// A short wave flume (h 0.1 m, H 0.02 m, T 0.5 s, dp 0.01 m) whose paddle moves.
const char* kMovingFlume = R"(<kelp name="moving_paddle">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="0.3" output_interval="0.1"/>
  <fluid dimension="2" dp="0.01" h_swl="0.1" coefsound="10" boundary="mdbc">
    <domain lo="-0.12 0 -0.05" hi="0.45 0 0.4"/>
    <fluid_box name="water" lo="0 0 0" hi="0.4 0 0.1"/>
    <tank name="flume" lo="-0.07 0 0" hi="0.4 0 0.15" layers="3"/>
    <wavemaker wave="regular" order="2" height="0.02" period="0.5" ramp_periods="1" x="0"
               layers="3" record_interval="0"/>
    <damping_zone start="0.2" end="0.4"/>
  </fluid>
</kelp>
)";

Scene<2> scene_of(const std::string& xml) {
  const casefile::CaseSpec spec = casefile::parse_case_string(xml, "flume.xml");
  return build_scene<2>(*spec.fluid);
}

struct Still : hydro::PaddleMotion {
  double displacement(double) const override { return 0; }
  double velocity(double) const override { return 0; }
  double target_elevation(double, double) const override { return 0; }
};

// Every paddle particle within 2h of the face x = 0 has the ghost offset of its mirror image
// across the face, 2 d along +x (into the fluid) at depth d; the deeper ones none.
TEST(FlumeMdbcXml, PaddleGhostsMirrorAcrossTheFrontFace) {
  const Scene<2> scene = scene_of(still_flume_xml("mdbc"));
  const ParticleSet<2>& p = scene.particles;
  const Real h = std::sqrt(2.0) * 0.01;  // coefh 1, h = sqrt(D) dp
  int paddle = 0, mirrored = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::MovingBoundary)
      continue;
    ++paddle;
    const Real depth = 0.0 - p.pos[i][0];  // behind the face
    ASSERT_GT(depth, 0.0);
    if (depth > 2 * h) {
      EXPECT_EQ(p.ghost[i], Vec<2>::Zero());
      continue;
    }
    ++mirrored;
    EXPECT_NEAR(p.ghost[i][0], 2 * depth, 1e-12);
    EXPECT_NEAR(p.ghost[i][1], 0.0, 1e-12);  // not mirrored across the bed or the top
  }
  EXPECT_EQ(paddle, 3 * 25);    // 3 layers x (0.25 m / dp)
  EXPECT_EQ(mirrored, paddle);  // depths 0.5, 1.5, 2.5 dp < 2h = 2.83 dp
  // The tank's bed mirrors upwards in front of the face, and through the face's lower edge
  // (0, 0) under the paddle (PaddleWallGhosts), where the deeper ones get none.
  int front = 0, edge = 0, deep = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::FixedBoundary || !(p.pos[i][1] < 0) || p.pos[i][0] > 0.29)
      continue;
    if (p.pos[i][0] > 0) {
      EXPECT_NEAR(p.ghost[i][1], -2 * p.pos[i][1], 1e-12);
      EXPECT_NEAR(p.ghost[i][0], 0.0, 1e-12);
      ++front;
    } else if (p.pos[i].norm() <= 2 * h) {
      EXPECT_NEAR(p.ghost[i][0], -2 * p.pos[i][0], 1e-12);
      EXPECT_NEAR(p.ghost[i][1], -2 * p.pos[i][1], 1e-12);
      ++edge;
    } else {
      EXPECT_EQ(p.ghost[i], Vec<2>::Zero());
      ++deep;
    }
  }
  EXPECT_EQ(front, 3 * 29);  // 3 layers under 0.29 m of bed
  EXPECT_GT(edge, 3);
  EXPECT_GT(deep, 0);
}

// The offsets ride along with the translating paddle: at every time the ghost node x + offset
// of a paddle particle is its mirror image across the face at its current position x_face(t) =
// X(t), and the fluid stays in front of the face.
TEST(FlumeMdbcXml, GhostNodesFollowTheMovingPaddle) {
  Scene<2> scene = scene_of(kMovingFlume);
  ASSERT_TRUE(scene.paddle_motion);
  Simulation<2> sim(std::move(scene.particles), scene.model, scene.domain);
  auto paddle = std::make_shared<PistonWavemakerDriver<2>>(scene.paddle_group, scene.paddle_motion,
                                                           scene.paddle_record_interval);
  ASSERT_TRUE(scene.paddle_wall_ghosts);
  paddle->follow_wall_ghosts(*scene.paddle_wall_ghosts);
  sim.add_driver(paddle);
  const Real h = std::sqrt(2.0) * 0.01;
  for (const Real t : {0.1, 0.2, 0.3}) {
    sim.advance_to(t);
    const Real face = scene.paddle_motion->displacement(t);
    const ParticleSet<2>& p = sim.particles();
    Real worst = 0, fluid_min = 1e9, bed_worst = 0;
    int checked = 0, bed = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == ParticleKind::Fluid)
        fluid_min = std::min(fluid_min, p.pos[i][0]);
      // The bed behind the face, within 2h of its lower edge (face, 0): mirrored through it.
      const Vec<2> edge(face, 0.0);
      if (p.kind[i] == ParticleKind::FixedBoundary && p.pos[i][0] < face && p.pos[i][1] < 0 &&
          (p.pos[i] - edge).norm() <= 2 * h) {
        bed_worst = std::max(bed_worst, (p.pos[i] + p.ghost[i] - (2 * edge - p.pos[i])).norm());
        ++bed;
      }
      if (p.kind[i] != ParticleKind::MovingBoundary)
        continue;
      const Vec<2> node = p.pos[i] + p.ghost[i];
      const Vec<2> mirror(2 * face - p.pos[i][0], p.pos[i][1]);
      worst = std::max(worst, (node - mirror).norm());
      ++checked;
    }
    std::printf(
        "t = %.1f s: paddle face at %+.5f m, ghost nodes off the mirror by %.1e m, "
        "fluid from x = %+.5f m\n",
        t, face, worst, fluid_min);
    EXPECT_EQ(checked, 3 * 15);
    EXPECT_LT(worst, 1e-12);
    EXPECT_GT(bed, 3);
    EXPECT_LT(bed_worst, 1e-12);
    EXPECT_GT(std::abs(face), 1e-4);  // the paddle has moved (ramp of one period)
    EXPECT_GT(fluid_min, face);       // no fluid behind the face
  }
}

// Mean fluid force on a paddle held at rest over t = 0.2-0.4 s (the acoustic start-up is over
// by 0.2 s) and the mean pressure of its front layer against hydrostatics.
struct RestThrust {
  Real force = 0;               // [N/m]
  Real front_pressure_err = 0;  // mean (p - rho0 g (h - z)) / (rho0 g h) over the wet front layer
  Real bed_force = 0;           // [N/m] x force on the bed under the paddle (21 instants' mean)
};

RestThrust paddle_at_rest(const std::string& boundary) {
  Scene<2> scene = scene_of(still_flume_xml(boundary));
  // The bed under the paddle (x < 0) as a motionless moving boundary of its own group, so that
  // the solver sums the fluid's force on it (it does for moving boundaries only).
  constexpr int kBedUnderPaddle = 7;
  for (std::size_t i = 0; i < scene.particles.size(); ++i) {
    if (scene.particles.kind[i] == ParticleKind::FixedBoundary && scene.particles.pos[i][0] < 0 &&
        scene.particles.pos[i][1] < 0) {
      scene.particles.kind[i] = ParticleKind::MovingBoundary;
      scene.particles.group[i] = kBedUnderPaddle;
    }
  }
  Simulation<2> sim(std::move(scene.particles), scene.model, scene.domain);
  auto paddle = std::make_shared<PistonWavemakerDriver<2>>(scene.paddle_group,
                                                           std::make_shared<Still>(), 0.0);
  sim.add_driver(paddle);
  // The tank rings in its acoustic mode (one instant samples a phase of it): the front layer's
  // pressure is averaged over 21 instants 0.01 s apart.
  const Real depth = 0.2, dp = 0.01;
  RestThrust r;
  int wet = 0;
  sim.advance_to(0.2);
  for (int k = 0; k <= 20; ++k) {
    sim.advance_to(0.2 + 0.01 * k);
    const ParticleSet<2>& p = sim.particles();
    const std::vector<Real>& pressure = sim.pressures();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == ParticleKind::MovingBoundary && p.group[i] == kBedUnderPaddle)
        r.bed_force += p.mass[i] * sim.rates().acc[i][0] / 21;
      if (p.kind[i] == ParticleKind::MovingBoundary && p.group[i] != kBedUnderPaddle &&
          p.pos[i][0] > -dp && p.pos[i][1] < depth - 2 * dp) {
        r.front_pressure_err +=
            (pressure[i] - kRho0 * kG * (depth - p.pos[i][1])) / (kRho0 * kG * depth);
        ++wet;
      }
    }
  }
  int n = 0;
  for (const auto& s : paddle->record()) {
    if (s.force_time >= 0.2) {
      r.force += s.force[0];
      ++n;
    }
  }
  EXPECT_GT(n, 100);
  r.force /= n;
  r.front_pressure_err /= wet;
  return r;
}

// The solid behind a paddle at rest carries the hydrostatic thrust rho0 g h^2 / 2 = 196.2 N/m
// (pointing away from the water, -x): by the x-momentum balance of the still water, the walls
// behind the face plane push it with that force. Those walls are the paddle and the bed under
// it: the bed particles behind the face lie within 2h of the fluid in the corner, and their
// pair forces on it have an x component. With either method they carry 2.5 % of the thrust
// (measured -4.97 N/m with both: DBC gives them the corner's density by continuity, mDBC by
// mirroring them through the face's lower edge, sph/mdbc.hpp PaddleWallGhosts). Asserted:
// paddle + bed within 2 % (measured +0.3 % mDBC, +0.1 % DBC). What remains is the tank's
// acoustic ringing (+-1 % instantaneously, period 2 x 0.35 m / c0 = 0.05 s: averaged over
// 0.2 s = 4 periods it leaves < 0.1 %) and the lattice start's mean over-pressure of ~1 % that
// the pressure gauges see in the still tank (docs/SPH.md, Output and gauges). The paddle alone
// (its paddle.csv force) within 5 %: measured -2.25 % mDBC, -2.42 % DBC. (Without the corner
// mirror, mDBC's bed under the paddle has no pressure, the paddle alone reads -0.3 %, and the
// fluid of the corner slips under the paddle in 3D.) The front layer's own pressure is printed,
// not asserted (it is 1-2 % of rho0 g h above hydrostatics with either method).
TEST(FlumeMdbcXml, PaddleAtRestCarriesHydrostaticThrust) {
  const Real thrust = kRho0 * kG * 0.2 * 0.2 / 2;
  const RestThrust mdbc = paddle_at_rest("mdbc");
  const RestThrust dbc = paddle_at_rest("dbc");
  std::printf(
      "paddle at rest, hydrostatic -%.2f N/m: mDBC %.2f N/m (%+.2f %%), DBC %.2f N/m "
      "(%+.2f %%); front-layer pressure - hydrostatic: mDBC %+.2f %%, DBC %+.2f %% of "
      "rho0 g h\n",
      thrust, mdbc.force, 100 * (mdbc.force / -thrust - 1), dbc.force,
      100 * (dbc.force / -thrust - 1), 100 * mdbc.front_pressure_err, 100 * dbc.front_pressure_err);
  const Real mdbc_total = mdbc.force + mdbc.bed_force, dbc_total = dbc.force + dbc.bed_force;
  std::printf(
      "bed under the paddle: mDBC %.2f N/m, DBC %.2f N/m; paddle + bed: mDBC %+.2f %%, "
      "DBC %+.2f %%\n",
      mdbc.bed_force, dbc.bed_force, 100 * (mdbc_total / -thrust - 1),
      100 * (dbc_total / -thrust - 1));
  EXPECT_NEAR(mdbc_total / -thrust, 1.0, 0.02);
  EXPECT_NEAR(dbc_total / -thrust, 1.0, 0.02);
  EXPECT_NEAR(mdbc.force / -thrust, 1.0, 0.05);
  EXPECT_NEAR(dbc.force / -thrust, 1.0, 0.05);
}

}  // namespace
}  // namespace kelp::sph
