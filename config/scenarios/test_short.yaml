# Short seeded scenario for the integration rostest: 4 arrivals (2 winged, 2 wingless) in
# 5 minutes, single pad, 8 km from the vertiport so the whole run is about 20 simulated minutes.
name: test_short
seed: 3
scheduler_profile: emergent
vertiport: single_pad
start_time_s: 1000.0
time_factor: 100.0
max_duration_s: 3600.0
airways:
  - name: wingless_east
    vehicle_type: ehang184
    vehicle_class: wingless
    count: 2
    window_start_s: 0.0
    window_end_s: 300.0
    bearing_deg: 0.0
    start_distance_m: 8000.0
    cruise_altitude_m: 500.0
  - name: winged_north
    vehicle_type: vahana
    vehicle_class: winged
    count: 2
    window_start_s: 0.0
    window_end_s: 300.0
    bearing_deg: 90.0
    start_distance_m: 8000.0
    cruise_altitude_m: 500.0
