<?xml version="1.0" encoding="UTF-8"?>
<!--
  2D dam break (SPH, x-z plane), Martin & Moyce (1952) n^2 = 2 / Koshizuka & Oka (1996)
  geometry, as tests/sph/test_dam_break.cpp builds it: a water column L = 0.25 m wide and
  2L = 0.5 m high at the left wall of a tank 5L = 1.25 m long with 2.5L = 0.625 m high walls;
  dp = L/25 = 0.01 m, 3 wall layers, density rho0 at t = 0 (no hydrostatic start, as the
  test), h_swl = 2L, defaults otherwise (Wendland, symplectic, alpha 0.01, Fourtakas 0.1).
  Surge front: Z = x/L against T = t sqrt(2 g / L); T = 2.5 at t = 0.282 s.
  Gauges: the water level at x = 0.5 m and x = 1.0 m, and the pressure on the right wall near
  the bed.
  The splash off the right wall leaves the domain's top (z = 1 m) from t = 0.709 s: those
  particles are removed and counted (outflow="remove"; 20 particles, 1.6 % of the water by
  t = 1 s); the run stops if more than 5 % of the water leaves.
-->
<kelp name="dambreak2d" description="2D dam break, Martin and Moyce / Koshizuka and Oka geometry">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="1" output_interval="0.02"/>
  <fluid dimension="2" dp="0.01" h_swl="0.5">
    <domain lo="-0.04 0 -0.04" hi="1.29 0 1" outflow="remove" max_removed_fraction="0.05"/>
    <fluid_box name="column" lo="0 0 0" hi="0.25 0 0.5" hydrostatic="false"/>
    <tank name="tank" lo="0 0 0" hi="1.25 0 0.625" layers="3"/>
    <gauge name="level_x050" quantity="elevation" point="0.5 0 0" interval="0.005"/>
    <gauge name="level_x100" quantity="elevation" point="1.0 0 0" interval="0.005"/>
    <gauge name="p_right_wall" quantity="pressure" point="1.24 0 0.02" interval="0.001"/>
  </fluid>
</kelp>
