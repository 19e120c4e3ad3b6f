/// @file multirotor.h
/// Multirotor (coaxial X8 EHang 184, plain quadrotor DJI Phantom 4) point-mass model with
/// momentum-theory power (docs/vehicle_models.md): dynamics, induced velocity, power, vortex-ring-state
/// ratio, all with analytic first derivatives, plus steady-state helpers.
#pragma once

#include <Eigen/Core>

namespace uam_vehicle_models {

/// Parameters of a multirotor. Defaults are the EHang 184 of docs/vehicle_models.md; values marked
/// "assumed" are not in the cited publications and are documented in config/vehicles/ehang184.yaml.
struct MultirotorParams {
  double mass_kg = 240.0;                 ///< take-off mass [kg]
  int num_rotors = 8;                     ///< total number of rotors (thrust per rotor T_r = T / num_rotors)
  bool coaxial = true;                    ///< coaxial counter-rotating pairs: induced power T v_i (1 + chi)
  int rotors_per_arm = 2;                 ///< rotors per arm (2 for coaxial, 1 for a plain multirotor)
  double rotor_radius_m = 0.8;            ///< rotor radius R [m]; disk area per rotor A = pi R^2
  double flat_plate_front_m2 = 2.11;      ///< equivalent flat-plate area F_x (horizontal drag) [m^2]
  double flat_plate_top_m2 = 1.47;        ///< equivalent flat-plate area F_h (vertical drag) [m^2]
  double drag_coefficient = 1.0;          ///< C_D applied to both flat-plate areas [-]
  double coaxial_interference_chi = 1.0;  ///< coaxial interference factor chi [-] (used only if coaxial)
  double max_power_W = 152000.0;          ///< maximum total power (path constraint) [W]
  double thrust_min_N = 0.0;              ///< total thrust lower bound [N]
  double thrust_max_N = 4800.0;           ///< total thrust upper bound [N]
  double ground_speed_min_mps = 0.0;      ///< lower bound on V_x [m/s]
  double ground_speed_max_mps = 27.78;    ///< upper bound on V_x [m/s]
  double cruise_speed_mps = 27.78;        ///< nominal cruise speed [m/s]
  double vmo_mps = 33.33;                 ///< maximum operating speed [m/s]
  double altitude_min_m = 0.0;            ///< altitude lower bound [m]
  double altitude_max_m = 3500.0;         ///< altitude upper bound [m]
  double pitch_max_deg = 25.0;            ///< |theta| bound of the collective-pitch vehicle [deg]
  double pitch_max_fixed_deg = 6.0;       ///< |theta| bound of the fixed-pitch (comfort) variant [deg]
  double vrs_ratio_min = -0.28;           ///< VRS bound: vrsRatio() >= vrs_ratio_min in descent [-]
  double climb_rate_max_mps = 5.0;        ///< V_h <= climb_rate_max_mps [m/s] (assumed for the EHang)
  double pitch_rate_max_dps = 11.5;       ///< |d theta / dt| bound [deg/s] (assumed; 0.2 rad/s)
  double thrust_rate_max_g_per_s = 1.0;   ///< |dT/dt| bound in weights per second [1/s] (assumed)
  /// Descent-rate bound as a positive magnitude: V_h >= -descent_rate_max_mps [m/s] (assumed for the EHang).
  double descent_rate_max_mps = 5.0;
  double default_distance_m = 20000.0;        ///< default along-track distance to go [m]
  double default_cruise_altitude_m = 500.0;   ///< default cruise / metering-fix altitude [m]
  double default_final_altitude_m = 5.0;      ///< default final altitude of the descent [m]
  /// Pin the density to 1.225 kg/m^3 (true, for comparisons) or use the ISA troposphere (false, the default).
  /// The docs/vehicle_models.md EHang numbers are sea-level numbers: the ISA's h = 0 values.
  bool sea_level_density = false;
  /// eps of the smooth |V_h| ~ sqrt(V_h^2 + eps^2) used in D_h [m/s] (optional key, default 0.01).
  double abs_smoothing_mps = 0.01;
};

/// Throws std::invalid_argument naming the first non-physical field (mass <= 0, radius <= 0,
/// negative area, min > max, rotors not divisible into arms, ...).
void validateMultirotorParams(const MultirotorParams& params);

/// State y = [x, h, V_x, V_h]: along-track [m], altitude [m], ground speed [m/s], climb rate [m/s].
using MultirotorState = Eigen::Vector4d;
/// Control u = [theta, T]: tip-path-plane pitch [rad] (positive tilts thrust forward), total thrust [N].
using MultirotorControl = Eigen::Vector2d;

/// Jacobians of the dynamics f(y, u) = dy/dt.
struct MultirotorDynamicsJacobian {
  Eigen::Matrix4d df_dy = Eigen::Matrix4d::Zero();                 ///< d f / d y
  Eigen::Matrix<double, 4, 2> df_du = Eigen::Matrix<double, 4, 2>::Zero();  ///< d f / d u
};

/// Value of a scalar function of the multirotor point variables and its partial derivatives.
/// Partials with respect to variables the function does not depend on are 0.
struct MultirotorScalar {
  double value = 0.0;
  double d_induced_velocity = 0.0;  ///< d value / d v_i [per m/s]
  double d_thrust = 0.0;            ///< d value / d T [per N]
  double d_vx = 0.0;                ///< d value / d V_x [per m/s]
  double d_vh = 0.0;                ///< d value / d V_h [per m/s]
  double d_theta = 0.0;             ///< d value / d theta [per rad]
  double d_altitude = 0.0;          ///< d value / d h [per m]
};

/// Power split of P = P_induced + P_parasite [W].
struct MultirotorPowerSplit {
  double total_W = 0.0;
  double induced_W = 0.0;   ///< T v_i (1 + chi) (coaxial) or T v_i (plain)
  /// T V sin(alpha) = T (V_x sin theta + V_h cos theta): parasite power in level flight, plus
  /// climb power when V_h != 0.
  double parasite_W = 0.0;
};

/// Steady level-flight trim at a given ground speed.
struct MultirotorLevelTrim {
  double speed_mps = 0.0;               ///< V_x [m/s]
  double theta_rad = 0.0;               ///< pitch balancing drag: tan(theta) = D_x / (m g) [rad]
  double thrust_N = 0.0;                ///< sqrt((m g)^2 + D_x^2) [N]
  double induced_velocity_mps = 0.0;    ///< v_i [m/s]
  double power_W = 0.0;                 ///< induced_W + parasite_W [W]
  double induced_W = 0.0;               ///< induced power [W]
  double parasite_W = 0.0;              ///< T V_x sin(theta) = D_x V_x [W]
};

/// Multirotor point-mass model (docs/vehicle_models.md). All functions are const and thread-safe.
class MultirotorModel {
 public:
  /// @throws std::invalid_argument if validateMultirotorParams() rejects @p params.
  explicit MultirotorModel(const MultirotorParams& params);

