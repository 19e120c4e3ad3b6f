# EHang 184: coaxial X8 multirotor (docs/vehicle_models.md). Flat keys, SI units named in the keys, degrees as _deg.
# Every key is required except abs_smoothing_mps. Values marked "assumed" are not in the cited publications.
name: ehang184
type: multirotor
vehicle_class: wingless
description: "EHang 184 coaxial X8 passenger multirotor (Pradeep & Wei 2018)"
mass_kg: 240.0
num_rotors: 8                 # 4 arms x 2 coaxial counter-rotating rotors
coaxial: true
rotors_per_arm: 2
rotor_radius_m: 0.8           # diameter 1.6 m
flat_plate_front_m2: 2.11     # F_x
flat_plate_top_m2: 1.47       # F_h
drag_coefficient: 1.0         # C_D
coaxial_interference_chi: 1.0 # chi
max_power_W: 152000.0
thrust_min_N: 0.0
thrust_max_N: 4800.0
ground_speed_min_mps: 0.0
ground_speed_max_mps: 27.78
cruise_speed_mps: 27.78       # nominal cruise (100 km/h)
vmo_mps: 33.33
altitude_min_m: 0.0
altitude_max_m: 3500.0
pitch_max_deg: 25.0           # collective-pitch vehicle
pitch_max_fixed_deg: 6.0      # fixed-pitch variant (passenger comfort)
vrs_ratio_min: -0.28          # -0.28 <= V sin(alpha) / (v_h)_e <= 0 in descent
climb_rate_max_mps: 5.0       # assumed
descent_rate_max_mps: 5.0     # assumed; positive magnitude, V_h >= -5 (the VRS bound, 3.06 m/s, binds first)
pitch_rate_max_dps: 11.5   # |dtheta/dt| bound [deg/s], assumed (0.2 rad/s)
thrust_rate_max_g_per_s: 1.0 # |dT/dt| bound [weights per second], assumed
default_distance_m: 20000.0
default_cruise_altitude_m: 500.0
default_final_altitude_m: 5.0
sea_level_density: false      # ISA; the docs/vehicle_models.md sea-level numbers (36.4 kW hover, 39.3 kW trim, 3.06 m/s) are its h = 0 values
abs_smoothing_mps: 0.01       # eps of the smooth |V_h| in D_h
# Battery pack (docs/vehicle_models.md "Battery"): 14.4 kWh; the cell layout, resistance and uncertainties are assumed.
battery_series_cells: 100
battery_capacity_Ah: 38.9
battery_resistance_ohm: 0.1
battery_cutoff_voltage_V: 300.0     # 3.0 V per cell
battery_reserve_soc: 0.2            # assumed eVTOL reserve (Taye & Wei's drone study used 0.5)
battery_required_success_probability: 0.95
battery_initial_soc_mean: 0.95
battery_initial_soc_std: 0.02
battery_capacity_std_fraction: 0.03
battery_resistance_std_fraction: 0.1
battery_monte_carlo_samples: 1000
# Cell-model pack (docs/battery.md): Daigle & Kulkarni 18650-size cells (7600 C, 3.7 V nominal: 7.81 Wh each) with
# the power-cell parameters below;
# 97s19p = 14.40 kWh nominal. Layout, drivetrain efficiency and uncertainties are assumed.
pack_cell_model: electrochem
pack_series_cells: 97               # assumed
pack_parallel_cells: 19             # assumed
pack_cell_capacity_scale: 1.0
pack_nominal_cell_voltage_V: 3.7
pack_drivetrain_efficiency: 0.9     # assumed (motor + controller)
pack_reserve_soc: 0.2               # assumed eVTOL reserve (Taye & Wei's drone study used 0.5)
pack_required_probability: 0.95     # Taye & Wei
pack_initial_charge_mean: 0.95      # assumed
pack_initial_charge_std: 0.02       # assumed
pack_capacity_std_fraction: 0.03    # assumed
pack_resistance_std_fraction: 0.1   # assumed
pack_power_error_std: 0.05          # assumed
pack_monte_carlo_samples: 500       # Taye & Wei
# Power cell (docs/battery.md "Power-cell packs"): the cell block (every scalar cell_ key, or none; the Redlich-Kister
# arrays cell_A_p, cell_A_n are optional and stay Daigle & Kulkarni's here). The default
# 18650-size cell of Daigle & Kulkarni 2013 is an energy cell calibrated up to about 2C; the six values marked
# "assumed" make it a power cell of the same charge (7600 C) and voltage curve: R_o / 5.86 (0.02 ohm, a
# high-power 18650), electrode areas S_n, S_p and rate constants k_n, k_p x 5, diffusion time constant / 10.
# The other values are Daigle & Kulkarni's.
cell_q_Mobile_C: 7600.0
cell_x_nMax: 0.6
cell_x_nMin: 0.0
cell_x_pMax: 1.0
cell_x_pMin: 0.4
cell_R_o_ohm: 0.02                  # assumed (Daigle & Kulkarni: 0.117215)
cell_alpha: 0.5
cell_S_n_m2: 0.002187725            # assumed (5 x 0.000437545)
cell_S_p_m2: 0.0015481              # assumed (5 x 0.00030962)
cell_k_n: 10604.8                   # assumed (5 x 2120.96) [A/m^2]
cell_k_p: 1244490.0                 # assumed (5 x 248898) [A/m^2]
cell_Vol_m3: 2.0e-5
cell_VolS_fraction: 0.1
cell_t_Diffusion_s: 7.0e5           # assumed (Daigle & Kulkarni: 7e6 s)
cell_t_o_s: 6.08671
cell_t_sn_s: 1001.38
cell_t_sp_s: 46.4311
cell_U0_p_V: 4.03
cell_U0_n_V: 0.01
cell_V_EOD_V: 3.0
cell_V_dropoff_V: 0.1
cell_t_b0_K: 292.1
cell_m_C: 37.04
cell_tau_s: 100.0
cell_aging: false
cell_w_q: -1.0e-2
cell_w_d: 1.0e-2
cell_w_r: 1.0e-6
cell_q_Mobile_EOL_C: 5320.0
