# Airbus A^3 Vahana: tandem tilt-wing (docs/vehicle_models.md). Every key is required except abs_smoothing_mps.
# Values marked "assumed" are not in the cited publications.
name: vahana
type: tiltwing
vehicle_class: winged
description: "Airbus A^3 Vahana tandem tilt-wing (Pradeep 2019 ch. 3)"
mass_kg: 752.2
span_m: 6.87                  # b_ref
wing_area_m2: 8.93            # S_ref
aspect_ratio: 5.29
oswald_efficiency: 1.3        # e
mean_chord_m: 0.65            # c_ref
cd0_wing: 0.012
cd0_fuselage: 0.039
cl_max: 1.1
lift_to_drag_cruise: 5.92     # reference value (informational)
lift_curve_slope_per_rad: 4.34  # assumed: Helmbold 2 pi AR / (2 + sqrt(AR^2 + 4)) for AR 5.29
zero_lift_alpha_deg: 0.0      # assumed
propeller_efficiency: 0.8     # eta_prop
flat_plate_top_m2: 5.8        # F_top (vertical descent drag)
vertical_drag_coefficient: 1.0  # assumed
num_rotors: 8
rotor_radius_m: 0.95
stall_speed_mps: 35.0
cruise_speed_min_mps: 45.5    # 1.3 V_stall
cruise_speed_max_mps: 80.0
cruise_speed_mps: 45.5        # nominal
vmo_mps: 80.0
vrs_ratio_min: -0.28          # -0.28 <= V_c / v_h <= 0 in vertical descent
transition_drag_coefficient: 1.0  # C_D of the tilted wing
wing_tilt_deg: 90.0           # alpha_w once tilted up
transition_end_speed_mps: 1.0 # assumed: the drag-only deceleration (dV/dt = -k V^2) ends in hover here
max_power_W: 360000.0         # assumed (8 x 45 kW)
thrust_max_N: 15000.0         # assumed (about 2 x weight)
altitude_min_m: 0.0
altitude_max_m: 3000.0        # assumed
climb_rate_max_mps: 5.0       # assumed
descent_rate_max_mps: 5.0     # assumed; positive magnitude (the VRS bound, 3.2-3.3 m/s, binds first)
thrust_rate_max_g_per_s: 1.0 # |dT/dt| bound in the descent [weights per second], assumed
default_distance_m: 50000.0   # docs/vehicle_models.md reference case
default_cruise_altitude_m: 500.0
default_final_altitude_m: 5.0
sea_level_density: false      # ISA: reproduces the 151 s descent 500 -> 5 m
abs_smoothing_mps: 0.01
# Battery pack (docs/vehicle_models.md "Battery"): all values assumed (60 kWh, 200 cells in series).
battery_series_cells: 200
battery_capacity_Ah: 81.0
battery_resistance_ohm: 0.15
battery_cutoff_voltage_V: 600.0     # 3.0 V per cell
battery_reserve_soc: 0.2            # assumed eVTOL reserve
battery_required_success_probability: 0.95
battery_initial_soc_mean: 0.95
battery_initial_soc_std: 0.02
battery_capacity_std_fraction: 0.03
battery_resistance_std_fraction: 0.1
battery_monte_carlo_samples: 1000
# Cell-model pack (docs/battery.md): all values assumed (no public pack figure): Daigle & Kulkarni 18650-size cells
# with the power-cell parameters below,
# 200s38p = 59.4 kWh nominal (the 60 kWh of the battery_ block).
pack_cell_model: electrochem
pack_series_cells: 200              # assumed
pack_parallel_cells: 38             # assumed
pack_cell_capacity_scale: 1.0
pack_nominal_cell_voltage_V: 3.7
pack_drivetrain_efficiency: 0.9     # assumed (motor + controller; the profile already divides by eta_prop)
pack_reserve_soc: 0.2               # assumed eVTOL reserve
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
