<?xml version="1.0"?>
<!-- an attribute given twice -->
<kelp name="bad">
  <run mode="dynamic" end_time="1" output_interval="0.1"/>
  <stem name="s1" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="20" base="0 0 0" direction="1 0 0"
        segments="40"/>
</kelp>
