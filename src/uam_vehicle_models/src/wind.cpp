#include <uam_vehicle_models/wind.h>

#include <algorithm>
#include <cmath>

#include "model_util.h"

namespace uam_vehicle_models {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

Eigen::Vector3d windFromMeteorological(double speed_mps, double from_deg) {
  const double from_rad = from_deg * kDegToRad;
  return Eigen::Vector3d(-speed_mps * std::sin(from_rad), -speed_mps * std::cos(from_rad), 0.0);
}

double windFromDeg(const Eigen::Vector3d& wind_mps) {
  if (wind_mps[0] == 0.0 && wind_mps[1] == 0.0) return 0.0;
  const double from_deg = std::atan2(-wind_mps[0], -wind_mps[1]) / kDegToRad;
  return from_deg < 0.0 ? from_deg + 360.0 : from_deg;
}

Eigen::Vector3d trackDirection(double bearing_rad) {
  return Eigen::Vector3d(std::cos(bearing_rad), std::sin(bearing_rad), 0.0);
}

double alongTrack_mps(const WindField& field, double x_m, double y_m, double h_m, double t_s, double bearing_rad) {
  return field.windAt(x_m, y_m, h_m, t_s).dot(trackDirection(bearing_rad));
}

double crossTrack_mps(const WindField& field, double x_m, double y_m, double h_m, double t_s, double bearing_rad) {
  return field.windAt(x_m, y_m, h_m, t_s).dot(trackDirection(bearing_rad + 0.5 * M_PI));
}

Eigen::Vector3d CalmWind::windAt(double, double, double, double) const { return Eigen::Vector3d::Zero(); }

void validate(const PowerLawWindParams& p) {
  detail::require(std::isfinite(p.speed_mps) && p.speed_mps >= 0.0, "speed_mps", ">= 0", p.speed_mps);
  detail::require(std::isfinite(p.from_deg), "from_deg", "finite", p.from_deg);
  detail::require(std::isfinite(p.reference_height_m) && p.reference_height_m > 0.0, "reference_height_m", "> 0",
              p.reference_height_m);
  detail::require(std::isfinite(p.shear_exponent) && p.shear_exponent >= 0.0, "shear_exponent", ">= 0",
              p.shear_exponent);
  detail::require(std::isfinite(p.floor_height_m) && p.floor_height_m >= 0.0, "floor_height_m", ">= 0",
              p.floor_height_m);
}

PowerLawWind::PowerLawWind(const PowerLawWindParams& params) : params_(params) {
  validate(params_);
  reference_wind_mps_ = windFromMeteorological(params_.speed_mps, params_.from_deg);
}

Eigen::Vector3d PowerLawWind::windAt(double, double, double h_m, double) const {
  const double h = std::max(h_m, params_.floor_height_m);
  return reference_wind_mps_ * std::pow(h / params_.reference_height_m, params_.shear_exponent);
}

SnapshotWind::SnapshotWind(std::vector<WindSnapshot> snapshots) : snapshots_(std::move(snapshots)) {
  if (snapshots_.empty()) throw std::invalid_argument("wind snapshots: the list is empty");
  for (std::size_t k = 0; k < snapshots_.size(); ++k) {
    const std::string where = "wind snapshot " + std::to_string(k);
    if (!snapshots_[k].field) throw std::invalid_argument(where + ": no field");
    detail::require(std::isfinite(snapshots_[k].time_s), where + " time_s", "finite", snapshots_[k].time_s);
    if (k > 0)
      detail::require(snapshots_[k].time_s > snapshots_[k - 1].time_s, where + " time_s",
                  "> the previous snapshot's time", snapshots_[k].time_s);
  }
}

Eigen::Vector3d SnapshotWind::windAt(double x_m, double y_m, double h_m, double t_s) const {
  if (!(t_s > snapshots_.front().time_s)) return snapshots_.front().field->windAt(x_m, y_m, h_m, t_s);
  if (t_s >= snapshots_.back().time_s) return snapshots_.back().field->windAt(x_m, y_m, h_m, t_s);
  const auto later = std::upper_bound(snapshots_.begin(), snapshots_.end(), t_s,
                                      [](double t, const WindSnapshot& s) { return t < s.time_s; });
  const auto earlier = later - 1;
  const double weight = (t_s - earlier->time_s) / (later->time_s - earlier->time_s);
  return (1.0 - weight) * earlier->field->windAt(x_m, y_m, h_m, t_s) + weight * later->field->windAt(x_m, y_m, h_m, t_s);
}

}  // namespace uam_vehicle_models
