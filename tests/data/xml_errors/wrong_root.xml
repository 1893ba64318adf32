<?xml version="1.0"?>
<!-- root element must be <kelp> -->
<case name="bad">
  <run mode="dynamic" end_time="1" output_interval="0.1"/>
</case>