  const MultirotorParams& params() const { return params_; }
  double weight_N() const;           ///< m g [N]
  double rotorDiskArea_m2() const;   ///< A = pi R^2 of one rotor [m^2]
  double inducedPowerFactor() const; ///< 1 + chi if coaxial, else 1 [-]
  double density(double altitude_m) const;            ///< air density [kg/m^3] per params().sea_level_density
  double densityDerivative(double altitude_m) const;  ///< d rho / d h [kg/m^4]

  /// Dynamics dy/dt = f(y, u) of docs/vehicle_models.md:
  ///   dx/dt = V_x, dh/dt = V_h, dV_x/dt = (T sin theta - D_x)/m, dV_h/dt = (T cos theta - D_h - m g)/m,
  ///   D_x = 0.5 rho C_D F_x V_x^2 (valid for V_x >= 0, the optimizer's bound),
  ///   D_h = 0.5 rho C_D F_h V_h sqrt(V_h^2 + eps^2) (smooth V_h |V_h|, eps = abs_smoothing_mps),
  ///   rho = rho(h) or 1.225.
  /// @param jacobian if non-null, receives df/dy and df/du.
  Eigen::Vector4d dynamics(const MultirotorState& y, const MultirotorControl& u,
                           MultirotorDynamicsJacobian* jacobian = nullptr) const;

  /// Hover induced velocity v_h = sqrt(T_r / (2 rho A)), T_r = T / num_rotors [m/s], with
  /// d/dT and d/dh. T <= 0 gives 0 (derivatives 0).
  MultirotorScalar hoverInducedVelocity(double thrust_N, double altitude_m) const;

  /// Induced-velocity residual (smooth NLP constraint, v_i as algebraic variable):
  ///   r = v_i^2 (V^2 + 2 v_i V sin(alpha) + v_i^2) - v_h^4   [m^4/s^4]
  /// with V sin(alpha) = V_x sin theta + V_h cos theta, V^2 = V_x^2 + V_h^2, v_h = v_h(T, h).
  MultirotorScalar inducedVelocityResidual(double induced_velocity_mps, double thrust_N, double vx_mps,
                                           double vh_mps, double theta_rad, double altitude_m) const;

