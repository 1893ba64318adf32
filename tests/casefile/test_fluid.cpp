// The <fluid> scene in the case file: a valid scene maps onto sph::FluidSceneSpec with the
// solver's defaults, --set reaches nested and named fluid elements, and malformed scenes fail
// with messages that name the file, the line, the element, the attribute and what is allowed.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "case_text.hpp"
#include "casefile/parser.hpp"
#include "sph/model.hpp"

namespace kc = kelp::casefile;

namespace {

// Line numbers below refer to this text (line 1 is "<kelp ...>").
const char* kScene = R"(<kelp name="tank">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="0.5" output_interval="0.05"/>
  <fluid dimension="2" dp="0.01">
    <domain lo="-0.04 0 -0.04" hi="0.44 0 0.4"/>
    <fluid_box name="water" lo="0 0 0" hi="0.4 0 0.2"/>
    <tank lo="0 0 0" hi="0.4 0 0.24"/>
    <gauge name="p1" quantity="pressure" point="0.2 0 0.05"/>
    <gauge name="eta" quantity="elevation" point="0.2 0 0" interval="0.01"/>
  </fluid>
</kelp>
)";

using kc::test::expect_has;

std::string with(const std::string& from, const std::string& to) {
  return kc::test::replaced(kScene, from, to);
}

std::string error_of(const std::string& xml, const std::vector<std::string>& sets = {}) {
  return kc::test::error_of(xml, "scene.xml", sets);
}

