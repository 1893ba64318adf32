<?xml version="1.0" encoding="UTF-8"?>
<!--
  Hydrostatic tank: still water h = 0.35 m deep in a square tank 0.08 m wide (SPH,
  3D), with the reference stem (L = 0.25 m, D = 0.01 m, E = 0.82 MPa, nu = 0.5, rho_s = 290
  kg/m^3, 10 segments) clamped upright at the centre of the bed and two-way coupled to the
  fluid (docs/COUPLING.md). The stem must stay upright and the fluid force on it must be
  hydrostatic.

  Reference: the stem's particles stand on the bed's particles, so no water reaches its base;
  the pressure acts on its sides and top only, and the vertical force is
      F_z = -rho0 g (h - L) A_section   (down; not Archimedes' +rho0 g A L)
  with A_section the section the particles realise: on the cartesian lattice n dp^2, the n
  lattice cells of dp^2 whose centres lie within the envelope (here dp = D = 0.01 m and
  envelope 2 dp = 0.02 m: 4 dp^2 = 4e-4 m^2, F_z = -0.3924 N; Archimedes +0.981 N). The side
  force is zero and the tip stays within 1 % of L.

  Resolution: dp = D = 0.01 m (the CI size of tests/coupling), 8 x 8 x 35 fluid particles, 3
  wall layers, about 8000 particles, dt ~ 7e-5 s (c0 = 20 sqrt(g h) = 37 m/s); about 25 s of
  wall time for 0.1 s on one core. Finer: set fluid.dp=0.005 set stem.coupling.envelope=0.01
  (D = 2 dp needs no envelope; about 10 times the work); the stem's base stays on a lattice
  corner (x = 0) for any dp that divides 0.04 m. Outputs: fluid.h5/xmf, results.h5/xmf
  (stem frames), stem_tip.csv, stem_coupling.csv (fluid force, base moment, power, work).
  The chain runs at IDA rtol 1e-4 (positions to ~1e-5 m << dp), as in coupling/stem_tank.cpp.
-->
<kelp name="hydrostatic_tank" description="Still-water tank with the reference stem clamped upright, two-way coupled">
  <gravity acceleration="0 0 -9.81"/>
  <solver rtol="1e-4" atol="1e-9"/>
  <run mode="dynamic" end_time="0.1" output_interval="0.01"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="10" base="0 0 0" direction="0 0 1">
    <coupling envelope="0.02" lattice="cartesian" fill="filled" added_mass="1" filter_time="0.005"
              stages="corrector_only"/>
  </stem>
  <fluid dimension="3" dp="0.01">
    <domain lo="-0.08 -0.08 -0.04" hi="0.08 0.08 0.565"/>
    <fluid_box name="water" lo="-0.04 -0.04 0" hi="0.04 0.04 0.35" hydrostatic="true"/>
    <tank name="tank" lo="-0.04 -0.04 0" hi="0.04 0.04 0.39" layers="3"/>
    <gauge name="p_mid" quantity="pressure" point="0.03 0.03 0.175"/>
  </fluid>
</kelp>
