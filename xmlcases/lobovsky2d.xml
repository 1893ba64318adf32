<?xml version="1.0" encoding="UTF-8"?>
<!--
  2D dam break of Lobovsky et al. (2014), J. Fluids Struct. 48:407-434, H = 0.3 m (x-z plane),
  as tests/sph/test_lobovsky.cpp builds it: a water column L = 0.6 m wide and H = 0.3 m high at
  the left wall of a tank 1.61 m long (walls left, right and bottom, 1.0 m high, open top);
  dp = H/30 = 0.01 m, 3 wall layers, density rho0 at t = 0, h_swl = H, defaults otherwise
  (Wendland, symplectic, alpha 0.01, Fourtakas 0.1). Time scale: T = t sqrt(g/H); T = 7 at
  t = 1.224 s.
  Gauges: the water level at H3 (x = 1.114 m) and H4 (x = 1.3625 m), every 0.005 s; the
  pressure at sensor 1 (3 mm above the bed on the right wall), sampled 2h = 2 sqrt(2) dp =
  0.02828 m inside the fluid from the wall (closer in, the DBC near-wall layer reads low; see
  docs/SPH.md), every 0.0005 s.
  Experimental curves: tests/data/sph/lobovsky2014_*.csv (h/H and p/(rho g H) against T).
-->
<kelp name="lobovsky2d" description="2D dam break of Lobovsky et al. 2014, H = 0.3 m">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="1.224" output_interval="0.02"/>
  <fluid dimension="2" dp="0.01" h_swl="0.3">
    <domain lo="-0.04 0 -0.04" hi="1.65 0 2"/>
    <fluid_box name="column" lo="0 0 0" hi="0.6 0 0.3" hydrostatic="false"/>
    <tank name="tank" lo="0 0 0" hi="1.61 0 1.0" layers="3"/>
    <gauge name="level_H3" quantity="elevation" point="1.114 0 0" interval="0.005"/>
    <gauge name="level_H4" quantity="elevation" point="1.3625 0 0" interval="0.005"/>
    <gauge name="p_sensor1" quantity="pressure" point="1.58172 0 0.003" interval="0.0005"/>
  </fluid>
</kelp>
