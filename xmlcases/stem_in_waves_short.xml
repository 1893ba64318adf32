<?xml version="1.0" encoding="UTF-8"?>
<!--
  The stem in waves (Sr07_T14_H09, xmlcases/stem_in_waves.xml) in the shortest flume that keeps
  the wave at the stem right: the case of the coarse coupled-waves test
  (tests/coupling/test_stem_in_waves.cpp, docs/COUPLING.md "Stem in waves").

  Why these lengths (h = 0.35 m, wavelength 2.28 m):
  - paddle -> stem 0.75 m = 2.1 h: the paddle's evanescent modes decay as exp(-pi x / h), down
    to 1e-3 of their paddle value at the stem (docs/WAVES.md puts its generation gauge at
    0.5 m, 1 %), and the wave has lost least of its height along the flume (with this case's
    DBC and artificial viscosity it decays by ~10-16 % over the first wavelength);
  - beach 1.0 -> 3.25 m = 0.99 wavelength (beta 10 1/s, xi^2 profile), starting 0.25 m = 5
    envelope diameters behind the stem so that its wake is not damped; against the long
    flume's beach the wave at the stem is within 2 % in eta and 4 % in u (docs/COUPLING.md);
  - ramp 1 period (the waves are at full height at the stem from t ~ 2 s).
  The strip is 0.3 m wide (12 dp, the periodic neighbour grid needs >= 6 h = 0.26 m), periodic
  in y, the stem at its centre line y = 0.15 m; the stem gauges are beside it, 0.15 m across the
  flow (midway to its periodic image). Everything else as in stem_in_waves.xml: dp 0.025 m,
  envelope 0.05 m, added-mass filter 0.05 s and artificial viscosity (both needed for a stable
  exchange, docs/COUPLING.md), coefsound 10.
  The stem has 5 segments (2 dp = 0.05 m each, two layers of particles): with 10 (one layer
  each) it folds after two waves and the run stops at t = 3.4 s; with 5 it sways for the
  whole run (docs/COUPLING.md, "Stem in waves").
  About 29 000 particles, dt ~ 4e-4 s: the 5.6 s take ~10 min on one core, a few seconds of
  it in the stem's IDA, which restarts at every fluid step.
-->
<kelp name="stem_in_waves_short"
      description="Coarse stem in waves in a short 3D SPH flume (paddle to stem 0.75 m, 1-wavelength beach), H 0.09 m, T 1.4 s, h 0.35 m">
  <gravity acceleration="0 0 -9.81"/>
  <solver rtol="1e-4" atol="1e-9"/>
  <run mode="dynamic" end_time="5.6" output_interval="0.07"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="5" base="0.75 0.15 0" direction="0 0 1">
    <coupling envelope="0.05" lattice="cartesian" fill="filled" added_mass="1" filter_time="0.05"
              stages="corrector_only"/>
  </stem>
  <fluid dimension="3" dp="0.025" h_swl="0.35" coefsound="10" viscosity="artificial" alpha="0.01">
    <domain lo="-0.3 0 -0.125" hi="3.375 0.3 1.45" periodic="y"/>
    <fluid_box name="water" lo="0 0 0" hi="3.25 0.3 0.35" hydrostatic="true"/>
    <tank name="flume" lo="-0.175 0 0" hi="3.25 0.3 0.55" layers="3"/>
    <output particles="fluid"/>
    <!-- Madsen's 2nd-order paddle term, not the default complete one: the coupling's extremes
         are validated with it; with the complete term the 1 GPa stem with 1 ms joint damping
         trips the energy guard at 3.7 s (docs/COUPLING.md, "Not done"; not investigated). -->
    <wavemaker type="piston" wave="regular" order="2" second_order="madsen" height="0.09"
               period="1.4" ramp_periods="1" x="0" layers="3" record_interval="0.01"/>
    <damping_zone start="1.0" end="3.25" beta="10"/>
    <gauge name="eta_stem" quantity="elevation" point="0.75 0 0" interval="0.01"/>
    <gauge name="u_stem_z0175" quantity="velocity" point="0.75 0 0.175" interval="0.01"/>
  </fluid>
</kelp>
