<launch>
  <!-- uam_trajopt node alone: service /uam_trajopt/optimize_trajectory, /uam/rta -> /uam/trajectories.
       Example: rosservice call /uam_trajopt/optimize_trajectory "{vehicle_type: ehang184, conop: 0, time_to_arrival: 1500}"
       Battery (own callback queue and thread, no arg needed; ~battery_* parameters in README "Battery in the optimizer"):
       rosservice call /uam_trajopt/assess_arrival "{vehicle_type: ehang184, conop: 1, state_of_charge: 0.95}" -->
  <arg name="config" default="$(find uam_trajopt)/../../config/solver/trajopt.yaml"/>
  <!-- restart the optimizer if it dies; on start it learns every current assignment from the
       latched /uam/schedule and plans those without a trajectory -->
  <arg name="respawn" default="true"/>
  <node pkg="uam_trajopt" type="uam_trajopt_node" name="uam_trajopt" output="screen" respawn="$(arg respawn)"
        respawn_delay="1">
    <rosparam command="load" file="$(arg config)"/>
  </node>
</launch>
