// The <hydrodynamics> element and its flow children: a valid case maps onto the spec, and
// every new attribute or rule error names the file, the line, the element, the attribute or
// element and what is allowed.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "casefile/parser.hpp"

namespace kc = kelp::casefile;

namespace {

const char* kMorison = R"(<kelp name="inline">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="1" output_interval="0.1"/>
  <stem name="s1" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" base="0 0 0" direction="0 0 1"/>
  <hydrodynamics model="morison" fluid_density="1025" drag="luhar_nepf" cf="0.01" ca="1">
    <waves theory="stokes2" height="0.09" period="1.4" depth="0.35" phase_at="0.5"/>
  </hydrodynamics>
</kelp>
)";

std::string with(const std::string& from, const std::string& to) {
  std::string xml = kMorison;
  const std::size_t at = xml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  xml.replace(at, from.size(), to);
  return xml;
}

std::string error_of(const std::string& xml, const std::vector<std::string>& sets = {}) {
  try {
    kc::parse_case_string(xml, "inline.xml", sets);
  } catch (const kc::CaseError& e) {
    return e.what();
  }
  return "(no error)";
}

#define EXPECT_HAS(msg, fragment) EXPECT_NE((msg).find(fragment), std::string::npos) << (msg)

}  // namespace

TEST(CasefileHydrodynamics, ValidWavesCase) {
  const kc::CaseSpec spec = kc::parse_case_string(kMorison, "inline.xml");
  ASSERT_TRUE(spec.hydrodynamics);
  const kc::HydrodynamicsSpec& h = *spec.hydrodynamics;
  EXPECT_EQ(h.fluid_density, 1025.0);
  EXPECT_EQ(h.drag, kc::HydrodynamicsSpec::DragLaw::LuharNepf);
  EXPECT_EQ(h.cf, 0.01);
  EXPECT_EQ(h.ca, 1.0);
  ASSERT_TRUE(h.waves);
  EXPECT_FALSE(h.current);
  EXPECT_EQ(h.waves->height, 0.09);
  EXPECT_EQ(h.waves->period, 1.4);
  EXPECT_EQ(h.waves->depth, 0.35);
  EXPECT_EQ(h.waves->phase_at, 0.5);
  EXPECT_EQ(h.waves->phase, 0.0);
}

TEST(CasefileHydrodynamics, CurrentAndRecordAndOverrides) {
  const std::string current = with(
      R"(<waves theory="stokes2" height="0.09" period="1.4" depth="0.35" phase_at="0.5"/>)",
      R"(<current depth="0.5" speed="0.1" amplitude="0.02" period="2" profile="power" exponent="0.2"/>)");
  const kc::CaseSpec spec =
      kc::parse_case_string(current, "dir/inline.xml", {"hydrodynamics.current.speed=0.3"});
  ASSERT_TRUE(spec.hydrodynamics && spec.hydrodynamics->current);
  const kc::CurrentSpec& c = *spec.hydrodynamics->current;
  EXPECT_EQ(c.speed, 0.3);
  EXPECT_EQ(c.amplitude, 0.02);
  EXPECT_EQ(c.period, 2.0);
  EXPECT_EQ(c.profile, kc::CurrentSpec::Profile::Power);
  EXPECT_EQ(c.exponent, 0.2);
  EXPECT_EQ(c.direction, Eigen::Vector3d::UnitX());
  const std::string record =
      with(R"(<waves theory="stokes2" height="0.09" period="1.4" depth="0.35" phase_at="0.5"/>)",
           R"(<velocity_record file="adv.csv" depth="0.4"/>)");
  const kc::CaseSpec rs = kc::parse_case_string(record, "dir/inline.xml");
  ASSERT_TRUE(rs.hydrodynamics && rs.hydrodynamics->velocity_record);
  EXPECT_EQ(rs.hydrodynamics->velocity_record->path, "dir/adv.csv");
  EXPECT_EQ(rs.hydrodynamics->velocity_record->line, 7);
}

