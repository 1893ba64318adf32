// The scene builder (sph/scene.hpp): bench/dambreak3d.xml builds exactly the particles of the
// programmatic bench/sph_dambreak.cpp build; hydrostatic initial density; boundary cylinders
// (ring counts, carving of the water they stand in, 2D circles); periodic tanks; and the scene
// errors that name the element and line (outside the domain, overlaps, features finer than dp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "casefile/parser.hpp"
#include "sph/geometry.hpp"
#include "sph/scene.hpp"

namespace {

using namespace kelp::sph;

std::string scene_error(const FluidSceneSpec& spec, int dimension) {
  try {
    if (dimension == 2)
      build_scene<2>(spec);
    else
      build_scene<3>(spec);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_has(const std::string& msg, const std::string& fragment) {
  EXPECT_NE(msg.find(fragment), std::string::npos) << "missing '" << fragment << "' in\n  " << msg;
}

// The 2D tank of xmlcases/still_tank2d.xml as a spec.
FluidSceneSpec tank2d() {
  FluidSceneSpec s;
  s.file = "t.xml";
  s.line = 4;
  s.dimension = 2;
  s.dp = 0.01;
  s.gravity = Eigen::Vector3d(0, 0, -9.81);
  s.domain_lo = Eigen::Vector3d(-0.04, 0, -0.04);
  s.domain_hi = Eigen::Vector3d(0.44, 0, 0.4);
  s.domain_line = 5;
  FluidBoxSpec water;
  water.name = "water";
  water.hi = Eigen::Vector3d(0.4, 0, 0.2);
  water.line = 6;
  s.fluid_boxes.push_back(water);
  TankSpec tank;
  tank.hi = Eigen::Vector3d(0.4, 0, 0.24);
  tank.line = 7;
  s.tanks.push_back(tank);
  return s;
}

// The estimate made before anything is allocated (kelp refuses a scene by it) against the
// particles the builder makes, for the shipped fluid scenes and the bench: within 5 % below
// and 10 % above (the estimate counts whole lattice volumes; carving and rounding remove some).
TEST(Scene, ParticleEstimateMatchesTheBuiltScenes) {
  const std::vector<std::string> cases = {
      "xmlcases/still_tank2d.xml",    "xmlcases/dambreak2d.xml",      "xmlcases/lobovsky2d.xml",
      "xmlcases/flume2d_regular.xml", "xmlcases/flume3d_regular.xml", "bench/dambreak3d.xml"};
  for (const std::string& c : cases) {
    const kelp::casefile::CaseSpec spec =
        kelp::casefile::parse_case_file(std::string(KELP_SOURCE_DIR) + "/" + c);
    const double estimate = estimate_particles(*spec.fluid);
    const double built = static_cast<double>(spec.fluid->dimension == 2
                                                 ? build_scene<2>(*spec.fluid).particles.size()
                                                 : build_scene<3>(*spec.fluid).particles.size());
    std::printf("[ measured ] %s: estimate %.0f, built %.0f particles\n", c.c_str(), estimate,
                built);
    EXPECT_GE(estimate, 0.95 * built) << c;
    EXPECT_LE(estimate, 1.1 * built) << c;
  }
}

TEST(Scene, DamBreak3dXmlEqualsTheProgrammaticBenchBuild) {
  const kelp::casefile::CaseSpec spec =
      kelp::casefile::parse_case_file(std::string(KELP_SOURCE_DIR) + "/bench/dambreak3d.xml");
  const Scene<3> scene = build_scene<3>(*spec.fluid);
  // bench/sph_dambreak.cpp build(): water, tank (3 layers), obstacle.
  const Real dp = 0.0085, rho0 = 1000;
  ParticleSet<3> p;
  add_box<3>(p, ParticleKind::Fluid, {Vec<3>(0, 0, 0), Vec<3>(0.4, 0.67, 0.3)}, dp, rho0);
  add_tank<3>(p, {Vec<3>(0, 0, 0), Vec<3>(1.6, 0.67, 0.4)}, dp, rho0, 3);
  add_box<3>(p, ParticleKind::FixedBoundary, {Vec<3>(0.9, 0.24, 0), Vec<3>(1.02, 0.36, 0.45)}, dp,
             rho0);
  const ParticleSet<3>& q = scene.particles;
  ASSERT_EQ(q.size(), p.size());
  EXPECT_EQ(q.size(), 266799u);
  EXPECT_EQ(q.count(ParticleKind::Fluid), 129955u);
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_EQ(q.kind[i], p.kind[i]) << i;
    ASSERT_EQ(q.pos[i], p.pos[i]) << i;
    ASSERT_EQ(q.rho[i], p.rho[i]) << i;
    ASSERT_EQ(q.mass[i], p.mass[i]) << i;
    ASSERT_EQ(q.id[i], p.id[i]) << i;
  }
  // The options of the benchmark case (DualSPHysics' 3D dam break) and the bench's domain.
  const FluidOptions<3>& o = scene.model.opt;
  EXPECT_EQ(o.kernel, Kernel::CubicSpline);
  EXPECT_EQ(o.scheme, TimeScheme::Verlet);
  EXPECT_EQ(o.diffusion, DensityDiffusion::Fourtakas);
  EXPECT_EQ(o.alpha, 0.1);
  EXPECT_EQ(o.delta, 0.1);
  EXPECT_EQ(o.cfl, 0.2);
  EXPECT_EQ(o.coefh, 1.0);
  EXPECT_EQ(o.coefsound, 20.0);
  EXPECT_EQ(o.h_swl, 0.3);
  EXPECT_NEAR(scene.domain.lo[0], -4 * dp, 1e-15);
  EXPECT_NEAR(scene.domain.hi[1], 0.67 + 4 * dp, 1e-15);
  EXPECT_EQ(scene.domain.hi[2], 1.0);
}

TEST(Scene, HydrostaticDensityInTheWaterAndTheWallsBesideIt) {
  const Scene<2> scene = build_scene<2>(tank2d());
  const FluidModel<2>& model = scene.model;
  EXPECT_DOUBLE_EQ(scene.model.opt.h_swl, 0.2);  // automatic: the fluid height at t = 0
  EXPECT_NEAR(model.c0, 20 * std::sqrt(9.81 * 0.2), 1e-12);
  const ParticleSet<2>& p = scene.particles;
  int walls_hydrostatic = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Real z = p.pos[i][1];
    const Real expected = model.eos.density(1000 * 9.81 * (0.2 - z));
    if (is_fluid(p.kind[i])) {
      EXPECT_NEAR(model.eos.pressure(p.rho[i]), 1000 * 9.81 * (0.2 - z), 1e-9);
    } else if (p.rho[i] != 1000.0) {
      EXPECT_NEAR(p.rho[i], expected, 1e-9);  // only below the surface, beside the water
      EXPECT_LT(z, 0.2 + 2 * model.h);
      ++walls_hydrostatic;
    }
  }
  // Bed (3 x 40) and side-wall particles below the surface within 2h = 0.028 m of the water.
  EXPECT_GT(walls_hydrostatic, 120);
  ASSERT_EQ(scene.parts.size(), 2u);
  EXPECT_EQ(scene.parts[0].particles, 800u);
  EXPECT_EQ(scene.parts[1].particles, 282u);
}

TEST(Scene, CylinderRingsCarveTheWaterIn3DAndAreCirclesIn2D) {
  FluidSceneSpec s;
  s.file = "c.xml";
  s.dimension = 3;
  s.dp = 0.01;
  s.c0 = 10.0;
  s.domain_lo = Eigen::Vector3d(-0.05, -0.05, -0.05);
  s.domain_hi = Eigen::Vector3d(0.25, 0.25, 0.3);
  FluidBoxSpec water;
  water.hi = Eigen::Vector3d(0.2, 0.2, 0.1);
  s.fluid_boxes.push_back(water);
  BoundaryCylinderSpec c;
  c.name = "stem";
  c.base = Eigen::Vector3d(0.1, 0.1, 0.0);
  c.radius = 0.03;
  c.length = 0.15;
  c.layers = 2;
  s.cylinders.push_back(c);
  const Scene<3> scene = build_scene<3>(s);
  const ParticleSet<3>& p = scene.particles;
  // Two rings of radius 0.025 and 0.015: round(2 pi r / dp) = 16 and 9 particles, 15 slices.
  EXPECT_EQ(scene.parts[1].particles, (16u + 9u) * 15u);
  std::size_t removed = 20 * 20 * 10 - scene.parts[0].particles;
  std::size_t inside = 0;  // lattice points of the box within radius + dp/2 of the axis
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const Real dx = (i + 0.5) * 0.01 - 0.1, dy = (j + 0.5) * 0.01 - 0.1;
      inside += std::hypot(dx, dy) < 0.035 ? 10 : 0;
    }
  EXPECT_EQ(removed, inside);
  Real r_min_fluid = 1, r_max_wall = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Real r = std::hypot(p.pos[i][0] - 0.1, p.pos[i][1] - 0.1);
    if (is_fluid(p.kind[i]))
      r_min_fluid = std::min(r_min_fluid, r);
    else
      r_max_wall = std::max(r_max_wall, r);
  }
  EXPECT_NEAR(r_max_wall, 0.025, 1e-12);
  EXPECT_GE(r_min_fluid, 0.035);
  // Filled: rings 0.025, 0.015, 0.005 (16, 9, 3 particles) and no centre particle (the hole
  // inside r = 0.005 is narrower than dp/2).
  s.cylinders[0].filled = true;
  EXPECT_EQ(build_scene<3>(s).parts[1].particles, (16u + 9u + 3u) * 15u);

  // 2D: a circle in the x-z plane.
  FluidSceneSpec t = tank2d();
  BoundaryCylinderSpec circle;
  circle.base = Eigen::Vector3d(0.2, 0, 0.1);
  circle.radius = 0.02;
  circle.filled = true;
  t.cylinders.push_back(circle);
  const Scene<2> s2 = build_scene<2>(t);
  // Rings 0.015 and 0.005: round(2 pi r / dp) = 9 and 3 particles, no centre particle.
  EXPECT_EQ(s2.parts[2].particles, 9u + 3u);
  std::size_t carved = 0;  // water lattice points within radius + dp/2 = 0.025 of the centre
  for (int i = 0; i < 40; ++i)
    for (int k = 0; k < 20; ++k)
      carved += std::hypot((i + 0.5) * 0.01 - 0.2, (k + 0.5) * 0.01 - 0.1) < 0.025 ? 1 : 0;
  EXPECT_EQ(s2.parts[0].particles, 800u - carved);
  EXPECT_GT(carved, 10u);
}

