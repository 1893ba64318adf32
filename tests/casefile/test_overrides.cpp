// --set KEY=VALUE overrides: every key form, element creation, and the errors for malformed
// keys, unknown elements/attributes and out-of-range values (which must name the --set).
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "casefile/parser.hpp"

namespace kc = kelp::casefile;

namespace {

const char* kOne = R"(<kelp name="one">
  <run mode="dynamic" end_time="4" output_interval="0.1"/>
  <stem name="s1" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" base="0 0 0" direction="1 0 0"/>
</kelp>
)";

const char* kTwo = R"(<kelp name="two">
  <solver rtol="1e-8"/>
  <run mode="dynamic" end_time="4" output_interval="0.1"/>
  <stem name="left" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" base="0 0 0" direction="0 0 1"/>
  <stem name="right" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" base="0.1 0 0" direction="0 0 1">
    <tip_load force="0 0 0"/>
  </stem>
</kelp>
)";

kc::CaseSpec parse(const char* xml, const std::vector<std::string>& sets) {
  return kc::parse_case_string(xml, "case.xml", sets);
}

std::string error_of(const char* xml, const std::vector<std::string>& sets) {
  try {
    parse(xml, sets);
  } catch (const kc::CaseError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(CasefileOverrides, TopLevelAttributes) {
  const kc::CaseSpec c = parse(
      kOne, {"solver.rtol=1e-9", "run.end_time=2", "kelp.name=sweep_3", "kelp.solver.max_order=2"});
  EXPECT_EQ(c.solver.rtol, 1e-9);  // <solver> did not exist: created
  EXPECT_EQ(c.solver.max_order, 2);
  EXPECT_EQ(c.run.end_time, 2.0);
  EXPECT_EQ(c.name, "sweep_3");
}

TEST(CasefileOverrides, SingleStemWithoutSelector) {
  const kc::CaseSpec c = parse(kOne, {"stem.segments=40", "stem.joints=segment_ends"});
  EXPECT_EQ(c.stems[0].rod.segments, 40);
  EXPECT_EQ(c.stems[0].rod.joints, kelp::mb::JointPlacement::SegmentEnds);
}

TEST(CasefileOverrides, StemSelectedByName) {
  const kc::CaseSpec c = parse(kTwo, {"stem[right].segments=40", "stem[left].damping_time=0.1"});
  EXPECT_EQ(c.stems[0].rod.segments, 20);
  EXPECT_EQ(c.stems[0].rod.damping_time, 0.1);
  EXPECT_EQ(c.stems[1].rod.segments, 40);
}

TEST(CasefileOverrides, NestedElementsAreCreatedOrUpdated) {
  const kc::CaseSpec one = parse(kOne, {"stem.line_load.q=0.004"});
  ASSERT_TRUE(one.stems[0].line_load.has_value());
  EXPECT_EQ(one.stems[0].line_load->q, 0.004);
  EXPECT_EQ(one.stems[0].line_load->direction, Eigen::Vector3d(0, 0, -1));

  const kc::CaseSpec two =
      parse(kTwo, {"stem[right].tip_load.force=0 0 -1e-3", "stem[left].tip_load.force=1 0 0"});
  ASSERT_TRUE(two.stems[0].tip_load.has_value());
  EXPECT_EQ(two.stems[0].tip_load->force, Eigen::Vector3d(1, 0, 0));
  ASSERT_TRUE(two.stems[1].tip_load.has_value());
  EXPECT_EQ(two.stems[1].tip_load->force, Eigen::Vector3d(0, 0, -1e-3));
}

TEST(CasefileOverrides, LaterSetWinsAndValueMayContainEquals) {
  const kc::CaseSpec c =
      parse(kOne, {"run.end_time=3", "run.end_time=2.5", "kelp.description=a=b"});
  EXPECT_EQ(c.run.end_time, 2.5);
}

TEST(CasefileOverrides, StemWithoutSelectorNeedsExactlyOneStem) {
  const std::string msg = error_of(kTwo, {"stem.segments=40"});
  EXPECT_EQ(msg,
            "case.xml: --set stem.segments=40: the case has 2 <stem> elements (names: left, "
            "right); select one with stem[NAME].segments");
}

TEST(CasefileOverrides, UnknownStemName) {
  const std::string msg = error_of(kTwo, {"stem[rigth].segments=40"});
  EXPECT_NE(msg.find("case.xml: --set stem[rigth].segments=40: no <stem> named 'rigth'; did you "
                     "mean 'right'? (stem names: left, right)"),
            std::string::npos)
      << msg;
}

TEST(CasefileOverrides, UnknownElementAndAttributeInKey) {
  std::string msg = error_of(kOne, {"solvr.rtol=1e-9"});
  EXPECT_NE(msg.find("case.xml: --set solvr.rtol=1e-9: unknown element <solvr> in <kelp>; did you "
                     "mean <solver>?"),
            std::string::npos)
      << msg;
  msg = error_of(kOne, {"stem.segmnts=4"});
  EXPECT_NE(msg.find("case.xml: --set stem.segmnts=4: unknown attribute 'segmnts' of <stem>; did "
                     "you mean 'segments'? (allowed: name, length,"),
            std::string::npos)
      << msg;
  msg = error_of(kOne, {"stem.tip_lod.force=0 0 1"});
  EXPECT_NE(msg.find("unknown element <tip_lod> in <stem>; did you mean <tip_load>?"),
            std::string::npos)
      << msg;
  msg = error_of(kOne, {"stem.line_load=1"});
  EXPECT_NE(msg.find("<line_load> is an element"), std::string::npos) << msg;
  msg = error_of(kOne, {"sph.particles=1000"});
  EXPECT_NE(msg.find("unknown element <sph> in <kelp>"), std::string::npos) << msg;
}

TEST(CasefileOverrides, MalformedKeys) {
  EXPECT_NE(error_of(kOne, {"solver.rtol"})
                .find("case.xml: --set 'solver.rtol': malformed "
                      "override (no '='); expected KEY=VALUE"),
            std::string::npos);
  EXPECT_NE(error_of(kOne, {"=3"}).find("malformed override (empty key)"), std::string::npos);
  EXPECT_NE(error_of(kOne, {""}).find("malformed override (no '=')"), std::string::npos);
  EXPECT_NE(error_of(kOne, {"rtol=1"}).find("needs ELEMENT.ATTRIBUTE"), std::string::npos);
  EXPECT_NE(error_of(kOne, {"solver..rtol=1"}).find("empty segment"), std::string::npos);
  EXPECT_NE(error_of(kOne, {"solver[x].rtol=1"}).find("<solver> appears at most once"),
            std::string::npos);
  EXPECT_NE(error_of(kOne, {"stem[s1.segments=1"}).find("malformed key segment"),
            std::string::npos);
  EXPECT_NE(error_of(kOne, {"stem[].segments=1"}).find("empty selector"), std::string::npos);
}

TEST(CasefileOverrides, ValueErrorsNameTheSet) {
  std::string msg = error_of(kOne, {"stem.segments=0"});
  EXPECT_EQ(msg,
            "case.xml:3: <stem name=\"s1\">: attribute 'segments' = '0' (from --set "
            "stem.segments=0) is out of range; allowed: integer in [1, 10000]");
  msg = error_of(kOne, {"solver.rtol=0.5"});
  EXPECT_NE(msg.find("case.xml:1: <solver> (created by --set solver.rtol=0.5): attribute 'rtol' = "
                     "'0.5' (from --set solver.rtol=0.5) is out of range; allowed: real in (0, "
                     "0.01]"),
            std::string::npos)
      << msg;
  msg = error_of(kTwo, {"run.output_interval=10"});
  EXPECT_NE(msg.find("case.xml:3: <run>: attribute 'output_interval' = '10' (from --set "
                     "run.output_interval=10) is not at most 'end_time' = '4'"),
            std::string::npos)
      << msg;
  msg = error_of(kOne, {"stem.line_load.direction=0 0 1"});  // created without its 'q'
  EXPECT_NE(msg.find("<line_load> in <stem name=\"s1\"> (created by --set "
                     "stem.line_load.direction=0 0 1): missing required attribute 'q' [N/m]"),
            std::string::npos)
      << msg;
  msg = error_of(kOne, {"run.tolerance=1e-6"});
  EXPECT_NE(msg.find("(from --set run.tolerance=1e-6) is not allowed with mode=\"dynamic\""),
            std::string::npos)
      << msg;
}

TEST(CasefileOverrides, RenamedStemIsValidatedForUniqueness) {
  const std::string msg = error_of(kTwo, {"stem[right].name=left"});
  EXPECT_NE(msg.find("case.xml:6: <stem name=\"left\">: attribute 'name' = 'left' (from --set "
                     "stem[right].name=left) is already used by the <stem> at line 4"),
            std::string::npos)
      << msg;
}
