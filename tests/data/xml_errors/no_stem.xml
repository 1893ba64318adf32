<?xml version="1.0"?>
<!-- no <stem> element -->
<kelp name="bad">
  <run mode="dynamic" end_time="1" output_interval="0.1"/>
</kelp>