TEST(Scene, ErrorsNameTheElementTheLineAndWhatIsAllowed) {
  FluidSceneSpec s = tank2d();
  s.fluid_boxes[0].hi = Eigen::Vector3d(0.42, 0, 0.2);  // into the right wall
  expect_has(scene_error(s, 2),
             "t.xml:7: <tank>: overlaps the <fluid_box name=\"water\"> at line 6: both put a "
             "particle at (0.405, 0, 0.005) m; allowed: parts that share no lattice point");

  s = tank2d();
  s.domain_lo = Eigen::Vector3d(-0.02, 0, -0.04);
  expect_has(scene_error(s, 2),
             "t.xml:7: <tank>: a particle at (-0.025, 0, -0.025) m lies outside the <domain> "
             "(line 5) on axis x: -0.025 m not in [-0.02, 0.44] m (its walls are 'layers' dp "
             "thick");

  s = tank2d();
  s.fluid_boxes[0].hi = Eigen::Vector3d(0.4, 0, 0.005);
  expect_has(scene_error(s, 2),
             "t.xml:6: <fluid_box name=\"water\">: the box is 0.005 m thick along z, less than "
             "dp = 0.01 m: dp is too coarse for it; allowed: at least dp on every axis");

  s = tank2d();
  BoundaryCylinderSpec c;
  c.name = "stem";
  c.base = Eigen::Vector3d(0.2, 0, 0.1);
  c.radius = 0.004;
  c.line = 8;
  s.cylinders.push_back(c);
  expect_has(scene_error(s, 2),
             "t.xml:8: <boundary_cylinder name=\"stem\">: radius 0.004 m is smaller than dp = "
             "0.01 m: dp is too coarse for the cylinder; allowed: radius >= dp");
  s.cylinders[0].radius = 0.02;
  s.cylinders[0].axis = Eigen::Vector3d(0, 0, 1);
  expect_has(scene_error(s, 2), "is not out of the plane");
  s.cylinders[0].axis.reset();
  s.dimension = 3;
  s.domain_hi.y() = 0.1;
  s.domain_lo.y() = -0.1;
  s.fluid_boxes[0].hi.y() = 0.05;
  s.tanks[0].hi.y() = 0.05;
  expect_has(scene_error(s, 3),
             "t.xml:8: <boundary_cylinder name=\"stem\">: missing attribute 'length' [m]");

  s = tank2d();
  s.periodic_x = true;
  s.domain_lo.x() = 0;
  s.domain_hi.x() = 0.405;
  expect_has(scene_error(s, 2),
             "t.xml:5: <domain>: the periodic length along x is 0.405 m = 40.5 dp; allowed: a "
             "whole number of dp = 0.01 m");
  s.domain_hi.x() = 0.4;
  EXPECT_EQ(scene_error(s, 2), "(no error)");  // a periodic channel: no side walls
  s.periodic_y = true;
  expect_has(scene_error(s, 2), "periodic in y is not possible in a 2D scene");

  s = tank2d();
  GaugeSceneSpec g;
  g.name = "far";
  g.point = Eigen::Vector3d(0.6, 0, 0.1);
  g.line = 9;
  s.gauges.push_back(g);
  expect_has(scene_error(s, 2),
             "t.xml:9: <gauge name=\"far\">: 'point' = \"0.6 0 0.1\" lies outside the <domain> "
             "(line 5) on axis x");
}

