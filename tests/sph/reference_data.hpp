// Published reference series for the SPH validation tests (tests/data/sph, copied from
// shared/reference/): line 1 names the source, line 2 the columns, then "a,b" rows.
#pragma once

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sph/types.hpp"

namespace kelp::sph::test {

struct ReferenceSeries {
  std::string source;      // line 1 of the file
  std::vector<Real> t, v;  // first and second column, scaled
};

// Reads tests/data/sph/<name>; columns scaled by t_scale and v_scale. Empty when missing.
inline ReferenceSeries read_reference_csv(const std::string& name, Real t_scale = 1,
                                          Real v_scale = 1) {
  std::ifstream in(std::string(KELP_SPH_TEST_DATA) + "/" + name);
  ReferenceSeries s;
  if (!in)
    return s;
  std::getline(in, s.source);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream row(line);
    Real a, b;
    if (row >> a >> b) {
      s.t.push_back(a * t_scale);
      s.v.push_back(b * v_scale);
    }
  }
  return s;
}

}  // namespace kelp::sph::test