  /// Induced velocity v_i(T, V_x, V_h, theta, h) [m/s]: the largest positive root of
  /// inducedVelocityResidual() (the normal-working-state branch, continuous from hover and climb;
  /// in axial flight it is -V_c/2 + sqrt(V_c^2/4 + v_h^2)). Robust in hover, climb, forward flight and
  /// descent: the quartic is increasing and convex above L = max(0, -V sin alpha); when the root lies
  /// there (hover, climb, forward flight, moderate descent) safeguarded Newton from L + v_h converges
  /// monotonically; otherwise (fast near-axial descent, where the root is below L) the largest real
  /// root of the quartic comes from its companion-matrix eigenvalues (Eigen PolynomialSolver) and is
  /// polished by Newton. In deep descent / vortex ring state momentum theory is not valid; the
  /// solver still returns this branch (it may jump where two roots merge); the VRS constraint
  /// keeps trajectories away from that region.
  /// Partials by the implicit function theorem (d_induced_velocity = 0). T <= 0 gives v_i = 0.
  MultirotorScalar inducedVelocity(double thrust_N, double vx_mps, double vh_mps, double theta_rad,
                                   double altitude_m) const;

  /// Total power P = T v_i k + T (V_x sin theta + V_h cos theta), k = inducedPowerFactor() [W].
  MultirotorScalar power(double thrust_N, double induced_velocity_mps, double vx_mps, double vh_mps,
                         double theta_rad) const;
  /// Induced part T v_i k of power() [W], with partials.
  MultirotorScalar inducedPower(double thrust_N, double induced_velocity_mps) const;
  /// Parasite (+ climb) part T (V_x sin theta + V_h cos theta) of power() [W], with partials.
  MultirotorScalar parasitePower(double thrust_N, double vx_mps, double vh_mps, double theta_rad) const;
  /// Both parts and their sum [W].
  MultirotorPowerSplit powerSplit(double thrust_N, double induced_velocity_mps, double vx_mps, double vh_mps,
                                  double theta_rad) const;

  /// Vortex-ring-state ratio (V sin alpha) / (v_h)_e, (v_h)_e = sqrt(2 T_r / (2 rho A)) = sqrt(2) v_h [-].
  /// Constraint in descent phases: vrs_ratio_min <= ratio <= 0. T must be > 0 (else value 0, partials 0).
  MultirotorScalar vrsRatio(double thrust_N, double vx_mps, double vh_mps, double theta_rad,
                            double altitude_m) const;

  // ---- steady-state helpers ----

  /// Hover power at altitude h: T = m g, P = m g v_h k [W] (EHang at sea level: 2 m g v_h = 36.4 kW).
  double hoverPower(double altitude_m) const;

  /// Level trim at airspeed V (V_h = 0; the ground speed in calm air): tan theta = D_x/(m g),
  /// T = sqrt((m g)^2 + D_x^2), D_x = kx rho V |V|, v_i from inducedVelocity(). A negative V (air overtaking the
  /// aircraft from behind) trims with theta < 0 and the power of |V|. @throws std::invalid_argument if V is not
  /// finite.
  MultirotorLevelTrim levelTrim(double speed_mps, double altitude_m) const;

  /// Largest level-flight speed whose trim satisfies theta <= @p pitch_max_rad, T <= thrust_max_N and
  /// P <= max_power_W [m/s]. The pitch limit gives V = sqrt(2 m g tan(pitch_max) / (rho C_D F_x))
  /// (EHang, 6 deg, sea level: 13.8 m/s); not clipped by vmo_mps (callers clip if they need to).
  /// Returns 0 if even hover violates the power / thrust limits.
  double maxLevelSpeed(double pitch_max_rad, double altitude_m) const;

  /// Fastest VRS-safe vertical descent rate at altitude h, as a positive number [m/s]:
  /// -vrs_ratio_min * sqrt(2) v_h at hover thrust (T = m g; EHang at sea level 0.28 sqrt(2) 7.73 = 3.06).
  /// Not limited by descent_rate_max_mps (see fastestVerticalDescentTime()).
  double maxVrsSafeDescentRate(double altitude_m) const;

  /// Fastest vertical descent time from @p h_from_m down to @p h_to_m [s]: the integral of
  /// dh / min(maxVrsSafeDescentRate(h), descent_rate_max_mps). Acceleration and deceleration
  /// transients are NOT included (the rate changes instantly at both ends); the density varies
  /// with altitude unless sea_level_density. EHang 500 -> 5 m: 159.8 s (ISA), 161.8 s at sea level.
  /// @throws std::invalid_argument if h_to_m > h_from_m.
  double fastestVerticalDescentTime(double h_from_m, double h_to_m) const;

  /// Speed minimizing level-flight trim power over [ground_speed_min_mps, vmo_mps] (NLopt, bounded
  /// local derivative-free search seeded by a coarse scan) [m/s]. This is the max-endurance speed.
  double minPowerSpeed(double altitude_m) const;

  /// Level-flight endurance at speed V with @p energy_J available: E / P_trim(V) [s].
  double endurance_s(double speed_mps, double energy_J, double altitude_m) const;
  /// Level-flight range at speed V with @p energy_J available: V E / P_trim(V) [m].
  double range_m(double speed_mps, double energy_J, double altitude_m) const;

 private:
  MultirotorParams params_;
};

}  // namespace uam_vehicle_models
