<?xml version="1.0" encoding="UTF-8"?>
<!--
  The fine level of a one-way nested 3D wave window (docs/WAVES.md, "Nested windows"): a
  0.6 m window, a 0.175 m strip periodic in y, at dp = 0.0125 m that follows the nesting record
  'fine' of xmlcases/nested_window3d_coarse.xml (dp = 0.025 m) instead of a Stokes wave: its fluid
  starts from the record's field at t = 0, its relaxation zones (0.1 m) pull towards the
  record's velocity and its pistons follow the record's low-passed flux. Run the coarse level
  first, with kelp run and the output folder out/nested_coarse3d, then this one (the record's
  path is relative to this file's folder; the kelp run option set changes it, e.g. set
  fluid.wave_window.record=/abs/path/fine.h5). Gauges at x = 0, y = 0.0875 m.
-->
<kelp name="nested_window3d_fine" description="Fine level of a nested 3D window, dp 0.0125 m">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="2.8" output_interval="0.07"/>
  <fluid dimension="3" dp="0.0125" h_swl="0.35" coefsound="10" coefh="1.2" scheme="symplectic"
         boundary="dbc" viscosity="laminar" nu="1e-6">
    <domain lo="-0.55 0 -0.1" hi="0.55 0.175 0.7" periodic="y"/>
    <tank name="window" lo="-0.45 0 0" hi="0.45 0.175 0.55" layers="3"/>
    <wave_window source="record" record="../out/nested_coarse3d/fine.h5" zone="0.1" rate="500"
                 relax="velocity" ends="pistons" start="-0.3" end="0.3" piston_layers="3"/>
    <output particles="fluid"/>
    <gauge name="eta_centre" quantity="elevation" point="0 0.0875 0" interval="0.01"/>
    <gauge name="u_centre_z0175" quantity="velocity" point="0 0.0875 0.175" interval="0.01"/>
  </fluid>
</kelp>
