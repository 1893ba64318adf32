// Error messages: every malformed case file in tests/data/xml_errors/ must fail with a
// CaseError naming the file, the line, the element, the attribute, the value and what is
// allowed; plus inline-XML errors via parse_case_string.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "casefile/parser.hpp"

namespace kc = kelp::casefile;

namespace {

struct ErrorCase {
  const char* file;  // in tests/data/xml_errors/
  int line;          // expected line (0: message has no line)
  std::vector<std::string> fragments;
};

std::string error_of(const std::string& path) {
  try {
    kc::parse_case_file(path);
  } catch (const kc::CaseError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string string_error(const std::string& xml, const std::vector<std::string>& sets = {}) {
  try {
    kc::parse_case_string(xml, "inline.xml", sets);
  } catch (const kc::CaseError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::vector<ErrorCase>& corpus() {
  static const std::vector<ErrorCase> cases = {
      {"syntax_error.xml", 0, {"XML syntax error at line "}},
      {"wrong_root.xml", 3, {"root element is <case>", "allowed: <kelp>"}},
      {"unknown_element.xml",
       5,
       {"<kelp name=\"bad\">: unknown element <stme>; did you mean <stem>?",
        "allowed in <kelp>: gravity, buoyancy, solver, run, stem"}},
      {"unknown_sph.xml",
       5,
       {"<kelp name=\"bad\">: unknown element <sph>",
        "note: an SPH fluid scene is described by <fluid>"}},
      {"unknown_attribute.xml",
       6,
       {"<stem name=\"s1\">: unknown attribute 'segmnets'; did you mean 'segments'?",
        "(allowed: name, length, diameter,"}},
      {"missing_length.xml",
       5,
       {"<stem name=\"s1\">: missing required attribute 'length' [m]", "allowed: real > 0 [m]"}},
      {"not_a_number.xml",
       5,
       {"<stem name=\"s1\">: attribute 'length' = 'abc' is not a number; allowed: real > 0 [m]"}},
      {"trailing_garbage.xml", 5, {"attribute 'length' = '0.25m' is not a number", "real > 0 [m]"}},
      {"segments_zero.xml",
       6,
       {"<stem name=\"s1\">: attribute 'segments' = '0' is out of range; allowed: integer in "
        "[1, 10000]"}},
      {"segments_fraction.xml", 6, {"attribute 'segments' = '2.5' is not an integer", "integer"}},
      {"infinite_modulus.xml",
       5,
       {"attribute 'youngs_modulus' = '1e400' is not a finite number; allowed: real > 0 [Pa]"}},
      {"nan_density.xml", 6, {"attribute 'density' = 'nan' is not a finite number", "[kg/m^3]"}},
      {"vector_two_components.xml",
       6,
       {"attribute 'base' = '0 0' has 2 components (3 needed); allowed: vector \"x y z\" [m]"}},
      {"vector_not_number.xml",
       6,
       {"attribute 'direction' = '1 0 x' has component 3 'x' that is not a number",
        "allowed: nonzero vector \"x y z\""}},
      {"zero_direction.xml",
       6,
       {"attribute 'direction' = '0 0 0' is the zero vector", "allowed: nonzero vector"}},
      {"bad_joints_word.xml",
       6,
       {"attribute 'joints' = 'henky' is not a known option (did you mean 'hencky'?)",
        "allowed: one of: hencky, segment_ends"}},
      {"bad_mode_word.xml",
       4,
       {"<run>: attribute 'mode' = 'dynamc' is not a known option (did you mean 'dynamic'?)",
        "one of: dynamic, static"}},
      {"duplicate_solver.xml",
       6,
       {"<solver>: duplicate element <solver>; it may appear at most once in <kelp>",
        "first at line 4"}},
      {"duplicate_stem_names.xml",
       7,
       {"<stem name=\"s1\">: attribute 'name' = 's1' is already used by the <stem> at line 5",
        "unique among <stem>"}},
      {"both_moduli.xml",
       5,
       {"attributes 'shear_modulus' = '3e5' and 'poisson_ratio' = '0.5' are both given",
        "exactly one of 'shear_modulus' or 'poisson_ratio'"}},
      {"neither_modulus.xml",
       5,
       {"<stem name=\"s1\">: missing attribute: give exactly one of 'shear_modulus' (real > 0 "
        "[Pa]) or 'poisson_ratio' (real in (-1, 0.5])"}},
      {"thick_stem.xml",
       5,
       {"attribute 'diameter' = '0.3' is not less than 'length' = '0.25'",
        "allowed: diameter < length"}},
      {"tolerance_dynamic.xml",
       4,
       {"<run>: attribute 'tolerance' = '1e-10' is not allowed with mode=\"dynamic\"",
        "allowed: 'tolerance' only with mode=\"static\""}},
      {"buoyancy_without_gravity.xml",
       4,
       {"<buoyancy>: requires a <gravity> element in <kelp>, which is missing"}},
      {"velocity_not_perpendicular.xml",
       7,
       {"<initial_velocity> in <stem name=\"s1\">: attribute 'direction' = '1 0 1' is not "
        "perpendicular to the <stem> 'direction' = '1 0 0' (line 5)"}},
      {"missing_run.xml",
       3,
       {"<kelp name=\"bad\">: missing required element <run> (required, exactly once)"}},
      {"no_stem.xml",
       3,
       {"<kelp name=\"bad\">: missing required element; allowed: at least one of <stem>, <canopy>, "
        "<fluid> inside <kelp> (the scene)"}},
      {"canopy_overlap.xml",
       5,
       {"<canopy name=\"c0\">: attribute 'spacing' = '0.005' m is not larger than the stem "
        "diameter 0.01 m (<stem> at line 6): neighbouring stems would overlap; allowed: "
        "spacing > 0.01 m"}},
      {"canopy_random_too_dense.xml",
       6,
       {"<canopy name=\"c0\">: arrangement 'random' placed ",
        "of the 2250 stems asked (attribute 'density' = '9000' 1/m^2",
        "fit at most 11550 per m^2 (hexagonal packing)",
        "allowed: a lower density, a smaller min_gap or a larger region"}},
      {"canopy_name_collision.xml",
       7,
       {"<canopy name=\"c0\">: its generated stem 'c0_001' has the name of <stem "
        "name=\"c0_001\"> at line 5; allowed: stem names unique"}},
      {"output_interval_too_long.xml",
       4,
       {"<run>: attribute 'output_interval' = '2' is not at most 'end_time' = '1'",
        "allowed: output_interval <= end_time"}},
      {"bad_stem_name.xml",
       5,
       {"attribute 'name' = 'my stem' is not a valid name",
        "allowed: name of letters, digits, '_' and '-'"}},
      {"rtol_too_large.xml",
       4,
       {"<solver>: attribute 'rtol' = '0.1' is out of range; allowed: real in (0, 0.01]"}},
      {"negative_line_load.xml",
       7,
       {"<line_load> in <stem name=\"s1\">: attribute 'q' = '-0.002' is out of range; allowed: "
        "real >= 0 [N/m]"}},
      {"text_content.xml", 5, {"<kelp name=\"bad\">: unexpected text 'hello'"}},
      // Characters tinyxml2 would decode into a value cut short (segments="4&#0;0" read as 4).
      {"nul_char_ref.xml",
       6,
       {"attribute 'segments' of <stem>: character reference '&#0;' to the NUL character",
        "allowed: references to characters 1 to 0x10FFFF"}},
      {"nul_hex_char_ref.xml",
       6,
       {"attribute 'segments' of <stem>: character reference '&#x00;' to the NUL character",
        "allowed: references to characters 1 to 0x10FFFF"}},
      {"nul_byte.xml",
       6,
       {"attribute 'segments' of <stem>: a NUL byte (character 0) at byte ",
        "allowed: UTF-8 text without NUL bytes"}},
      {"utf16_no_bom.xml",
       1,
       {"a NUL byte (character 0) at byte 1;", "allowed: UTF-8 text without NUL bytes",
        "UTF-16 without a byte-order mark"}},
      {"utf16_bom.xml",
       0,
       {"the file is UTF-16 encoded (its byte-order mark says so)",
        "allowed: UTF-8 (or ASCII) text"}},
      // tinyxml2's bare error codes, explained.
      {"duplicate_attribute.xml",
       0,
       {"XML syntax error at line 7: attribute 'segments' is given twice in <stem> (first at "
        "line 6)",
        "allowed: each attribute at most once per element", "XML_ERROR_PARSING_ATTRIBUTE"}},
      {"unquoted_attribute.xml",
       0,
       {"XML syntax error at line 5: malformed attribute (a value without quotes",
        "allowed: name=\"value\""}},
      {"mismatched_end_tag.xml",
       0,
       {"XML syntax error at line 3: an end tag that does not match the element open there",
        "XML_ERROR_MISMATCHED_ELEMENT"}},
      {"unclosed_comment.xml", 0, {"a comment '<!--' not closed by '-->'"}},
      {"nesting_too_deep.xml",
       0,
       {"XML syntax error at line 4: elements nested more than 100 deep; allowed: the nesting of "
        "docs/FORMAT.md",
        "XML_ELEMENT_DEPTH_EXCEEDED"}},
      {"empty_file.xml", 0, {"empty case file; expected a <kelp> root element"}},
      // Huge names and values are quoted cut short; no "did you mean" search on them.
      {"long_value.xml",
       5,
       {"attribute 'length' = '" + std::string(60, '1') +
        "... (100000 bytes)' is not a finite "
        "number; allowed: real > 0 [m]"}},
      {"long_attribute_name.xml",
       6,
       {"unknown attribute 'segmnetssegmnets", "... (100000 bytes)' (allowed: name, length,"}},
      {"long_element_name.xml",
       5,
       {"unknown element <stmestme", "... (100000 bytes)> (allowed in <kelp>: gravity,"}},
      {"long_word.xml",
       6,
       {"attribute 'joints' = 'henkyhenky",
        "... (100000 bytes)' is not a known option; allowed: "
        "one of: hencky, segment_ends"}},
      {"long_stem_name.xml",
       6,
       {"<stem name=\"" + std::string(60, 's') +
        "... (100000 bytes)\">: attribute 'segments' = "
        "'0' is out of range; allowed: integer in [1, 10000]"}},
      // Extreme numbers: the attribute that causes them, as a case error.
      {"huge_length.xml",
       5,
       {"<stem name=\"s1\">: attribute 'length' = '1e308' gives a segment length length/segments "
        "of 5e306 m,",
        "outside [1e-200, 1e200]; allowed: values whose segment length, section, mass, "
        "stiffness and inertia lie in [1e-200, 1e200] (SI units)"}},
      {"denormal_diameter.xml",
       5,
       {"attribute 'diameter' = '1e-320' is a denormal number (0 < |value| < "
        "2.2250738585072014e-308, below the smallest normal double); allowed: real > 0 [m]"}},
      {"tiny_diameter.xml",
       5,
       {"attribute 'diameter' = '1e-60' gives a section second moment of ",
        "outside [1e-200, 1e200]"}},
      {"denormal_vector.xml",
       6,
       {"attribute 'base' = '1e-310 0 0' has component 1 '1e-310' that is a denormal number",
        "allowed: vector \"x y z\" [m]"}},
      {"vector_many_components.xml",
       6,
       {"attribute 'base' = '0 0 0 0 0 0",
        "... (199999 bytes)' has 100000 components (3 "
        "needed); allowed: vector \"x y z\" [m]"}},
      {"segments_overflow.xml",
       6,
       {"attribute 'segments' = '99999999999999999999999' is out of range; allowed: integer in "
        "[1, 10000]"}},
      // Output frames are bounded.
      {"output_interval_tiny.xml",
       4,
       {"<run>: attribute 'output_interval' = '1e-300' s gives 1e300 output frames over "
        "end_time = 1 s, more than the limit of 1000000; allowed: output_interval >= end_time / "
        "1000000 = 1e-6 s"}},
      {"end_time_huge.xml",
       4,
       {"<run>: attribute 'output_interval' = '0.1' s gives 1e301 output frames over end_time "
        "= 1e300 s, more than the limit of 1000000"}},
      {"fluid_output_interval_tiny.xml",
       10,
       {"<output> in <fluid>: attribute 'interval' = '1e-300' s gives 1e300 output frames",
        "allowed: interval >= end_time / 1000000 = 1e-6 s"}},
      // Fluid leaving the domain: the outflow option and its limit.
      {"outflow_bad_word.xml",
       7,
       {"<domain> in <fluid>: attribute 'outflow' = 'delete' is not a known option; allowed: "
        "one of: stop, remove"}},
      {"max_removed_without_remove.xml",
       7,
       {"attribute 'max_removed_fraction' = '0.1' is not allowed with outflow=\"stop\"; "
        "allowed: 'max_removed_fraction' only with outflow=\"remove\""}},
      {"max_removed_out_of_range.xml",
       7,
       {"attribute 'max_removed_fraction' = '1.5' is out of range; allowed: real in (0, 1]"}},
      {"fluid_dp_denormal.xml",
       6,
       {"<fluid>: attribute 'dp' = '1e-310' is a denormal number", "allowed: real > 0 [m]"}},
      // A coupled stem must lie inside the fluid's domain.
      {"stem_outside_domain.xml",
       7,
       {"<stem name=\"stem\">: attribute 'base' = '0.5 0 0' puts the coupled stem's base at x = "
        "0.5 m (envelope radius 0.01 m), outside the fluid <domain> (line 11) x from -0.08 to "
        "0.08 m; allowed: a stem whose base, tip and envelope lie inside the domain"}},
      {"stem_longer_than_domain.xml",
       6,
       {"<stem name=\"stem\">: attribute 'length' = '0.6' puts the coupled stem's tip at z = "
        "0.6 m",
        "outside the fluid <domain> (line 11) z from -0.04 to 0.565 m"}},
  };
  return cases;
}

}  // namespace

class CasefileErrorCorpus : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(CasefileErrorCorpus, MessageNamesFileLineAndProblem) {
  const ErrorCase& c = GetParam();
  const std::string path = std::string(KELP_XML_ERRORS_DIR) + "/" + c.file;
  const std::string msg = error_of(path);
  const std::string where = c.line > 0 ? path + ":" + std::to_string(c.line) + ": " : path + ": ";
  EXPECT_EQ(msg.rfind(where, 0), 0u) << "expected prefix '" << where << "' in\n  " << msg;
  for (const std::string& f : c.fragments) {
    EXPECT_NE(msg.find(f), std::string::npos) << "missing '" << f << "' in\n  " << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, CasefileErrorCorpus, ::testing::ValuesIn(corpus()),
                         [](const ::testing::TestParamInfo<ErrorCase>& param_info) {
                           std::string n = param_info.param.file;
                           n = n.substr(0, n.find('.'));
                           for (char& ch : n) {
                             if (ch == '-')
                               ch = '_';
                           }
                           return n;
                         });

namespace {

const char* kValid = R"(<kelp name="inline">
  <run mode="dynamic" end_time="1" output_interval="0.1"/>
  <stem name="s1" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" base="0 0 0" direction="1 0 0"/>
</kelp>
)";

std::string with(const std::string& from, const std::string& to) {
  std::string xml = kValid;
  const std::size_t at = xml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  xml.replace(at, from.size(), to);
  return xml;
}

}  // namespace

TEST(CasefileErrors, MissingFile) {
  const std::string msg = error_of("/nonexistent/dir/case.xml");
  EXPECT_EQ(msg, "/nonexistent/dir/case.xml: cannot open case file: No such file or directory");
}

TEST(CasefileErrors, DirectoryInsteadOfFile) {
  EXPECT_NE(error_of(KELP_XML_ERRORS_DIR).find("is a directory"), std::string::npos);
}

TEST(CasefileErrors, EmptyDocument) {
  EXPECT_EQ(string_error("  \n"), "inline.xml: empty case file; expected a <kelp> root element");
}

TEST(CasefileErrors, SyntaxErrorCarriesTinyxmlLine) {
  const std::string msg = string_error("<kelp name=\"x\">\n\n  <run mode=\"static\"\n</kelp>\n");
  EXPECT_EQ(msg.rfind("inline.xml: XML syntax error at line ", 0), 0u) << msg;
}

TEST(CasefileErrors, SecondTopLevelElement) {
  const std::string msg = string_error(std::string(kValid) + "<kelp name=\"again\"/>\n");
  EXPECT_NE(msg.find("inline.xml:6: second top-level element <kelp>"), std::string::npos) << msg;
}

TEST(CasefileErrors, RootNameRequiredAndChecked) {
  EXPECT_NE(string_error(with("<kelp name=\"inline\">", "<kelp>"))
                .find("inline.xml:1: <kelp>: missing required attribute 'name'"),
            std::string::npos);
  EXPECT_NE(string_error(with("name=\"inline\"", "name=\"a/b\""))
                .find("inline.xml:1: <kelp name=\"a/b\">: attribute 'name' = 'a/b' is not a "
                      "valid name"),
            std::string::npos);
}

TEST(CasefileErrors, IntegerGivenExponentOrOverflow) {
  EXPECT_NE(string_error(with("segments=\"20\"", "segments=\"1e3\"")).find("is not an integer"),
            std::string::npos);
  EXPECT_NE(string_error(with("segments=\"20\"", "segments=\"99999999999999999999999\""))
                .find("is out of range; allowed: integer in [1, 10000]"),
            std::string::npos);
  EXPECT_NE(string_error(with("segments=\"20\"", "segments=\"\"")).find("'segments' = '' is empty"),
            std::string::npos);
}

TEST(CasefileErrors, NonFiniteAndHexNumbers) {
  EXPECT_NE(string_error(with("length=\"0.25\"", "length=\"inf\"")).find("is not a finite number"),
            std::string::npos);
  EXPECT_NE(string_error(with("length=\"0.25\"", "length=\"0x1p-2\"")).find("is not a number"),
            std::string::npos);
  EXPECT_NE(string_error(with("base=\"0 0 0\"", "base=\"0 0 1e999\""))
                .find("has component 3 '1e999' that is not a finite number"),
            std::string::npos);
  EXPECT_NE(string_error(with("base=\"0 0 0\"", "base=\"0 0 0 0\"")).find("has 4 components"),
            std::string::npos);
}

TEST(CasefileErrors, PoissonRatioRange) {
  const std::string msg = string_error(with("poisson_ratio=\"0.5\"", "poisson_ratio=\"0.6\""));
  EXPECT_NE(msg.find("inline.xml:3: <stem name=\"s1\">: attribute 'poisson_ratio' = '0.6' is out "
                     "of range; allowed: real in (-1, 0.5]"),
            std::string::npos)
      << msg;
  EXPECT_NE(
      string_error(with("poisson_ratio=\"0.5\"", "poisson_ratio=\"-1\"")).find("out of range"),
      std::string::npos);
}

TEST(CasefileErrors, UnknownElementInsideStemAndMisplacedElement) {
  std::string msg = string_error(with("direction=\"1 0 0\"/>",
                                      "direction=\"1 0 0\">\n"
                                      "    <tip_lod force=\"0 0 1\"/>\n"
                                      "  </stem>"));
  EXPECT_NE(msg.find("inline.xml:5: <stem name=\"s1\">: unknown element <tip_lod>; did you mean "
                     "<tip_load>?"),
            std::string::npos)
      << msg;
  EXPECT_EQ(msg.find("multibody-only"), std::string::npos) << msg;
  msg = string_error(with("<run", "<line_load q=\"1\"/>\n  <run"));
  EXPECT_NE(msg.find("inline.xml:2: <kelp name=\"inline\">: element <line_load> is not allowed in "
                     "<kelp>; it belongs in <stem>"),
            std::string::npos)
      << msg;
}

TEST(CasefileErrors, SphWordsPointToTheFluidElement) {
  const std::string sph = string_error(with("<run", "<sph/>\n  <run"));
  EXPECT_NE(sph.find("unknown element <sph>"), std::string::npos) << sph;
  EXPECT_NE(sph.find("an SPH fluid scene is described by <fluid>"), std::string::npos) << sph;
  // <wavemaker> exists, under <fluid>.
  const std::string wm = string_error(with("<run", "<wavemaker/>\n  <run"));
  EXPECT_NE(wm.find("element <wavemaker> is not allowed in <kelp>; it belongs in <fluid>"),
            std::string::npos)
      << wm;
  // <fluid> exists: an empty one names its first missing attribute.
  const std::string msg = string_error(with("<run", "<fluid/>\n  <run"));
  EXPECT_NE(msg.find("inline.xml:2: <fluid>: missing required attribute 'dimension'"),
            std::string::npos)
      << msg;
}

TEST(CasefileErrors, CaseOfNamesMatters) {
  const std::string msg = string_error(with("<stem ", "<Stem "));
  EXPECT_NE(msg.find("unknown element <Stem>; did you mean <stem>?"), std::string::npos) << msg;
}

TEST(CasefileErrors, MissingRequiredChildOfInitialVelocity) {
  const std::string msg = string_error(
      with("direction=\"1 0 0\"/>",
           "direction=\"1 0 0\">\n    <initial_velocity shape=\"first_mode\" direction=\"0 1 0\"/>"
           "\n  </stem>"));
  EXPECT_NE(msg.find("inline.xml:5: <initial_velocity> in <stem name=\"s1\">: missing required "
                     "attribute 'tip_speed' [m/s]; allowed: real [m/s]"),
            std::string::npos)
      << msg;
}

// Never a crash and never a non-CaseError exception: every prefix of a full case, and the case
// with any one character deleted, either parses or fails with a CaseError.
TEST(CasefileErrors, MutatedInputsOnlyEverThrowCaseError) {
  const std::string full = R"(<kelp name="m">
  <gravity acceleration="0 0 -9.81"/>
  <buoyancy fluid_density="1000"/>
  <solver rtol="1e-8" max_order="3"/>
  <run mode="static" end_time="1" output_interval="0.1" tolerance="1e-9"/>
  <stem name="a" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" base="0 0 0" direction="1 0 0">
    <line_load q="0.002" direction="0 0 -1"/>
    <tip_load force="0 0 -0.001"/>
    <initial_velocity shape="first_mode" tip_speed="0.01" direction="0 0 1"/>
  </stem>
</kelp>
)";
  ASSERT_NO_THROW(kc::parse_case_string(full, "m.xml"));
  int errors = 0;
  for (std::size_t i = 0; i < full.size(); ++i) {
    for (const std::string& xml : {full.substr(0, i), full.substr(0, i) + full.substr(i + 1)}) {
      try {
        kc::parse_case_string(xml, "m.xml", {"stem.segments=3"});
      } catch (const kc::CaseError& e) {
        ++errors;
        EXPECT_EQ(std::string(e.what()).rfind("m.xml", 0), 0u) << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << "non-CaseError exception '" << e.what() << "' for\n" << xml;
      }
    }
  }
  EXPECT_GT(errors, static_cast<int>(full.size()));
}

TEST(CasefileErrors, CheckpointIntervalsArePositiveTimes) {
  const std::string msg = string_error(
      with("output_interval=\"0.1\"", "output_interval=\"0.1\" checkpoint_interval=\"0\""));
  EXPECT_NE(msg.find("inline.xml:2: <run>: attribute 'checkpoint_interval' = '0' is out of "
                     "range; allowed: real > 0"),
            std::string::npos)
      << msg;
  const std::string wall = string_error(kValid, {"run.checkpoint_wall_interval=-5"});
  EXPECT_NE(wall.find("'checkpoint_wall_interval' = '-5'"), std::string::npos) << wall;
}
