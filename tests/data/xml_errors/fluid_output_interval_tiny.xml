<?xml version="1.0"?>
<!-- a snapshot every 1e-300 s -->
<kelp name="bad">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="1" output_interval="0.02"/>
  <fluid dimension="2" dp="0.01" h_swl="0.5">
    <domain lo="-0.04 0 -0.04" hi="1.29 0 1"/>
    <fluid_box name="column" lo="0 0 0" hi="0.25 0 0.5" hydrostatic="false"/>
    <tank name="tank" lo="0 0 0" hi="1.25 0 0.625" layers="3"/>
    <output interval="1e-300"/>
  </fluid>
</kelp>
