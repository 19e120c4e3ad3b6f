# Trajectory-worker fault test (src/uam_sim/test/pipeline_fault_worker.test): 6 arrivals spread over
# 15 minutes on one pad, so that aircraft still need trajectories after a worker is killed.
name: test_workers
seed: 7
operations: emergent
vertiport: single_pad
start_time_s: 1000.0
time_factor: 20.0
max_duration_s: 3600.0
airways:
  - name: wingless_east
    vehicle_type: ehang184
    vehicle_class: wingless
    count: 3
    window_start_s: 0.0
    window_end_s: 900.0
    bearing_deg: 0.0
    start_distance_m: 8000.0
    cruise_altitude_m: 500.0
  - name: winged_north
    vehicle_type: vahana
    vehicle_class: winged
    count: 3
    window_start_s: 0.0
    window_end_s: 900.0
    bearing_deg: 90.0
    start_distance_m: 8000.0
    cruise_altitude_m: 500.0
