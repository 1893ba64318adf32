// The wave window in the case file (<wave_window>): a valid window maps onto the scene spec;
// every bad value fails with a message that names the file, the line, the element, the
// attribute or value and what is allowed; a breaking wave warns.
#include <string>

#include <gtest/gtest.h>

#include "case_text.hpp"
#include "casefile/parser.hpp"
#include "sph/scene.hpp"

namespace kc = kelp::casefile;
namespace ks = kelp::sph;

namespace {

// The reference wave in a 0.5 m window between pistons at dp = 0.025 m. Line numbers below
// refer to this text (line 1 is "<kelp ...>"; <wave_window> is on line 7).
const char* kWindow = R"(<kelp name="window">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="0.5" output_interval="0.05"/>
  <fluid dimension="2" dp="0.025" h_swl="0.35" coefsound="10">
    <domain lo="-0.55 0 -0.1" hi="0.55 0 0.7"/>
    <tank name="window" lo="-0.45 0 0" hi="0.45 0 0.55" layers="3"/>
    <wave_window height="0.09" period="1.4" zone="0.15" start="-0.25" end="0.25"/>
  </fluid>
</kelp>
)";

// The same window in 3D, 0.325 m wide (6 h = 0.312 m at dp = 0.025 m), periodic in y.
const char* kWindow3d = R"(<kelp name="window3d">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="0.5" output_interval="0.05"/>
  <fluid dimension="3" dp="0.025" h_swl="0.35" coefsound="10" coefh="1.2">
    <domain lo="-0.55 0 -0.1" hi="0.55 0.325 0.7" periodic="y"/>
    <tank name="window" lo="-0.45 0 0" hi="0.45 0.325 0.55" layers="3"/>
    <wave_window height="0.09" period="1.4" zone="0.15" start="-0.25" end="0.25"/>
  </fluid>
</kelp>
)";

using kc::test::expect_has;

std::string with(const std::string& from, const std::string& to, const char* xml = kWindow) {
  return kc::test::replaced(xml, from, to);
}

