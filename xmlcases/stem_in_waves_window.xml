<?xml version="1.0" encoding="UTF-8"?>
<!--
  The reference test Sr07_T14_H09 in a wave window (docs/WAVES.md, "Wave window"): the
  reference stem (L = 0.25 m, D = 0.01 m, E = 0.82 MPa, nu = 0.5, rho_s = 290 kg/m^3) clamped
  upright at the centre of a 3D window that carries the 2nd-order Stokes wave H = 0.09 m,
  T = 1.40 s, h = 0.35 m from t = 0 (phase pi/2: a zero up-crossing at the stem, where the
  water does not yet cross it, so that the stem at rest starts without an impulse; docs/WAVES.md,
  "A coupled stem in a window"), two-way coupled as in xmlcases/stem_in_waves.xml
  (docs/COUPLING.md): no paddle, ramp or beach. Fluid 0.5 m long between two flux-following
  pistons, relaxation zones 0.15 m at each end (the stem stands 0.1 m from each zone's inner
  edge), periodic sides in y, strip 0.16 m wide (>= 6 h at dp = 0.01 m; the stem's images are
  16 D apart), stem base at (0, 0.08, 0) on a lattice corner for dp = 0.01 / 0.005 / 0.0025 m.
  Resolution by the kelp run option set:
     dp = D:   the defaults (envelope 2 dp = 0.02 m, 10 segments of 2.5 dp)
     dp = D/2: set fluid.dp=0.005  set stem.coupling.envelope=0.01
     dp = D/4: set fluid.dp=0.0025 set stem.coupling.envelope=0.01 set stem.segments=20
  The added mass's filter time is 0.1 s: at 0.05 s the stem's lateral sway grows until its
  segment modes make the run crawl at t = 2.18 s; at 0.1 s it grows more slowly and the run
  reaches t = 4.42 s (three whole periods) before the crawl guard stops it (docs/WAVES.md).
  Gauges (interval 0.01 s) at the stem's x and y = 0.01 m, near the midpoint y = 0 between the
  stem and its periodic image: elevation, and u at z = 0.175 m.
-->
<kelp name="stem_in_waves_window"
      description="Reference stem two-way coupled in a 3D wave window, H 0.09 m, T 1.4 s, h 0.35 m">
  <gravity acceleration="0 0 -9.81"/>
  <solver rtol="1e-4" atol="1e-9"/>
  <run mode="dynamic" end_time="7" output_interval="0.07"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="10" base="0 0.08 0" direction="0 0 1">
    <coupling envelope="0.02" lattice="cartesian" fill="filled" added_mass="1" filter_time="0.1"
              stages="corrector_only"/>
  </stem>
  <fluid dimension="3" dp="0.01" h_swl="0.35" coefsound="10" coefh="1.2" scheme="symplectic"
         boundary="dbc" viscosity="artificial" alpha="0.01">
    <domain lo="-0.55 0 -0.1" hi="0.55 0.16 0.7" periodic="y"/>
    <tank name="window" lo="-0.45 0 0" hi="0.45 0.16 0.55" layers="3"/>
    <wave_window order="2" height="0.09" period="1.4" phase="1.5707963" zone="0.15" rate="500"
                 relax="velocity" ends="pistons" start="-0.25" end="0.25" piston_layers="3"/>
    <output particles="fluid"/>
    <gauge name="eta_stem" quantity="elevation" point="0 0.01 0" interval="0.01"/>
    <gauge name="u_stem_z0175" quantity="velocity" point="0 0.01 0.175" interval="0.01"/>
  </fluid>
</kelp>
