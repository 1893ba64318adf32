// Stability guards: non-finite values, particles leaving the domain, dt below its floor and
// invalid options each throw a diagnosis that names what, where, when and the dt criterion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cases.hpp"

namespace kelp::sph {
namespace {

Simulation<2> small_tank() {
  return test::still_tank(0.02, 0.2, 0.1, FluidOptions<2>{});
}

std::size_t some_fluid_slot(const ParticleSet<2>& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_fluid(p.kind[i]) && p.pos[i][1] > 0.05 && p.pos[i][0] > 0.08)
      return i;
  }
  return 0;
}

TEST(SphGuards, NonFiniteVelocityIsDiagnosed) {
  auto sim = small_tank();
  sim.step();
  auto& p = sim.mutable_particles();
  const std::size_t i = some_fluid_slot(p);
  const auto id = p.id[i];
  p.vel[i][0] = std::numeric_limits<Real>::quiet_NaN();
  try {
    sim.step();
    FAIL() << "no throw";
  } catch (const SphError& e) {
    const Diagnosis& d = e.diagnosis();
    std::printf("%s\n", e.what());
    EXPECT_EQ(d.what, "non-finite velocity");
    EXPECT_EQ(d.particle_id, id);  // the source, not a neighbour whose rates it spoilt
    EXPECT_EQ(d.particle_kind, "fluid");
    EXPECT_EQ(d.step, 1);
    EXPECT_GT(d.time, 0);
    EXPECT_TRUE(d.dt_previous);
    EXPECT_NE(d.dt_limit.find("criterion"), std::string::npos);
  }
}

TEST(SphGuards, ParticleLeavingTheDomainIsDiagnosed) {
  auto sim = small_tank();
  auto& p = sim.mutable_particles();
  const std::size_t i = some_fluid_slot(p);
  const auto id = p.id[i];
  p.pos[i] = Vec<2>(0.1, 0.198);  // lift it near the top of the domain (0.2 m), moving up
  p.vel[i] = Vec<2>(0, 5.0);
  try {
    for (int k = 0; k < 50; ++k)
      sim.step();
    FAIL() << "no throw";
  } catch (const SphError& e) {
    const Diagnosis& d = e.diagnosis();
    std::printf("%s\n", e.what());
    EXPECT_EQ(d.what, "particle left the domain");
    EXPECT_EQ(d.particle_id, id);
    EXPECT_EQ(d.particle_kind, "fluid");
    ASSERT_EQ(d.position.size(), 2u);
    EXPECT_GT(d.position[1], sim.domain().hi[1]);
    EXPECT_NE(d.dt_limit.find("criterion"), std::string::npos);
  }
}

// Outflow::Remove: the particle lifted out of the top is removed (its state when it left kept),
// the others stay, the total mass drops by exactly its mass.
TEST(SphGuards, OutflowRemoveTakesTheParticleOutAndCountsIt) {
  FluidOptions<2> opt;
  opt.outflow = Outflow::Remove;
  opt.max_removed_fraction = 1.0;
  auto sim = test::still_tank(0.02, 0.2, 0.1, opt);
  auto& p = sim.mutable_particles();
  const std::size_t n = p.size();
  const std::size_t i = some_fluid_slot(p);
  const auto id = p.id[i];
  const Real mass = p.mass[i];
  const Real total = sim.total_mass();
  const Real fluid_mass = sim.initial_fluid_mass();
  p.pos[i] = Vec<2>(0.1, 0.198);
  p.vel[i] = Vec<2>(0, 5.0);
  for (int k = 0; k < 50 && sim.removed().empty(); ++k)
    sim.step();
  ASSERT_EQ(sim.removed().size(), 1u);
  const RemovedParticle<2>& q = sim.removed().front();
  EXPECT_EQ(q.id, id);
  EXPECT_EQ(q.mass, mass);
  EXPECT_GT(q.pos[1], sim.domain().hi[1]);
  EXPECT_GT(q.vel[1], 0);
  EXPECT_EQ(q.time, sim.time());
  EXPECT_EQ(sim.particles().size(), n - 1);
  EXPECT_EQ(sim.particles().slot_of(id), n - 1);  // no slot holds it
  EXPECT_EQ(sim.removed_mass(), mass);
  EXPECT_NEAR(sim.total_mass(), total - mass, 1e-12 * total);
  EXPECT_EQ(sim.initial_fluid_mass(), fluid_mass);
  for (int k = 0; k < 5; ++k)
    sim.step();  // the smaller set steps on
  EXPECT_EQ(sim.removed().size(), 1u);
}

