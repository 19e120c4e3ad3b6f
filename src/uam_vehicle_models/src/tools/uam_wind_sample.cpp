// uam_wind_sample: the wind of a wind file at one point (docs/wind.md "Command line").
//   rosrun uam_vehicle_models uam_wind_sample --wind FILE --x X_m --y Y_m --h H_m [--t T_s] [--bearing DEG]
//     one JSON object: the field's wind (east, north, up), speed, from_deg, and along / cross-track for a bearing
//   ... --duration S --dt S [--stream N]
//     CSV t_s,w_east_mps,w_north_mps,w_up_mps from t to t + duration at the point: the field plus the file's
//     turbulence (the field alone if it has none)
// Bad input: one line on stderr, exit 2. Limits: |x|, |y| <= 1e6 m, h in [-1000, 20000] m, t in [0, 1e7] s.
#include <cmath>
#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/wind_config.h>

namespace uvm = uam_vehicle_models;

namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kMaxHorizontal_m = 1e6;
constexpr double kMaxTime_s = 1e7;

struct Options {
  std::string wind_file;
  double x_m = 0.0, y_m = 0.0, h_m = 0.0, t_s = 0.0;
  std::optional<double> bearing_deg;
  std::optional<double> duration_s;
  double dt_s = 1.0;
  long long stream = 0;
};

void printPoint(const uvm::WindModel& model, const Options& o) {
  const Eigen::Vector3d w = model.field->windAt(o.x_m, o.y_m, o.h_m, o.t_s);
  nlohmann::json out = {{"wind_file", o.wind_file},
                        {"x_m", o.x_m},
                        {"y_m", o.y_m},
                        {"h_m", o.h_m},
                        {"t_s", o.t_s},
                        {"w_east_mps", w[0]},
                        {"w_north_mps", w[1]},
                        {"w_up_mps", w[2]},
                        {"horizontal_speed_mps", std::hypot(w[0], w[1])},
                        {"from_deg", uvm::windFromDeg(w)},
                        {"turbulence", model.turbulence.has_value()}};
  if (o.bearing_deg) {
    const double bearing_rad = *o.bearing_deg * kDegToRad;
    out["bearing_deg"] = *o.bearing_deg;
    out["along_track_mps"] = uvm::alongTrack_mps(*model.field, o.x_m, o.y_m, o.h_m, o.t_s, bearing_rad);
    out["cross_track_mps"] = uvm::crossTrack_mps(*model.field, o.x_m, o.y_m, o.h_m, o.t_s, bearing_rad);
  }
  std::cout << out.dump() << std::endl;
}

void printSeries(const uvm::WindModel& model, const Options& o) {
  std::optional<uvm::TurbulentWind> turbulent;
  if (model.turbulence) turbulent.emplace(model.field, *model.turbulence, static_cast<std::uint64_t>(o.stream));
  std::cout << "t_s,w_east_mps,w_north_mps,w_up_mps\n";
  const long long steps = static_cast<long long>(std::floor(*o.duration_s / o.dt_s + 1e-9));
  for (long long n = 0; n <= steps; ++n) {
    const double t = o.t_s + n * o.dt_s;
    const Eigen::Vector3d w = turbulent ? turbulent->sample(o.x_m, o.y_m, o.h_m, t) : model.field->windAt(o.x_m, o.y_m, o.h_m, t);
    std::cout << t << "," << w[0] << "," << w[1] << "," << w[2] << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Wind of a wind file (config/wind/*.yaml) at one point, or its turbulent time series there",
               "uam_wind_sample");
  Options o;
  app.add_option("--wind", o.wind_file, "wind YAML file (docs/wind.md)")->required();
  app.add_option("--x", o.x_m, "east [m]")->required()->check(uvm::cli::finiteRange(-kMaxHorizontal_m, kMaxHorizontal_m, "m"));
  app.add_option("--y", o.y_m, "north [m]")->required()->check(uvm::cli::finiteRange(-kMaxHorizontal_m, kMaxHorizontal_m, "m"));
  app.add_option("--h", o.h_m, "height [m]")->required()->check(uvm::cli::finiteRange(-1000.0, 20000.0, "m"));
  app.add_option("--t", o.t_s, "time [s] (start of the series)")->check(uvm::cli::finiteRange(0.0, kMaxTime_s, "s"));
  app.add_option("--bearing", o.bearing_deg, "track bearing, ENU degrees counter-clockwise from east")
      ->check(uvm::cli::finiteRange(-360.0, 360.0, "deg"));
  auto* duration = app.add_option("--duration", o.duration_s, "print a CSV series this long [s]")
                       ->check(uvm::cli::finiteRange(0.0, kMaxTime_s, "s"));
  app.add_option("--dt", o.dt_s, "series step [s]")->needs(duration)->check(uvm::cli::finiteRange(1e-3, 1e4, "s"));
  app.add_option("--stream", o.stream, "turbulence stream (one per aircraft)")
      ->needs(duration)->check(uvm::cli::integerRange(0, 1000000000));
  const int parsed = uvm::cli::parse(app, argc, argv);
  if (parsed >= 0) return parsed;
  try {
    const uvm::WindModel model = uvm::loadWindField(o.wind_file);
    if (o.duration_s && *o.duration_s / o.dt_s > 1e7)
      return uvm::cli::reportError(app.get_name(), "--duration / --dt exceeds 1e7 samples");
    if (o.duration_s)
      printSeries(model, o);
    else
      printPoint(model, o);
  } catch (const std::exception& e) {
    return uvm::cli::reportError(app.get_name(), e.what());
  }
  return 0;
}
