// Two-level variable resolution in 3D (label validation, ~40 min on one core): still water in
// a tank with a fine box in its middle, interfaces on both horizontal axes, for 5 s (the
// issue's test): velocities under 1 % of sqrt(g h), hydrostatic pressure within 1 % at gauges
// in both zones, the fine level's fluid held.
#include "refinement_checks.hpp"

namespace kelp::sph {
namespace {

TEST(RefinementValidation, StillWater3dTwoLevelsStaysHydrostaticAtRestFor5s) {
  RefinementBox<3> box;
  box.lo = Vec<3>(0.2, 0.1, 0);  // the bed
  box.hi = Vec<3>(0.4, 0.3, 1);
  box.interface = {true, true, false};
  box.band = 0.04;           // >= 2 h_fine = 0.035 m
  box.coarse_margin = 0.08;  // >= 2 h_coarse = 0.069 m
  test::still_water_two_levels<3>(
      Vec<3>(0.6, 0.4, 0), 0.3, box, 0.02, 0.01, 5.0,
      {{0.1, 0.1}, {0.1, 0.2}, {0.2, 0.1}, {0.3, 0.1}, {0.3, 0.2}, {0.5, 0.1}, {0.5, 0.2}});
}

}  // namespace
}  // namespace kelp::sph
