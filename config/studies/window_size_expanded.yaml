# Window-size study in early expanded operations (the dissertation's Table 5.9; benchmarks/results/studies.md):
# 100 arrivals in one hour (50 wingless EHang 184 + 50 winged Vahana), four pads, minimum MF1 separation 30 s,
# ILS-TA with window k = 2..7. The kinematic fallback (no trajectory optimizer).
#   rosrun uam_sim uam_study config/studies/window_size_expanded.yaml --jobs 2
name: window_size_expanded
description: Table 5.9, makespan against the ILS window size k, early expanded operations, 4 pads
base_scenario: expanded
grid:
  scheduler.window_k: [2, 3, 4, 5, 6, 7]
seeds: [1, 2, 3]
metrics: [makespan_s, late, landed, diverted, mean_delay_s, max_delay_s, separation_violations]
fixed:
  traffic.count: 50
  scheduler.min_separation_s: 30.0
  sim.divert_late: false
  max_duration_s: 20000.0
  no_trajopt: true
