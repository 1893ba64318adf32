<?xml version="1.0" encoding="UTF-8"?>
<!--
  DualSPHysics 5.4's 3D dam break (examples/main/01_DamBreak) rebuilt in kelp's XML: the speed
  reference of the SPH core (bench/RESULTS.md). Tank 1.6 x 0.67 x 0.4 m with its origin at (0, 0, 0), walls on the
  bottom and the four sides (3 layers); water 0.4 x 0.67 x 0.3 m at the origin; an obstacle
  0.12 x 0.12 x 0.45 m at (0.9, 0.24, 0). dp = 0.0085 m; coefh 1, CFL 0.2, coefsound 20
  (h_swl 0.3 m), artificial viscosity alpha 0.1, Fourtakas delta 0.1, DBC, cubic spline,
  Verlet. Built exactly like bench/sph_dambreak.cpp (same particles, same order, density rho0
  at t = 0; tests/sph/test_scene.cpp checks it): 266 799 particles, 129 955 fluid.
  `kelp info bench/dambreak3d.xml` prints the figures; kelp run with the option
  set run.end_time=0.01 runs a short piece.
-->
<kelp name="dambreak3d" description="DualSPHysics 5.4 3D dam break with an obstacle">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="1.5" output_interval="0.05"/>
  <fluid dimension="3" dp="0.0085" kernel="cubic_spline" coefh="1" cfl="0.2" coefsound="20"
         h_swl="0.3" viscosity="artificial" alpha="0.1" diffusion="fourtakas" delta="0.1"
         scheme="verlet" boundary="dbc">
    <domain lo="-0.034 -0.034 -0.034" hi="1.634 0.704 1"/>
    <fluid_box name="water" lo="0 0 0" hi="0.4 0.67 0.3" hydrostatic="false"/>
    <tank name="tank" lo="0 0 0" hi="1.6 0.67 0.4" layers="3"/>
    <boundary_box name="obstacle" lo="0.9 0.24 0" hi="1.02 0.36 0.45"/>
  </fluid>
</kelp>
