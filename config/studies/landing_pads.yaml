# Landing-pad study (the dissertation's Table 5.7; benchmarks/results/studies.md): 80 arrivals in one hour
# (40 wingless EHang 184 + 40 winged Vahana, each airway exactly 40 uniform in the hour, i.e. a Poisson process
# conditioned on its count), early expanded operations, ILS-TA with window k = 5, MF1 separation
# max(45 s, t_v / N), N = 1..6 pads. Early expanded operations need two pads or more: N = 1 runs the emergent
# profile (one pad, separation t_v of the leader, which is max(45 s, t_v / 1)) on the same vertiport; 5 and 6
# pads lie on a circle of 61 m radius (the four_pads 45 m would put them closer than the 61 m minimum spacing).
# The kinematic fallback (no trajectory optimizer, so no battery assessment): the scheduler's sequence is flown
# as the sim's fallback profiles; LATE aircraft land late (sim.divert_late false), so the makespan counts them.
#   rosrun uam_sim uam_study config/studies/landing_pads.yaml --jobs 2
name: landing_pads
description: Table 5.7, makespan against the pad count, 80 arrivals in 1 h
base_scenario: expanded
grid:
  pads:
    values: [1, 2, 3, 4, 5, 6]
    set: scheduler.num_pads
    with:
      1: {scheduler_profile: emergent}
      5: {vertiport.pad_radius_m: 61.0}   # the polygon's pads 61 m apart at least (45 m radius: 52.9 m)
      6: {vertiport.pad_radius_m: 61.0}
seeds: [1, 2, 3]
metrics: [makespan_s, late, landed, diverted, mean_delay_s, max_delay_s, throughput_per_hour,
          landings_below_reserve, separation_violations]
fixed:
  traffic.count: 40
  scheduler.window_k: 5
  scheduler.min_separation_s: 45.0
  sim.divert_late: false
  max_duration_s: 30000.0   # one pad: about 13800 s until the last of 80 lands
  no_trajopt: true
