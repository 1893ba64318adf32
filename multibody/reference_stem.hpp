// The reference study's stem (SPHERIC test Sr07_T14_H09, ../shared/mission/reference-study.md)
// as named constants with units, for tests, benchmarks and examples.
#pragma once

#include "multibody/rod.hpp"

namespace kelp::mb::reference_stem {

constexpr double kLength = 0.25;           // L [m]
constexpr double kDiameter = 0.01;         // D [m]
constexpr double kYoungsModulus = 0.82e6;  // E [Pa] (sponge rubber)
constexpr double kPoissonRatio = 0.5;      // nu [-]
constexpr double kDensity = 290.0;         // rho_s [kg/m^3]

// The stem clamped at the origin along +z (the direction can be changed by the caller).
inline RodSpec rod(int segments, JointPlacement joints = JointPlacement::Hencky,
                   double damping_time = 0.0) {
  RodSpec spec;
  spec.name = "reference";
  spec.length = kLength;
  spec.section.diameter = kDiameter;
  spec.youngs_modulus = kYoungsModulus;
  spec.shear_modulus = kYoungsModulus / (2.0 * (1.0 + kPoissonRatio));
  spec.density = kDensity;
  spec.segments = segments;
  spec.joints = joints;
  spec.damping_time = damping_time;
  return spec;
}

}  // namespace kelp::mb::reference_stem
