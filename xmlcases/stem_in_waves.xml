<?xml version="1.0" encoding="UTF-8"?>
<!--
  The reference test Sr07_T14_H09 of the reference study: regular
  waves H = 0.09 m, T = 1.40 s in h = 0.35 m (wavelength 2.28 m, kh = 0.96) on the reference
  stem (L = 0.25 m, D = 0.01 m, E = 0.82 MPa, nu = 0.5, rho_s = 290 kg/m^3, 5 segments at the default dp)
  clamped upright on the bed and two-way coupled to a 3D SPH fluid (docs/COUPLING.md).

  Flume (the layout of xmlcases/flume3d_regular.xml, docs/WAVES.md): piston paddle face at
  x = 0 (2nd order, 2-period ramp), stem base at x = 2.25 m (1 wavelength from the paddle, the
  stem-gauge distance of docs/WAVES.md, on the lattice corner that every dp below shares) on
  the centre line y = 0.15 m of a strip 0.3 m wide with periodic sides (the stem's images are
  0.3 m = 30 D apart), damping beach 2.8 -> 5.25 m (beta 10 1/s, 1.07 wavelengths), coefsound
  10. Artificial viscosity (alpha 0.01) rather than the flume's laminar one, and an added-mass
  filter of 0.05 s: with laminar viscosity or a 5 ms filter the exchange with the light stem is
  unstable (docs/COUPLING.md, "Artificial added mass").

  Gauges (interval 0.01 s): elevation at the paddle-side generation point x = 0.5 m and at
  the stem's x, and horizontal velocity at the stem's x and z = 0.175 m (mid-depth); both stem
  gauges sit beside the stem, half a strip width (0.15 m) across the flow from it, i.e.
  midway between the stem and its periodic image, out of its wake and envelope.

  Outputs (snapshots every T/20 = 0.07 s, fluid particles only): fluid.h5/xmf, gauge_<name>.csv, paddle.csv, stem_tip.csv (tip position),
  results.h5/xmf (the centreline nodes and segment states at every snapshot),
  stem_coupling.csv (per chain advance: total fluid force Fx, Fy, Fz; moment about the base;
  the clamp's reaction force and moment on the stem; power, work).

  Resolution. The default dp = 0.025 m (2.5 D) is the coarse, runnable variant: the stem is an
  envelope of 2 dp = 0.05 m (2 x 2 particles per layer), its weight and EI those of the real
  stem, but the fluid sees the 5 cm envelope (section 4 dp^2 = 32 times the stem's): the sway
  and force are not the experiment's. The study's resolutions (the envelope is then the stem
  itself, D >= 2 dp):
     dp = D/4: set fluid.dp=0.0025    set stem.coupling.envelope=0.01
     dp = D/5: set fluid.dp=0.002     set stem.coupling.envelope=0.01
     dp = D/6: set fluid.dp=0.0016666666666666668 set stem.coupling.envelope=0.01
  plus set stem.segments=20 (or more) at those: the default 5 segments are 2 dp = 0.05 m long
  at dp = 0.025 m, the shortest that carries two layers of particles (with one layer, 10
  segments, the coarse stem folds in waves; kelp warns below 2 dp, docs/COUPLING.md).
  Every coordinate below is a multiple of 0.025 m and of 0.01 m, so the lattice (and the
  stem's base on a lattice corner) stays exact for all of them. Particle counts, dt and
  projected wall times: docs/COUPLING.md. The short flume for the CI test:
  xmlcases/stem_in_waves_short.xml.
-->
<kelp name="stem_in_waves"
      description="Reference test Sr07_T14_H09: the reference stem two-way coupled in a 3D SPH wave flume, H 0.09 m, T 1.4 s, h 0.35 m">
  <gravity acceleration="0 0 -9.81"/>
  <solver rtol="1e-4" atol="1e-9"/>
  <run mode="dynamic" end_time="13" output_interval="0.07"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="5" base="2.25 0.15 0" direction="0 0 1">
    <coupling envelope="0.05" lattice="cartesian" fill="filled" added_mass="1" filter_time="0.05"
              stages="corrector_only"/>
  </stem>
  <fluid dimension="3" dp="0.025" h_swl="0.35" coefsound="10" viscosity="artificial" alpha="0.01">
    <domain lo="-0.3 0 -0.125" hi="5.375 0.3 1.45" periodic="y"/>
    <fluid_box name="water" lo="0 0 0" hi="5.25 0.3 0.35" hydrostatic="true"/>
    <tank name="flume" lo="-0.175 0 0" hi="5.25 0.3 0.55" layers="3"/>
    <output particles="fluid"/>
    <!-- Madsen's 2nd-order paddle term, not the default complete one: the coupling's extremes
         are validated with it; with the complete term the 1 GPa stem with 1 ms joint damping
         trips the energy guard at 3.7 s (docs/COUPLING.md, "Not done"; not investigated). -->
    <wavemaker type="piston" wave="regular" order="2" second_order="madsen" height="0.09"
               period="1.4" ramp_periods="2" x="0" layers="3" record_interval="0.01"/>
    <damping_zone start="2.8" end="5.25" beta="10"/>
    <gauge name="eta_x050" quantity="elevation" point="0.5 0 0" interval="0.01"/>
    <gauge name="eta_stem" quantity="elevation" point="2.25 0 0" interval="0.01"/>
    <gauge name="u_stem_z0175" quantity="velocity" point="2.25 0 0.175" interval="0.01"/>
  </fluid>
</kelp>
