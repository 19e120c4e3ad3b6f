/**
 * @file wind.h
 * @brief Wind fields over the vertiport area (docs/wind.md): calm, uniform with power-law shear,
 *        gridded (trilinear) from a CSV file, and time snapshots of these.
 *
 * ROS-free. Coordinates are ENU metres in the vertiport frame (x east, y north, h up, REP-103), time in
 * seconds. A wind vector is the velocity of the air (east, north, up) in m/s. Inputs in the
 * meteorological convention give the direction the wind blows FROM, in degrees clockwise from north.
 * Track bearings are ENU angles: the direction of travel in radians counter-clockwise from east (the
 * yaw of REP-103, atan2(v_north, v_east)).
 */
#pragma once

#include <istream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace uam_vehicle_models {

/// A malformed wind input (YAML or CSV); the message names the file and the key or line.
class WindConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A wind field: the velocity of the air at a point and time.
class WindField {
 public:
  virtual ~WindField() = default;
  /// Air velocity (east, north, up) [m/s] at ENU position (@p x_m, @p y_m, @p h_m) [m] and time @p t_s [s].
  virtual Eigen::Vector3d windAt(double x_m, double y_m, double h_m, double t_s) const = 0;
};

using WindFieldPtr = std::shared_ptr<const WindField>;

/// Horizontal air velocity (east, north, 0) [m/s] of a wind of @p speed_mps blowing FROM @p from_deg
/// (degrees clockwise from north): (-s sin(from), -s cos(from), 0). 10 m/s from 270 is (+10, 0, 0).
Eigen::Vector3d windFromMeteorological(double speed_mps, double from_deg);

/// Meteorological direction [deg, in [0, 360)] the horizontal part of @p wind_mps blows FROM (the inverse
/// of windFromMeteorological(); 0 for calm air).
double windFromDeg(const Eigen::Vector3d& wind_mps);

/// Unit vector (cos b, sin b, 0) of the ENU track bearing @p bearing_rad (counter-clockwise from east).
Eigen::Vector3d trackDirection(double bearing_rad);

/// Tailwind component [m/s] of @p field along the track bearing @p bearing_rad (ENU, counter-clockwise from
/// east): w . (cos b, sin b, 0). Positive pushes the aircraft forward (tailwind), negative is a headwind.
double alongTrack_mps(const WindField& field, double x_m, double y_m, double h_m, double t_s, double bearing_rad);

/// Crosswind component [m/s] to the LEFT of the track bearing @p bearing_rad: w . (-sin b, cos b, 0).
/// Positive pushes the aircraft to the left of its track (counter-clockwise), negative to the right.
double crossTrack_mps(const WindField& field, double x_m, double y_m, double h_m, double t_s, double bearing_rad);

/// No wind anywhere.
class CalmWind : public WindField {
 public:
  Eigen::Vector3d windAt(double x_m, double y_m, double h_m, double t_s) const override;
};

/// Parameters of PowerLawWind.
struct PowerLawWindParams {
  double speed_mps = 0.0;            ///< horizontal speed at the reference height [m/s], >= 0
  double from_deg = 270.0;           ///< direction the wind blows from, degrees clockwise from north, finite
  double reference_height_m = 10.0;  ///< height of speed_mps [m], > 0
  double shear_exponent = 0.0;       ///< power-law exponent alpha (0 = uniform at every height), >= 0
  double floor_height_m = 0.0;       ///< heights below this use the value at it [m], >= 0
};

/// Throws std::invalid_argument naming the field unless every parameter is in its stated range.
void validate(const PowerLawWindParams& params);

/**
 * Horizontal wind of constant direction with power-law shear:
 * w(h) = w_ref (max(h, h_floor) / h_ref)^alpha, w_ref = windFromMeteorological(speed, from).
 * With the default floor 0 m the wind is zero at and below the ground for alpha > 0, and w_ref at every
 * height for alpha = 0 (0^0 = 1).
 */
class PowerLawWind : public WindField {
 public:
  /// @throws std::invalid_argument for a parameter out of range.
  explicit PowerLawWind(const PowerLawWindParams& params);
  Eigen::Vector3d windAt(double x_m, double y_m, double h_m, double t_s) const override;
  const PowerLawWindParams& params() const { return params_; }

 private:
  PowerLawWindParams params_;
  Eigen::Vector3d reference_wind_mps_;
};

/// What GriddedWind answers for a point outside its grid box.
enum class OutsideGrid {
  Clamp,  ///< the value at the nearest point of the grid box (each coordinate clamped to its axis range)
  Error   ///< throws std::out_of_range naming the point
};

/// Parses "clamp" or "error"; throws std::invalid_argument otherwise.
OutsideGrid outsideGridFromString(const std::string& text);

/// A complete regular grid of wind vectors; node (i, j, k) is value(i, j, k).
struct WindGrid {
  std::vector<double> x_m, y_m, h_m;   ///< increasing, evenly spaced node coordinates of each axis [m]
  std::vector<Eigen::Vector3d> wind_mps;  ///< air velocity (east, north, up) [m/s], index (k * ny + j) * nx + i

  std::size_t index(std::size_t i, std::size_t j, std::size_t k) const { return (k * y_m.size() + j) * x_m.size() + i; }
  const Eigen::Vector3d& value(std::size_t i, std::size_t j, std::size_t k) const { return wind_mps[index(i, j, k)]; }
};

/**
 * Reads a wind grid from CSV text with the header `x_m,y_m,h_m,w_east_mps,w_north_mps[,w_up_mps]` (any
 * column order, no other columns; w_up_mps 0 if absent; '#' comment lines and blank lines skipped), one
 * row per node in any order. The nodes must form a complete regular grid: every axis evenly spaced
 * (relative tolerance 1e-9), every node exactly once, every value finite.
 * @param source names the input in errors ("SOURCE line L: ...").
 * @throws WindConfigError naming the source and the line or node of the problem.
 */
WindGrid parseWindGridCsv(std::istream& in, const std::string& source);

/// parseWindGridCsv() of a file; throws WindConfigError naming it if it cannot be read.
WindGrid loadWindGridCsv(const std::string& path);

/// Trilinear interpolation of a WindGrid (steady in time). An axis with one node is constant along it.
class GriddedWind : public WindField {
 public:
  /// @throws std::invalid_argument if the grid is empty or inconsistent (sizes, unsorted axes).
  GriddedWind(WindGrid grid, OutsideGrid outside = OutsideGrid::Clamp);
  /// @throws std::out_of_range "wind grid: point (x, y, h) m is outside ..." under OutsideGrid::Error.
  Eigen::Vector3d windAt(double x_m, double y_m, double h_m, double t_s) const override;
  const WindGrid& grid() const { return grid_; }
  OutsideGrid outside() const { return outside_; }

 private:
  WindGrid grid_;
  OutsideGrid outside_;
};

/// A wind field valid at one time.
struct WindSnapshot {
  double time_s = 0.0;  ///< time of the snapshot [s]
  WindFieldPtr field;   ///< the field at that time (its own time argument receives the query time)
};

/// Linear interpolation in time between snapshots; the first is held before its time, the last after.
class SnapshotWind : public WindField {
 public:
  /// @throws std::invalid_argument if empty, a field is null, or the times are not finite and strictly increasing.
  explicit SnapshotWind(std::vector<WindSnapshot> snapshots);
  Eigen::Vector3d windAt(double x_m, double y_m, double h_m, double t_s) const override;
  const std::vector<WindSnapshot>& snapshots() const { return snapshots_; }

 private:
  std::vector<WindSnapshot> snapshots_;
};

}  // namespace uam_vehicle_models
