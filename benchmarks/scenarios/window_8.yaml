# Scheduler benchmark instance (benchmarks/scheduler_bench.sh): the dissertation's window-size study in emergent
# operations (Table 5.8): 8 arrivals, 4 wingless and 4 winged, one per 180 s on average (8 in 1440 s).
# Only the entry times and classes are used (ETA = entry time); the geometry keeps the scenario valid.
name: window_8
seed: 1
scheduler_profile: emergent
vertiport: single_pad
airways:
  - name: wingless
    vehicle_type: ehang184
    vehicle_class: wingless
    count: 4
    window_start_s: 0.0
    window_end_s: 1440.0
    bearing_deg: 0.0
  - name: winged
    vehicle_type: vahana
    vehicle_class: winged
    count: 4
    window_start_s: 0.0
    window_end_s: 1440.0
    bearing_deg: 90.0
