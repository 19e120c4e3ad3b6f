# Battery-aware arrival management: emergent operations (one pad), an hour of mixed traffic dense enough to
# force delays (28 arrivals in an hour on one pad), aircraft entering with part of their charge (docs/battery.md "In the loop").
# Entry distances and charges are chosen so that every aircraft can land above its 20 % reserve on time
# (EHang 12 km out with 65-85 % charge: the battery allows 100-400 s of delay beyond its earliest arrival at
# MF1; Vahana 20 km out with 60-80 %: 160-470 s), while the delays the traffic forces on one pad are longer
# for some of them. Run it battery-aware (the default) and battery-blind:
#   make run SCENARIO=battery
#   make run SCENARIO=battery LAUNCH_ARGS="battery_aware:=false"
# (benchmarks/battery_scenario.sh runs both and writes the comparison table).
# Times are seconds after the scenario start; angles in degrees (ENU: 0 = east, counter-clockwise);
# bearing = direction from the vertiport to the entry point.
name: battery
seed: 11
scheduler_profile: emergent   # config/scheduler/<name>.yaml: operations, method, separations (docs/scheduling.md)
vertiport: single_pad          # config/vertiports/<name>.yaml: pads (the pad count), metering gates
start_time_s: 1000.0        # ROS time of the scenario start (the sim's /clock begins here) [s]
time_factor: 50.0           # simulated seconds per wall second (launch arg time_factor overrides)
max_duration_s: 9000.0      # hard stop [s]
battery_spread: false       # true: each aircraft's cells drawn from the pack's capacity / resistance spread
battery_telemetry:          # pack telemetry (/uam/battery_states) and the onboard SoC filter (docs/battery_estimation.md)
  rate_hz: 1.0              # samples per simulated second, (0, 1]; 0 = off (aircraft report the true SoC)
  voltage_noise_std_V: 0.01 # noise of each series-cell voltage [V]
  current_noise_std_A: 1.0  # noise of the pack current [A]
  temperature_noise_std_K: 0.5
  onboard_estimation: true  # each aircraft reports its UKF estimate and std (false: the true SoC)
  initial_soc_std: 0.02     # spread of the filter's initial guess around the true entry charge [-]
airways:
  - name: wingless_east
    vehicle_type: ehang184  # config/vehicles/<vehicle_type>.yaml (its pack_* keys)
    vehicle_class: wingless
    count: 14               # exactly 14 arrivals, uniform in the window
    window_start_s: 0.0
    window_end_s: 3600.0
    bearing_deg: 0.0
    bearing_spread_deg: 15.0
    start_distance_m: 12000.0
    cruise_altitude_m: 500.0
    initial_soc_min: 0.65   # entry state of charge, uniform in [min, max] [-]
    initial_soc_max: 0.85
  - name: winged_north
    vehicle_type: vahana
    vehicle_class: winged
    count: 14
    window_start_s: 0.0
    window_end_s: 3600.0
    bearing_deg: 90.0
    bearing_spread_deg: 15.0
    start_distance_m: 20000.0
    cruise_altitude_m: 500.0
    initial_soc_min: 0.6
    initial_soc_max: 0.8
