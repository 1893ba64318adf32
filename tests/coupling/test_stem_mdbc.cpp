// mDBC ghost nodes of a coupled stem (StemDriver::enable_mdbc_ghosts): the ghost node of every
// stem particle is its mirror image across the stem's surface (the envelope cylinder and the
// tip face) in the segment's current placement, also in a bent chain; and the hydrostatic
// tank with mDBC walls and stem carries the sealed-base force -rho0 g (h - L) A.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "coupling/stem_driver.hpp"
#include "coupling/stem_particles.hpp"
#include "coupling/stem_tank.hpp"
#include "multibody/reference_stem.hpp"
#include "rotation.hpp"
#include "sph/mdbc.hpp"

namespace kelp::coupling {
namespace {

constexpr double kRho0 = 1000.0;  // [kg/m^3]

using test::rotation_by_hand;

// In a chain bent by its first mode, every stem particle's ghost node x + ghost is, in its
// segment's frame, the mirror image across the nearest stem surface: radially to 2R - r for a
// particle nearer the side (R - r < L - s), axially to 2L - s for one nearer the tip face.
TEST(StemMdbc, GhostNodesMirrorAcrossTheSurfaceOfTheBentStem) {
  const mb::ChainModel model = mb::discretise(mb::reference_stem::rod(8));
  mb::ChainOptions copt;
  copt.integrator.rtol = 1e-8;
  copt.atol_position = 1e-11;
  auto chain = std::make_shared<mb::ChainSystem>(model, copt);
  mb::ChainState s0 = mb::rest_state(model);
  mb::set_first_mode_velocity(model, 0.5, Eigen::Vector3d::UnitX(), s0);
  chain->start(s0, 0.0);
  StemParticleOptions opt;
  opt.dp = 0.001;  // D = 5 dp: several rings, side and tip particles
  const StemGeometry g = make_stem_geometry(model, opt);
  sph::ParticleSet<3> p;
  const std::int64_t first = add_stem_particles(p, g, s0, 1, kRho0);
  StemDriver driver(chain, g, first, 1);
  const std::size_t given = driver.enable_mdbc_ghosts(std::numeric_limits<double>::infinity(), p);
  EXPECT_EQ(given, g.particles.size());
  sph::Rates<3> rates;
  rates.acc.assign(p.size(), sph::Vec<3>::Zero());
  driver.move_to(0.2, sph::StepStage::Whole, rates, p);
  const mb::ChainState s = chain->state();
  ASSERT_GT((chain->tip() - Eigen::Vector3d(0, 0, model.rod.length)).norm(), 0.01)
      << "the chain should be visibly bent";

  const double R = 0.5 * g.diameter, L = g.length;
  std::vector<double> centre(static_cast<std::size_t>(model.size()));
  double start = 0;
  for (int j = 0; j < model.size(); ++j) {
    centre[static_cast<std::size_t>(j)] = start + 0.5 * model.segments[j].length;
    start += model.segments[j].length;
  }
  int side = 0, tip = 0;
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const StemParticle& q = g.particles[static_cast<std::size_t>(p.id[i] - first)];
    const double r = std::hypot(q.body.x(), q.body.y());
    const double axial = q.body.z() + centre[static_cast<std::size_t>(q.segment)];
    const double to_side = R - r, to_tip = L - axial;
    if (std::abs(to_side - to_tip) < 1e-9)
      continue;  // equidistant from both faces (corner): mirrored through the edge
    Eigen::Vector3d expected_body = Eigen::Vector3d::Zero();
    if (to_side < to_tip) {
      expected_body.head<2>() = 2 * to_side * q.body.head<2>() / r;
      ++side;
    } else {
      expected_body.z() = 2 * to_tip;
      ++tip;
    }
    const Eigen::Vector3d expected = rotation_by_hand(s.orientation[q.segment]) * expected_body;
    worst = std::max(worst, (p.ghost[i] - expected).norm());
  }
  std::printf(
      "%zu stem particles (%d mirrored to the side, %d to the tip face): ghost "
      "offsets off the mirror images by at most %.2e m\n",
      g.particles.size(), side, tip, worst);
  EXPECT_GT(side, 0);
  EXPECT_GT(tip, 0);
  EXPECT_LT(worst, 1e-12);
}

// Mean fluid force on the reference stem (dp = 0.01 m = 2 D, envelope 2 dp, 2 x 2 particles
// per layer) in the still-water tank of test_hydrostatic.cpp over t = 0.04-0.08 s.
Eigen::Vector3d stem_tank_force(sph::BoundaryMethod boundary, double* sealed) {
  constexpr double kWidth = 0.08, kDepth = 0.35;  // [m] as test_hydrostatic.cpp
  StemTankSpec spec = reference_stem_tank(0.01, 10);
  spec.width = kWidth;
  spec.depth = kDepth;
  spec.fluid.boundary = boundary;
  StemTank tank = make_stem_tank(spec);
  if (boundary == sph::BoundaryMethod::Mdbc) {
    // make_stem_tank builds DBC walls: the tank's walls mirror across their inner faces
    // (tank_walls of the inner box, as make_stem_tank's add_tank), the stem across its own
    // surface; both only within 2h (the deeper particles never see fluid).
    const double dp = spec.particles.dp, w = 0.5 * kWidth;
    const double two_h = 2 * std::sqrt(3.0) * spec.fluid.coefh * dp;
    sph::ParticleSet<3>& p = tank.sim->mutable_particles();
    const sph::LatticeBox<3> inner{sph::Vec<3>(-w, -w, 0.0), sph::Vec<3>(w, w, kDepth + 4 * dp)};
    sph::assign_ghost_offsets<3>(p, sph::tank_walls<3>(inner), dp, two_h);
    EXPECT_GT(tank.driver->enable_mdbc_ghosts(two_h, p), 0u);
  }
  const double t0 = 0.04, t1 = 0.08;
  tank.sim->advance_to(t0);
  const std::size_t from = tank.driver->records().size();
  tank.sim->advance_to(t1);
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  double time = 0;
  for (std::size_t k = from; k < tank.driver->records().size(); ++k) {
    force += tank.driver->records()[k].dt * tank.driver->records()[k].force;
    time += tank.driver->records()[k].dt;
  }
  *sealed = -spec.fluid.rho0 * tank.g * (kDepth - spec.rod.length) *
            tank.driver->geometry().section_area();
  return force / time;
}

// The stem stands on the bed, so the fluid presses on its sides and its top only: the vertical
// force is -rho0 g (h - L) A, A the section its particles realise (4 dp^2), within 2 % as
// with DBC (HydrostaticTank.ForceOnTheStemIsThePressureOnItsTop: measured +0.01 %; mDBC
// +0.9 %), and no side force (symmetry). 27 s CPU single-threaded (machine under load 6):
// label validation.
TEST(StemMdbcValidation, HydrostaticTankForceIsThePressureOnTheTop) {
  double sealed = 0;
  const Eigen::Vector3d f = stem_tank_force(sph::BoundaryMethod::Mdbc, &sealed);
  std::printf(
      "stem in still water with mDBC: F = (%.3g, %.3g, %.5g) N, sealed-base reference "
      "%.5g N (%+.2f %%)\n",
      f.x(), f.y(), f.z(), sealed, 100 * (f.z() / sealed - 1));
  EXPECT_NEAR(f.z() / sealed, 1.0, 0.02);
  EXPECT_LT(f.head<2>().norm(), 0.01 * std::abs(sealed));
}

}  // namespace
}  // namespace kelp::coupling
