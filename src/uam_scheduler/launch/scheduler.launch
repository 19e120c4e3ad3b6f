<launch>
  <!-- uam_scheduler node. scenario_file: a config/scenarios/*.yaml; the node loads the scheduler profile it
       names (scheduler_profile) and takes the pad count from its vertiport (docs/scheduling.md "Configuration").
       respawn: the node restarts respawn_delay s after it exits; it publishes a new epoch on
       /uam/scheduler_epoch and the aircraft re-announce themselves (docs/reliability.md). -->
  <arg name="scenario_file" default="$(dirname)/../../../config/scenarios/emergent.yaml"/>
  <arg name="output" default="screen"/>
  <arg name="respawn_delay" default="1" doc="seconds between the node's exit and its restart"/>
  <arg name="battery_aware" default="true" doc="latest time from the battery (docs/scheduling.md); false: battery-blind"/>
  <node pkg="uam_scheduler" type="uam_scheduler_node" name="uam_scheduler" output="$(arg output)"
        respawn="true" respawn_delay="$(arg respawn_delay)">
    <param name="scenario_file" value="$(arg scenario_file)"/>
    <param name="battery_aware" value="$(arg battery_aware)"/>
  </node>
</launch>
