// Case-file parser: reads a kelp XML case, applies command-line --set overrides to the DOM,
// validates it against the schema (casefile/schema.hpp) and returns a typed CaseSpec.
// Every problem is a CaseError whose message names file, line, element, attribute, value
// and what is allowed.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "casefile/case_spec.hpp"

namespace kelp::casefile {

class CaseError : public std::runtime_error {
 public:
  using runtime_error::runtime_error;
};

// Largest case file read; the file must be a regular file (not a FIFO or a device).
constexpr std::size_t kMaxCaseFileBytes = std::size_t{16} << 20;  // 16 MiB

// Parses the case file at `path`. `overrides` are "KEY=VALUE" strings from --set, e.g.
// "solver.rtol=1e-9", "stem[s1].segments=40", "stem.line_load.q=0.004".
CaseSpec parse_case_file(const std::string& path, const std::vector<std::string>& overrides = {});

// Same, from XML text; `display_name` stands for the file name in messages and CaseSpec::file.
CaseSpec parse_case_string(const std::string& xml, const std::string& display_name,
                           const std::vector<std::string>& overrides = {});

// The format reference (docs/FORMAT.md), generated from the schema table.
std::string format_reference_markdown();

}  // namespace kelp::casefile
