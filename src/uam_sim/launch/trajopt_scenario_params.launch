<?xml version="1.0"?>
<!-- The scenario's wind, route planner and no-fly zones as the private parameters of trajectory workers
     first_index .. first_index + num_workers - 1 (uam_trajopt, uam_trajopt_1, ...: src/uam_trajopt/launch/workers.launch):
     wind_file (the resolved wind.forecast file, "" = calm), route_planner (straight | mdp | ocp), no_fly_file
     ("" = none). The values come from `rosrun uam_sim uam_scenario_param`, which loads and checks the whole
     scenario: a bad one stops the launch before any node starts. The file includes itself once per further worker. -->
<launch>
  <arg name="scenario_file"/>
  <arg name="config_dir"/>
  <arg name="num_workers" default="1"/>
  <arg name="first_index" default="0"/>
  <arg name="worker" value="$(eval '/uam_trajopt' if int(arg('first_index')) == 0 else '/uam_trajopt_' + str(arg('first_index')))"/>
  <arg name="query" value="rosrun uam_sim uam_scenario_param --scenario-file $(arg scenario_file) --config-dir $(arg config_dir) --key"/>
  <param name="$(arg worker)/wind_file" type="str" command="$(arg query) wind_file"/>
  <param name="$(arg worker)/route_planner" type="str" command="$(arg query) route_planner"/>
  <param name="$(arg worker)/no_fly_file" type="str" command="$(arg query) no_fly_file"/>
  <include if="$(eval int(arg('num_workers')) > 1)" file="$(find uam_sim)/launch/trajopt_scenario_params.launch">
    <arg name="scenario_file" value="$(arg scenario_file)"/>
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="num_workers" value="$(eval int(arg('num_workers')) - 1)"/>
    <arg name="first_index" value="$(eval int(arg('first_index')) + 1)"/>
  </include>
</launch>
