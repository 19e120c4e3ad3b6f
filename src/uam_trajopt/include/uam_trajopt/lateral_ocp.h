/// @file lateral_ocp.h
/// @brief Minimum-energy lateral route of a multirotor in a horizontal wind field, with no-fly zones
/// (docs/lateral_route.md; Pradeep 2019, appendix: lateral trajectory optimization in wind).
///
/// Level quasi-steady cruise at one altitude in the vertiport's ENU frame (x east, y north [m]). States
/// [x, y, V_T, psi] (true airspeed [m/s], heading psi [rad] counter-clockwise from east), attitude [theta, phi]
/// (pitch, bank [rad]; carried as states driven by their rates, bounded by the vehicle's pitch_rate_max_dps, with
/// the small rate regularization of the arrival model in the cost), algebraic v_i (induced velocity [m/s]);
/// thrust from the lift balance
/// T cos(phi) cos(theta) = m g; zero sideslip:
///
///     dx/dt = V_T cos(psi) + W_x,   dy/dt = V_T sin(psi) + W_y
///     dV_T/dt = (T cos(phi) sin(theta) - D) / m - (dW_x/dt) cos(psi) - (dW_y/dt) sin(psi)
///     V_T dpsi/dt = T sin(phi) / m + (dW_x/dt) sin(psi) - (dW_y/dt) cos(psi)
///     D = 0.5 rho C_D F_x V_T^2,   dW/dt = (dW/dx) dx/dt + (dW/dy) dy/dt   (steady field)
///
/// with the rotor power of docs/vehicle_models.md at the airspeed: P = k T v_i + T V_T cos(phi) sin(theta),
/// v_i^2 (V_T^2 + 2 v_i V_T cos(phi) sin(theta) + v_i^2) = v_h^4, v_h = v_h(T, h) of the vehicle model.
/// Cost: the energy, the integral of P (reported without the regularization). The problem is solved by the OCP core (ocp.h) with exact
/// derivatives (Jet2).
#pragma once

#include <uam_trajopt/ocp.h>
#include <uam_vehicle_models/multirotor.h>
#include <uam_vehicle_models/wind.h>

