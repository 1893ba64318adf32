// Rod library: turns an Euler–Bernoulli stem description (geometry, material, segment count)
// into the rigid segments and spring joints of a multibody chain. See docs/ROD_MODEL.md for
// where the joints sit and why (Hencky placement, O(1/N^2) tip deflection).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/option_words.hpp"

namespace kelp::mb {

// Where the bending/torsion springs of the discrete chain sit.
enum class JointPlacement {
  // Joints at every segment end; the base spring carries a half element (2EI/l), so the
  // discrete bending energy is the trapezoidal rule of the continuous one: O(1/N^2).
  Hencky,
  // Joints at every segment end, every spring EI/l (base included): left Riemann sum, O(1/N).
  SegmentEnds,
};
constexpr std::array<OptionWord<JointPlacement>, 2> option_words(JointPlacement) {
  return {{{JointPlacement::Hencky, "hencky"}, {JointPlacement::SegmentEnds, "segment_ends"}}};
}

// Cross-section of the stem. Only the solid circle exists today; a flat blade (b x t) will
// add a second shape with its own area and second moments.
struct CircularSection {
  double diameter = 0.0;         // [m]
  double area() const;           // [m^2]
  double second_moment() const;  // I about a diameter [m^4]
  double polar_moment() const;   // J (torsion constant) [m^4]
};

// A stem as the user describes it (all SI units).
struct RodSpec {
  std::string name;
  double length = 0.0;          // L [m]
  CircularSection section;      // D [m]
  double youngs_modulus = 0.0;  // E [Pa]
  double shear_modulus = 0.0;   // G [Pa]
  double density = 0.0;         // rho_s [kg/m^3]
  int segments = 0;             // N >= 1
  JointPlacement joints = JointPlacement::Hencky;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();        // clamp point [m]
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  // unit vector base -> tip
  double damping_time = 0.0;  // Kelvin–Voigt time constant beta [s]: c = beta * k

  // Derived once here, used by the discretisation, the DAE's scaling and the relaxation.
  double bending_stiffness() const { return youngs_modulus * section.second_moment(); }  // EI
  double torsional_stiffness() const { return shear_modulus * section.polar_moment(); }  // GJ
  double mass_per_length() const { return density * section.area(); }                    // [kg/m]
  // First cantilever mode of the continuous stem, 1.8751^2 sqrt(EI / (m L^4)) [rad/s].
  double first_mode_omega() const;
};

struct ChainModel;

// Checks a RodSpec for physically meaningless values; throws std::invalid_argument naming the
// field, the value and what is allowed.
void validate(const RodSpec& spec);

// Discretises a stem into N equal rigid segments joined by spherical joints with bending and
// torsion springs (k_b = EI/l, k_t = GJ/l; the clamp spring doubled for Hencky placement) and
// Kelvin–Voigt dampers c = damping_time * k. Segment mass and inertia are those of a solid
// cylinder piece, from geometry and density.
ChainModel discretise(const RodSpec& spec);

}  // namespace kelp::mb
