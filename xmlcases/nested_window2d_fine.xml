<?xml version="1.0" encoding="UTF-8"?>
<!--
  The fine level of a one-way nested 2D wave window (docs/WAVES.md, "Nested windows"): a
  0.6 m window at dp = 0.01 m that follows the nesting record 'fine' of
  xmlcases/nested_window2d_coarse.xml (dp = 0.02 m) instead of a Stokes wave: its fluid
  starts from the record's field at t = 0, its relaxation zones (0.1 m) pull towards the
  record's velocity and its pistons follow the record's low-passed flux. Run the coarse level
  first, with kelp run and the output folder out/nested_coarse, then this one (the record's
  path is relative to this file's folder; the kelp run option set changes it, e.g. set
  fluid.wave_window.record=/abs/path/fine.h5). Gauges at x = 0 as in the coarse level.
-->
<kelp name="nested_window2d_fine" description="Fine level of a nested 2D window, dp 0.01 m">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="5.6" output_interval="0.07"/>
  <fluid dimension="2" dp="0.01" h_swl="0.35" coefsound="10" coefh="1.2" scheme="symplectic"
         boundary="dbc" viscosity="laminar" nu="1e-6">
    <domain lo="-0.55 0 -0.1" hi="0.55 0 0.7"/>
    <tank name="window" lo="-0.45 0 0" hi="0.45 0 0.55" layers="3"/>
    <wave_window source="record" record="../out/nested_coarse/fine.h5" zone="0.1" rate="500"
                 relax="velocity" ends="pistons" start="-0.3" end="0.3" piston_layers="3"/>
    <output particles="fluid"/>
    <gauge name="eta_centre" quantity="elevation" point="0 0 0" interval="0.01"/>
    <gauge name="u_centre_z0175" quantity="velocity" point="0 0 0.175" interval="0.01"/>
  </fluid>
</kelp>
