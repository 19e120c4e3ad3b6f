# Early expanded operations: four pads, 100 arrivals in one hour (50 winged + 50 wingless on
# separate airways merging at the metering gates; `count` = a Poisson process conditioned on its
# count; use rate_per_hour: 50 instead for a Poisson count with mean 50).
name: expanded
seed: 7
scheduler_profile: expanded
vertiport: four_pads
start_time_s: 1000.0
time_factor: 50.0           # simulated seconds per wall second: 50, so the battery assessments of 100 aircraft (0.2-0.4 s wall each on 2 cores) keep up (launch arg time_factor overrides)
battery_telemetry:          # 100 aircraft: one pack sample per 5 s keeps the bag small (docs/battery_estimation.md)
  rate_hz: 0.2
max_duration_s: 10800.0
airways:
  - name: wingless_southwest
    vehicle_type: ehang184
    vehicle_class: wingless
    count: 50
    window_start_s: 0.0
    window_end_s: 3600.0
    bearing_deg: 225.0
    bearing_spread_deg: 20.0
    start_distance_m: 20000.0
    cruise_altitude_m: 500.0
    initial_soc_min: 0.8
    initial_soc_max: 0.95
  - name: winged_northeast
    vehicle_type: vahana
    vehicle_class: winged
    count: 50
    window_start_s: 0.0
    window_end_s: 3600.0
    bearing_deg: 45.0
    bearing_spread_deg: 20.0
    start_distance_m: 20000.0
    cruise_altitude_m: 500.0
    initial_soc_min: 0.8
    initial_soc_max: 0.95
