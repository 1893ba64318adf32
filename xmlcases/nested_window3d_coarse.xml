<?xml version="1.0" encoding="UTF-8"?>
<!--
  The coarse level of a one-way nested 3D wave window (docs/WAVES.md, "Nested windows"): the
  reference wave of the study (H = 0.09 m, T = 1.40 s, h = 0.35 m, 2nd-order Stokes) in a
  1.8 m window, a 0.325 m strip periodic in y (6 h), at dp = 0.025 m, 2 periods, with a nesting
  record of the free surface and the velocity on the mid plane y = 0.1625 m over
  x = -0.4 ... 0.4 m (every 0.0125 m, every 0.01 s) for xmlcases/nested_window3d_fine.xml to
  follow at dp = 0.0125 m. Gauges at x = 0, y = 0.16 m: elevation, and u at z = 0.175 m.
  Run it with kelp run and the output folder out/nested_coarse3d (the fine level's default).
-->
<kelp name="nested_window3d_coarse" description="Coarse level of a nested 3D window, dp 0.025 m">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="2.8" output_interval="0.07"/>
  <fluid dimension="3" dp="0.025" h_swl="0.35" coefsound="10" coefh="1.2" scheme="symplectic"
         boundary="dbc" viscosity="laminar" nu="1e-6">
    <domain lo="-1.2 0 -0.1" hi="1.2 0.325 0.7" periodic="y"/>
    <tank name="window" lo="-1.1 0 0" hi="1.1 0.325 0.55" layers="3"/>
    <wave_window order="2" height="0.09" period="1.4" zone="0.3" rate="500"
                 relax="velocity" ends="pistons" start="-0.9" end="0.9" piston_layers="3"/>
    <output particles="fluid"/>
    <nesting_record name="fine" start="-0.4" end="0.4" spacing="0.0125" interval="0.01"/>
    <gauge name="eta_centre" quantity="elevation" point="0 0.16 0" interval="0.01"/>
    <gauge name="u_centre_z0175" quantity="velocity" point="0 0.16 0.175" interval="0.01"/>
  </fluid>
</kelp>
