// Two-level variable resolution in 3D (label validation): still water in a tank 0.6 x 0.4 m,
// 0.3 m deep (dp 0.02 m) with a fine box 0.2 x 0.2 m (dp 0.01 m) in its middle, interfaces on
// both horizontal axes, for 5 s (the test): velocities under 1 % of sqrt(g h),
// hydrostatic pressure within 1 % of rho0 g h at gauges in both zones, the coarse mass
// unchanged, the fine level's fluid held to 1 %. Not against the uniform fine tank (72 k
// particles for 5 s: about 3 h on one core).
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
