/// @file tiltwing.h
/// Tandem tilt-wing (Airbus Vahana) model of docs/vehicle_models.md: level cruise, constant-altitude
/// transition (deceleration by drag) and vertical descent, with analytic first derivatives,
/// plus steady-state helpers.
#pragma once

namespace uam_vehicle_models {

/// Parameters of a tilt-wing. Defaults are the Vahana of docs/vehicle_models.md; values marked "assumed"
/// are not in the cited publications and are documented in config/vehicles/vahana.yaml.
struct TiltWingParams {
  double mass_kg = 752.2;                 ///< mass [kg]
  double span_m = 6.87;                   ///< reference span b_ref [m]
  double wing_area_m2 = 8.93;             ///< reference area S_ref [m^2]
  double aspect_ratio = 5.29;             ///< AR [-] (must agree with b^2/S within 5 %)
  double oswald_efficiency = 1.3;         ///< span efficiency e [-]
  double mean_chord_m = 0.65;             ///< reference chord c_ref [m]
  double cd0_wing = 0.012;                ///< zero-lift drag coefficient of the wing [-]
  double cd0_fuselage = 0.039;            ///< zero-lift drag coefficient of the fuselage [-]
  double cl_max = 1.1;                    ///< maximum lift coefficient [-]
  double lift_to_drag_cruise = 5.92;      ///< (L/D) in cruise (reference value, informational) [-]
  /// Lift-curve slope dC_L/dalpha [1/rad] (assumed: Helmbold's finite-wing estimate for AR 5.29, 4.34).
  double lift_curve_slope_per_rad = 4.34;
  double zero_lift_alpha_deg = 0.0;       ///< zero-lift angle of attack [deg] (assumed 0)
  double propeller_efficiency = 0.8;      ///< eta_prop [-]
  double flat_plate_top_m2 = 5.8;         ///< F_top, vertical-descent drag area [m^2]
  double vertical_drag_coefficient = 1.0; ///< C_D applied to F_top in vertical flight [-] (assumed 1)
  int num_rotors = 8;                     ///< number of rotors [-]
  double rotor_radius_m = 0.95;           ///< rotor radius R [m]
  double stall_speed_mps = 35.0;          ///< V_stall [m/s]
  double cruise_speed_min_mps = 45.5;     ///< cruise speed lower bound 1.3 V_stall [m/s]
  double cruise_speed_max_mps = 80.0;     ///< cruise speed upper bound [m/s]
  double cruise_speed_mps = 45.5;         ///< nominal cruise speed [m/s]
  double vmo_mps = 80.0;                  ///< maximum operating speed [m/s]
  double vrs_ratio_min = -0.28;           ///< VRS bound in vertical descent: V_c / v_h >= vrs_ratio_min [-]
  double transition_drag_coefficient = 1.0;  ///< C_D of the tilted wing in transition [-]
  double wing_tilt_deg = 90.0;            ///< wing tilt alpha_w once tilted up [deg]
  /// Speed at which the drag-only transition is taken to end in hover [m/s] (assumed 1.0; with
  /// dV/dt = -k V^2 the speed never reaches 0 exactly).
  double transition_end_speed_mps = 1.0;
  double max_power_W = 400000.0;          ///< maximum total power [W] (assumed)
  double thrust_max_N = 15000.0;          ///< total thrust upper bound [N] (assumed)
  double altitude_min_m = 0.0;            ///< altitude lower bound [m]
  double altitude_max_m = 3000.0;         ///< altitude upper bound [m] (assumed)
  double climb_rate_max_mps = 5.0;        ///< climb-rate bound [m/s] (assumed)
  /// Descent-rate bound as a positive magnitude: V_c >= -descent_rate_max_mps [m/s] (assumed).
  double descent_rate_max_mps = 5.0;
  double thrust_rate_max_g_per_s = 1.0;  ///< |dT/dt| bound in the descent, weights per second [1/s] (assumed)
  double default_distance_m = 50000.0;       ///< default along-track distance [m] (reference case, docs/vehicle_models.md)
  double default_cruise_altitude_m = 500.0;  ///< default cruise altitude [m]
  double default_final_altitude_m = 5.0;     ///< default final altitude [m]
  /// Pin the density to 1.225 kg/m^3; false = ISA (the 151 s descent of docs/vehicle_models.md is an ISA number).
  bool sea_level_density = false;
  /// eps of the smooth |V_c| ~ sqrt(V_c^2 + eps^2) in the vertical drag [m/s] (optional key, default 0.01).
  double abs_smoothing_mps = 0.01;
};

/// Throws std::invalid_argument naming the first non-physical field.
void validateTiltWingParams(const TiltWingParams& params);

/// Value of a scalar tilt-wing function and its partial derivatives. "speed" is the airspeed V
/// for cruise / transition functions and the climb rate V_c (positive up) for vertical ones.
/// Partials with respect to variables the function does not depend on are 0.
struct TiltWingScalar {
  double value = 0.0;
  double d_speed = 0.0;     ///< d value / d V or d V_c [per m/s]
  double d_alpha = 0.0;     ///< d value / d alpha [per rad]
  double d_thrust = 0.0;    ///< d value / d T [per N]
  double d_altitude = 0.0;  ///< d value / d h [per m]
};

/// Level cruise trim at a given airspeed.
struct TiltWingCruiseTrim {
  double speed_mps = 0.0;          ///< V [m/s]
  double alpha_rad = 0.0;          ///< angle of attack = thrust inclination to the velocity [rad]
  double thrust_N = 0.0;           ///< T [N]
  double lift_coefficient = 0.0;   ///< C_L [-]
  double drag_N = 0.0;             ///< D [N]
  double power_W = 0.0;            ///< T V cos(alpha) / eta_prop = D V / eta_prop [W]
  double induced_W = 0.0;          ///< induced-drag power D_i V / eta_prop [W]
  double parasite_W = 0.0;         ///< zero-lift-drag power D_0 V / eta_prop [W]
};

/// Tilt-wing model (docs/vehicle_models.md). The lift model C_L = a (alpha - alpha_0) (a = lift_curve_slope_per_rad)
/// closes the level-flight condition T sin(alpha) + L = W, so cruise has the controls (alpha, T).
class TiltWingModel {
 public:
  /// @throws std::invalid_argument if validateTiltWingParams() rejects @p params.
  explicit TiltWingModel(const TiltWingParams& params);

