// libFuzzer harness of the case loader: the input is a case file, optionally preceded by lines
// "#set KEY=VALUE" that become --set overrides. Any outcome but a parsed CaseSpec or a CaseError
// (another exception, a crash, a sanitizer report, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "casefile/parser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  const std::string tag = "#set ";
  while (text.compare(0, tag.size(), tag) == 0) {
    const std::size_t end = text.find('\n');
    overrides.push_back(text.substr(tag.size(), end == std::string::npos ? end : end - tag.size()));
    text = end == std::string::npos ? std::string() : text.substr(end + 1);
  }
  try {
    kelp::casefile::parse_case_string(text, "fuzz.xml", overrides);
  } catch (const kelp::casefile::CaseError&) {
  }
  return 0;
}