TEST(CasefileHydrodynamics, AttributeErrorsNameAttributeAndLine) {
  EXPECT_HAS(error_of(with("drag=\"luhar_nepf\"", "drag=\"luhar-nepf\"")),
             "inline.xml:6: <hydrodynamics>: attribute 'drag' = 'luhar-nepf' is not a known option "
             "(did you mean 'luhar_nepf'?); allowed: one of: luhar_nepf, constant");
  EXPECT_HAS(error_of(with("model=\"morison\"", "model=\"sph\"")),
             "inline.xml:6: <hydrodynamics>: attribute 'model' = 'sph' is not a known option");
  EXPECT_HAS(error_of(with("model=\"morison\" ", "")),
             "inline.xml:6: <hydrodynamics>: missing required attribute 'model'");
  EXPECT_HAS(error_of(with("fluid_density=\"1025\"", "fluid_density=\"-1\"")),
             "inline.xml:6: <hydrodynamics>: attribute 'fluid_density' = '-1' is out of range; "
             "allowed: real > 0 [kg/m^3]");
  EXPECT_HAS(error_of(with("cf=\"0.01\"", "cf=\"-0.01\"")),
             "attribute 'cf' = '-0.01' is out of range; allowed: real >= 0");
  EXPECT_HAS(error_of(with("ca=\"1\"", "ca=\"one\"")),
             "inline.xml:6: <hydrodynamics>: attribute 'ca' = 'one' is not a number");
  EXPECT_HAS(error_of(with("cf=\"0.01\"", "cd=\"1.2\"")),
             "inline.xml:6: <hydrodynamics>: attribute 'cd' = '1.2' is not allowed with "
             "drag=\"luhar_nepf\"; allowed: 'cd' only with drag=\"constant\"");
  EXPECT_HAS(error_of(with("height=\"0.09\"", "height=\"0\"")),
             "inline.xml:7: <waves> in <hydrodynamics>: attribute 'height' = '0' is out of range; "
             "allowed: real > 0 [m]");
  EXPECT_HAS(error_of(with("height=\"0.09\"", "height=\"0.4\"")),
             "inline.xml:7: <waves> in <hydrodynamics>: attribute 'height' = '0.4' is not less "
             "than 'depth' = '0.35'");
  EXPECT_HAS(error_of(with("theory=\"stokes2\"", "theory=\"stokes5\"")),
             "inline.xml:7: <waves> in <hydrodynamics>: attribute 'theory' = 'stokes5' is not a "
             "known option");
  EXPECT_HAS(error_of(with(" period=\"1.4\"", "")),
             "inline.xml:7: <waves> in <hydrodynamics>: missing required attribute 'period' [s]");
  EXPECT_HAS(error_of(with("phase_at=\"0.5\"", "phase_at=\"0 0\"")),
             "attribute 'phase_at' = '0 0' is not a number; allowed: real [m]");
  const std::string waves =
      R"(<waves theory="stokes2" height="0.09" period="1.4" depth="0.35" phase_at="0.5"/>)";
  EXPECT_HAS(error_of(with(waves, R"(<current depth="0.5" speed="0.1" period="-2"/>)")),
             "inline.xml:7: <current> in <hydrodynamics>: attribute 'period' = '-2' is out of "
             "range; allowed: real >= 0 [s]");
  EXPECT_HAS(error_of(with(waves, R"(<current depth="0.5" speed="0.1" exponent="0.2"/>)")),
             "inline.xml:7: <current> in <hydrodynamics>: attribute 'exponent' = '0.2' is not "
             "allowed with profile=\"uniform\"");
  EXPECT_HAS(error_of(with(waves, R"(<current depth="0.5" speed="0.1" direction="0 0 0"/>)")),
             "attribute 'direction' = '0 0 0' is the zero vector");
  EXPECT_HAS(error_of(with(waves, R"(<current speed="0.1"/>)")),
             "inline.xml:7: <current> in <hydrodynamics>: missing required attribute 'depth' [m]");
  EXPECT_HAS(error_of(with(waves, R"(<velocity_record depth="0.5"/>)")),
             "inline.xml:7: <velocity_record> in <hydrodynamics>: missing required attribute "
             "'file'");
  EXPECT_HAS(error_of(kMorison, {"hydrodynamics.waves.heigth=0.1"}),
             "unknown attribute 'heigth' of <waves>; did you mean 'height'?");
}

TEST(CasefileHydrodynamics, FlowChildAndBuoyancyRules) {
  const std::string waves =
      R"(<waves theory="stokes2" height="0.09" period="1.4" depth="0.35" phase_at="0.5"/>)";
  EXPECT_HAS(error_of(with(waves, waves + "\n    <current depth=\"0.5\" speed=\"0.1\"/>")),
             "inline.xml:8: <hydrodynamics>: elements <waves> (line 7), <current> (line 8) are "
             "all given; allowed: exactly one of <waves>, <current>, <velocity_record> inside "
             "<hydrodynamics>");
  EXPECT_HAS(error_of(with(waves, "")),
             "inline.xml:6: <hydrodynamics>: missing flow element; allowed: exactly one of "
             "<waves>, <current>, <velocity_record> inside <hydrodynamics>");
  EXPECT_HAS(error_of(with(waves, waves + "\n    " + waves)),
             "inline.xml:8: <waves> in <hydrodynamics>: duplicate element <waves>");
  EXPECT_HAS(error_of(with("<run", "<buoyancy fluid_density=\"1000\"/>\n  <run")),
             "inline.xml:3: <hydrodynamics>: element <buoyancy> at line 3 may not be given "
             "together with <hydrodynamics>; allowed: no <buoyancy> element in <kelp> (the "
             "hydrodynamics includes the buoyancy)");
  EXPECT_HAS(error_of(with("<run", "<waves height=\"0.1\" period=\"1\" depth=\"1\"/>\n  <run")),
             "element <waves> is not allowed in <kelp>; it belongs in <hydrodynamics>");
}
