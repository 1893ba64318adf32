<?xml version="1.0"?>
<!-- a random canopy asking for more stems than random placement fits: refused after a bounded
     search with the count placed -->
<kelp name="bad">
  <run mode="static" end_time="1" output_interval="0.1"/>
  <canopy name="c0" lo="0 0" hi="0.5 0.5" density="9000" arrangement="random" seed="11">
    <stem length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
          density="290" segments="10" base="0 0 0" direction="0 0 1"/>
  </canopy>
</kelp>