  const TiltWingParams& params() const { return params_; }
  double weight_N() const;           ///< m g [N]
  double rotorDiskArea_m2() const;   ///< pi R^2 of one rotor [m^2]
  double cd0Total() const;           ///< cd0_wing + cd0_fuselage [-]
  double density(double altitude_m) const;            ///< [kg/m^3]
  double densityDerivative(double altitude_m) const;  ///< [kg/m^4]

  // ---- 1. level cruise (gamma = 0); variables (V, alpha, T, h) ----

  /// C_L = a (alpha - alpha_0) [-] (d_alpha only).
  TiltWingScalar liftCoefficient(double alpha_rad) const;
  /// L = 0.5 rho V^2 S C_L(alpha) [N].
  TiltWingScalar lift(double speed_mps, double alpha_rad, double altitude_m) const;
  /// D = 0.5 rho V^2 S (C_D0 + C_L^2 / (pi AR e)) [N].
  TiltWingScalar cruiseDrag(double speed_mps, double alpha_rad, double altitude_m) const;
  /// dV/dt = (T cos(alpha) - D) / m [m/s^2].
  TiltWingScalar cruiseAcceleration(double speed_mps, double alpha_rad, double thrust_N, double altitude_m) const;
  /// Level-flight residual T sin(alpha) + L - W [N] (= 0 in level cruise).
  TiltWingScalar cruiseVerticalForceResidual(double speed_mps, double alpha_rad, double thrust_N,
                                             double altitude_m) const;
  /// P = T V cos(alpha) / eta_prop [W].
  TiltWingScalar cruisePower(double speed_mps, double alpha_rad, double thrust_N) const;
  /// Steady level cruise at V: solves T cos(alpha) = D, T sin(alpha) + L = W (Newton on alpha).
  /// @throws std::invalid_argument if V <= 0, std::runtime_error if the trim needs C_L > cl_max.
  TiltWingCruiseTrim cruiseTrim(double speed_mps, double altitude_m) const;

