<?xml version="1.0"?>
<!-- N trajectory-optimizer workers sharing the /uam/rta stream (docs/reliability.md). Worker 0 is named
     uam_trajopt (its service is /uam_trajopt/optimize_trajectory), worker i >= 1 uam_trajopt_<i>.
     The file includes itself once per further worker.
     To run workers on other hosts: start this file there with the same ROS_MASTER_URI
     (first_index:=N so the names stay unique), or give each <node> a machine="..." attribute. -->
<launch>
  <!-- number of workers started by this file (>= 1) -->
  <arg name="num_workers" default="1"/>
  <!-- index of the first worker started here (names stay unique across hosts) -->
  <arg name="first_index" default="0"/>
  <!-- solver parameters: config/solver/trajopt.yaml -->
  <arg name="config" default="$(find uam_trajopt)/../../config/solver/trajopt.yaml"/>
  <!-- restart a worker that died (its aircraft move to the others meanwhile) -->
  <arg name="respawn" default="true"/>
  <!-- command prefix, e.g. "nice -n 10": the solver is background work -->
  <arg name="launch_prefix" default="nice -n 10"/>
  <arg name="output" default="screen"/>

  <node pkg="uam_trajopt" type="uam_trajopt_node" output="$(arg output)" respawn="$(arg respawn)" respawn_delay="1"
        name="$(eval 'uam_trajopt' if int(arg('first_index')) == 0 else 'uam_trajopt_' + str(arg('first_index')))"
        launch-prefix="$(arg launch_prefix)">
    <rosparam command="load" file="$(arg config)"/>
  </node>
  <include if="$(eval int(arg('num_workers')) > 1)" file="$(find uam_trajopt)/launch/workers.launch">
    <arg name="num_workers" value="$(eval int(arg('num_workers')) - 1)"/>
    <arg name="first_index" value="$(eval int(arg('first_index')) + 1)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="respawn" value="$(arg respawn)"/>
    <arg name="launch_prefix" value="$(arg launch_prefix)"/>
    <arg name="output" value="$(arg output)"/>
  </include>
</launch>
