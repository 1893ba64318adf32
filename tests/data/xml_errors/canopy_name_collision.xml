<?xml version="1.0"?>
<!-- an explicit stem named like one a canopy generates -->
<kelp name="bad">
  <run mode="static" end_time="1" output_interval="0.1"/>
  <stem name="c0_001" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="10" base="-1 0 0" direction="0 0 1"/>
  <canopy name="c0" lo="0 0" hi="0.2 0.2" spacing="0.1" arrangement="aligned">
    <stem length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
          density="290" segments="10" base="0 0 0" direction="0 0 1"/>
  </canopy>
</kelp>
