<?xml version="1.0" encoding="UTF-8"?>
<!--
  A generated canopy (docs/CANOPY.md, "Generated canopies"): 2 x 2 copies of the reference stem
  of stem_in_current.xml on an aligned lattice of spacing 0.1 m in the region 0..0.2 m x
  0..0.2 m of the bed (stems canopy0_000 .. canopy0_003 at x, y = 0.05 or 0.15 m), in the same
  steady uniform current with Morison drag and buoyancy (prescribed flow, no fluid particles),
  relaxed to static equilibrium.
  Stem: L = 0.25 m, D = 0.01 m, E = 0.82 MPa, rho_s = 290 kg/m^3, nu = 0.5, N = 20 Hencky
  segments, clamped at the bed (z = 0) pointing up; water depth 0.5 m, U = 0.1 m/s along +x,
  C_D = 1.95. In a prescribed flow the stems do not shelter one another, so every stem bends
  exactly as the same stem alone (tests/tools/test_canopy_cli.py checks it against a single
  <stem> run). Output: canopy0.csv (every stem's base and tip at every output time) and
  canopy0_000_tip.csv ... canopy0_003_tip.csv.
-->
<kelp name="canopy_morison_current"
      description="A 2 x 2 aligned canopy of reference stems in a steady current (Morison), static">
  <gravity acceleration="0 0 -9.81"/>
  <solver rtol="1e-8" atol="1e-10"/>
  <run mode="static" end_time="30" output_interval="0.1" tolerance="1e-7"/>
  <canopy name="canopy0" lo="0 0" hi="0.2 0.2" spacing="0.1" arrangement="aligned">
    <stem length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
          density="290" segments="20" joints="hencky" base="0 0 0" direction="0 0 1"/>
  </canopy>
  <hydrodynamics model="morison" fluid_density="1000" drag="constant" cd="1.95" cf="0" ca="1">
    <current depth="0.5" speed="0.1" direction="1 0 0" profile="uniform"/>
  </hydrodynamics>
</kelp>