template <int D>
std::string scene_error(const std::string& xml) {
  const kc::CaseSpec spec = kc::parse_case_string(xml, "window.xml");
  try {
    ks::build_scene<D>(*spec.fluid);
  } catch (const ks::SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CasefileWaveWindow, ValidWindowMapsOntoTheSpec) {
  const kc::CaseSpec spec = kc::parse_case_string(kWindow, "window.xml");
  ASSERT_TRUE(spec.fluid->wave_window.has_value());
  const ks::WaveWindowSceneSpec& w = *spec.fluid->wave_window;
  EXPECT_EQ(w.order, ks::WindowWaveOrder::Second);
  EXPECT_EQ(w.height, 0.09);
  EXPECT_EQ(w.period, 1.4);
  EXPECT_FALSE(w.depth.has_value());
  EXPECT_EQ(w.zone, 0.15);
  EXPECT_EQ(w.rate, ks::RelaxationZonesSpec{}.rate);
  EXPECT_EQ(w.ends, ks::WindowEnds::Pistons);
  EXPECT_EQ(w.relax, ks::WindowRelaxation::Velocity);
  EXPECT_EQ(*w.start, -0.25);
  EXPECT_EQ(*w.end, 0.25);
  EXPECT_EQ(w.line, 7);
  const ks::Scene<2> scene = ks::build_scene<2>(*spec.fluid);
  ASSERT_TRUE(scene.relaxation_zones.has_value());
  EXPECT_EQ(scene.relaxation_zones->zone, 0.15);
  EXPECT_EQ(scene.window_pistons.size(), 2u);
  EXPECT_TRUE(scene.wave_warnings.empty());
  const kc::CaseSpec linear =
      kc::parse_case_string(with("<wave_window ", "<wave_window order=\"1\" "), "window.xml");
  EXPECT_EQ(linear.fluid->wave_window->order, ks::WindowWaveOrder::Linear);
  EXPECT_EQ(ks::build_scene<3>(*kc::parse_case_string(kWindow3d, "w.xml").fluid).parts.size(),
            4u);  // tank, two pistons, the window's fluid
}

TEST(CasefileWaveWindow, SchemaErrorsNameAttributeAndAllowed) {
  std::string e = kc::test::error_of(with("zone=\"0.15\"", "zone=\"-0.1\""), "window.xml");
  expect_has(e, "window.xml:7");
  expect_has(e, "<wave_window>");
  expect_has(e, "zone");
  e = kc::test::error_of(with("<wave_window ", "<wave_window ends=\"open\" "), "window.xml");
  expect_has(e, "ends");
  expect_has(e, "pistons");
  expect_has(e, "periodic");
  e = kc::test::error_of(with("height=\"0.09\" ", ""), "window.xml");
  expect_has(e, "height");
}

TEST(CasefileWaveWindow, WindowShorterThanItsZonesIsRefused) {
  const std::string e = scene_error<2>(with("zone=\"0.15\"", "zone=\"0.25\""));
  expect_has(e, "window.xml:7: <wave_window>");
  expect_has(e, "attribute 'zone' = 0.25 m");
  expect_has(e, "fluid length 0.5 m");
  expect_has(e, "allowed: zone < 0.25 m");
}

TEST(CasefileWaveWindow, PistonsWithoutRoomOrOffTheLatticeAreRefused) {
  std::string e = scene_error<2>(with("start=\"-0.25\"", "start=\"-0.4\""));
  expect_has(e, "attribute 'start' = -0.4 m");
  expect_has(e, "beyond the inner wall of the <tank> at line 6 at -0.45 m");
  expect_has(e, "allowed: start >= ");
  e = scene_error<2>(with("end=\"0.25\"", "end=\"0.26\""));
  expect_has(e, "attribute 'end' = 0.26 m is not a whole number of dp = 0.025 m");
  e = scene_error<2>(with("coefsound=\"10\"", "coefsound=\"10\" boundary=\"mdbc\""));
  expect_has(e, "ends=\"pistons\" with boundary=\"mdbc\"");
  expect_has(e, "allowed: boundary=\"dbc\"");
}

TEST(CasefileWaveWindow, EndsMustMatchTheDomain) {
  // walls: no start / end, and a domain closed in x.
  std::string e = kc::test::error_of(
      with("start=\"-0.25\" end=\"0.25\"", "ends=\"walls\" start=\"-0.25\""), "window.xml");
  expect_has(e, "window.xml:7: <wave_window>");
  expect_has(e, "'start' = '-0.25' is not allowed with ends=\"walls\"");
  // periodic: a periodic domain, the tank spanning it, a whole number of wavelengths.
  e = scene_error<2>(with("start=\"-0.25\" end=\"0.25\"", "ends=\"periodic\""));
  expect_has(e, "ends=\"periodic\" but the <domain> (line 5) is not periodic in x");
  const std::string periodic =
      kc::test::replaced(with("start=\"-0.25\" end=\"0.25\"", "ends=\"periodic\""),
                         "<domain lo=\"-0.55 0 -0.1\" hi=\"0.55 0 0.7\"/>",
                         "<domain lo=\"-0.45 0 -0.1\" hi=\"0.45 0 0.7\" periodic=\"x\"/>");
  e = scene_error<2>(periodic);
  expect_has(e, "is not a whole number of wavelengths (lambda = 2.282");
  e = scene_error<2>(kc::test::replaced(with("start=\"-0.25\" end=\"0.25\"", "ends=\"walls\""),
                                        "hi=\"0.55 0 0.7\"/>",
                                        "hi=\"0.55 0 0.7\" periodic=\"x\"/>"));
  expect_has(e, "ends=\"walls\" but the <domain> (line 5) is periodic in x");
}

TEST(CasefileWaveWindow, ThreeDimensionalWindowNeedsPeriodicSidesAndWidth) {
  std::string e = scene_error<3>(
      with("hi=\"0.55 0.325 0.7\" periodic=\"y\"", "hi=\"0.55 0.325 0.7\"", kWindow3d));
  expect_has(e, "is not periodic in y; allowed: periodic=\"y\" or \"xy\"");
  e = scene_error<3>(
      kc::test::replaced(with("hi=\"0.55 0.325 0.7\"", "hi=\"0.55 0.3 0.7\"", kWindow3d),
                         "hi=\"0.45 0.325 0.55\"", "hi=\"0.45 0.3 0.55\""));
  expect_has(e, "window.xml:7: <wave_window>: the window's width");
  expect_has(e, "is 0.3 m, under 6 h = 0.31176");
  expect_has(e, "allowed: width >= 0.31176");
}

TEST(CasefileWaveWindow, OtherWaterOrPaddlesOrCrestAboveTheWallsAreRefused) {
  std::string e = scene_error<2>(
      with("<wave_window ", "<fluid_box lo=\"-0.2 0 0\" hi=\"0.2 0 0.1\"/>\n    <wave_window "));
  expect_has(e, "no <fluid_box> with a <wave_window>");
  e = scene_error<2>(with("hi=\"0.45 0 0.55\"", "hi=\"0.45 0 0.375\""));
  expect_has(e, "the wave's crest reaches z = ");
  e = scene_error<2>(with("<tank name=\"window\"",
                          "<tank name=\"other\" lo=\"0.5 0 0\" hi=\"0.525 0 0.1\"/>\n"
                          "    <tank name=\"window\""));
  expect_has(e, "exactly one <tank>");
  e = scene_error<2>(with(" h_swl=\"0.35\"", ""));
  expect_has(e, "missing attribute 'depth'");
}

TEST(CasefileWaveWindow, BreakingWaveWarns) {
  // H 0.3 m in h 0.35 m, T 1.4 s: H/L 0.16 beyond Miche's 0.107; a tank tall enough for its
  // crest.
  const kc::CaseSpec tall = kc::parse_case_string(
      kc::test::replaced(
          kc::test::replaced(kc::test::replaced(with("height=\"0.09\"", "height=\"0.3\""),
                                                "start=\"-0.25\" end=\"0.25\"", "ends=\"walls\""),
                             "hi=\"0.45 0 0.55\"", "hi=\"0.45 0 0.9\""),
          "hi=\"0.55 0 0.7\"", "hi=\"0.55 0 1.1\""),
      "window.xml");
  const ks::Scene<2> scene = ks::build_scene<2>(*tall.fluid);
  ASSERT_FALSE(scene.wave_warnings.empty());
}

// source="record": the Stokes attributes are refused, the record is required, and the words
// and rules name what is allowed.
TEST(CasefileWaveWindow, RecordSourceTakesItsOwnAttributes) {
  const std::string record =
      with("height=\"0.09\" period=\"1.4\"", "source=\"record\" record=\"coarse/fine.h5\"");
  const kc::CaseSpec spec = kc::parse_case_string(record, "cases/window.xml");
  ASSERT_TRUE(spec.fluid->wave_window);
  EXPECT_EQ(spec.fluid->wave_window->source, ks::WindowSource::Record);
  EXPECT_EQ(spec.fluid->wave_window->record_path, "cases/coarse/fine.h5");
  EXPECT_EQ(spec.fluid->wave_window->record_start, 0.0);
  EXPECT_FALSE(spec.fluid->wave_window->piston_cutoff);
  std::string e = kc::test::error_of(
      with("height=\"0.09\" period=\"1.4\"", "source=\"record\""), "window.xml");
  expect_has(e, "window.xml:7: <wave_window> in <fluid>: missing attribute 'record'");
  expect_has(e, "'record' required with source=\"record\"");
  e = kc::test::error_of(with("<wave_window ", "<wave_window source=\"record\" record=\"r.h5\" "),
                         "window.xml");
  expect_has(e, "window.xml:7: <wave_window> in <fluid>: attribute 'height' = '0.09' is not "
                "allowed with "
                "source=\"record\"");
  e = kc::test::error_of(with("period=\"1.4\"", "period=\"1.4\" record_start=\"1\""),
                         "window.xml");
  expect_has(e, "'record_start' = '1' is not allowed with source=\"stokes\"");
  e = kc::test::error_of(with("period=\"1.4\" ", ""), "window.xml");
  expect_has(e, "missing attribute 'period'");
  expect_has(e, "required with source=\"stokes\"");
  e = kc::test::error_of(with("<wave_window ", "<wave_window source=\"tide\" "), "window.xml");
  expect_has(e, "stokes");
  expect_has(e, "record");
}

// <nesting_record>: its attributes and rules.
TEST(CasefileWaveWindow, NestingRecordMapsOntoTheSpecAndChecksItsRange) {
  const std::string xml =
      with("</fluid>",
           "  <nesting_record name=\"fine\" start=\"-0.2\" end=\"0.2\" spacing=\"0.01\" "
           "interval=\"0.01\"/>\n  </fluid>");
  const kc::CaseSpec spec = kc::parse_case_string(xml, "window.xml");
  ASSERT_EQ(spec.fluid->nesting_records.size(), 1u);
  const ks::NestingRecordSceneSpec& r = spec.fluid->nesting_records.front();
  EXPECT_EQ(r.name, "fine");
  EXPECT_EQ(r.start, -0.2);
  EXPECT_EQ(r.end, 0.2);
  EXPECT_EQ(r.spacing, 0.01);
  EXPECT_EQ(r.interval, 0.01);
  EXPECT_EQ(r.line, 8);
  std::string e = kc::test::error_of(kc::test::replaced(xml, "end=\"0.2\"", "end=\"-0.3\""),
                                     "window.xml");
  expect_has(e, "window.xml:8: <nesting_record name=\"fine\">");
  expect_has(e, "start < end");
  e = kc::test::error_of(kc::test::replaced(xml, "interval=\"0.01\"", "interval=\"0\""),
                         "window.xml");
  expect_has(e, "window.xml:8");
  expect_has(e, "interval");
}

}  // namespace
