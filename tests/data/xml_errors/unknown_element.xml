<?xml version="1.0"?>
<!-- misspelt element <stme> -->
<kelp name="bad">
  <run mode="dynamic" end_time="1" output_interval="0.1"/>
  <stme name="s1"/>
</kelp>
