// Stem particle geometry and the driver's kinematics and wrench sums, against hand
// computations: cylindrical-lattice volumes, rigid placement in a bent moving chain, force and
// moment of a synthetic acceleration field.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "coupling/stem_driver.hpp"
#include "coupling/stem_particles.hpp"
#include "multibody/reference_stem.hpp"
#include "rotation.hpp"

namespace kelp::coupling {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRho0 = 1000.0;  // [kg/m^3]

using test::rotation_by_hand;

mb::ChainOptions chain_options() {
  mb::ChainOptions o;
  o.integrator.rtol = 1e-8;
  o.atol_position = 1e-11;
  return o;
}

TEST(StemParticles, CylindricalLatticeTilesTheCylinder) {
  const mb::ChainModel model = mb::discretise(mb::reference_stem::rod(10));
  const double L = mb::reference_stem::kLength;
  for (double dp : {0.01, 0.005, 0.0025, 0.002}) {
    StemParticleOptions opt;
    opt.dp = dp;
    opt.lattice = StemLattice::Cylindrical;
    opt.envelope_diameter = envelope_diameter(mb::reference_stem::kDiameter, dp);
    const StemGeometry g = make_stem_geometry(model, opt);
    const double radius = 0.5 * g.diameter;
    EXPECT_NEAR(g.volume(), kPi * radius * radius * L, 1e-12 * g.volume()) << "dp " << dp;
    for (const auto& q : g.particles) {
      const double half = 0.5 * model.segments[q.segment].length;
      EXPECT_LE(std::abs(q.body.z()), half + 1e-12);
      EXPECT_LT(std::hypot(q.body.x(), q.body.y()), radius);
    }
  }
  // The envelope only applies to thin stems: D = 0.01 m, dp = 0.01 -> 0.02 m; dp = 0.0025 -> D.
  EXPECT_DOUBLE_EQ(envelope_diameter(0.01, 0.01), 0.02);
  EXPECT_DOUBLE_EQ(envelope_diameter(0.01, 0.0025), 0.01);
}

// On the Cartesian lattice the stem at rest (axis on a lattice corner) occupies exactly the
// fluid lattice points it displaces: carving a fluid block removes n_layers x n_section points,
// each at the position of one stem particle.
TEST(StemParticles, CartesianStemFillsTheCarvedFluidLattice) {
  const mb::ChainModel model = mb::discretise(mb::reference_stem::rod(10));
  const double L = mb::reference_stem::kLength;
  for (double dp : {0.01, 0.005, 0.0025}) {
    StemParticleOptions opt;
    opt.dp = dp;
    opt.envelope_diameter = envelope_diameter(mb::reference_stem::kDiameter, dp);
    const StemGeometry g = make_stem_geometry(model, opt);
    // Independent count of the lattice points inside the circle of the envelope.
    const double radius = 0.5 * g.diameter;
    int in_circle = 0;
    for (int a = -10; a < 10; ++a) {
      for (int b = -10; b < 10; ++b)
        in_circle += std::hypot((a + 0.5) * dp, (b + 0.5) * dp) < radius ? 1 : 0;
    }
    ASSERT_EQ(static_cast<int>(g.particles.size()), in_circle * g.layers) << "dp " << dp;
    EXPECT_NEAR(g.section_area(), in_circle * dp * dp, 1e-15);
    sph::ParticleSet<3> p;
    for (int a = -6; a < 6; ++a) {
      for (int b = -6; b < 6; ++b) {
        for (int c = 0; c < static_cast<int>(std::lround(1.2 * L / dp)); ++c) {
          p.add(sph::ParticleKind::Fluid,
                sph::Vec<3>((a + 0.5) * dp, (b + 0.5) * dp, (c + 0.5) * dp), sph::Vec<3>::Zero(),
                kRho0, kRho0 * dp * dp * dp);
        }
      }
    }
    const std::size_t before = p.size();
    const mb::ChainState rest = mb::rest_state(model);
    EXPECT_EQ(remove_fluid_inside(p, g, model, rest, 0.0), g.particles.size());
    EXPECT_EQ(p.size(), before - g.particles.size());
    double min_gap = 1e9;
    for (const auto& q : g.particles) {
      const Eigen::Vector3d x = world_position(rest, q);
      for (std::size_t i = 0; i < p.size(); ++i)
        min_gap = std::min(min_gap, (p.pos[i] - x).norm());
    }
    EXPECT_NEAR(min_gap, dp, 1e-12) << "the stem and the fluid form one lattice";
  }
}

TEST(StemParticles, ShellKeepsOuterRingsAndSolidCap) {
  const mb::ChainModel model = mb::discretise(mb::reference_stem::rod(4));
  StemParticleOptions opt;
  opt.dp = 0.001;  // 5 rings in R = 5 mm
  opt.lattice = StemLattice::Cylindrical;
  opt.fill = StemFill::Shell;
  opt.shell_rings = 2;
  const StemGeometry g = make_stem_geometry(model, opt);
  ASSERT_EQ(g.rings, 5);
  const double dr = 0.5 * g.diameter / g.rings;
  const double cap_start = (g.layers - opt.shell_rings) * g.layer_spacing - 0.5 * g.length;
  for (const auto& q : g.particles) {
    const double r = std::hypot(q.body.x(), q.body.y());
    const double s = q.body.z() + (q.segment + 0.5) * model.segments[0].length - 0.5 * g.length;
    if (s < cap_start) {
      EXPECT_GT(r, (g.rings - opt.shell_rings) * dr);
    }
  }
}

TEST(StemParticles, RefusesBadOptions) {
  const mb::ChainModel model = mb::discretise(mb::reference_stem::rod(4));
  StemParticleOptions opt;
  opt.dp = -1;
  EXPECT_THROW(make_stem_geometry(model, opt), std::invalid_argument);
  opt.dp = 0.005;
  opt.envelope_diameter = 0.005;  // smaller than D = 0.01
  try {
    make_stem_geometry(model, opt);
    FAIL() << "an envelope smaller than the section was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("envelope_diameter"), std::string::npos) << e.what();
  }
}

// A chain set swinging in its first mode and advanced: a bent, moving state. The driver must
// place every particle at r + R x_body with velocity v + omega x (x - r), R from the
// quaternion by hand, and the particles of a segment must keep their mutual distances.
TEST(StemDriver, PlacesParticlesRigidlyInABentMovingChain) {
  const mb::ChainModel model = mb::discretise(mb::reference_stem::rod(8));
  auto chain = std::make_shared<mb::ChainSystem>(model, chain_options());
  mb::ChainState s0 = mb::rest_state(model);
  mb::set_first_mode_velocity(model, 0.5, Eigen::Vector3d::UnitX(), s0);
  chain->start(s0, 0.0);
  StemParticleOptions opt;
  opt.dp = 0.0025;
  const StemGeometry g = make_stem_geometry(model, opt);
  sph::ParticleSet<3> p;
  p.add(sph::ParticleKind::Fluid, sph::Vec<3>(1, 1, 1), sph::Vec<3>::Zero(), kRho0, 1e-6);
  const std::int64_t first = add_stem_particles(p, g, s0, 1, kRho0);
  // reverse the slots, as the cell reordering would shuffle them
  std::vector<std::size_t> order(p.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    order[k] = order.size() - 1 - k;
  p.permute(order);
  StemDriver driver(chain, g, first, 1);
  sph::Rates<3> rates;
  rates.acc.assign(p.size(), sph::Vec<3>::Zero());
  driver.move_to(0.2, sph::StepStage::Whole, rates, p);  // Verlet: every call advances the chain

  const mb::ChainState s = chain->state();
  double max_bend = 0.0;
  for (int j = 0; j < model.size(); ++j)
    max_bend = std::max(max_bend, std::abs(s.angular_velocity[j].y()));
  ASSERT_GT((chain->tip() - Eigen::Vector3d(0, 0, model.rod.length)).norm(), 0.01)
      << "the chain should be visibly bent";
  ASSERT_GT(max_bend, 0.1);
  std::vector<sph::Vec<3>> placed(g.particles.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != sph::ParticleKind::MovingBoundary)
      continue;
    const auto local = static_cast<std::size_t>(p.id[i] - first);
    const StemParticle& q = g.particles[local];
    const int j = q.segment;
    const Eigen::Vector3d x = s.position[j] + rotation_by_hand(s.orientation[j]) * q.body;
    const Eigen::Vector3d v = s.velocity[j] + s.angular_velocity[j].cross(x - s.position[j]);
    EXPECT_LT((p.pos[i] - x).norm(), 1e-13);
    EXPECT_LT((p.vel[i] - v).norm(), 1e-12);
    placed[local] = p.pos[i];
  }
  for (std::size_t a = 0; a < g.particles.size(); a += 7) {
    for (std::size_t b = a + 1; b < g.particles.size(); b += 13) {
      if (g.particles[a].segment != g.particles[b].segment)
        continue;
      EXPECT_NEAR((placed[a] - placed[b]).norm(),
                  (g.particles[a].body - g.particles[b].body).norm(), 1e-13);
    }
  }
}

// A synthetic acceleration field a(x) = a0 + B x on a straight stem: each segment's force
// and torque about its centre equal the direct sums, and the totals equal the closed forms
// F = rho0 V a0 + rho0 B S1 and M_base = sum m x x a (a uniform a0 alone gives F = rho0 pi R^2
// L a0 and M_base = (L/2) e_z x F).
TEST(StemDriver, SumsForceAndTorqueOfASyntheticField) {
  const mb::ChainModel model = mb::discretise(mb::reference_stem::rod(5));
  auto chain = std::make_shared<mb::ChainSystem>(model, chain_options());
  chain->start(mb::rest_state(model), 0.0);
  StemParticleOptions opt;
  opt.dp = 0.002;
  opt.lattice = StemLattice::Cylindrical;  // volume pi R^2 L exactly
  const StemGeometry g = make_stem_geometry(model, opt);
  sph::ParticleSet<3> p;
  const std::int64_t first = add_stem_particles(p, g, mb::rest_state(model), 3, kRho0);
  const Eigen::Vector3d a0(0.3, -0.2, 0.7);
  sph::Rates<3> rates;
  rates.acc.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    rates.acc[i] = a0;
  StemDriver driver(chain, g, first, 3);
  driver.move_to(1e-6, sph::StepStage::Whole, rates, p);
  const double radius = 0.5 * g.diameter, L = model.rod.length;
  const Eigen::Vector3d f_exact = kRho0 * kPi * radius * radius * L * a0;
  const auto& rec = driver.records().at(0);
  EXPECT_LT((rec.force - f_exact).norm(), 1e-12 * f_exact.norm());
  const Eigen::Vector3d m_exact = Eigen::Vector3d(0, 0, 0.5 * L).cross(f_exact);
  EXPECT_LT((rec.moment - m_exact).norm(), 1e-10 * m_exact.norm());
  EXPECT_NEAR(rec.dt, 1e-6, 1e-18);

  // Linear field: direct per-segment sums (hand loop over the particles, rest positions).
  Eigen::Matrix3d b;
  b << 1, 2, 0, -1, 0.5, 3, 0, -2, 1;
  const mb::ChainState s = chain->state();  // placed state for the next call
  for (std::size_t i = 0; i < p.size(); ++i)
    rates.acc[i] = a0 + b * p.pos[i];
  std::vector<mb::Wrench> expect(model.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const StemParticle& q = g.particles[static_cast<std::size_t>(p.id[i] - first)];
    const Eigen::Vector3d f = p.mass[i] * rates.acc[i];
    expect[q.segment].force += f;
    expect[q.segment].torque += (p.pos[i] - s.position[q.segment]).cross(f);
  }
  driver.move_to(2e-6, sph::StepStage::Whole, rates, p);
  for (int j = 0; j < model.size(); ++j) {
    EXPECT_LT((driver.last_wrenches()[j].force - expect[j].force).norm(),
              1e-12 * expect[j].force.norm());
    EXPECT_LT((driver.last_wrenches()[j].torque - expect[j].torque).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace kelp::coupling