  // ---- 2. transition at constant altitude; variables (V, h) ----

  /// Transition drag D = 0.5 rho V^2 S_ref (cd0_fuselage + C_D sin(alpha_w)) [N].
  TiltWingScalar transitionDrag(double speed_mps, double altitude_m) const;
  /// dV/dt = -D / m [m/s^2].
  TiltWingScalar transitionAcceleration(double speed_mps, double altitude_m) const;
  /// P = W v_h / eta_prop, v_h = sqrt((W / n) / (2 rho A)) [W] (depends on h only).
  TiltWingScalar transitionPower(double altitude_m) const;
  /// Time to decelerate from V0 to transition_end_speed_mps at constant altitude:
  /// (1/k)(1/V_end - 1/V0), k = rho S_ref (cd0_fuselage + C_D sin alpha_w) / (2 m) [s]; 0 if V0 <= V_end.
  double transitionTime_s(double initial_speed_mps, double altitude_m) const;
  /// The same deceleration from airspeed V0 to airspeed @p end_speed_mps (> 0) [s]; 0 if V0 <= V_end.
  double transitionTime_s(double initial_speed_mps, double altitude_m, double end_speed_mps) const;
  /// Distance flown in that deceleration: (1/k) ln(V0 / V_end) [m]; 0 if V0 <= V_end.
  double transitionDistance_m(double initial_speed_mps, double altitude_m) const;
  /// Distance through the air of the deceleration from airspeed V0 to airspeed @p end_speed_mps (> 0) [m];
  /// 0 if V0 <= V_end.
  double transitionDistance_m(double initial_speed_mps, double altitude_m, double end_speed_mps) const;
  /// Energy of that deceleration: transitionPower(h) * transitionTime_s [J].
  double transitionEnergy_J(double initial_speed_mps, double altitude_m) const;

  // ---- 3. vertical flight; variables (V_c, T, h), V_c = dh/dt positive up ----

  /// v_h = sqrt((T / n) / (2 rho A)) [m/s]; T <= 0 gives 0.
  TiltWingScalar hoverInducedVelocity(double thrust_N, double altitude_m) const;
  /// dV_c/dt = (T - W - D) / m, D = 0.5 rho C_D F_top V_c sqrt(V_c^2 + eps^2) (smooth V_c |V_c|) [m/s^2].
  TiltWingScalar verticalAcceleration(double climb_rate_mps, double thrust_N, double altitude_m) const;
  /// v_i = -V_c/2 + sqrt(V_c^2/4 + v_h^2) [m/s] (closed form, valid in climb, hover and descent).
  TiltWingScalar verticalInducedVelocity(double climb_rate_mps, double thrust_N, double altitude_m) const;
  /// P = T (V_c + v_i) / eta_prop [W].
  TiltWingScalar verticalPower(double climb_rate_mps, double thrust_N, double altitude_m) const;
  /// VRS ratio V_c / v_h [-]; constraint vrs_ratio_min <= ratio <= 0 in descent. T must be > 0.
  TiltWingScalar vrsRatio(double climb_rate_mps, double thrust_N, double altitude_m) const;

  // ---- steady-state helpers ----

  /// Hover power W v_h / eta_prop at T = W [W].
  double hoverPower(double altitude_m) const;
  /// Fastest VRS-safe vertical descent rate -vrs_ratio_min * v_h at hover thrust, positive [m/s].
  double maxVrsSafeDescentRate(double altitude_m) const;
  /// Fastest vertical descent time from h_from down to h_to: integral of dh / min(maxVrsSafeDescentRate(h),
  /// descent_rate_max_mps) [s]; accel/decel transients NOT included. Vahana, ISA, 500 -> 5 m: 151.6 s.
  /// @throws std::invalid_argument if h_to_m > h_from_m.
  double fastestVerticalDescentTime(double h_from_m, double h_to_m) const;

 private:
  double transitionDragFactor(double altitude_m) const;  ///< k [1/m] with dV/dt = -k V^2
  TiltWingParams params_;
};

}  // namespace uam_vehicle_models
