<?xml version="1.0" encoding="UTF-8"?>
<!--
  The coarse level of a one-way nested 2D wave window (docs/WAVES.md, "Nested windows"): the
  reference wave of the study (H = 0.09 m, T = 1.40 s, h = 0.35 m, 2nd-order Stokes) in a
  1.8 m window at dp = 0.02 m, with a nesting record of the free surface and the velocity over
  x = -0.4 ... 0.4 m (every 0.01 m, every 0.01 s) for xmlcases/nested_window2d_fine.xml to
  follow at dp = 0.01 m. Gauges at x = 0: elevation, and u at z = 0.175 m.
  Run it with kelp run and the output folder out/nested_coarse (the fine level's default).
-->
<kelp name="nested_window2d_coarse" description="Coarse level of a nested 2D window, dp 0.02 m">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="5.6" output_interval="0.07"/>
  <fluid dimension="2" dp="0.02" h_swl="0.35" coefsound="10" coefh="1.2" scheme="symplectic"
         boundary="dbc" viscosity="laminar" nu="1e-6">
    <domain lo="-1.2 0 -0.1" hi="1.2 0 0.7"/>
    <tank name="window" lo="-1.1 0 0" hi="1.1 0 0.55" layers="3"/>
    <wave_window order="2" height="0.09" period="1.4" zone="0.3" rate="500"
                 relax="velocity" ends="pistons" start="-0.9" end="0.9" piston_layers="3"/>
    <output particles="fluid"/>
    <nesting_record name="fine" start="-0.4" end="0.4" spacing="0.01" interval="0.01"/>
    <gauge name="eta_centre" quantity="elevation" point="0 0 0" interval="0.01"/>
    <gauge name="u_centre_z0175" quantity="velocity" point="0 0 0.175" interval="0.01"/>
  </fluid>
</kelp>