// Past max_removed_fraction of the initial fluid mass the run stops with a diagnosis.
TEST(SphGuards, OutflowRemoveStopsPastItsLimit) {
  FluidOptions<2> opt;
  opt.outflow = Outflow::Remove;
  auto probe = test::still_tank(0.02, 0.2, 0.1, opt);
  const std::size_t fluid = probe.particles().count(ParticleKind::Fluid);
  opt.max_removed_fraction = 1.5 / static_cast<Real>(fluid);  // one particle passes, two do not
  auto sim = test::still_tank(0.02, 0.2, 0.1, opt);
  auto& p = sim.mutable_particles();
  std::vector<std::int64_t> lifted;
  for (std::size_t i = 0, k = 0; i < p.size() && k < 2; ++i) {
    if (!is_fluid(p.kind[i]) || p.pos[i][1] < 0.05)
      continue;
    p.pos[i] = Vec<2>(0.06 + 0.04 * static_cast<Real>(k++), 0.198);
    p.vel[i] = Vec<2>(0, 5.0);
    lifted.push_back(p.id[i]);
  }
  try {
    for (int k = 0; k < 50; ++k)
      sim.step();
    FAIL() << "no throw";
  } catch (const SphError& e) {
    std::printf("%s\n", e.what());
    EXPECT_EQ(e.diagnosis().what, "removed fluid mass above the limit");
    EXPECT_NE(std::find(lifted.begin(), lifted.end(), e.diagnosis().particle_id), lifted.end());
    EXPECT_NE(std::string(e.what()).find("2 fluid particles removed"), std::string::npos);
  }
}

TEST(SphGuards, TimeStepBelowFloorIsDiagnosed) {
  FluidOptions<2> opt;
  opt.dt_min = 1.0;  // any step is below a 1 s floor
  auto sim = test::still_tank(0.02, 0.2, 0.1, opt);
  try {
    sim.step();
    FAIL() << "no throw";
  } catch (const SphError& e) {
    std::printf("%s\n", e.what());
    EXPECT_EQ(e.diagnosis().what, "time step below its floor");
    EXPECT_GE(e.diagnosis().particle_id, 0);
    EXPECT_NE(e.diagnosis().dt_limit.find("criterion"), std::string::npos);
    EXPECT_NE(e.diagnosis().detail.find("floor"), std::string::npos);
  }
}

TEST(SphGuards, InvalidOptionsAreNamed) {
  FluidOptions<2> opt;
  opt.h_swl = 0.1;
  opt.dp = 0;
  try {
    (void)make_fluid_model(opt);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dp"), std::string::npos);
  }
  opt.dp = 0.01;
  opt.h_swl = 0;
  EXPECT_THROW((void)make_fluid_model(opt), std::invalid_argument);  // no c0, no depth
  opt.c0 = 30.0;
  EXPECT_NO_THROW((void)make_fluid_model(opt));
  opt.cfl = 2;
  EXPECT_THROW((void)make_fluid_model(opt), std::invalid_argument);
}

TEST(SphGuards, DerivedConstants) {
  FluidOptions<2> opt;
  opt.h_swl = 0.3;
  const auto m = make_fluid_model(opt);
  EXPECT_NEAR(m.c0, 20 * std::sqrt(9.81 * 0.3), 1e-12);
  EXPECT_NEAR(m.eos.b, m.c0 * m.c0 * 1000 / 7, 1e-9);
  EXPECT_NEAR(m.h, std::sqrt(2.0) * 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(m.eos.pressure(1000), 0.0);
  EXPECT_NEAR(m.eos.density(m.eos.pressure(1013.7)), 1013.7, 1e-9);
}

}  // namespace
}  // namespace kelp::sph
