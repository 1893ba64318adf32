// Option words (common/option_words.hpp): every option enum's table reads each of its words
// back to the value it names, names every value once, and refuses a word it lacks; the case
// file's schema allows exactly the table's words.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "casefile/case_spec.hpp"
#include "casefile/schema.hpp"
#include "common/option_words.hpp"

namespace kelp {
namespace {

template <class E>
void expect_round_trip(std::size_t values) {
  const std::vector<std::string> words = words_of<E>();
  EXPECT_EQ(words.size(), values);
  std::set<int> seen;
  for (const std::string& w : words) {
    const std::optional<E> v = value_of<E>(w);
    ASSERT_TRUE(v.has_value()) << w;
    EXPECT_EQ(word_of(*v), w);
    EXPECT_TRUE(seen.insert(static_cast<int>(*v)).second) << w << " names a value twice";
  }
  EXPECT_FALSE(value_of<E>("no_such_word").has_value());
  EXPECT_THROW(checked_value_of<E>("no_such_word"), std::logic_error);
}

TEST(OptionWords, EveryTableRoundTrips) {
  expect_round_trip<sph::Kernel>(2);
  expect_round_trip<sph::DensityDiffusion>(3);
  expect_round_trip<sph::Viscosity>(2);
  expect_round_trip<sph::TimeScheme>(2);
  expect_round_trip<sph::BoundaryMethod>(2);
  expect_round_trip<sph::Outflow>(2);
  expect_round_trip<sph::Turbulence>(2);
  expect_round_trip<sph::GaugeQuantity>(3);
  expect_round_trip<sph::WaveKind>(2);
  expect_round_trip<sph::WindowEnds>(3);
  expect_round_trip<sph::WindowRelaxation>(2);
  expect_round_trip<hydro::SecondOrderTheory>(2);
  expect_round_trip<hydro::MorisonParams::DragLaw>(2);
  expect_round_trip<hydro::CurrentParams::Profile>(2);
  expect_round_trip<mb::JointPlacement>(2);
  expect_round_trip<coupling::StemLattice>(2);
  expect_round_trip<coupling::StemFill>(2);
  expect_round_trip<coupling::StageCoupling>(2);
  expect_round_trip<coupling::StemHydrostatics>(2);
  expect_round_trip<coupling::StemDensity>(2);
  expect_round_trip<casefile::RunSpec::Mode>(2);
}

// The schema's word attributes list the tables' words (one definition: the table).
TEST(OptionWords, SchemaAllowsTheTablesWords) {
  const auto words_in_schema = [](const std::string& element, const std::string& attr) {
    for (const casefile::ElementDef& e : casefile::schema()) {
      if (e.name != element)
        continue;
      for (const casefile::AttrDef& a : e.attrs) {
        if (a.name == attr)
          return a.words;
      }
    }
    return std::vector<std::string>{};
  };
  EXPECT_EQ(words_in_schema("fluid", "kernel"), words_of<sph::Kernel>());
  EXPECT_EQ(words_in_schema("fluid", "boundary"), words_of<sph::BoundaryMethod>());
  EXPECT_EQ(words_in_schema("stem", "joints"), words_of<mb::JointPlacement>());
  EXPECT_EQ(words_in_schema("coupling", "lattice"), words_of<coupling::StemLattice>());
  EXPECT_EQ(words_in_schema("coupling", "density"), words_of<coupling::StemDensity>());
  EXPECT_EQ(words_in_schema("run", "mode"), words_of<casefile::RunSpec::Mode>());
}

}  // namespace
}  // namespace kelp
