<?xml version="1.0" encoding="UTF-8"?>
<!--
  3D wave window (docs/WAVES.md, "Wave window"): xmlcases/wave_window2d.xml across a strip with
  periodic sides in y. Reference wave H = 0.09 m, T = 1.40 s, h = 0.35 m (2nd-order Stokes);
  fluid 0.5 m long between two pistons whose flux follows the target's, relaxation zones of
  0.15 m at each end (Jacobsen's weight, rate 500 1/s), gauges at the centre x = 0, y = 0.075 m.
  The strip is 0.15 m wide: a window must be at least 6 h wide (6 h = 0.125 m at dp = 0.01 m,
  coefh 1.2); the lab's stem spacing, 0.048 m, needs dp <= 0.0038 m. Change the width with
  set fluid.domain.hi=... and fluid.tank.hi=... together. dp = 0.01 m (= D); every coordinate
  is a multiple of 0.005 m and of 0.025 m.
-->
<kelp name="wave_window3d" description="3D wave window, reference wave H 0.09 m, T 1.40 s, h 0.35 m, periodic in y">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="12.6" output_interval="0.07"/>
  <fluid dimension="3" dp="0.01" h_swl="0.35" coefsound="10" coefh="1.2" scheme="symplectic"
         boundary="dbc" viscosity="laminar" nu="1e-6">
    <domain lo="-0.55 0 -0.1" hi="0.55 0.15 0.7" periodic="y"/>
    <tank name="window" lo="-0.45 0 0" hi="0.45 0.15 0.55" layers="3"/>
    <wave_window order="2" height="0.09" period="1.4" zone="0.15" rate="500"
                 relax="velocity" ends="pistons" start="-0.25" end="0.25" piston_layers="3"/>
    <output particles="fluid"/>
    <gauge name="eta_centre" quantity="elevation" point="0 0.075 0" interval="0.01"/>
    <gauge name="u_centre_z0175" quantity="velocity" point="0 0.075 0.175" interval="0.01"/>
  </fluid>
</kelp>
