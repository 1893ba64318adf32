<?xml version="1.0" encoding="UTF-8"?>
<!--
  2D wave window (docs/WAVES.md, "Wave window") for the reference wave of the study:
  H = 0.09 m, T = 1.40 s in h = 0.35 m (2nd-order Stokes, L = 2.28 m, kh = 0.96). No paddle,
  no ramp, no beach: the fluid starts from the wave's own field at t = 0 (particles under
  eta(x, 0), Stokes velocity, hydrostatic plus linear dynamic pressure) and a relaxation zone
  at each end of the 0.5 m window blends the velocity towards the target (Jacobsen's weight,
  rate 500 1/s). The window is centred on x = 0 (the stem's place in
  xmlcases/stem_in_waves_window.xml); gauges there: elevation, and u at z = 0.175 m.
  Fluid options as xmlcases/flume2d_regular.xml (coefh 1.2, mDBC, laminar, symplectic,
  coefsound 10). dp = 0.01 m (= D); change it with set fluid.dp=0.005 (every coordinate is a
  multiple of 0.005 m). Measured against the target: docs/WAVES.md, "Wave window".
-->
<kelp name="wave_window2d" description="2D wave window, reference wave H 0.09 m, T 1.40 s, h 0.35 m">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="12.6" output_interval="0.07"/>
  <fluid dimension="2" dp="0.01" h_swl="0.35" coefsound="10" coefh="1.2" scheme="symplectic"
         boundary="dbc" viscosity="laminar" nu="1e-6">
    <domain lo="-0.55 0 -0.1" hi="0.55 0 0.7"/>
    <tank name="window" lo="-0.45 0 0" hi="0.45 0 0.55" layers="3"/>
    <wave_window order="2" height="0.09" period="1.4" zone="0.15" rate="500"
                 relax="velocity" ends="pistons" start="-0.25" end="0.25" piston_layers="3"/>
    <output particles="fluid"/>
    <gauge name="eta_centre" quantity="elevation" point="0 0 0" interval="0.01"/>
    <gauge name="u_centre_z0175" quantity="velocity" point="0 0 0.175" interval="0.01"/>
  </fluid>
</kelp>
