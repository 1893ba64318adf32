// Generated canopies: the layout function (casefile/canopy_layout.hpp: exact aligned and
// staggered lattices, random placement with its gap, seed and count, a bounded search) and
// <canopy> in the case file (stems generated into CaseSpec::stems with their names, the
// template's attributes and children; every bad input refused with its file, line, element,
// attribute, value and what is allowed).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "case_text.hpp"
#include "casefile/canopy_layout.hpp"
#include "casefile/parser.hpp"

namespace kc = kelp::casefile;

namespace {

using kc::test::expect_has;
using Arrangement = kc::CanopyArrangement;

kc::CanopyLayoutSpec layout(Arrangement arrangement, double spacing, Eigen::Vector2d hi,
                            double diameter = 0.01) {
  kc::CanopyLayoutSpec s;
  s.lo = Eigen::Vector2d::Zero();
  s.hi = hi;
  s.arrangement = arrangement;
  s.spacing = spacing;
  s.diameter = diameter;
  return s;
}

double least_centre_distance(const std::vector<Eigen::Vector2d>& p) {
  double least = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j)
      least = std::min(least, (p[i] - p[j]).norm());
  }
  return least;
}

TEST(CanopyLayout, AlignedIsTheSquareLatticeCentredInTheRegion) {
  // 1 m x 0.5 m at s = 0.25 m: 4 x 2 stems at the cell centres, row by row from lo.
  const auto p = kc::canopy_positions(layout(Arrangement::Aligned, 0.25, {1.0, 0.5}));
  ASSERT_EQ(p.size(), 8u);
  EXPECT_EQ(kc::canopy_stem_count(layout(Arrangement::Aligned, 0.25, {1.0, 0.5})), 8.0);
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d& q = p[static_cast<std::size_t>(4 * j + i)];
      EXPECT_NEAR(q.x(), 0.125 + 0.25 * i, 1e-15);
      EXPECT_NEAR(q.y(), 0.125 + 0.25 * j, 1e-15);
    }
  }
  // A region that is not a multiple of s: as many as fit, centred (0.9 m: 3 columns at
  // 0.2, 0.45, 0.7 m).
  const auto q = kc::canopy_positions(layout(Arrangement::Aligned, 0.25, {0.9, 0.3}));
  ASSERT_EQ(q.size(), 3u);
  EXPECT_NEAR(q[0].x(), 0.2, 1e-15);
  EXPECT_NEAR(q[2].x(), 0.7, 1e-15);
  EXPECT_NEAR(q[0].y(), 0.15, 1e-15);
  // Narrower than one spacing: one row at the middle.
  const auto r = kc::canopy_positions(layout(Arrangement::Aligned, 0.25, {1.0, 0.1}));
  ASSERT_EQ(r.size(), 4u);
  EXPECT_NEAR(r[3].y(), 0.05, 1e-15);
}

TEST(CanopyLayout, StaggeredShiftsEveryOtherRowByHalfASpacing) {
  // 1 m x 0.75 m at s = 0.25: 3 rows of 4; the pattern's width 3.5 s centred: x0 = 0.0625 m.
  const auto p = kc::canopy_positions(layout(Arrangement::Staggered, 0.25, {1.0, 0.75}));
  ASSERT_EQ(p.size(), 12u);
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d& q = p[static_cast<std::size_t>(4 * j + i)];
      EXPECT_NEAR(q.x(), 0.0625 + (j % 2 == 1 ? 0.125 : 0.0) + 0.25 * i, 1e-15) << i << " " << j;
      EXPECT_NEAR(q.y(), 0.125 + 0.25 * j, 1e-15);
      EXPECT_GE(q.x(), 0.0);
      EXPECT_LE(q.x(), 1.0);
    }
  }
  // Nearest neighbours s apart along a row, sqrt(s^2 + s^2/4) across rows.
  EXPECT_NEAR(least_centre_distance(p), 0.25, 1e-12);
  EXPECT_NEAR((p[4] - p[0]).norm(), std::sqrt(0.25 * 0.25 * 1.25), 1e-12);
  // One row: nothing to shift.
  const auto one = kc::canopy_positions(layout(Arrangement::Staggered, 0.25, {1.0, 0.25}));
  ASSERT_EQ(one.size(), 4u);
  EXPECT_NEAR(one[0].x(), 0.125, 1e-15);
}