TEST(CasefileFluid, ValidSceneMapsOntoTheSpecWithSolverDefaults) {
  const kc::CaseSpec spec = kc::parse_case_string(kScene, "scene.xml");
  ASSERT_TRUE(spec.fluid.has_value());
  EXPECT_TRUE(spec.stems.empty());
  const kelp::sph::FluidSceneSpec& f = *spec.fluid;
  const kelp::sph::FluidOptions<2> defaults;
  EXPECT_EQ(f.dimension, 2);
  EXPECT_EQ(f.dp, 0.01);
  EXPECT_EQ(f.kernel, defaults.kernel);
  EXPECT_EQ(f.coefh, defaults.coefh);
  EXPECT_EQ(f.coefsound, defaults.coefsound);
  EXPECT_FALSE(f.c0.has_value());
  EXPECT_FALSE(f.h_swl.has_value());
  EXPECT_EQ(f.alpha, defaults.alpha);
  EXPECT_EQ(f.delta, defaults.delta);
  EXPECT_EQ(f.diffusion, defaults.diffusion);
  EXPECT_EQ(f.scheme, defaults.scheme);
  EXPECT_EQ(f.cfl, defaults.cfl);
  EXPECT_EQ(f.boundary, defaults.boundary);
  EXPECT_EQ(f.deterministic, defaults.deterministic);
  EXPECT_EQ(f.neighbour_skin, defaults.neighbour_skin);
  EXPECT_EQ(f.gravity, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_EQ(f.domain_line, 5);
  EXPECT_FALSE(f.periodic_x);
  ASSERT_EQ(f.fluid_boxes.size(), 1u);
  EXPECT_EQ(f.fluid_boxes[0].name, "water");
  EXPECT_TRUE(f.fluid_boxes[0].hydrostatic);
  EXPECT_EQ(f.fluid_boxes[0].line, 6);
  ASSERT_EQ(f.tanks.size(), 1u);
  EXPECT_EQ(f.tanks[0].layers, 3);
  ASSERT_EQ(f.gauges.size(), 2u);
  EXPECT_EQ(f.gauges[1].quantity, kelp::sph::GaugeQuantity::Elevation);
  EXPECT_EQ(f.gauges[1].interval, 0.01);
  EXPECT_EQ(f.gauges[0].interval, 0.0);
  EXPECT_FALSE(f.output.interval.has_value());
  EXPECT_TRUE(f.output.boundary_particles);
}

TEST(CasefileFluid, WordsAndSetOverridesReachTheSpec) {
  const kc::CaseSpec spec = kc::parse_case_string(
      with("<fluid dimension=\"2\" dp=\"0.01\">",
           "<fluid dimension=\"2\" dp=\"0.01\" kernel=\"cubic_spline\" scheme=\"verlet\" "
           "viscosity=\"laminar\" nu=\"2e-6\" diffusion=\"molteni\" c0=\"30\" "
           "deterministic=\"true\">"),
      "scene.xml",
      {"fluid.dp=0.005", "fluid.gauge[eta].interval=0.02", "fluid.fluid_box[water].velocity=1 0 0",
       "fluid.domain.periodic=x", "fluid.output.interval=0.1", "fluid.output.particles=fluid"});
  const kelp::sph::FluidSceneSpec& f = *spec.fluid;
  EXPECT_EQ(f.kernel, kelp::sph::Kernel::CubicSpline);
  EXPECT_EQ(f.scheme, kelp::sph::TimeScheme::Verlet);
  EXPECT_EQ(f.viscosity, kelp::sph::Viscosity::Laminar);
  EXPECT_EQ(f.nu, 2e-6);
  EXPECT_EQ(f.diffusion, kelp::sph::DensityDiffusion::Molteni);
  EXPECT_EQ(*f.c0, 30.0);
  EXPECT_TRUE(f.deterministic);
  EXPECT_EQ(f.dp, 0.005);
  EXPECT_EQ(f.gauges[1].interval, 0.02);
  EXPECT_EQ(f.fluid_boxes[0].velocity, Eigen::Vector3d(1, 0, 0));
  EXPECT_TRUE(f.periodic_x);
  EXPECT_EQ(*f.output.interval, 0.1);
  EXPECT_FALSE(f.output.boundary_particles);
}

TEST(CasefileFluid, ErrorsNameLineElementAttributeAndWhatIsAllowed) {
  expect_has(error_of(with("dp=\"0.01\">", "dp=\"0.01\" kernel=\"wendlnd\">")),
             "scene.xml:4: <fluid>: attribute 'kernel' = 'wendlnd' is not a known option (did "
             "you mean 'wendland'?); allowed: one of: wendland, cubic_spline");
  expect_has(error_of(with("dp=\"0.01\">", "dp=\"-0.01\">")),
             "scene.xml:4: <fluid>: attribute 'dp' = '-0.01' is out of range; allowed: real > 0 "
             "[m]");
  expect_has(error_of(with("dp=\"0.01\">", "dp=\"0.01\" c0=\"30\" coefsound=\"10\">")),
             "scene.xml:4: <fluid>: attributes 'c0' = '30' and 'coefsound' = '10' are both "
             "given; allowed: at most one of 'c0' or 'coefsound'");
  expect_has(error_of(with("dp=\"0.01\">", "dp=\"0.01\" viscosity=\"laminar\" alpha=\"0.1\">")),
             "attribute 'alpha' = '0.1' is not allowed with viscosity=\"laminar\"; allowed: "
             "'alpha' only with viscosity=\"artificial\"");
  expect_has(error_of(with("dimension=\"2\"", "dimension=\"4\"")),
             "scene.xml:4: <fluid>: attribute 'dimension' = '4' is out of range; allowed: "
             "integer in [2, 3]");
  expect_has(error_of(with("quantity=\"pressure\"", "quantity=\"presure\"")),
             "scene.xml:8: <gauge name=\"p1\"> in <fluid>: attribute 'quantity' = 'presure' is "
             "not a known option (did you mean 'pressure'?)");
  expect_has(error_of(with("name=\"eta\"", "name=\"p1\"")),
             "scene.xml:9: <gauge name=\"p1\"> in <fluid>: attribute 'name' = 'p1' is already "
             "used by the <gauge> at line 8");
  expect_has(error_of(with("<fluid_box", "<fluid_bx")),
             "scene.xml:6: <fluid>: unknown element <fluid_bx>; did you mean <fluid_box>?");
  expect_has(error_of(with("    <domain lo=\"-0.04 0 -0.04\" hi=\"0.44 0 0.4\"/>\n", "")),
             "scene.xml:4: <fluid>: missing required element <domain> (required, exactly once)");
  expect_has(error_of(with("    <fluid_box name=\"water\" lo=\"0 0 0\" hi=\"0.4 0 0.2\"/>\n", "")),
             "scene.xml:4: <fluid>: missing required element; allowed: at least one of "
             "<fluid_box>, <wave_window> inside <fluid> (the water)");
  expect_has(error_of(with("mode=\"dynamic\"", "mode=\"static\"")),
             "scene.xml:3: <run>: attribute 'mode' = 'static' is not possible with a <fluid> "
             "scene (line 4); allowed: mode=\"dynamic\"");
  expect_has(error_of(with("<domain lo", "<domain periodic=\"z\" lo")),
             "attribute 'periodic' = 'z' is not a known option; allowed: one of: none, x, y, xy");
  // --set errors name the key.
  expect_has(error_of(kScene, {"fluid.gauge[p2].interval=1"}),
             "scene.xml: --set fluid.gauge[p2].interval=1: no <gauge> named 'p2'; did you mean "
             "'p1'?");
  expect_has(error_of(kScene, {"fluid.dp=0"}),
             "scene.xml:4: <fluid>: attribute 'dp' = '0' (from --set fluid.dp=0) is out of range");
}

TEST(CasefileFluid, TwoDimensionalVectorsLieInTheXZPlane) {
  expect_has(error_of(with("hi=\"0.4 0 0.2\"", "hi=\"0.4 0.1 0.2\"")),
             "scene.xml:6: <fluid_box name=\"water\"> in <fluid>: attribute 'hi' = '0.4 0.1 0.2' "
             "has y = 0.1; a 2D fluid scene (dimension=\"2\") lies in the x-z plane; allowed: "
             "\"x 0 z\"");
  expect_has(error_of(with("acceleration=\"0 0 -9.81\"", "acceleration=\"0 -9.81 0\"")),
             "scene.xml:2: <gravity>: attribute 'acceleration' = '0 -9.81 0' has y = -9.81");
  // The same vectors are fine in 3D.
  EXPECT_EQ(
      error_of(with("dimension=\"2\"", "dimension=\"3\""), {"fluid.fluid_box.hi=0.4 0.1 0.2"}),
      "(no error)");
}

TEST(CasefileFluid, StemOnlyElementsNeedStems) {
  expect_has(error_of(with("<run", "<solver rtol=\"1e-6\"/>\n  <run")),
             "scene.xml:3: <solver>: requires a <stem> or <canopy> element in <kelp>, which is "
             "missing (it integrates stems)");
  expect_has(error_of(with("<run", "<buoyancy/>\n  <run")),
             "requires a <stem> or <canopy> element in <kelp>, which is missing (it acts on "
             "stems)");
}

}  // namespace
