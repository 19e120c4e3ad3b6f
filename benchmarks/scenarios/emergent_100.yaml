# Scheduler benchmark instance (benchmarks/scheduler_bench.sh): emergent operations, 100 arrivals (50 + 50) in 5 h, one pad.
# Only the entry times and classes are used (ETA = entry time); the geometry keeps the scenario valid.
name: emergent_100
seed: 1
scheduler_profile: emergent
vertiport: single_pad
airways:
  - name: wingless
    vehicle_type: ehang184
    vehicle_class: wingless
    count: 50
    window_start_s: 0.0
    window_end_s: 18000.0
    bearing_deg: 0.0
  - name: winged
    vehicle_type: vahana
    vehicle_class: winged
    count: 50
    window_start_s: 0.0
    window_end_s: 18000.0
    bearing_deg: 90.0
