<?xml version="1.0" encoding="UTF-8"?>
<!--
  Reference stem upright in a steady uniform current: static reconfiguration with Morison
  hydrodynamics (reduced order: prescribed flow, no fluid particles).
  Stem: L = 0.25 m, D = 0.01 m, E = 0.82 MPa, rho_s = 290 kg/m^3, nu = 0.5, N = 40 Hencky
  segments, clamped at the bed (z = 0) pointing up. Water depth 0.5 m (the stem is fully
  submerged), current U = 0.1 m/s along +x, uniform over depth.
  Forces: normal drag 1/2 rho C_D D U_n^2 with a constant C_D = 1.95 (Luhar & Nepf's steady
  value), no skin friction (cf = 0), buoyancy of the submerged volume and the stem's weight.
  Cauchy number Ca = rho C_D D U^2 L^3 / (2 E I) = 3.79, buoyancy parameter
  B = (rho - rho_s) g A L^3 / (E I) = 21.2.
  Reference (tests/hydro): shooting on the planar elastica with the flow-normal drag
  q(theta) = 1/2 rho C_D D U^2 cos^2(theta) and the net buoyancy (rho - rho_s) A g per length;
  the Cauchy sweep Ca = 0.1 ... 1000 runs this file with
  set gravity.acceleration="0 0 0" (no weight, no buoyancy) and
  set hydrodynamics.current.speed=U.
-->
<kelp name="stem_in_current"
      description="Reference stem upright in a steady current (Morison drag + buoyancy), static reconfiguration">
  <gravity acceleration="0 0 -9.81"/>
  <solver rtol="1e-8" atol="1e-10"/>
  <run mode="static" end_time="60" output_interval="0.05" tolerance="1e-8"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="40" joints="hencky" base="0 0 0" direction="0 0 1"/>
  <hydrodynamics model="morison" fluid_density="1000" drag="constant" cd="1.95" cf="0" ca="1">
    <current depth="0.5" speed="0.1" direction="1 0 0" profile="uniform"/>
  </hydrodynamics>
</kelp>