TEST(CanopyLayout, RandomKeepsTheGapTheCountAndTheSeed) {
  // 400 stems per m^2 over 0.5 m x 0.4 m: round(80) = 80 stems, D = 1 cm, surfaces >= 1 cm apart.
  kc::CanopyLayoutSpec s = layout(Arrangement::Random, 1.0 / std::sqrt(400.0), {0.5, 0.4});
  s.lo = {1.0, -0.2};
  s.hi = {1.5, 0.2};
  s.min_gap = 0.01;
  s.seed = 7;
  const auto p = kc::canopy_positions(s);
  ASSERT_EQ(p.size(), 80u);
  EXPECT_EQ(kc::canopy_stem_count(s), 80.0);
  EXPECT_GE(least_centre_distance(p), s.diameter + s.min_gap);
  for (const Eigen::Vector2d& q : p) {
    EXPECT_GE(q.x(), 1.0);
    EXPECT_LE(q.x(), 1.5);
    EXPECT_GE(q.y(), -0.2);
    EXPECT_LE(q.y(), 0.2);
  }
  // The realised density within one stem of the target.
  EXPECT_LE(std::abs(static_cast<double>(p.size()) - 400.0 * 0.5 * 0.4), 1.0);
  // The same seed, the same canopy; another seed, another.
  const auto again = kc::canopy_positions(s);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_EQ(p[i], again[i]);
  s.seed = 8;
  EXPECT_NE(kc::canopy_positions(s)[0], p[0]);
  // A count that rounds: 0.3 m x 0.3 m at 50 per m^2 = 4.5 -> round = 5 (within one stem).
  kc::CanopyLayoutSpec r = layout(Arrangement::Random, 1.0 / std::sqrt(50.0), {0.3, 0.3});
  EXPECT_EQ(kc::canopy_positions(r).size(), 5u);
}

TEST(CanopyLayout, RandomPlacementBeyondRoomStopsWithFewerStems) {
  // 0.9 of the densest packing: random sequential placement jams near 0.6 of it; the search
  // gives up after its bounded tries and returns what it placed.
  kc::CanopyLayoutSpec s = layout(Arrangement::Random, 0.0, {0.2, 0.2});
  const double max_density = kc::canopy_max_density(s);
  EXPECT_NEAR(max_density, 2.0 / (std::sqrt(3.0) * 1e-4), 1e-6);
  s.spacing = 1.0 / std::sqrt(0.9 * max_density);
  const double wanted = kc::canopy_stem_count(s);
  const auto p = kc::canopy_positions(s);
  EXPECT_LT(static_cast<double>(p.size()), wanted);
  EXPECT_GT(static_cast<double>(p.size()), 0.4 * wanted);
  EXPECT_GE(least_centre_distance(p), s.diameter);
}

TEST(CanopyLayout, PreconditionsAndTheStemLimitAreCheckedBeforeAllocation) {
  // 1e6 x 1e6 m at 1 m: 1e12 stems counted, refused without allocating them.
  const kc::CanopyLayoutSpec huge = layout(Arrangement::Aligned, 1.0, {1e6, 1e6});
  EXPECT_EQ(kc::canopy_stem_count(huge), 1e12);
  EXPECT_THROW(kc::canopy_positions(huge), std::invalid_argument);
  EXPECT_THROW(kc::canopy_positions(layout(Arrangement::Aligned, 0.1, {1.0, 0.0})),
               std::invalid_argument);
  EXPECT_THROW(kc::canopy_positions(layout(Arrangement::Random, 0.0, {1.0, 1.0})),
               std::invalid_argument);
}

