<?xml version="1.0" encoding="UTF-8"?>
<!--
  3D narrow numerical wave flume (SPH) for the reference wave H = 0.09 m, T = 1.40 s,
  h = 0.35 m (L = 2.28 m): the layout of flume2d_regular.xml (paddle face at x = 0, gauges at
  0.5, 1.71 and 2.28 m, velocity probe at 2.28 m and z = 0.175 m, damping zone 2.8 -> 5.25 m,
  coefsound 10, laminar viscosity, mDBC walls and paddle, the symplectic scheme, the complete
  second-order paddle term; docs/WAVES.md) in a strip 0.3 m wide with periodic sides in y (no
  side walls: a long-crested wave, no side-wall boundary layers). The width is 12 dp, at least
  3 x 2h = 0.26 m, so that the neighbour grid has 3 cells across the periodic axis
  (sph/wave_flume.hpp). Gauges on the centre line y = 0.15 m. coefh 1.0 (1.2 would cost 1.7 x
  the neighbours in 3D; the 3D kernel already holds ~4 x the 2D one's).
  dp = 0.025 m: 35 280 fluid particles (h/dp = 14, H/dp = 3.6). To 14 s (one thread beside
  other runs, 76 min; ~55 min on 2 threads), analysed by `kelp waves`:
  H +3.7 % at 0.5 m (5 waves), -0.9 % at 2.28 m (4 waves; 14.5 s gives 5), T within 0.2 %,
  crest / trough 52.7 / -36.5 mm at 2.28 m (Stokes 53.2 / -36.8), u1 -5.0 %, Kr 0.011.
-->
<kelp name="flume3d_regular" description="3D narrow periodic SPH wave flume, reference wave H 0.09 m, T 1.40 s, h 0.35 m">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="14.5" output_interval="0.1"/>
  <fluid dimension="3" dp="0.025" h_swl="0.35" coefsound="10" scheme="symplectic"
         boundary="mdbc" viscosity="laminar" nu="1e-6">
    <domain lo="-0.3 0 -0.125" hi="5.375 0.3 1.45" periodic="y"/>
    <fluid_box name="water" lo="0 0 0" hi="5.25 0.3 0.35"/>
    <tank name="flume" lo="-0.175 0 0" hi="5.25 0.3 0.55" layers="3"/>
    <wavemaker type="piston" wave="regular" order="2" height="0.09" period="1.4"
               ramp_periods="2" x="0" layers="3" record_interval="0.01"/>
    <damping_zone start="2.8" end="5.25" beta="10"/>
    <gauge name="eta_x050" quantity="elevation" point="0.5 0.15 0" interval="0.01"/>
    <gauge name="eta_x171" quantity="elevation" point="1.71 0.15 0" interval="0.01"/>
    <gauge name="eta_x228" quantity="elevation" point="2.28 0.15 0" interval="0.01"/>
    <gauge name="u_x228_z0175" quantity="velocity" point="2.28 0.15 0.175" interval="0.01"/>
  </fluid>
</kelp>