TEST(Scene, PeriodicChannelHasNoSideWalls) {
  FluidSceneSpec s = tank2d();
  s.periodic_x = true;
  s.domain_lo.x() = 0;
  s.domain_hi.x() = 0.4;
  const Scene<2> scene = build_scene<2>(s);
  EXPECT_TRUE(scene.domain.periodic[0]);
  EXPECT_EQ(scene.parts[1].particles, 3u * 40u);  // the bed only
}

}  // namespace

// boundary="mdbc": every wall particle of a tank gets the mirror image across the nearest wall
// face (bed layer k at depth (k + 1/2) dp -> offset 2 (k + 1/2) dp up); a box standing on the
// bed mirrors across its free faces only (never down into the bed it rests on).
TEST(Scene, MdbcGhostOffsetsMirrorAcrossTheWallSurface) {
  FluidSceneSpec s = tank2d();
  s.boundary = BoundaryMethod::Mdbc;
  BoundaryBoxSpec block;
  block.name = "block";
  block.lo = Eigen::Vector3d(0.3, 0, 0.0);
  block.hi = Eigen::Vector3d(0.34, 0, 0.05);
  block.line = 8;
  s.boundary_boxes.push_back(block);
  s.fluid_boxes[0].hi = Eigen::Vector3d(0.3, 0, 0.2);
  const Scene<2> scene = build_scene<2>(s);
  const ParticleSet<2>& p = scene.particles;
  std::size_t bed = 0, block_checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i])) {
      EXPECT_EQ(p.ghost[i].norm(), 0.0);
      continue;
    }
    const Vec<2>& x = p.pos[i];
    const Vec<2> mirror = p.pos[i] + p.ghost[i];
    if (x.y() < 0 && x.x() > 0.1 && x.x() < 0.25) {  // bed under open water, away from walls
      EXPECT_NEAR(p.ghost[i].x(), 0.0, 1e-9);
      EXPECT_NEAR(p.ghost[i].y(), -2.0 * x.y(), 1e-9) << "bed particle at z = " << x.y();
      ++bed;
    }
    if (x.x() > 0.3 && x.x() < 0.34 && x.y() > 0) {  // inside the block: mirror above or beside
      EXPECT_GT(mirror.y(), 0.0) << "block particle mirrored into the bed";
      const bool out_top = mirror.y() > 0.05 - 1e-9;
      const bool out_side = mirror.x() < 0.3 + 1e-9 || mirror.x() > 0.34 - 1e-9;
      EXPECT_TRUE(out_top || out_side) << "ghost of (" << x.x() << ", " << x.y() << ") inside";
      ++block_checked;
    }
  }
  EXPECT_EQ(bed, 3u * 15u);  // 3 layers x 15 columns in 0.1 < x < 0.25
  EXPECT_EQ(block_checked, 4u * 5u);
}
