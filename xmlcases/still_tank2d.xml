<?xml version="1.0" encoding="UTF-8"?>
<!--
  Still water in a 2D tank (SPH, x-z plane): the water must stay at rest with a hydrostatic
  pressure p = rho0 g (H - z) and a flat free surface at z = H.
  Tank 0.4 m long, water depth H = 0.2 m, dp = 0.01 m (h = 0.0141 m), 3 wall layers, the
  initial density hydrostatic in the water and in the walls next to it; Wendland kernel,
  symplectic scheme, artificial viscosity alpha = 0.01, Fourtakas density diffusion delta =
  0.1 (the defaults). c0 = 20 sqrt(g H) = 28.0 m/s, dt ~ 1e-4 s; 800 fluid and 282 wall
  particles, about 10 s of wall time for 1 s on one core (1e6 particle-steps/s).
  Gauges: pressure at depth 0.15 m (exact 1471.5 Pa), the free surface at mid-tank (exact
  0.2 m) and the velocity at mid-depth (exact 0).
-->
<kelp name="still_tank2d" description="2D still-water tank: hydrostatic pressure and a flat surface">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="1" output_interval="0.05"/>
  <fluid dimension="2" dp="0.01">
    <domain lo="-0.04 0 -0.04" hi="0.44 0 0.4"/>
    <fluid_box name="water" lo="0 0 0" hi="0.4 0 0.2" hydrostatic="true"/>
    <tank name="tank" lo="0 0 0" hi="0.4 0 0.24" layers="3"/>
    <gauge name="p_mid" quantity="pressure" point="0.2 0 0.05"/>
    <gauge name="surface" quantity="elevation" point="0.2 0 0" interval="0.01"/>
    <gauge name="u_mid" quantity="velocity" point="0.2 0 0.1" interval="0.01"/>
  </fluid>
</kelp>
