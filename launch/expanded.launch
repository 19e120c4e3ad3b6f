<?xml version="1.0"?>
<!-- Early expanded operations: 4 pads, 100 arrivals in one hour (50 winged + 50 wingless)
     (config/scenarios/expanded.yaml). `SCENARIO=expanded make run` runs this one.
     Args (all optional): time_factor (0 = scenario's 150), use_trajopt, use_scheduler, traffic_file
     (replay a traffic CSV), record, bag (output path), divert_late, rviz, num_trajopt_workers (1),
     respawn_trajopt (true). See src/uam_sim/launch/pipeline.launch. -->
<launch>
  <arg name="time_factor" default="0"/>
  <arg name="use_trajopt" default="true"/>
  <arg name="use_scheduler" default="true"/>
  <arg name="traffic_file" default=""/>
  <arg name="record" default="true"/>
  <arg name="bag" default=""/>
  <arg name="summary_file" default=""/>
  <arg name="divert_late" default="false"/>
  <arg name="rviz" default="false"/>
  <arg name="num_trajopt_workers" default="1"/>
  <arg name="respawn_trajopt" default="true"/>
  <include file="$(find uam_sim)/launch/pipeline.launch">
    <arg name="scenario" value="expanded"/>
    <arg name="ops" value="expanded"/>
    <arg name="time_factor" value="$(arg time_factor)"/>
    <arg name="use_trajopt" value="$(arg use_trajopt)"/>
    <arg name="use_scheduler" value="$(arg use_scheduler)"/>
    <arg name="traffic_file" value="$(arg traffic_file)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="bag" value="$(arg bag)"/>
    <arg name="summary_file" value="$(arg summary_file)"/>
    <arg name="divert_late" value="$(arg divert_late)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="num_trajopt_workers" value="$(arg num_trajopt_workers)"/>
    <arg name="respawn_trajopt" value="$(arg respawn_trajopt)"/>
  </include>
</launch>
