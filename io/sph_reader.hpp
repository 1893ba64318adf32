// Reads a fluid run's particle snapshots back from DIR/fluid.h5 (the layout io/sph_output
// writes, docs/OUTPUT.md): the root attributes, the time axis, the particle kinds and one
// frame's fields at a time. Errors name the file and the item (kelp::io::OutputError).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/sph_output.hpp"  // SphFrame

namespace kelp::io {

struct SphRunInfo {
  int dimension = 3;
  double dp = 0, h = 0, rho0 = 0;
  std::string kernel;  // "Wendland" or "CubicSpline" (the `kernel` attribute)
  std::string status;
  std::vector<double> times;       // complete frames (the length of /fluid/time)
  std::vector<std::uint8_t> kind;  // per particle
};

class SphReader {
 public:
  // Opens `h5_path` read-only and reads the attributes, the time axis and the kinds.
  explicit SphReader(const std::string& h5_path);
  ~SphReader();
  SphReader(const SphReader&) = delete;
  SphReader& operator=(const SphReader&) = delete;

  const SphRunInfo& info() const;
  // Frame k < info().times.size(): position, velocity (3 N), density, pressure (N) as double.
  SphFrame frame(std::size_t k) const;
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kelp::io
