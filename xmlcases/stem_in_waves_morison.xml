<?xml version="1.0" encoding="UTF-8"?>
<!--
  Reference stem in the reference regular wave, Morison hydrodynamics (the fast reduced-order
  counterpart of the coupled SPH case: same stem, same wave, same output format).
  Wave: second-order Stokes, H = 0.09 m, T = 1.40 s, h = 0.35 m, travelling along +x, a crest
  at the stem base (x = 0) at t = 0. k h = 0.963, wavelength 2.28 m, Ursell number 10.9.
  Stem: L = 0.25 m, D = 0.01 m, E = 0.82 MPa, rho_s = 290 kg/m^3, nu = 0.5, N = 20 Hencky
  segments, clamped at the bed (z = 0) pointing up; fully submerged (h - H/2 > L).
  Forces: drag with the Luhar & Nepf law C_D = max(1.95, 10 KC^(-1/3)), KC = U_w T / D from
  the local first-order orbital velocity amplitude (U_w = 0.18 m/s at the bed, 0.225 m/s at
  the tip: KC = 25 ... 32, C_D = 3.4 ... 3.2), added-mass coefficient C_A = 1 (inertia
  coefficient 2), skin friction C_F = 0.01, buoyancy and weight.
  10 waves (14 s), starting from rest under a crest. Solver rtol = atol = 1e-6 with BDF order
  <= 2: against rtol 1e-9 / atol 1e-10 the tip differs by 1.1e-5 m at t = 2.8 s (2e-4 of the
  sway); the tight run needs 160x more steps. 401 frames (T / 40).
  Measured (waves 6-10, periodic): tip sway x from -0.045 to +0.089 m (amplitude 0.067 m, mean
  +0.025 m downstream of the base: the second-order crest/trough asymmetry under quadratic
  drag), lowest tip z 0.231 m; total horizontal fluid force on the stem -0.042 ... +0.074 N
  (amplitude 0.058 N); 3.3 s CPU on one core.
-->
<kelp name="stem_in_waves_morison"
      description="Reference stem in 2nd-order Stokes waves H 0.09 m, T 1.4 s, h 0.35 m; Morison drag, added mass, buoyancy">
  <gravity acceleration="0 0 -9.81"/>
  <solver rtol="1e-6" atol="1e-6" max_order="2"/>
  <run mode="dynamic" end_time="14" output_interval="0.035"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" joints="hencky" base="0 0 0" direction="0 0 1"/>
  <hydrodynamics model="morison" fluid_density="1000" drag="luhar_nepf" cf="0.01" ca="1">
    <waves theory="stokes2" height="0.09" period="1.4" depth="0.35" phase_at="0" phase="0"/>
  </hydrodynamics>
</kelp>
