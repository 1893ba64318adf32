<?xml version="1.0" encoding="UTF-8"?>
<!--
  2D numerical wave flume (SPH, x-z plane) for the reference wave of the study: H = 0.09 m,
  T = 1.40 s in h = 0.35 m (L = 2.28 m, kh = 0.96, Ursell 10.9), 2nd-order piston paddle
  (Biesel + the complete second-order theory's term), as tests/flume and bench/sph_flume build it with make_wave_flume
  (docs/WAVES.md):
    paddle face at x = 0 (3 layers; the tank leaves 0.175 m behind it for the stroke
      S0/2 + X2 = 48 mm plus 2 dp), ramp 2 periods;
    gauges: generation 0.5 m (0.22 L, evanescent modes ~1 %), reflection pair 1.71 and 2.28 m
      (0.25 L apart, Goda & Suzuki), stem gauge and velocity probe at 2.28 m = 1 L,
      z = 0.175 m (mid-depth);
    beach: damping zone from 2.8 m rising as xi^2 to full strength at the far wall, 5.25 m
      (1.07 L), beta = 10 1/s;
    coefsound 10 (c0 = 18.5 m/s), laminar viscosity nu = 1e-6 m^2/s (the artificial viscosity's
      bed boundary layer damps the wave more);
    what keeps the wave over the first wavelength (docs/WAVES.md, "What damps the wave"):
      coefh 1.2 (h = 1.70 dp), mDBC walls and paddle, the symplectic scheme. With coefh 1.0,
      DBC and Verlet the wave loses 15 % of its height by 1 L.
  Resolution: dp = 0.025 m (H/dp = 3.6, h/dp = 14; 3.8 k particles, 68 s on one core to
  14.45 s, 5 waves at every gauge): by `kelp waves`, H +1.9 % at 0.5 m, -0.5 % at 2.28 m,
  crest / trough 52.5 / -37.1 mm there (Stokes 53.2 / -36.8), u1 at (2.28, 0.175) m -9.6 %,
  Kr 0.015. dp = 0.0125 m (6 min):
  H -1.2 % at 2.28 m, u1 -5.7 % (docs/WAVES.md, three resolutions).
  Change it with e.g. the kelp run option set fluid.dp=0.0175 (keep the tank's
  lo x at or below -(3 dp + 48 mm); lo, hi and depth must stay multiples of dp).
-->
<kelp name="flume2d_regular" description="2D SPH wave flume, reference wave H 0.09 m, T 1.40 s, h 0.35 m">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="14.5" output_interval="0.1"/>
  <fluid dimension="2" dp="0.025" h_swl="0.35" coefsound="10" coefh="1.2" scheme="symplectic"
         boundary="mdbc" viscosity="laminar" nu="1e-6">
    <domain lo="-0.3 0 -0.125" hi="5.375 0 1.45"/>
    <fluid_box name="water" lo="0 0 0" hi="5.25 0 0.35"/>
    <tank name="flume" lo="-0.175 0 0" hi="5.25 0 0.55" layers="3"/>
    <wavemaker type="piston" wave="regular" order="2" height="0.09" period="1.4"
               ramp_periods="2" x="0" layers="3" record_interval="0.01"/>
    <damping_zone start="2.8" end="5.25" beta="10"/>
    <gauge name="eta_x050" quantity="elevation" point="0.5 0 0" interval="0.01"/>
    <gauge name="eta_x171" quantity="elevation" point="1.71 0 0" interval="0.01"/>
    <gauge name="eta_x228" quantity="elevation" point="2.28 0 0" interval="0.01"/>
    <gauge name="u_x228_z0175" quantity="velocity" point="2.28 0 0.175" interval="0.01"/>
  </fluid>
</kelp>
