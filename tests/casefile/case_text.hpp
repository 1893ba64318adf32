// Helpers of the case-file tests that write inline XML: edit a case text, catch the parse
// error's message, check that a message holds a fragment.
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "casefile/parser.hpp"

namespace kelp::casefile::test {

// `xml` with the first occurrence of `from` replaced by `to` (a test failure if absent).
inline std::string replaced(std::string xml, const std::string& from, const std::string& to) {
  const std::size_t at = xml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos)
    xml.replace(at, from.size(), to);
  return xml;
}

// The CaseError message of parsing `xml` as `file`, or "(no error)".
inline std::string error_of(const std::string& xml, const std::string& file,
                            const std::vector<std::string>& sets = {}) {
  try {
    parse_case_string(xml, file, sets);
  } catch (const CaseError& e) {
    return e.what();
  }
  return "(no error)";
}

inline void expect_has(const std::string& msg, const std::string& fragment) {
  EXPECT_NE(msg.find(fragment), std::string::npos) << "missing '" << fragment << "' in\n  " << msg;
}

}  // namespace kelp::casefile::test
