# Scheduler benchmark instance (benchmarks/scheduler_bench.sh): early expanded operations, 1000 arrivals (500 + 500) in 13.3 h (75 per hour), four pads.
# Only the entry times and classes are used (ETA = entry time); the geometry keeps the scenario valid.
name: expanded_1000
seed: 1
scheduler_profile: expanded
vertiport: four_pads
airways:
  - name: wingless
    vehicle_type: ehang184
    vehicle_class: wingless
    count: 500
    window_start_s: 0.0
    window_end_s: 48000.0
    bearing_deg: 0.0
  - name: winged
    vehicle_type: vahana
    vehicle_class: winged
    count: 500
    window_start_s: 0.0
    window_end_s: 48000.0
    bearing_deg: 90.0
