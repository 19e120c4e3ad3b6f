# DJI Phantom 4: plain quadrotor, validation vehicle (docs/vehicle_models.md). Every key is required except
# abs_smoothing_mps and mission_cruise_altitude_m. Values marked "assumed" are not in the cited publications.
name: phantom4
type: multirotor
vehicle_class: wingless
description: "DJI Phantom 4 quadrotor (validation vehicle, Pradeep 2019 ch. 4)"
mass_kg: 1.41
num_rotors: 4
coaxial: false                # P = T v_i + T V sin(alpha)
rotors_per_arm: 1
rotor_radius_m: 0.12          # diameter 0.24 m
flat_plate_front_m2: 0.012
flat_plate_top_m2: 0.03
drag_coefficient: 1.0         # assumed, as for the EHang
coaxial_interference_chi: 0.0 # unused (not coaxial)
max_power_W: 350.0            # assumed (about 4.5 x the ideal hover power)
thrust_min_N: 0.0
thrust_max_N: 35.0            # assumed (thrust-to-weight about 2.5)
ground_speed_min_mps: 0.0
ground_speed_max_mps: 20.0
cruise_speed_mps: 10.0        # return-to-home speed
vmo_mps: 20.0
altitude_min_m: 0.0
altitude_max_m: 121.92        # 400 ft
pitch_max_deg: 35.0           # assumed (sport-mode tilt)
pitch_max_fixed_deg: 15.0     # assumed (position-mode tilt)
vrs_ratio_min: -0.28
climb_rate_max_mps: 6.0
descent_rate_max_mps: 4.0     # positive magnitude: V_h >= -4 m/s
pitch_rate_max_dps: 120.0   # |dtheta/dt| bound [deg/s], assumed (small agile drone)
thrust_rate_max_g_per_s: 5.0 # |dT/dt| bound [weights per second], assumed
default_distance_m: 12000.0   # assumed (the Phantom mission is range-free, 1200 s: docs/vehicle_models.md)
default_cruise_altitude_m: 5.0
default_final_altitude_m: 5.0
mission_cruise_altitude_m: 100.0 # cruise altitude of the validation mission, assumed (docs/vehicle_models.md)
sea_level_density: false      # ISA (5 m: 1.2244 kg/m^3)
abs_smoothing_mps: 0.01
# Battery pack (docs/vehicle_models.md "Battery"): 4S 5870 mAh LiPo; resistance and uncertainties assumed; reserve and
# required probability as in Taye & Wei.
battery_series_cells: 4
battery_capacity_Ah: 5.87
battery_resistance_ohm: 0.05
battery_cutoff_voltage_V: 12.0
battery_reserve_soc: 0.5
battery_required_success_probability: 0.95
battery_initial_soc_mean: 0.95
battery_initial_soc_std: 0.02
battery_capacity_std_fraction: 0.03
battery_resistance_std_fraction: 0.1
battery_monte_carlo_samples: 1000
# Cell-model pack (docs/battery.md): DJI's public figures, 4S LiPo, 5350 mAh, 15.2 V (81.3 Wh); each cell is
# the Daigle & Kulkarni cell scaled to 5350 mAh (19260 C / 7600 C = 2.5342). Efficiency and uncertainties assumed.
pack_cell_model: electrochem
pack_series_cells: 4
pack_parallel_cells: 1
pack_cell_capacity_scale: 2.5342
pack_nominal_cell_voltage_V: 3.8    # 15.2 V / 4
pack_drivetrain_efficiency: 0.8     # assumed (small motors and controllers)
pack_reserve_soc: 0.5               # Taye & Wei
pack_required_probability: 0.95     # Taye & Wei
pack_initial_charge_mean: 0.95      # assumed
pack_initial_charge_std: 0.02       # assumed
pack_capacity_std_fraction: 0.03    # assumed
pack_resistance_std_fraction: 0.1   # assumed
pack_power_error_std: 0.05          # assumed
pack_monte_carlo_samples: 500       # Taye & Wei
