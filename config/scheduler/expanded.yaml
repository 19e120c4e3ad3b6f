# uam_scheduler node parameters: early expanded operations (dissertation 5.2.2): metering gates, N pads.
# Named by a scenario (config/scenarios/*.yaml: scheduler_profile); the node loads it into its private namespace
# (keys = parameter names). The pad count is the scenario's vertiport's (config/vertiports/*.yaml: num_pads).
operations: expanded        # emergent | expanded | matrix
method: ils-ta              # fcfs | ils-ta | ils-milp | exact
window_k: 3                 # ILS window size (k! orders per window)
objective: makespan         # makespan | total-delay | weighted-deviation
exact_time_limit_s: 2.0     # exact method: CBC wall-clock limit per reschedule [s]
# Frozen horizon: aircraft whose RTA is closer than this keep RTA and pad [s]. 600 s rather than
# 120 s: every RTA change makes the optimizer re-plan (1-5 s wall per solve = 50-750 s of simulated
# time at the scenarios' time factors 50 / 150), and a trajectory is flown only while its RTA holds.
# A longer horizon lands more aircraft on optimized trajectories at a slightly longer makespan
# (measured for 120 / 300 / 600 s: README.md, scenario results).
freeze_horizon_s: 600.0
timer_period_s: 5.0         # periodic step on ROS time (retirement, frozen horizon), 0 = only on requests [s]
retire_after_s: 60.0        # forget aircraft this long after their landing time [s]
rta_change_tolerance_s: 0.001  # RTA changes below this are not republished [s]
# RTA hysteresis (src/uam_scheduler/include/uam_scheduler/rta_stability.h): an aircraft keeps its RTA
# and pad when the new schedule would move it by less than this [s], unless that breaks a separation,
# its window, a priority arrival's slot, adds lateness or costs more than the threshold (makespan).
# 0 = off. MF1 slots are 45 s apart here, so an aircraft passed by another keeps its slot.
rta_hysteresis_s: 60.0
# FCFS key = the earliest ETA an aircraft announced: its later updates (it flies slower than nominal
# while absorbing its delay, so its nominal ETA drifts later) do not move it back in the sequence,
# which otherwise re-sequenced aircraft on every update; earliest / latest still follow each update.
sequence_by_earliest_eta: true
# Separation: MF1 sep(i, j) = max(min_separation_s, t_v(i) / N); a pad is busy from MF1 until landed + pad_clear_time_s.
descent_time_wingless_s: 173.0
descent_time_winged_s: 151.0
derive_descent_times: false      # true: t_v and V_cruise/VMO from the vehicle models below
descent_vehicle_wingless: ehang184
descent_vehicle_winged: vahana
min_separation_s: 45.0      # expanded ops only: MF1 separation max(min_separation_s, t_v / N) [s]
pad_clear_time_s: 0.0       # pad busy this long after landing [s]
# separation_matrix_s: [173, 173, 151, 151]  # operations: matrix; leader x trailer [wingless>wingless, wingless>winged, winged>wingless, winged>winged] [s]
# Time windows when a request leaves earliest / latest at zero (problem.h computeMissingTimeWindows):
cruise_to_vmo_ratio_wingless: 0.8333333  # E = t0 + (V_cruise / VMO)(ETA - t0)
cruise_to_vmo_ratio_winged: 0.625
latest_margin_min_s: 900.0  # L = ETA + U, U uniform in [min, max] (deterministic per id and seed)
latest_margin_max_s: 1200.0
seed: 1
# Input validation and load (the arrival manager, docs/reliability.md):
known_vehicle_types: [ehang184, vahana, phantom4]  # accepted vehicle_type names (config/vehicles/); others REJECTED
max_past_s: 3600.0          # reject eta / earliest / latest / slot_rta older than now - this [s]
max_future_s: 86400.0       # reject eta / earliest / latest / slot_rta newer than now + this [s]
max_tracked_aircraft: 10000 # new aircraft beyond this many are shed: REJECTED "capacity: ...", counted, warned
# Intake and batching: requests queue on their own thread; one reschedule per batch answers them all.
request_queue_size: 20000   # subscriber queue of /uam/eta_requests [messages]
rta_queue_size: 20000       # publisher queue of /uam/rta [messages]
batch_period_s: 0.05        # wall-clock period of the batch step (runs only when requests are queued) [s]
startup_collect_s: 1.0      # no scheduling during this wall time after start: a re-announcement lands in one batch [s]
