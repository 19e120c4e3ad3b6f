# The emergent traffic (config/scenarios/emergent.yaml: a single pad, 10 arrivals in 30 minutes, 50/50
# winged/wingless) in the gridded urban wind: the ETAs and the trajectory optimizer use the forecast, the simulated
# aircraft fly a turbulent truth (src/uam_sim/README.md "Wind in the sim", docs/wind.md).
# Times are seconds after the scenario start; angles in degrees (ENU: 0 = east, counter-clockwise);
# bearing = direction from the vertiport to the entry point.
name: windy
seed: 42
scheduler_profile: emergent   # config/scheduler/<name>.yaml: operations, method, separations (docs/scheduling.md)
vertiport: single_pad          # config/vertiports/<name>.yaml: pads (the pad count), metering gates
start_time_s: 1000.0        # ROS time of the scenario start (the sim's /clock begins here) [s]
time_factor: 20.0           # simulated seconds per wall second (launch arg time_factor overrides): the battery
                            # assessments in wind take 3-6 s wall each, 60-120 s simulated at this factor; the
                            # scheduler waits for them with `make run SCENARIO=windy LAUNCH_ARGS="assess_max_wait_s:=8"`
max_duration_s: 7200.0      # hard stop [s]
wind:
  # what the ETAs, the earliest times and the trajectory optimizer (its wind_file) use: a config/wind/<name>.yaml
  # name or a path (relative to config/); "" or absent = calm. The gridded urban field: a 4-6 m/s westerly with
  # a 14 m/s channel 20 deg north of east through (0, -4 km) (config/wind/urban_grid.yaml)
  forecast: urban_grid
  # what the aircraft fly (optional, default the forecast): the same grid with a forecast bias and
  # Gauss-Markov gusts (its turbulence block: bias 0.5/-0.3/0 m/s, sigma 1.5/1.5/0.8 m/s, tau 10 s, seed 7;
  # TurbulentWind, docs/wind.md "Turbulence"), each aircraft its own stream of the seed
  truth: turbulent_urban
route_planner: mdp   # the trajectory optimizer's lateral route planner: straight | mdp | ocp
no_fly: ""           # no-fly zones for the planner: a config/airspace/<name>.yaml name or a path; "" = none
airways:
  # from the west: flies east with the westerly background (a 4-6 m/s tailwind); the channel lies south of its
  # straight track. From the east the EHang's pack cannot make the 20 km into the headwind with its reserve at
  # P_success 0.95 (the battery-aware scheduler diverts every one: --set airways.0.bearing_deg=0)
  - name: wingless_west
    vehicle_type: ehang184  # config/vehicles/<vehicle_type>.yaml
    vehicle_class: wingless
    count: 5
    window_start_s: 0.0
    window_end_s: 1800.0
    bearing_deg: 180.0
    bearing_spread_deg: 15.0
    start_distance_m: 20000.0
    cruise_altitude_m: 500.0
    initial_soc_min: 0.8
    initial_soc_max: 0.95
  - name: winged_north      # flies south across the westerly and the channel
    vehicle_type: vahana
    vehicle_class: winged
    count: 5
    window_start_s: 0.0
    window_end_s: 1800.0
    bearing_deg: 90.0
    bearing_spread_deg: 15.0
    start_distance_m: 20000.0
    cruise_altitude_m: 500.0
    initial_soc_min: 0.8
    initial_soc_max: 0.95
