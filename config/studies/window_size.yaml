# Window-size study in emergent operations (the dissertation's Table 5.8; benchmarks/results/studies.md):
# 8 arrivals (4 wingless EHang 184 + 4 winged Vahana) uniform in 1440 s, i.e. one per 180 s, one pad, ILS-TA
# with window k = 3..8 (k! orders per window). The kinematic fallback (no trajectory optimizer).
#   rosrun uam_sim uam_study config/studies/window_size.yaml --jobs 2
name: window_size
description: Table 5.8, makespan against the ILS window size k, emergent operations
base_scenario: emergent
grid:
  scheduler.window_k: [3, 4, 5, 6, 7, 8]
seeds: [1, 2, 3]
metrics: [makespan_s, late, landed, diverted, mean_delay_s, max_delay_s, separation_violations]
fixed:
  traffic.count: 4
  traffic.window_start_s: 0.0
  traffic.window_end_s: 1440.0
  sim.divert_late: false
  no_trajopt: true
