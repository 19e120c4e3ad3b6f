# Impossible demand for the integration rostest: 10 arrivals within 60 s on a single pad.
# Emergent separation (about 150-175 s per leader) makes the last ones miss their latest
# time (ETA + 900..1200 s): the scheduler must report them LATE and the run must still end.
name: test_overload
seed: 11
scheduler_profile: emergent
vertiport: single_pad
start_time_s: 1000.0
time_factor: 200.0
max_duration_s: 7200.0
airways:
  - name: wingless_east
    vehicle_type: ehang184
    vehicle_class: wingless
    count: 10
    window_start_s: 0.0
    window_end_s: 60.0
    bearing_deg: 0.0
    bearing_spread_deg: 30.0
    start_distance_m: 5000.0
    cruise_altitude_m: 500.0
