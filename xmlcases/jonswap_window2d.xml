<?xml version="1.0" encoding="UTF-8"?>
<!--
  A 2D wave window carrying an irregular sea (docs/WAVES.md, "A JONSWAP sea as the target"): a
  linear JONSWAP sea of the reference wave's Hs = 0.09 m and Tp = 1.40 s (gamma 3.3, 200
  components from 0.5 to 3 fp, seed 1) in h = 0.35 m, in a 1.8 m window at dp = 0.02 m between
  two pistons that follow the linear flux of the components up to 1.5 fp, relaxation zones
  0.3 m at each end towards the components' linear velocities at Wheeler's stretched height,
  started from the sea's field at t = 0. Gauges at x = 0: elevation, and u at z = 0.175 m.
  The 30 s take ~6 min on one core, three quarters of it in the zones' 200-component sums.
-->
<kelp name="jonswap_window2d" description="2D wave window carrying a JONSWAP sea">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="30" output_interval="0.5"/>
  <fluid dimension="2" dp="0.02" h_swl="0.35" coefsound="10" coefh="1.2" scheme="symplectic"
         boundary="dbc" viscosity="laminar" nu="1e-6">
    <domain lo="-1.2 0 -0.1" hi="1.2 0 0.7"/>
    <tank name="window" lo="-1.1 0 0" hi="1.1 0 0.55" layers="3"/>
    <wave_window source="jonswap" hs="0.09" tp="1.4" gamma="3.3" components="200" seed="1"
                 zone="0.3" rate="500" relax="velocity" ends="pistons" start="-0.9" end="0.9"
                 piston_layers="3"/>
    <output particles="fluid"/>
    <gauge name="eta_centre" quantity="elevation" point="0 0 0" interval="0.01"/>
    <gauge name="u_centre_z0175" quantity="velocity" point="0 0 0.175" interval="0.01"/>
  </fluid>
</kelp>