// Line numbers below refer to this text (line 1 is "<kelp ...>").
const char* kCanopyCase = R"(<kelp name="c">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="static" end_time="10" output_interval="0.1"/>
  <stem name="alone" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="10" base="-1 0 0" direction="0 0 1"/>
  <canopy name="c0" lo="0 0" hi="0.3 0.2" spacing="0.1" arrangement="aligned">
    <stem length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
          density="290" segments="10" base="0 0 0.05" direction="0 0 1">
      <line_load q="0.001" direction="1 0 0"/>
    </stem>
  </canopy>
  <hydrodynamics model="morison" drag="constant" cd="1.95">
    <current depth="0.5" speed="0.1"/>
  </hydrodynamics>
</kelp>
)";

std::string with(const std::string& from, const std::string& to) {
  return kc::test::replaced(kCanopyCase, from, to);
}

std::string error_of(const std::string& xml, const std::vector<std::string>& sets = {}) {
  return kc::test::error_of(xml, "canopy.xml", sets);
}

TEST(CasefileCanopy, StemsAreGeneratedFromTheTemplateIntoTheCaseStems) {
  const kc::CaseSpec spec = kc::parse_case_string(kCanopyCase, "canopy.xml");
  ASSERT_EQ(spec.stems.size(), 7u);  // "alone" and 3 x 2 generated
  EXPECT_EQ(spec.stems[0].rod.name, "alone");
  EXPECT_TRUE(spec.stems[0].canopy.empty());
  ASSERT_EQ(spec.canopies.size(), 1u);
  const kc::CanopySpec& c = spec.canopies[0];
  EXPECT_EQ(c.name, "c0");
  EXPECT_EQ(c.first_stem, 1u);
  EXPECT_EQ(c.stems, 6u);
  EXPECT_EQ(c.line, 6);
  EXPECT_FALSE(c.density);
  EXPECT_NEAR(c.realised_density(), 100.0, 1e-9);
  for (std::size_t k = 0; k < 6; ++k) {
    const kc::StemCaseSpec& s = spec.stems[1 + k];
    EXPECT_EQ(s.rod.name, "c0_00" + std::to_string(k));
    EXPECT_EQ(s.canopy, "c0");
    EXPECT_EQ(s.line, 7);
    EXPECT_NEAR(s.rod.base.x(), 0.05 + 0.1 * static_cast<double>(k % 3), 1e-15);
    EXPECT_NEAR(s.rod.base.y(), 0.05 + 0.1 * static_cast<double>(k / 3), 1e-15);
    EXPECT_EQ(s.rod.base.z(), 0.05);  // the bed: the template's base z
    EXPECT_EQ(s.rod.segments, 10);
    ASSERT_TRUE(s.line_load);
    EXPECT_EQ(s.line_load->q, 0.001);
  }
  EXPECT_EQ(kc::stem_label(spec.stems[3]),
            "<stem> in <canopy name=\"c0\"> (generated stem c0_002)");
  // A density is the lattice of spacing 1/sqrt(density): the same stems.
  const kc::CaseSpec by_density =
      kc::parse_case_string(with("spacing=\"0.1\"", "density=\"100\""), "canopy.xml");
  ASSERT_EQ(by_density.stems.size(), 7u);
  EXPECT_NEAR(by_density.stems[6].rod.base.x(), spec.stems[6].rod.base.x(), 1e-12);
  EXPECT_EQ(*by_density.canopies[0].density, 100.0);
}

TEST(CasefileCanopy, ManyStemsAndOverridesOfTheTemplate) {
  // 40 x 30 stems: four-digit names c0_0000 .. c0_1199.
  const kc::CaseSpec spec = kc::parse_case_string(
      with("hi=\"0.3 0.2\" spacing=\"0.1\"", "hi=\"0.4 0.3\" spacing=\"0.01\"").replace(0, 0, ""),
      "canopy.xml", {"canopy.stem.diameter=0.002", "canopy[c0].stem.segments=4"});
  ASSERT_EQ(spec.stems.size(), 1201u);
  EXPECT_EQ(spec.stems[1].rod.name, "c0_0000");
  EXPECT_EQ(spec.stems[1200].rod.name, "c0_1199");
  EXPECT_EQ(spec.stems[1200].rod.segments, 4);
  EXPECT_EQ(spec.stems[1200].rod.section.diameter, 0.002);
  // A staggered and a random canopy beside it, each with its own names.
  const std::string two =
      with("  <hydrodynamics",
           "  <canopy name=\"c1\" lo=\"2 0\" hi=\"2.4 0.4\" density=\"50\" arrangement=\"random\" "
           "seed=\"3\" min_gap=\"0.02\">\n"
           "    <stem length=\"0.2\" diameter=\"0.01\" youngs_modulus=\"1e6\" "
           "shear_modulus=\"3e5\" density=\"300\" segments=\"5\" base=\"0 0 0\" "
           "direction=\"0 0 1\"/>\n  </canopy>\n  <hydrodynamics");
  const kc::CaseSpec both = kc::parse_case_string(two, "canopy.xml");
  ASSERT_EQ(both.canopies.size(), 2u);
  EXPECT_EQ(both.canopies[1].stems, 8u);  // round(50 * 0.16)
  EXPECT_EQ(both.stems.back().rod.name, "c1_007");
  EXPECT_EQ(both.stems.back().rod.length, 0.2);
}

