// The inline case of a coupled stem in a small 3D tank of still water (dp = D, envelope 2 D),
// shared by the case-file tests of <coupling> and the coupling tests that run it through the
// fluid driver. Line numbers in those tests refer to this text (line 1 is "<kelp ...>";
// <coupling> is on line 6).
#pragma once

namespace kelp::test {

inline const char* const kCoupledTankCase = R"(<kelp name="tank">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="0.1" output_interval="0.01"/>
  <stem name="s1" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="10" base="0 0 0" direction="0 0 1">
    <coupling envelope="0.02"/>
  </stem>
  <fluid dimension="3" dp="0.01">
    <domain lo="-0.08 -0.08 -0.04" hi="0.08 0.08 0.56"/>
    <fluid_box name="water" lo="-0.04 -0.04 0" hi="0.04 0.04 0.35" hydrostatic="true"/>
    <tank lo="-0.04 -0.04 0" hi="0.04 0.04 0.39"/>
  </fluid>
</kelp>
)";

}  // namespace kelp::test
