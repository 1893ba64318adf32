// A <stem> in a 3D <fluid> case is coupled to the fluid: <coupling> maps onto
// StemCouplingSpec with the coupling library's defaults, and what the coupling cannot do is
// refused with a message naming the file, line, element and attribute: <buoyancy> or
// <hydrodynamics> in a fluid case, a stem in a 2D fluid, an envelope smaller than the stem.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "case_text.hpp"
#include "casefile/parser.hpp"
#include "coupled_tank_case.hpp"
#include "coupling/stem_particles.hpp"
#include "coupling/stem_tank.hpp"

namespace kc = kelp::casefile;

namespace {

// Line numbers below refer to this text (tests/casefile/coupled_tank_case.hpp).
const char* const kCoupled = kelp::test::kCoupledTankCase;

using kc::test::expect_has;

std::string with(const std::string& from, const std::string& to) {
  return kc::test::replaced(kCoupled, from, to);
}

std::string error_of(const std::string& xml) {
  return kc::test::error_of(xml, "tank.xml");
}

TEST(CasefileCoupledStem, CouplingMapsOntoTheSpecWithTheLibraryDefaults) {
  const kc::CaseSpec spec = kc::parse_case_string(kCoupled, "tank.xml");
  ASSERT_TRUE(spec.fluid.has_value());
  ASSERT_EQ(spec.stems.size(), 1u);
  const kc::StemCouplingSpec& spec_c = spec.stems[0].coupling;
  const kelp::coupling::CouplingOptions& c = spec_c.options;
  EXPECT_EQ(c.particles.envelope_diameter, 0.02);
  EXPECT_EQ(spec_c.line, 6);
  const kelp::coupling::StemParticleOptions particle_defaults;
  EXPECT_EQ(c.particles.lattice, particle_defaults.lattice);
  EXPECT_EQ(c.particles.fill, particle_defaults.fill);
  EXPECT_EQ(c.particles.shell_rings, particle_defaults.shell_rings);
  const kelp::coupling::StemTankSpec tank_defaults;
  EXPECT_EQ(c.added_mass_coefficient, tank_defaults.added_mass_coefficient);
  EXPECT_EQ(c.added_mass_filter_time, tank_defaults.added_mass_filter_time);
  EXPECT_EQ(c.stages, tank_defaults.stages);
  EXPECT_EQ(c.hydrostatic == kelp::coupling::StemHydrostatics::Exact,
            tank_defaults.hydrostatic_split);

  // Every word and --set reach the element; absent <coupling>: no envelope (the stem's D).
  const kc::CaseSpec set =
      kc::parse_case_string(kCoupled, "tank.xml",
                            {"stem.coupling.lattice=cylindrical", "stem.coupling.fill=shell",
                             "stem.coupling.shell_rings=2", "stem.coupling.stages=each_stage",
                             "stem.coupling.added_mass=0", "stem.coupling.filter_time=0.002",
                             "stem.coupling.hydrostatic=exact"});
  const kelp::coupling::CouplingOptions& s = set.stems[0].coupling.options;
  EXPECT_EQ(s.particles.lattice, kelp::coupling::StemLattice::Cylindrical);
  EXPECT_EQ(s.particles.fill, kelp::coupling::StemFill::Shell);
  EXPECT_EQ(s.particles.shell_rings, 2);
  EXPECT_EQ(s.stages, kelp::coupling::StageCoupling::EachStage);
  EXPECT_EQ(s.added_mass_coefficient, 0.0);
  EXPECT_EQ(s.added_mass_filter_time, 0.002);
  EXPECT_EQ(s.hydrostatic, kelp::coupling::StemHydrostatics::Exact);
  const kc::CaseSpec bare =
      kc::parse_case_string(with("    <coupling envelope=\"0.02\"/>\n", ""), "tank.xml");
  EXPECT_EQ(bare.stems[0].coupling.options.particles.envelope_diameter, 0.0);
  EXPECT_EQ(bare.stems[0].coupling.line, 0);
}

TEST(CasefileCoupledStem, BuoyancyInAFluidCaseIsRefused) {
  const std::string msg =
      error_of(with("  <run mode", "  <buoyancy fluid_density=\"1000\"/>\n  <run mode"));
  expect_has(msg, "tank.xml:3:");  // the <buoyancy> line
  expect_has(msg, "<fluid>");
  expect_has(msg, "element <buoyancy> at line 3 may not be given together with <fluid>");
  expect_has(msg, "buoyancy from the fluid pressure");
}

TEST(CasefileCoupledStem, HydrodynamicsInAFluidCaseIsRefused) {
  const std::string msg =
      error_of(with("  <run mode",
                    "  <hydrodynamics model=\"morison\">\n    <current depth=\"0.35\" "
                    "speed=\"0.1\"/>\n  </hydrodynamics>\n  <run mode"));
  expect_has(msg, "tank.xml:3:");
  expect_has(msg, "element <hydrodynamics> at line 3 may not be given together with <fluid>");
  expect_has(msg, "hydrodynamic forces from the fluid");
}

TEST(CasefileCoupledStem, StemInA2DFluidIsRefused) {
  const std::string xml = error_of(with("<fluid dimension=\"3\"", "<fluid dimension=\"2\""));
  // The stem is refused before the plane check of the fluid's vectors could matter.
  expect_has(xml, "tank.xml:4: <stem name=\"s1\">:");
  expect_has(xml, "<fluid> at line 8, attribute 'dimension' = '2'");
  expect_has(xml, "coupling is 3D only");
  expect_has(xml, "allowed: <fluid dimension=\"3\">");
}

TEST(CasefileCoupledStem, EnvelopeSmallerThanTheStemIsRefused) {
  const std::string msg = error_of(with("envelope=\"0.02\"", "envelope=\"0.005\""));
  expect_has(msg, "tank.xml:6: <coupling> in <stem name=\"s1\">:");
  expect_has(msg, "attribute 'envelope' = '0.005' m is smaller than the stem's diameter 0.01 m");
  expect_has(msg, "allowed: envelope >= diameter");
  // Equal is allowed (no envelope beyond the stem).
  EXPECT_EQ(error_of(with("envelope=\"0.02\"", "envelope=\"0.01\"")), "(no error)");
}

TEST(CasefileCoupledStem, CouplingWithoutAFluidIsRefused) {
  std::string xml = kCoupled;
  const std::size_t from = xml.find("  <fluid");
  const std::size_t to = xml.find("</fluid>\n") + 9;
  xml.erase(from, to - from);
  const std::string msg = error_of(xml);
  expect_has(msg, "tank.xml:6: <coupling> in <stem name=\"s1\">:");
  expect_has(msg, "coupled only to a <fluid> scene");
}

TEST(CasefileCoupledStem, ShellRingsOnlyWithAShell) {
  const std::string msg =
      error_of(with("envelope=\"0.02\"", "envelope=\"0.02\" shell_rings=\"2\""));
  expect_has(msg, "tank.xml:6:");
  expect_has(msg, "shell_rings");
  expect_has(msg, "fill");
}

}  // namespace

