#set fluid.dp=0.02
#set fluid.domain.outflow=remove
#set fluid.gauge[p].interval=0.01
<kelp name="seed">
  <gravity acceleration="0 0 -9.81"/>
  <run mode="dynamic" end_time="0.1" output_interval="0.05"/>
  <fluid dimension="2" dp="0.01">
    <domain lo="-0.04 0 -0.04" hi="0.44 0 0.4"/>
    <fluid_box name="water" lo="0 0 0" hi="0.4 0 0.2"/>
    <tank name="tank" lo="0 0 0" hi="0.4 0 0.24"/>
    <gauge name="p" quantity="pressure" point="0.2 0 0.05"/>
    <output interval="0.05" particles="fluid"/>
  </fluid>
</kelp>