#include <Eigen/Core>

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace uam_trajopt
{
/// The horizontal wind at one point: velocity of the air [m/s] (east, north), its Jacobian
/// d(w_east, w_north)/d(x, y) [1/s] and the Hessians of both components [1/(m s)].
struct HorizontalWindSample
{
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero();                    ///< row: component, column: d/dx, d/dy
  std::array<Eigen::Matrix2d, 2> hessian{ Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero() };  ///< east, north
};

/// A steady horizontal wind field at the route's altitude, w(x, y) in the ENU frame. The OCP's Hessian is exact
/// for fields whose components are at most quadratic in x and y (uniform, linear, bilinear cells); for others
/// it omits the third derivatives.
using HorizontalWindField = std::function<HorizontalWindSample(double x_m, double y_m)>;

/// Uniform wind: the air moves at (east, north) [m/s] everywhere.
HorizontalWindField uniformHorizontalWind(double east_mps, double north_mps);
/// Wind varying linearly: w(p) = w0 + J (p - p0), p = (x, y) [m], w0 [m/s], J [1/s].
HorizontalWindField linearHorizontalWind(const Eigen::Vector2d& p0_m, const Eigen::Vector2d& w0_mps,
                                         const Eigen::Matrix2d& jacobian_per_s);

/// The horizontal part of @p field at altitude @p altitude_m and time @p t_s, as the route OCP's steady field:
/// the Jacobian and Hessians by central differences with step @p step_m [m] (exact for the trilinear cells of a
/// gridded field away from cell faces, and for uniform and sheared fields).
HorizontalWindField horizontalWindAt(std::shared_ptr<const uam_vehicle_models::WindField> field, double altitude_m,
                                     double t_s = 0.0, double step_m = 10.0);

/// A circular no-fly zone [m].
struct NoFlyCircle
{
  std::string name;
  double center_x_m = 0.0, center_y_m = 0.0, radius_m = 0.0;
};

/// A convex polygonal no-fly zone: vertices (x, y) [m] in order (either orientation, at least 3, convex).
struct NoFlyPolygon
{
  std::string name;
  std::vector<Eigen::Vector2d> vertices_m;
};

/// The no-fly zones of an airspace file.
struct NoFlyZones
{
  std::vector<NoFlyCircle> circles;
  std::vector<NoFlyPolygon> polygons;
};

/// Reads an airspace YAML file: `no_fly:` a list of zones, each `name:` and either `circle: {center_m: [x, y],
/// radius_m: r}` or `polygon_m: [[x, y], ...]` (convex, ENU metres in the vertiport frame).
/// @throws std::invalid_argument naming the file, the zone and the key (unknown key, missing value, non-finite
/// number, non-convex polygon).
NoFlyZones loadNoFlyZones(const std::string& path);

/// Options of a lateral route solve. Every number is validated by planLateralRoute().
struct LateralRouteOptions
{
  double altitude_m = 500.0;          ///< cruise altitude (density, wind) [m]
  std::optional<double> initial_speed_mps;    ///< airspeed at the start [m/s]; unset = free
  std::optional<double> final_speed_mps;      ///< airspeed at the end [m/s]; unset = free
  std::optional<double> initial_heading_rad;  ///< heading at the start [rad, ENU from east]; unset = free
  std::optional<double> duration_s;           ///< flight time [s]; unset = free (minimum energy over the time)
  double speed_min_mps = 3.0;         ///< airspeed bounds [m/s]
  double speed_max_mps = 0.0;         ///< 0 = min(the vehicle's ground_speed_max_mps, vmo_mps)
  double bank_max_rad = 0.5236;       ///< |phi| bound [rad] (30 deg)
  double pitch_max_rad = 0.0;         ///< |theta| bound [rad]; 0 = the vehicle's pitch_max_deg
  double target_interval_s = 30.0;    ///< mesh: about one interval per this many seconds of the guess [s]
  int min_intervals = 20;             ///< mesh: at least this many intervals
  /// No-fly zones are enforced this far out from their boundary at the collocation points [m], so the
  /// interpolated path between them stays outside (the clearance is reported against the true boundary).
  double no_fly_margin_m = 30.0;
  /// Sharpness of the smooth maximum over a polygon's half-planes [1/m]: the constraint is conservative by
  /// at most ln(number of edges) / sharpness.
  double polygon_sharpness_per_m = 0.05;
  double output_step_s = 1.0;         ///< output sample step [s]
  SolverOptions solver;               ///< Ipopt options of the solve
};

/// One output sample of a lateral route.
struct LateralRoutePoint
{
  double t = 0.0;                 ///< [s] from the start
  double x = 0.0, y = 0.0;        ///< ENU position [m]
  double airspeed = 0.0;          ///< V_T [m/s]
  double heading = 0.0;           ///< psi [rad] ENU, counter-clockwise from east
  double ground_speed = 0.0;      ///< |(dx/dt, dy/dt)| [m/s]
  double pitch = 0.0, bank = 0.0; ///< theta, phi [rad]
  double thrust = 0.0;            ///< T [N]
  double power = 0.0;             ///< P [W]
  double energy = 0.0;            ///< since the start [J]
  double no_fly_clearance = 0.0;  ///< distance outside the nearest no-fly zone [m] (negative: inside); +inf without zones
};

/// Outcome of planLateralRoute().
struct LateralRouteResult
{
  SolveStatus status = SolveStatus::Failed;
  std::string message;
  double energy_J = 0.0;
  double duration_s = 0.0;
  double length_m = 0.0;                   ///< ground-track length of the output samples [m]
  double min_no_fly_clearance_m = 0.0;     ///< over every output sample [m]; +inf without zones
  int iterations = 0;
  double solve_time_s = 0.0;
  std::vector<LateralRoutePoint> samples;  ///< collocation points and output_step_s samples, by time
  bool ok() const { return status == SolveStatus::Optimal || status == SolveStatus::Acceptable; }
};

/// Minimum-energy lateral route of `model` from `from` to `to` (ENU [m]) in `wind` (empty: calm), outside the
/// no-fly zones. @throws std::invalid_argument naming the field for a bad option, a start or end inside a
/// zone, or a non-convex polygon. Solver failures are reported in the result, never thrown.
LateralRouteResult planLateralRoute(const uam_vehicle_models::MultirotorModel& model, const Eigen::Vector2d& from_m,
                                    const Eigen::Vector2d& to_m, const HorizontalWindField& wind,
                                    const std::vector<NoFlyCircle>& circles, const std::vector<NoFlyPolygon>& polygons,
                                    const LateralRouteOptions& options = LateralRouteOptions());

/// The straight route for comparison: the direct line flown at constant airspeed `options.initial_speed_mps`
/// (default: the calm-air best speed), level, crabbed into the crosswind so the track stays on the line; ground
/// speed W_along + sqrt(V^2 - W_cross^2), power the level trim at V (docs/lateral_route.md). It ignores no-fly zones
/// (their clearance is reported). Status Optimal when the line can be flown, Failed (with the reason) when the
/// crosswind exceeds the airspeed or the ground speed falls below 0.5 m/s.
LateralRouteResult straightLateralRoute(const uam_vehicle_models::MultirotorModel& model, const Eigen::Vector2d& from_m,
                                        const Eigen::Vector2d& to_m, const HorizontalWindField& wind,
                                        const std::vector<NoFlyCircle>& circles,
                                        const std::vector<NoFlyPolygon>& polygons,
                                        const LateralRouteOptions& options = LateralRouteOptions());

/// Distance of point p [m] outside the zones (negative inside); +inf when there are none.
/// @throws std::invalid_argument for a polygon that is not convex.
double noFlyClearance_m(const Eigen::Vector2d& p_m, const std::vector<NoFlyCircle>& circles,
                        const std::vector<NoFlyPolygon>& polygons);

/// noFlyClearance_m() for zones already checked by it (convex polygons): no checks and no allocation, for the
/// inner loops of the planners.
double noFlyClearanceOfCheckedZones_m(const Eigen::Vector2d& p_m, const std::vector<NoFlyCircle>& circles,
                                      const std::vector<NoFlyPolygon>& polygons);

/// Distance from point p to the segment ab [m].
double segmentDistance_m(const Eigen::Vector2d& p_m, const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m);

/// Energy of the straight-line level cruise over distance_m in calm air at the best constant airspeed
/// (minimizing P_trim(V) / V over [speed_min, speed_max]) [J], and that speed [m/s]: the calm-air reference.
double straightCruiseEnergy_J(const uam_vehicle_models::MultirotorModel& model, double distance_m, double altitude_m,
                              double speed_min_mps, double speed_max_mps, double* best_speed_mps = nullptr);
}  // namespace uam_trajopt