TEST(CasefileCanopy, TheTemplateTakesStemAttributesButNoName) {
  expect_has(error_of(with("<stem length=\"0.25\"", "<stem name=\"t\" length=\"0.25\"")),
             "canopy.xml:7: <stem name=\"t\"> in <canopy name=\"c0\">: unknown attribute "
             "'name'");
  expect_has(error_of(with("segments=\"10\" base=\"0 0 0.05\"", "base=\"0 0 0.05\"")),
             "canopy.xml:7: <stem> in <canopy name=\"c0\">: missing required attribute "
             "'segments'");
  expect_has(
      error_of(with("      <line_load q=\"0.001\" direction=\"1 0 0\"/>\n", "").replace(0, 0, "")),
      "(no error)");
  const std::string no_template =
      "<kelp name=\"c\">\n  <run mode=\"static\" end_time=\"1\" output_interval=\"0.1\"/>\n"
      "  <canopy name=\"c0\" lo=\"0 0\" hi=\"1 1\" spacing=\"0.1\" arrangement=\"aligned\"/>\n"
      "</kelp>\n";
  expect_has(error_of(no_template),
             "canopy.xml:3: <canopy name=\"c0\">: missing required element <stem>");
}

TEST(CasefileCanopy, BadRegionsSpacingsAndDensitiesAreRefused) {
  expect_has(error_of(with("hi=\"0.3 0.2\"", "hi=\"0.3 0\"")),
             "canopy.xml:6: <canopy name=\"c0\">: attribute 'hi' = '0.3 0' is not above 'lo' = "
             "'0 0' in y: the region has zero area; allowed: hi > lo in x and in y");
  expect_has(error_of(with("hi=\"0.3 0.2\"", "hi=\"0.3\"")),
             "attribute 'hi' = '0.3' has 1 component (2 needed); allowed: vector \"x y\" [m]");
  expect_has(error_of(with("spacing=\"0.1\"", "spacing=\"0.01\"")),
             "canopy.xml:6: <canopy name=\"c0\">: attribute 'spacing' = '0.01' m is not larger "
             "than the stem diameter 0.01 m (<stem> at line 7): neighbouring stems would "
             "overlap; allowed: spacing > 0.01 m");
  expect_has(error_of(with("spacing=\"0.1\"", "density=\"20000\"")),
             "attribute 'density' = '20000' 1/m^2 gives a lattice spacing 1/sqrt(density) = "
             "0.007071 m, not larger than the stem diameter 0.01 m (<stem> at line 7)"
             ": neighbouring stems would overlap; allowed: density < 1/diameter^2 = 10000 1/m^2");
  expect_has(error_of(with("spacing=\"0.1\"", "spacing=\"0.1\" density=\"100\"")),
             "attributes 'density' = '100' and 'spacing' = '0.1' are both given; allowed: "
             "exactly one of 'density' or 'spacing'");
  expect_has(error_of(with("spacing=\"0.1\"", "")),
             "missing attribute: give exactly one of 'density' (real > 0 [1/m^2]) or 'spacing'");
  expect_has(error_of(with("arrangement=\"aligned\"", "arrangement=\"aligned\" seed=\"3\"")),
             "attribute 'seed' = '3' is not allowed with arrangement=\"aligned\"; allowed: "
             "'seed' only with arrangement=\"random\"");
  expect_has(error_of(with("arrangement=\"aligned\"", "arrangement=\"hexagonal\"")),
             "attribute 'arrangement' = 'hexagonal' is not a known option; allowed: one of: "
             "aligned, staggered, random");
  // Too many stems: counted before anything is allocated.
  expect_has(error_of(with("hi=\"0.3 0.2\" spacing=\"0.1\"", "hi=\"1000 1000\" spacing=\"0.1\"")),
             "canopy.xml:6: <canopy name=\"c0\">: attribute 'spacing' = '0.1' m over the "
             "region's 1000000 m^2 asks for 1e8 stems, more than the limit of 10000 per "
             "canopy");
  // A random canopy of no stem.
  expect_has(error_of(with("spacing=\"0.1\" arrangement=\"aligned\"",
                           "density=\"1\" arrangement=\"random\"")),
             "attribute 'density' = '1' 1/m^2 over the region's 0.06 m^2 gives round(1 * 0.06) = "
             "0 stems; allowed: density * area >= 0.5");
}

