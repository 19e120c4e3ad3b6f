// rosrun uam_trajopt uam_route --vehicle NAME --from X,Y [--to X,Y] [--altitude M]
//   [--wind FILE | --wind-uniform SPEED,FROM_DEG] [--planner ocp|mdp|straight] [--no-fly FILE]
//   [--duration S] [--speed V] [--output OUT.csv] [--config-dir DIR]
// Minimum-energy lateral route of a multirotor in wind (docs/lateral_route.md). Positions are ENU metres in the
// vertiport frame (x east, y north); SPEED,FROM_DEG is meteorological (the direction the wind blows FROM,
// degrees clockwise from north: 10,270 is a 10 m/s westerly). OUT.csv: t,x,y,h,v_air,heading,power
// (s, m, m, m, m/s, rad ENU counter-clockwise from east, W). Last stdout line: one JSON object with status,
// energy_J, length_m, time_s, min_no_fly_clearance_m (null without zones), solve_time_s. Exit 0 when the route
// is planned (and, for the straight planner, outside every zone), 1 when not, 2 on bad input (one line on
// stderr).
#include <uam_trajopt/lateral_ocp.h>
#include <uam_trajopt/route_mdp.h>

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/json_util.h>
#include <uam_vehicle_models/vehicle.h>
#include <uam_vehicle_models/wind_config.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace
{
namespace um = uam_vehicle_models;

/// Documented limits of the command line.
constexpr double kMaxCoordinate_m = 500000.0;

}  // namespace

