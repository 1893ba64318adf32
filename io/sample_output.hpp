// Output of `kelp sample` on a plane: a structured NV x NU grid of sample points with fields
// at several times, written as DIR/NAME.h5 (group /sample) and the ParaView index DIR/NAME.xmf
// (a temporal collection of 2DSMesh grids). Layout: docs/OUTPUT.md, "Sampled fields".
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace kelp::io {

struct PlaneSamples {
  std::size_t nu = 0, nv = 0;  // nodes along the first and the second edge
  std::vector<double> points;  // [m], (nv, nu, 3) row-major
  std::vector<double> times;   // [s], F frame times
  struct Field {
    std::string name;  // dataset name, e.g. "velocity"
    int columns = 1;   // 1 (scalar) or 3 (vector)
    std::string units, description;
    std::vector<double> values;  // (F, nv, nu[, 3]) row-major; NaN where undefined
  };
  std::vector<Field> fields;
  std::vector<std::pair<std::string, double>> attributes;            // root, e.g. {"dp", 0.01}
  std::vector<std::pair<std::string, std::string>> text_attributes;  // root, e.g. {"run", ...}
};

// Writes `h5_path` and `xmf_path` (the index refers to the .h5 by its file name, so keep the
// two together); both are replaced. Throws OutputError naming the path and the reason, or a
// field whose size does not match.
void write_plane_samples(const std::string& h5_path, const std::string& xmf_path,
                         const PlaneSamples& s);

}  // namespace kelp::io
