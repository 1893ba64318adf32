// Time-averaged fluid force on a coupled stem over its driver's records from `first` on
// (each advance weighted by its dt), shared by the coupling tests.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "coupling/stem_driver.hpp"

namespace kelp::coupling::test {

inline Eigen::Vector3d mean_force(const std::vector<CouplingRecord>& records, std::size_t first) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double time = 0.0;
  for (std::size_t k = first; k < records.size(); ++k) {
    sum += records[k].dt * records[k].force;
    time += records[k].dt;
  }
  return time > 0.0 ? Eigen::Vector3d(sum / time) : Eigen::Vector3d::Zero();
}

}  // namespace kelp::coupling::test