TEST(CasefileCanopy, ARandomCanopyDenserThanFitsIsRefusedWithoutAHang) {
  const std::string random = with("spacing=\"0.1\" arrangement=\"aligned\"",
                                  "density=\"DENSITY\" arrangement=\"random\" min_gap=\"0.01\"");
  // Beyond the densest packing of discs 2 cm apart (2887 per m^2): refused before placing.
  expect_has(error_of(kc::test::replaced(random, "DENSITY", "3000")),
             "canopy.xml:6: <canopy name=\"c0\">: attribute 'density' = '3000' 1/m^2 asks for "
             "3000 stems per m^2, more than fit: the stem diameter 0.01 m (<stem> at line 7) with "
             "surfaces min_gap = 0.01 m apart pack at most 2887 per m^2 (hexagonal "
             "packing), random placement about 1741; allowed: density < 1741 1/m^2");
  // Below it but beyond what random placement reaches: the stems placed, the density asked
  // and the most that fits.
  const std::string msg = error_of(kc::test::replaced(random, "DENSITY", "2500"));
  expect_has(msg, "canopy.xml:6: <canopy name=\"c0\">: arrangement 'random' placed ");
  expect_has(msg,
             " of the 150 stems asked (attribute 'density' = '2500' 1/m^2, 2500 per m^2 over "
             "0.06 m^2) before a stem found no room in 1000 tries;");
  expect_has(msg,
             "fit at most 2887 per m^2 (hexagonal packing), random placement "
             "about");
  expect_has(msg, "allowed: a lower density, a smaller min_gap or a larger region");
  // Well below: placed.
  EXPECT_EQ(error_of(kc::test::replaced(random, "DENSITY", "1000")), "(no error)");
}

TEST(CasefileCanopy, GeneratedNamesMeetingAStemNameAreRefused) {
  expect_has(error_of(with("name=\"alone\"", "name=\"c0_004\"")),
             "canopy.xml:6: <canopy name=\"c0\">: its generated stem 'c0_004' has the name of "
             "<stem name=\"c0_004\"> at line 4; allowed: stem names unique among the <stem>s and "
             "the canopies' generated stems");
  expect_has(error_of(with("<canopy name=\"c0\"", "<canopy name=\"alone\"").replace(0, 0, "")),
             "(no error)");
  const std::string twice = with("  <hydrodynamics",
                                 "  <canopy name=\"c0\" lo=\"2 0\" hi=\"2.1 0.1\" spacing=\"0.1\" "
                                 "arrangement=\"aligned\">\n    <stem length=\"0.25\" "
                                 "diameter=\"0.01\" youngs_modulus=\"1e6\" poisson_ratio=\"0.5\" "
                                 "density=\"290\" segments=\"4\" base=\"0 0 0\" direction=\"0 0 "
                                 "1\"/>\n  </canopy>\n  <hydrodynamics");
  expect_has(error_of(twice),
             "canopy.xml:12: <canopy name=\"c0\">: attribute 'name' = 'c0' is "
             "already used by the <canopy> at line 6");
}

