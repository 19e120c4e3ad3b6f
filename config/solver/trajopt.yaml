# uam_trajopt node private parameters (rosparam load into ~). Defaults in brackets are the
# values used when a key is absent (uam_trajopt::PlannerOptions).
num_threads: 2                 # planning threads = concurrent solves (service calls: as many AsyncSpinner threads) [2];
                               # with linear_solver mumps the solves still run one at a time (MUMPS is not thread-safe)
default_conop: 1               # CONOP for trajectories planned from /uam/rta (0..5) [1]: nominal level
                               # cruise, delay in the descent (docs/conops.md)
fixed_pitch: false             # multirotors: fixed-pitch (+-pitch_max_fixed_deg) variant [false]
# Routed arrivals of the /uam/rta-driven trajectories (docs/lateral_route.md "Routed arrivals"): the start is
# distance_to_go out along the state's approach_bearing; bad values stop the node at start-up.
wind_file: ""                  # forecast wind YAML: a path or a name under config/wind/ without .yaml ("" = calm) [""]
wind_uniform: ""               # uniform wind "SPEED,FROM_DEG" [m/s, deg clockwise from north]; "" = none; not with
                               # wind_file [""]
route_planner: straight        # lateral route: straight | mdp | ocp [straight]
no_fly_file: ""                # airspace YAML with a no_fly list (config/airspace/*.yaml; "" = none) [""]
frame_id: vertiport            # frame of Trajectory4D / Path [vertiport]
# Trajectory workers (docs/reliability.md): N nodes share /uam/rta by rendezvous hashing of the
# aircraft id over the workers heard on /uam/trajopt_workers.
heartbeat_period_s: 0.5        # WorkerHeartbeat period [s, wall clock] [0.5]
worker_timeout_s: 2.0          # a worker silent this long loses its aircraft to the others [s, wall clock] [2.0]
rta_queue_size: 1000           # /uam/rta subscriber queue: intake never drops a burst [1000]
config_dir: ""                 # directory with vehicles/ ("" = the repository's config/) [""]
hessian: exact                 # exact | limited-memory (Ipopt L-BFGS) [exact]
linear_solver: multifrontal    # KKT solver: multifrontal (uam_trajopt's LDL^T via Ipopt's MA27 interface) | mumps [multifrontal]
tolerance: 1.0e-7              # Ipopt tol [1e-7]
acceptable_tolerance: 1.0e-5   # Ipopt acceptable_tol [1e-5]
max_iterations: 3000           # Ipopt max_iter per solve [3000]
max_cpu_time_s: 20.0           # wall-time limit of one solve [s] [20], checked in Ipopt's intermediate callback (TIME_LIMIT)
mu_strategy: adaptive          # Ipopt mu_strategy [adaptive]
max_restoration_iterations: 200 # stop a solve stuck this many iterations in Ipopt's restoration phase (0 = never) [200]
target_interval_s: 15.0        # Hermite-Simpson interval length aimed at [s] [15]
min_intervals: 6               # intervals per phase, lower clamp [6]
max_intervals: 150             # intervals per phase, upper clamp [150]
max_time_to_arrival_s: 7200.0  # latest accepted time to arrival [s] [7200]
max_distance_to_go_m: 1.0e6    # longer distance_to_go is BAD_REQUEST [m] [1e6]: beyond what any vehicle
                               # flies within max_time_to_arrival_s (Vahana at VMO 80 m/s for 2 h: 576 km)
min_distance_to_go_m: 100.0    # shorter non-zero distance_to_go is BAD_REQUEST [m] [100]; multirotors also
                               # need the distance to stop from the initial speed at the pitch bound
tod_glide_angle_deg: 3.0       # CONOP 2/5 fixed-TOD path angle [deg] [3]
transition_time_factor: 2.0    # CONOP 4 deceleration lasts factor * V / (g tan(pitch_max)) [2]
sample_step_s: 1.0             # Trajectory4D sample step (plus the collocation points) [s] [1]
always_compute_earliest: false # solve the earliest feasible arrival for every request [false]
max_mesh_refinements: 4        # re-solves on a refined mesh while the RK4 re-integration misses the fix [4]
refine_split_fraction: 0.1     # halve intervals whose local RK4 error is >= this share of the largest [0.1]
reintegration_altitude_tolerance_m: 2.0  # RK4 arrival altitude error that triggers refinement [m] [2]
reintegration_distance_tolerance: 0.01   # RK4 along-track arrival error, share of the distance [0.01]
