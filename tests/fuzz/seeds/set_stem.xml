#set stem.segments=40
#set solver.rtol=1e-9
#set stem[stem].line_load.q=0.004
<kelp name="seed">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="static" end_time="1" output_interval="0.5"/>
  <stem name="stem" length="0.25" diameter="0.01" youngs_modulus="0.82e6" poisson_ratio="0.5"
        density="290" segments="10" base="0 0 0" direction="1 0 0">
    <line_load q="0.002" direction="0 0 -1"/>
  </stem>
</kelp>
