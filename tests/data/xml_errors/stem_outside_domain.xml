<?xml version="1.0"?>
<!-- a coupled stem whose base lies outside the fluid domain -->
<kelp name="bad">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="0.1" output_interval="0.01"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="10" base="0.5 0 0" direction="0 0 1">
    <coupling envelope="0.02"/>
  </stem>
  <fluid dimension="3" dp="0.01" h_swl="0.35">
    <domain lo="-0.08 -0.08 -0.04" hi="0.08 0.08 0.565"/>
    <fluid_box name="water" lo="-0.04 -0.04 0" hi="0.04 0.04 0.35"/>
    <tank name="tank" lo="-0.04 -0.04 0" hi="0.04 0.04 0.5" layers="3"/>
  </fluid>
</kelp>
