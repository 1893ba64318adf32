<?xml version="1.0" encoding="UTF-8"?>
<!--
  Free vibration of a cantilever in its first mode (reference study stem).
  A horizontal stem along +x, clamped at the origin, no gravity, no load: L = 0.25 m,
  D = 0.01 m, E = 0.82 MPa, rho = 290 kg/m^3, nu = 0.5; N = 20 Hencky segments. At t = 0 the
  stem is straight and moves with the first-mode shape, tip speed 0.01 m/s along +z.
  Analytical reference (Euler-Bernoulli, small amplitude):
    omega1 = 1.8751^2 sqrt(E I / (rho A L^4)) = 7.48 rad/s   (period T1 = 0.840 s),
    tip  w(L, t) = (v_tip / omega1) sin(omega1 t).
  end_time = 4.3 s covers a bit more than 5 periods.
  Solver: BDF order capped at 2 (A-stable, so the undamped chain's high-frequency modes are
  damped numerically instead of forcing tiny steps) with rtol 1e-6, atol 1e-9 m. Measured with
  these settings: period error vs omega1 1.4e-3 (the N = 20 discretisation error), amplitude
  change over 5 cycles < 2e-5, about 6 s wall on one core; rtol 1e-9/atol 1e-12 gives the same
  answer in 17 s.
-->
<kelp name="cantilever_dynamic"
      description="Clamped horizontal stem released with a first-mode velocity; checked against w_tip = (v_tip/omega1) sin(omega1 t)">
  <solver rtol="1e-6" atol="1e-9" max_order="2"/>
  <run mode="dynamic" end_time="4.3" output_interval="0.005"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" joints="hencky" base="0 0 0" direction="1 0 0">
    <initial_velocity shape="first_mode" tip_speed="0.01" direction="0 0 1"/>
  </stem>
</kelp>
