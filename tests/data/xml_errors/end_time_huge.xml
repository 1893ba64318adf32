<?xml version="1.0"?>
<!-- 1e300 s of output frames every 0.1 s -->
<kelp name="bad">
  <run mode="dynamic" end_time="1e300" output_interval="0.1"/>
  <stem name="s1" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" base="0 0 0" direction="1 0 0"/>
</kelp>
