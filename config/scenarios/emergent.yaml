# Emergent operations: a single pad, 10 arrivals in 30 minutes, 50/50 winged/wingless mix.
# Times are seconds after the scenario start; angles in degrees (ENU: 0 = east, counter-clockwise);
# bearing = direction from the vertiport to the entry point. Each airway gives either `count`
# (exactly n arrivals uniform in the window) or `rate_per_hour` (Poisson process in the window).
name: emergent
seed: 42
scheduler_profile: emergent   # config/scheduler/<name>.yaml: operations, method, separations (docs/scheduling.md)
vertiport: single_pad          # config/vertiports/<name>.yaml: pads (the pad count), metering gates
start_time_s: 1000.0        # ROS time of the scenario start (the sim's /clock begins here) [s]
time_factor: 50.0           # simulated seconds per wall second (launch arg time_factor overrides)
max_duration_s: 7200.0      # hard stop [s]
airways:
  - name: wingless_east
    vehicle_type: ehang184  # config/vehicles/<vehicle_type>.yaml
    vehicle_class: wingless
    count: 5
    window_start_s: 0.0
    window_end_s: 1800.0
    bearing_deg: 0.0
    bearing_spread_deg: 15.0
    start_distance_m: 20000.0
    cruise_altitude_m: 500.0
    initial_soc_min: 0.8
    initial_soc_max: 0.95
  - name: winged_north
    vehicle_type: vahana
    vehicle_class: winged
    count: 5
    window_start_s: 0.0
    window_end_s: 1800.0
    bearing_deg: 90.0
    bearing_spread_deg: 15.0
    start_distance_m: 20000.0
    cruise_altitude_m: 500.0
    initial_soc_min: 0.8
    initial_soc_max: 0.95
