<?xml version="1.0"?>
<!-- One scenario end to end: config/scenarios/<scenario>.yaml (traffic, seed, time factor) names its scheduler
     profile (config/scheduler/) and its vertiport (config/vertiports/); the sim and the scheduler read them.
       roslaunch launch/scenario.launch                      (emergent: 1 pad, 10 arrivals in 30 min)
       roslaunch launch/scenario.launch scenario:=expanded   (4 pads, 100 arrivals in one hour)
       roslaunch launch/scenario.launch scenario:=windy      (emergent traffic, 10 m/s westerly forecast, turbulent truth)
     A scenario's wind (wind.forecast / wind.truth / wind.turbulence), route_planner and no_fly come from its YAML:
     the sim flies the truth, the trajectory workers get the forecast file, the planner and the no-fly file as
     ~wind_file, ~route_planner, ~no_fly_file (src/uam_sim/README.md "Wind in the sim").
     `make run SCENARIO=<name>` runs this file with scenario:=<name>. A new scenario is one new YAML file.
     Args (all optional): scenario (emergent), time_factor (0 = the scenario's), use_trajopt, use_scheduler,
     traffic_file (replay a traffic CSV), record, bag (output path), summary_file, divert_late, divert_battery_late (true), rviz,
     num_trajopt_workers (1), respawn_trajopt (true), battery_aware (true), assess_max_wait_s (the profile's). See src/uam_sim/launch/pipeline.launch. -->
<launch>
  <arg name="scenario" default="emergent" doc="config/scenarios/NAME.yaml"/>
  <arg name="time_factor" default="0"/>
  <arg name="use_trajopt" default="true"/>
  <arg name="use_scheduler" default="true"/>
  <arg name="traffic_file" default=""/>
  <arg name="record" default="true"/>
  <arg name="bag" default=""/>
  <arg name="summary_file" default=""/>
  <arg name="divert_late" default="false"/>
  <arg name="divert_battery_late" default="true" doc="LATE past the battery's latest time: divert"/>
  <arg name="rviz" default="false"/>
  <arg name="num_trajopt_workers" default="1"/>
  <arg name="respawn_trajopt" default="true"/>
  <!-- true: the scheduler takes each aircraft's latest time from its battery (the optimizer's
       /uam_trajopt/assess_arrival; docs/scheduling.md "Latest time from the battery"); false: battery-blind
       (latest = ETA + U), the baseline of a comparison -->
  <arg name="battery_aware" default="true"/>
  <param name="/uam_scheduler/battery_aware" value="$(arg battery_aware)"/>
  <!-- wall time [s] an aircraft's first request waits for its battery assessment before the scheduler submits it on
       the nominal latest time; "" = the scheduler profile's (2 s). Assessments in wind take longer (SCENARIO=windy:
       3-6 s wall per EHang), so there: assess_max_wait_s:=8 -->
  <arg name="assess_max_wait_s" default=""/>
  <param if="$(eval str(arg('assess_max_wait_s')) != '')" name="/uam_scheduler/assess_max_wait_s" type="double"
         value="$(arg assess_max_wait_s)"/>
  <include file="$(find uam_sim)/launch/pipeline.launch">
    <arg name="scenario" value="$(arg scenario)"/>
    <arg name="time_factor" value="$(arg time_factor)"/>
    <arg name="use_trajopt" value="$(arg use_trajopt)"/>
    <arg name="use_scheduler" value="$(arg use_scheduler)"/>
    <arg name="traffic_file" value="$(arg traffic_file)"/>
    <arg name="record" value="$(arg record)"/>
    <arg name="bag" value="$(arg bag)"/>
    <arg name="summary_file" value="$(arg summary_file)"/>
    <arg name="divert_late" value="$(arg divert_late)"/>
    <arg name="divert_battery_late" value="$(arg divert_battery_late)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="num_trajopt_workers" value="$(arg num_trajopt_workers)"/>
    <arg name="respawn_trajopt" value="$(arg respawn_trajopt)"/>
  </include>
</launch>