TEST(CasefileCanopy, ANameInTheFormOfAnotherOutputFileIsRefused) {
  for (const std::string name : {"s1_tip", "s1_coupling", "gauge_p1", "piston_start", "paddle"}) {
    expect_has(error_of(with("<canopy name=\"c0\"", "<canopy name=\"" + name + "\"")),
               "canopy.xml:6: <canopy name=\"" + name + "\">: attribute 'name' = '" + name +
                   "' would name its table " + name +
                   ".csv, the form of another output file; allowed: a name not ending in _tip");
  }
  EXPECT_EQ(error_of(with("<canopy name=\"c0\"", "<canopy name=\"tip_meadow\"")), "(no error)");
}

TEST(CasefileCanopy, RulesThatNeedStemsAcceptACanopy) {
  const std::string only_canopy = with(
      "  <stem name=\"alone\" length=\"0.25\" diameter=\"0.01\" youngs_modulus=\"0.82e6\" "
      "poisson_ratio=\"0.5\"\n        density=\"290\" segments=\"10\" base=\"-1 0 0\" "
      "direction=\"0 0 1\"/>\n",
      "");
  const kc::CaseSpec spec = kc::parse_case_string(only_canopy, "canopy.xml");
  EXPECT_EQ(spec.stems.size(), 6u);
  EXPECT_EQ(spec.stems[0].rod.name, "c0_000");
}

// A canopy of coupled stems in a 3D tank: the fluid's checks apply to every generated stem and
// name the canopy and the stem.
const char* kCoupledCanopy = R"(<kelp name="tank">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="0.1" output_interval="0.01"/>
  <canopy name="row" lo="-0.04 -0.01" hi="0.04 0.01" spacing="0.04" arrangement="aligned">
    <stem length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
          density="290" segments="10" base="0 0 0" direction="0 0 1">
      <coupling envelope="0.02"/>
    </stem>
  </canopy>
  <fluid dimension="3" dp="0.01">
    <domain lo="-0.08 -0.08 -0.04" hi="0.08 0.08 0.56"/>
    <fluid_box name="water" lo="-0.06 -0.06 0" hi="0.06 0.06 0.35" hydrostatic="true"/>
    <tank lo="-0.06 -0.06 0" hi="0.06 0.06 0.39"/>
  </fluid>
</kelp>
)";

TEST(CasefileCanopy, GeneratedCoupledStemsAreCheckedAgainstTheFluid) {
  const kc::CaseSpec spec = kc::parse_case_string(kCoupledCanopy, "tank.xml");
  ASSERT_EQ(spec.stems.size(), 2u);
  EXPECT_NEAR(spec.stems[0].rod.base.x(), -0.02, 1e-15);
  EXPECT_NEAR(spec.stems[1].rod.base.x(), 0.02, 1e-15);
  EXPECT_EQ(spec.stems[1].coupling.options.particles.envelope_diameter, 0.02);
  // A region reaching beyond the domain: the generated stem named, the canopy's line.
  expect_has(
      kc::test::error_of(kc::test::replaced(kCoupledCanopy, "hi=\"0.04 0.01\" spacing=\"0.04\"",
                                            "hi=\"0.2 0.01\" spacing=\"0.04\""),
                         "tank.xml"),
      "tank.xml:4: <stem> in <canopy name=\"row\"> (generated stem row_003): the canopy's "
      "region (base 0.1 0 0 m) puts the coupled stem's base at x = 0.1 m (envelope radius "
      "0.01 m), outside the fluid <domain> (line 11) x from -0.08 to 0.08 m");
  // The template's coupling is checked once, named with its canopy.
  expect_has(kc::test::error_of(
                 kc::test::replaced(kCoupledCanopy, "envelope=\"0.02\"", "envelope=\"0.005\""),
                 "tank.xml"),
             "tank.xml:7: <coupling> in <stem> in <canopy name=\"row\">: attribute 'envelope' = "
             "'0.005' m is smaller than the stem's diameter 0.01 m");
}

}  // namespace
