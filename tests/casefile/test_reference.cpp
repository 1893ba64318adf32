// The format reference: docs/FORMAT.md must equal the text generated from the schema, and the
// schema's defaults must agree with the CaseSpec structs.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "casefile/parser.hpp"
#include "casefile/schema.hpp"

namespace kc = kelp::casefile;

TEST(CasefileReference, FormatMdMatchesSchema) {
  const std::string path = std::string(KELP_SOURCE_DIR) + "/docs/FORMAT.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot read " << path;
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(text.str() == kc::format_reference_markdown())
      << path << " is out of date; regenerate it with\n"
      << "  build/casefile/kelp-format-reference > docs/FORMAT.md";
}

TEST(CasefileReference, EveryElementAndAttributeIsDocumented) {
  const std::string md = kc::format_reference_markdown();
  for (const kc::ElementDef& e : kc::schema()) {
    EXPECT_NE(md.find("`<" + e.name + ">`"), std::string::npos) << e.name;
    EXPECT_FALSE(e.doc.empty()) << e.name;
    for (const kc::AttrDef& a : e.attrs) {
      EXPECT_NE(md.find("| `" + a.name + "` |"), std::string::npos) << e.name << "." << a.name;
      EXPECT_FALSE(a.doc.empty()) << e.name << "." << a.name;
    }
  }
  EXPECT_NE(md.find("`stem[NAME].line_load.q`"), std::string::npos);
  EXPECT_NE(md.find("`solver.rtol`"), std::string::npos);
}

TEST(CasefileReference, SchemaDefaultsMatchSpecStructs) {
  const kc::ElementDef* solver = kc::find_child(kc::root_element(), "solver");
  ASSERT_NE(solver, nullptr);
  EXPECT_EQ(std::stod(solver->find_attr("rtol")->default_text), kc::SolverSpec{}.rtol);
  EXPECT_EQ(std::stod(solver->find_attr("atol")->default_text), kc::SolverSpec{}.atol);
  EXPECT_EQ(std::stoi(solver->find_attr("max_order")->default_text), kc::SolverSpec{}.max_order);
  EXPECT_EQ(std::stol(solver->find_attr("max_steps")->default_text), kc::SolverSpec{}.max_steps);
  const kc::ElementDef* run = kc::find_child(kc::root_element(), "run");
  EXPECT_EQ(std::stod(run->find_attr("tolerance")->default_text), kc::RunSpec{}.static_tolerance);
}

TEST(CasefileReference, DidYouMean) {
  EXPECT_EQ(kc::edit_distance("stme", "stem"), 1);
  EXPECT_EQ(kc::edit_distance("segmnets", "segments"), 1);
  EXPECT_EQ(kc::closest_name("stme", {"gravity", "run", "stem"}), "stem");
  EXPECT_EQ(kc::closest_name("sph", {"gravity", "run", "stem"}), "");
  EXPECT_EQ(kc::closest_name("youngs_modulous", {"youngs_modulus", "shear_modulus"}),
            "youngs_modulus");
}

TEST(CasefileReference, FormatReal) {
  EXPECT_EQ(kc::format_real(1e-8), "1e-8");
  EXPECT_EQ(kc::format_real(0.25), "0.25");
  EXPECT_EQ(kc::format_real(1000.0), "1000");
  EXPECT_EQ(kc::format_real(-0.0), "0");
  EXPECT_EQ(kc::format_real(0.1), "0.1");
}