int main(int argc, char** argv)
{
  namespace cli = um::cli;
  namespace json = um::json;
  std::string vehicle, from_text, to_text = "0,0", wind_file, wind_uniform, planner = "ocp", no_fly_file, output;
  std::string config_dir = um::defaultConfigDir();
  double altitude_m = 0.0, duration_s = 0.0, speed_mps = 0.0;

  CLI::App app("Plans the minimum-energy lateral route of a multirotor in wind (docs/lateral_route.md). "
               "OUT.csv: t,x,y,h,v_air,heading,power. The last stdout line is one JSON object; exit 0 if planned, "
               "1 if not, 2 on bad input.",
               "uam_route");
  app.add_option("--vehicle", vehicle, "vehicle name (config/vehicles/NAME.yaml, a multirotor)")->required();
  app.add_option("--from", from_text, "start X,Y [m] (ENU, vertiport frame)")
      ->required()
      ->check(cli::numberPair(kMaxCoordinate_m, "X,Y in metres"));
  app.add_option("--to", to_text, "end X,Y [m] (the metering fix; default the vertiport 0,0)")
      ->check(cli::numberPair(kMaxCoordinate_m, "X,Y in metres"));
  app.add_option("--altitude", altitude_m, "cruise altitude [m] (0: the vehicle's default cruise altitude)")
      ->check(cli::finiteRange(0.0, 20000.0, "m"));
  auto* wind_opt = app.add_option("--wind", wind_file, "wind field YAML (config/wind/*.yaml)");
  app.add_option("--wind-uniform", wind_uniform, "uniform wind SPEED,FROM_DEG [m/s, deg clockwise from north]")
      ->check(cli::numberPair(360.0, "SPEED,FROM_DEG"))
      ->excludes(wind_opt);
  app.add_option("--planner", planner, "ocp (minimum energy, avoids no-fly zones) | mdp (decision-step planner, "
                                       "Taye & Wei) | straight (the direct line)")
      ->check(CLI::IsMember({ "ocp", "mdp", "straight" }))
      ->capture_default_str();
  app.add_option("--no-fly", no_fly_file, "airspace YAML with a no_fly list (config/airspace/*.yaml)");
  app.add_option("--duration", duration_s, "fixed flight time [s] (0: free)")->check(cli::finiteRange(0.0, 86400.0, "s"));
  app.add_option("--speed", speed_mps, "airspeed at the start and the end [m/s] (0: free; straight: its constant "
                                       "airspeed, 0 = the calm-air best speed)")
      ->check(cli::finiteRange(0.0, 200.0, "m/s"));
  app.add_option("--output", output, "write the route CSV here");
  app.add_option("--config-dir", config_dir, "directory with vehicles/ [path]")->capture_default_str();
  const int parsed = cli::parse(app, argc, argv);
  if (parsed >= 0)
    return parsed;

  try
  {
    Eigen::Vector2d from, to;
    cli::parseNumberPair(from_text, from.x(), from.y());
    cli::parseNumberPair(to_text, to.x(), to.y());
    const um::VehicleConfig config = um::loadVehicleConfig(vehicle, config_dir);
    if (!config.isMultirotor())
      return cli::reportError("uam_route", "vehicle '" + vehicle + "' is not a multirotor: the lateral route model "
                                                                   "is the multirotor's (docs/lateral_route.md)");
    const um::MultirotorModel model(config.multirotor());
    uam_trajopt::LateralRouteOptions options;
    options.altitude_m = altitude_m > 0.0 ? altitude_m : model.params().default_cruise_altitude_m;
    if (duration_s > 0.0)
      options.duration_s = duration_s;
    if (speed_mps > 0.0)
      options.initial_speed_mps = options.final_speed_mps = speed_mps;

    const um::WindFieldPtr field = um::windFromOptions(wind_file, wind_uniform);
    const uam_trajopt::HorizontalWindField wind =
        field ? uam_trajopt::horizontalWindAt(field, options.altitude_m) : uam_trajopt::HorizontalWindField();
    uam_trajopt::NoFlyZones zones;
    if (!no_fly_file.empty())
      zones = uam_trajopt::loadNoFlyZones(no_fly_file);

    uam_trajopt::LateralRouteResult r;
    if (planner == "straight")
      r = uam_trajopt::straightLateralRoute(model, from, to, wind, zones.circles, zones.polygons, options);
    else if (planner == "ocp")
      r = uam_trajopt::planLateralRoute(model, from, to, wind, zones.circles, zones.polygons, options);
    else
    {
      const uam_trajopt::MdpRoute m = uam_trajopt::planMdpRoute(model, from, to, wind, zones, {}, options);
      r.status = m.reached ? uam_trajopt::SolveStatus::Optimal : uam_trajopt::SolveStatus::Failed;
      r.message = m.reached ? "reached the fix" : m.message;
      r.energy_J = m.energy_J;
      r.duration_s = m.duration_s;
      r.length_m = m.length_m;
      r.min_no_fly_clearance_m = m.min_no_fly_clearance_m;
      r.solve_time_s = m.planning_time_s;
      r.samples = m.samples;
    }

    std::printf("%s route %s: %.3f MJ, %.0f m, %.1f s\n", planner.c_str(), uam_trajopt::toString(r.status),
                r.energy_J * 1e-6, r.length_m, r.duration_s);
    if (!output.empty())
    {
      std::ofstream csv(output);
      if (!csv)
        return cli::reportError("uam_route", "cannot write " + output);
      csv << "t,x,y,h,v_air,heading,power\n";
      csv.precision(10);
      for (const auto& s : r.samples)
        csv << s.t << "," << s.x << "," << s.y << "," << options.altitude_m << "," << s.airspeed << "," << s.heading
            << "," << s.power << "\n";
    }
    const bool clear = !(r.min_no_fly_clearance_m < 0.0);
    json::Object o;
    o["status"] = !r.ok() ? uam_trajopt::toString(r.status) : (clear ? "OPTIMAL" : "NO_FLY_VIOLATION");
    if (r.ok() && planner != "ocp" && clear)
      o["status"] = "FEASIBLE";  // a planned route, not an optimum
    o["message"] = r.message;
    o["planner"] = planner;
    o["energy_J"] = json::number(r.energy_J);
    o["length_m"] = json::number(r.length_m);
    o["time_s"] = json::number(r.duration_s);
    o["min_no_fly_clearance_m"] = json::number(r.min_no_fly_clearance_m);  // null when infinite (no zones)
    o["solve_time_s"] = json::number(r.solve_time_s);
    o["iterations"] = r.iterations;
    o["altitude_m"] = json::number(options.altitude_m);
    std::cout << json::line(o) << std::endl;
    return r.ok() && clear ? 0 : 1;
  }
  catch (const std::exception& e)
  {
    return cli::reportError("uam_route", e.what());
  }
}
