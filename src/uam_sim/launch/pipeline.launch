<?xml version="1.0"?>
<!-- The whole arrival-management pipeline on simulated time (included by launch/scenario.launch and the rostests):
     uam_sim (traffic, /clock, replay) -> uam_scheduler -> uam_trajopt worker(s) -> uam_sim, plus rosbag record.
     Every node runs on /clock published by uam_sim (use_sim_time). The scheduler respawns after a crash
     (the sim re-announces every flying aircraft to the new scheduler epoch); the trajectory workers
     respawn unless respawn_trajopt is false (docs/reliability.md). -->
<launch>
  <!-- scenario name: config/scenarios/<scenario>.yaml; it names the scheduler profile (scheduler_profile:
       config/scheduler/<name>.yaml) and the vertiport (vertiport: config/vertiports/<name>.yaml), which the
       sim and the scheduler node read themselves (src/uam_sim/README.md "Scenario files") -->
  <arg name="scenario" default="emergent"/>
  <!-- the repository's config/ directory -->
  <arg name="config_dir" default="$(find uam_sim)/../../config"/>
  <arg name="trajopt_config" default="$(arg config_dir)/solver/trajopt.yaml"/>
  <!-- false: run without the scheduler / optimizer (the sim then holds or flies its kinematic fallback) -->
  <arg name="use_scheduler" default="true"/>
  <arg name="use_trajopt" default="true"/>
  <!-- number of trajectory-optimizer workers (uam_trajopt, uam_trajopt_1, ...; src/uam_trajopt/launch/workers.launch) -->
  <arg name="num_trajopt_workers" default="1"/>
  <!-- restart a trajectory worker that died (its aircraft move to the other workers meanwhile) -->
  <arg name="respawn_trajopt" default="true"/>
  <!-- simulated seconds per wall second; 0 = the scenario's time_factor -->
  <arg name="time_factor" default="0"/>
  <!-- replay a traffic CSV (id,class,entry_time_s,distance_m,bearing_deg,altitude_m[,vehicle_type,initial_soc])
       instead of generating seeded Poisson traffic; e.g. runs/<run>_traffic.csv written by analyze_bag -->
  <arg name="traffic_file" default=""/>
  <!-- record all /uam topics, /tf, /tf_static and /clock -->
  <arg name="record" default="true"/>
  <!-- bag path; empty = rosbag's own naming: $(arg runs_dir)/<scenario>_<local time>.bag -->
  <arg name="bag" default=""/>
  <arg name="runs_dir" default="$(find uam_sim)/../../runs"/>
  <!-- write the sim summary JSON here (empty: only the latched /uam/sim_summary topic) -->
  <arg name="summary_file" default=""/>
  <!-- LATE assignments: divert (true) or land late (false) -->
  <arg name="divert_late" default="false"/>
  <!-- LATE past the battery's latest time (the scheduler's latest_source LATEST_BATTERY): divert (true) or land late -->
  <arg name="divert_battery_late" default="true"/>
  <!-- the sim node ends the launch when the run is over (false inside rostests) -->
  <arg name="sim_required" default="true"/>
  <!-- further /uam/eta_requests listeners the sim waits for before starting the clock (a test node) -->
  <arg name="extra_eta_subscribers" default="0"/>
  <arg name="rviz" default="false"/>

  <param name="/use_sim_time" value="true"/>

  <!-- respawned after a crash; a new instance publishes a new epoch on /uam/scheduler_epoch. It loads the
       scenario's scheduler profile and takes the pad count from the scenario's vertiport. -->
  <node if="$(arg use_scheduler)" pkg="uam_scheduler" type="uam_scheduler_node" name="uam_scheduler" output="screen"
        respawn="true" respawn_delay="1">
    <param name="scenario_file" value="$(arg config_dir)/scenarios/$(arg scenario).yaml"/>
    <param name="config_dir" value="$(arg config_dir)"/>
  </node>

  <!-- nice: the solver is background work; the sim's clock and the bag recorder (whose subscriber queue holds
       100 messages) must not starve behind it on a small machine -->
  <include if="$(arg use_trajopt)" file="$(find uam_trajopt)/launch/workers.launch">
    <arg name="num_workers" value="$(arg num_trajopt_workers)"/>
    <arg name="config" value="$(arg trajopt_config)"/>
    <arg name="respawn" value="$(arg respawn_trajopt)"/>
    <arg name="launch_prefix" value="nice -n 10"/>
  </include>
  <!-- the scenario's forecast wind (wind.forecast), route_planner and no_fly for every worker's planning
       (after workers.launch: these values win over the solver config's) -->
  <include if="$(arg use_trajopt)" file="$(find uam_sim)/launch/trajopt_scenario_params.launch">
    <arg name="scenario_file" value="$(arg config_dir)/scenarios/$(arg scenario).yaml"/>
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="num_workers" value="$(arg num_trajopt_workers)"/>
  </include>

  <node pkg="uam_sim" type="uam_sim_node" name="uam_sim" output="screen" required="$(arg sim_required)">
    <param name="config_dir" value="$(arg config_dir)"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="traffic_file" value="$(arg traffic_file)"/>
    <param name="summary_file" value="$(arg summary_file)"/>
    <param name="time_factor" value="$(arg time_factor)"/>
    <param name="divert_late" value="$(arg divert_late)"/>
    <param name="divert_battery_late" value="$(arg divert_battery_late)"/>
    <!-- start the clock only when the scheduler and the recorder listen and the optimizer is up -->
    <param name="min_eta_subscribers" value="$(eval int(arg('use_scheduler')) + int(arg('record')) + int(arg('extra_eta_subscribers')))"/>
    <param name="wait_for_recorder" value="$(arg record)"/>
    <param name="wait_for_service" value="$(eval '/uam_trajopt/optimize_trajectory' if arg('use_trajopt') else '')"/>
    <param name="startup_timeout_s" value="30.0"/>
    <param name="settle_time_s" value="1.5"/>
    <param name="shutdown_delay_s" value="1.5"/>
    <!-- end of run: stop the scheduler and every optimizer worker (uam_trajopt*) before the summary counts are
         taken, so that no /uam message follows them (an optimizer backlog would otherwise publish after the run) -->
    <param name="stop_nodes_at_end" value="$(eval ('uam_scheduler ' if arg('use_scheduler') else '') + ('uam_trajopt*' if arg('use_trajopt') else ''))"/>
  </node>

  <group if="$(arg record)">
    <node if="$(eval arg('bag') != '')" pkg="rosbag" type="record" name="uam_bag_recorder" output="log"
          args="-O $(arg bag) --regex '(/uam/.*|/tf|/tf_static|/clock)'"/>
    <node if="$(eval arg('bag') == '')" pkg="rosbag" type="record" name="uam_bag_recorder" output="log"
          args="-o $(arg runs_dir)/$(arg scenario) --regex '(/uam/.*|/tf|/tf_static|/clock)'"/>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find uam_sim)/launch/uam.rviz"/>
</launch>
