<?xml version="1.0" encoding="UTF-8"?>
<!--
  Static cantilever under a uniform line load (reference study stem).
  A horizontal stem along +x, clamped at the origin, no gravity: L = 0.25 m, D = 0.01 m,
  E = 0.82 MPa, rho = 290 kg/m^3, nu = 0.5; N = 40 Hencky segments; dead load q = 0.002 N/m
  along -z. The damped dynamics run until the stem comes to rest (static mode).
  Analytical reference (small-deflection Euler-Bernoulli):
    w(x) = q x^2 (6 L^2 - 4 L x + x^2) / (24 E I),   I = pi D^4 / 64,
    tip  w(L) = q L^4 / (8 E I) = 2.43 mm.
-->
<kelp name="cantilever_static"
      description="Clamped horizontal stem under a uniform line load; checked against w(x) = q x^2 (6L^2 - 4Lx + x^2)/(24EI)">
  <solver rtol="1e-9" atol="1e-12"/>
  <run mode="static" end_time="60" output_interval="0.05" tolerance="1e-10"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="40" joints="hencky" base="0 0 0" direction="1 0 0">
    <line_load q="0.002" direction="0 0 -1"/>
  </stem>
</kelp>