// <coupling model="morison">: a sub-resolution stem's Morison coefficients; they are refused
// on a particle stem, kc without drag="luhar_nepf".
TEST(CasefileCoupledStem, MorisonModelMapsOntoTheOptions) {
  const kc::CaseSpec spec = kc::parse_case_string(
      with(R"(<coupling envelope="0.02"/>)",
           R"(<coupling model="morison" drag="luhar_nepf" kc="20" ca="0.5"/>)"),
      "tank.xml");
  const kelp::coupling::CouplingOptions& c = spec.stems[0].coupling.options;
  EXPECT_EQ(c.model, kelp::coupling::StemCouplingModel::Morison);
  EXPECT_EQ(c.morison.morison.drag_law, kelp::hydro::MorisonParams::DragLaw::LuharNepf);
  EXPECT_EQ(c.morison.kc, 20.0);
  EXPECT_EQ(c.morison.morison.ca, 0.5);
  const kc::CaseSpec plain = kc::parse_case_string(kCoupled, "tank.xml");
  EXPECT_EQ(plain.stems[0].coupling.options.model, kelp::coupling::StemCouplingModel::Particles);

  const std::string cd_on_particles =
      error_of(with(R"(<coupling envelope="0.02"/>)", R"(<coupling envelope="0.02" cd="1"/>)"));
  expect_has(cd_on_particles, "tank.xml:6");
  expect_has(cd_on_particles, "cd");
  expect_has(cd_on_particles, "morison");
  const std::string kc_constant =
      error_of(with(R"(<coupling envelope="0.02"/>)", R"(<coupling model="morison" kc="10"/>)"));
  expect_has(kc_constant, "tank.xml:6");
  expect_has(kc_constant, "luhar_nepf");
}
