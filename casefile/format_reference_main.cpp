// kelp-format-reference: prints the case-file format reference (the text of docs/FORMAT.md),
// generated from the schema table.
#include <iostream>

#include "casefile/parser.hpp"

int main() {
  std::cout << kelp::casefile::format_reference_markdown();
  return 0;
}
