<launch>
  <!-- uam_scheduler node; config_file: a config/scheduler/*.yaml parameter file.
       respawn: the node restarts respawn_delay s after it exits; it publishes a new epoch on
       /uam/scheduler_epoch and the aircraft re-announce themselves (docs/reliability.md). -->
  <arg name="config_file" default="$(dirname)/../../../config/scheduler/emergent.yaml"/>
  <arg name="output" default="screen"/>
  <arg name="respawn_delay" default="1" doc="seconds between the node's exit and its restart"/>
  <node pkg="uam_scheduler" type="uam_scheduler_node" name="uam_scheduler" output="$(arg output)"
        respawn="true" respawn_delay="$(arg respawn_delay)">
    <rosparam command="load" file="$(arg config_file)"/>
  </node>
</launch>
