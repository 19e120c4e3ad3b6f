# Scheduler benchmark instance (benchmarks/scheduler_bench.sh): landing-pad study, 80 arrivals (40 + 40) in one hour (the benchmark varies the pad count).
# Only the entry times and classes are used (ETA = entry time); the geometry keeps the scenario valid.
name: pads_80
seed: 1
scheduler_profile: expanded
vertiport: four_pads
airways:
  - name: wingless
    vehicle_type: ehang184
    vehicle_class: wingless
    count: 40
    window_start_s: 0.0
    window_end_s: 3600.0
    bearing_deg: 0.0
  - name: winged
    vehicle_type: vahana
    vehicle_class: winged
    count: 40
    window_start_s: 0.0
    window_end_s: 3600.0
    bearing_deg: 90.0
