# Entry-charge study (benchmarks/results/studies.md): the battery scenario (emergent operations, one pad, 28
# arrivals in an hour: EHang 184 12 km out, Vahana 20 km out) with every aircraft entering at the same state of
# charge (traffic.initial_soc_min = traffic.initial_soc_max), battery-aware and battery-blind scheduling.
# With the trajectory optimizer: it serves the scheduler's battery assessments (docs/battery.md "In the loop").
# Makespan, landings below the 20 % reserve and ends of discharge against the entry charge.
#   rosrun uam_sim uam_study config/studies/reserve_charge.yaml --jobs 2
name: reserve_charge
description: makespan and landings below reserve against the entry charge, battery-aware and -blind
base_scenario: battery
grid:
  entry_soc:
    values: [0.5, 0.6, 0.7, 0.8]
    set: [traffic.initial_soc_min, traffic.initial_soc_max]
  battery_blind: [false, true]
seeds: [1, 2, 3]
metrics: [makespan_s, landings_below_reserve, end_of_discharge, min_soc_landing, late, landed, diverted,
          mean_delay_s, landed_on_optimized_trajectory, separation_violations]
