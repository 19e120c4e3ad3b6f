// rosrun uam_trajopt uam_trajopt_cli --vehicle NAME --conop C --time-to-arrival S [--distance M]
//   [--altitude M] [--final-altitude M] [--fixed-pitch] [--output OUT.csv]
//   [--wind FILE | --wind-uniform SPEED,FROM_DEG] [--approach-bearing RAD] [--planner straight|mdp|ocp]
//   [--no-fly FILE]
//   extensions: [--initial-speed V] [--cruise-mode constant|free] [--cruise-speed V]
//               [--mesh-factor F] [--hessian exact|limited-memory] [--mesh-check] [--warm-resolve DT]
//               [--linear-solver multifrontal|mumps]
//   [--mission] [--optimize-speed] [--max-refinements N] [--refine-split F]
//   battery: [--state-of-charge S [--state-of-charge-std S] [--reserve SOC] [--required-probability P]
//             [--seed N] [--assess [--grid-step S] [--assess-repeat N] [--assess-threads N]]]
// OUT.csv: t,x,h,vx,vh,theta,thrust,power,phase. Last stdout line: one JSON object. Exit 0 optimal,
// 1 not optimal, 2 bad input (one line on stderr). --state-of-charge checks the trajectory against the
// vehicle's pack (README "Battery in the optimizer"); --assess adds the assessment over the feasible times
// to arrival as the last JSON line (exit 0 when its status is OK). Limits: times in [0, 86400] s, distance in
// [0, 500000] m, altitudes in [0, 20000] m, speeds in [0, 200] m/s, --conop a registered CONOP
// (uam_trajopt::builtinConops(): 0..5). --planner plans the lateral route from the start (distance out along the
// approach bearing) to the vertiport in the wind and around the --no-fly zones (docs/lateral_route.md "Routed
// arrivals"); the JSON's route_length_m is the distance flown along it.
#include <uam_trajopt/arrival_assessment.h>
#include <uam_trajopt/route_arrival.h>
#include <uam_trajopt/trajectory_planner.h>

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/json_util.h>
#include <uam_vehicle_models/wind_config.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace
{
/// Documented limits of the command line (README "uam_trajopt_cli").
constexpr double kMaxTime_s = 86400.0;
constexpr double kMaxDistance_m = 500000.0;
constexpr double kMaxAltitude_m = 20000.0;
constexpr double kMaxSpeed_mps = 200.0;

/// The battery options (state_of_charge 0: no battery check).
struct BatteryOptions
{
  uam_trajopt::AssessmentRequest request;  ///< battery fields (the trajectory is filled in by run())
  bool assess = false;
  int assess_repeat = 1;  ///< answers in a row (the first plans, the others use the cache)
  int threads = uam_trajopt::ArrivalAssessorParams().threads;
  double grid_step_s = uam_trajopt::ArrivalAssessorParams().grid_step_s;
};

/// JSON of an assessment (the AssessArrival response fields).
uam_vehicle_models::json::Object assessmentJson(const uam_trajopt::ArrivalAssessment& a)
{
  namespace json = uam_vehicle_models::json;
  json::Object o;
  o["assessment_status"] = uam_trajopt::toString(a.status);
  o["message"] = a.message;
  o["earliest_feasible_arrival_s"] = json::number(a.earliest_feasible_arrival_s);
  o["latest_feasible_arrival_s"] = json::number(a.latest_feasible_arrival_s);
  o["latest_battery_arrival_s"] = json::number(a.latest_battery_arrival_s);
  o["time_to_arrival_s"] = json::number(a.evaluated_time_to_arrival_s);
  o["p_success"] = json::number(a.p_success);
  o["go"] = a.go;
  o["margin_s"] = json::number(a.margin_s);
  o["soc_landing_mean"] = json::number(a.soc_landing_mean);
  o["soc_landing_p05"] = json::number(a.soc_landing_p05);
  o["reserve_soc"] = json::number(a.reserve_soc);
  o["required_probability"] = json::number(a.required_probability);
  o["solve_time_s"] = json::number(a.solve_time_s);
  o["optimizer_calls"] = a.optimizer_calls;
  o["monte_carlo_runs"] = a.monte_carlo_runs;
  json::Object grid = json::Object::array();
  for (std::size_t k = 0; k < a.time_to_arrival_grid_s.size(); ++k)
    grid.push_back(json::Object{ { "time_to_arrival_s", json::number(a.time_to_arrival_grid_s[k]) },
                                 { "energy_J", json::number(a.energy_grid_J[k]) },
                                 { "p_success", json::number(a.p_success_grid[k]) } });
  o["grid"] = std::move(grid);
  return o;
}

/// Plans, prints the phases, writes OUT.csv and the JSON line; 0 if optimal, 1 if not, 2 if OUT.csv fails.
int run(uam_trajopt::TrajectoryRequest req, const uam_trajopt::PlannerOptions& options, const std::string& output,
        bool mesh_check, bool optimize_speed, double warm_resolve_dt, BatteryOptions battery,
        const uam_trajopt::RouteArrivalResult& route)
{
  const uam_trajopt::TrajectoryPlanner planner(options);
  double optimal_speed = std::nan("");
  uam_trajopt::TrajectoryResult res =
      optimize_speed ? planner.optimalMissionSpeed(req, optimal_speed) : planner.plan(req);
  if (optimize_speed)
    req.cruise_speed_mps = optimal_speed;
  uam_trajopt::ArrivalAssessorParams assessor_params;
  assessor_params.grid_step_s = battery.grid_step_s;
  assessor_params.threads = battery.threads;
  const uam_trajopt::ArrivalAssessor assessor(planner, assessor_params);
  battery.request.trajectory = req;
  // the assessment first: its first answer starts from an empty profile cache
  uam_trajopt::ArrivalAssessment a;
  uam_vehicle_models::json::Object answer_times = uam_vehicle_models::json::Object::array();
  for (int k = 0; battery.assess && k < battery.assess_repeat; ++k)
  {
    a = assessor.assess(battery.request);
    answer_times.push_back(uam_vehicle_models::json::number(a.solve_time_s));
  }
  const uam_trajopt::BatteryCheck check = assessor.checkPlanned(battery.request, res);
  uam_trajopt::ArrivalAssessor::applyBatteryCheck(check, res);
  for (const auto& p : res.phases)
    std::printf("phase %-10s start %8.2f s  duration %8.2f s  energy %10.4f MJ\n", uam_trajopt::phaseName(p.phase),
                p.start_time_s, p.duration_s, p.energy_J * 1e-6);
  std::printf("status %s: %s\n", uam_trajopt::toString(res.status), res.message.c_str());

  double mesh_change = std::nan("");
  if (mesh_check && res.status == uam_trajopt::PlanStatus::Optimal)
  {
    uam_trajopt::PlannerOptions fine = options;
    fine.mesh_factor = 2.0 * options.mesh_factor;
    const uam_trajopt::TrajectoryResult f = uam_trajopt::TrajectoryPlanner(fine).plan(req);
    if (f.status == uam_trajopt::PlanStatus::Optimal)
      mesh_change = std::fabs(res.energy_J - f.energy_J) / std::fabs(f.energy_J);
  }
  double warm_time = std::nan(""), warm_iterations = std::nan(""), warm_energy = std::nan("");
  std::string warm_status = "none";
  if (warm_resolve_dt != 0.0 && res.status == uam_trajopt::PlanStatus::Optimal)
  {
    uam_trajopt::TrajectoryRequest r2 = req;
    r2.time_to_arrival_s += warm_resolve_dt;
    const uam_trajopt::TrajectoryResult w = planner.plan(r2, &res);
    warm_time = w.solve_time_s;
    warm_iterations = w.iterations;
    warm_status = uam_trajopt::toString(w.status);
    if (w.status != uam_trajopt::PlanStatus::Optimal)
      std::fprintf(stderr, "warm re-solve: %s: %s\n", warm_status.c_str(), w.message.c_str());
    warm_energy = w.energy_J;
  }
  if (!output.empty())
  {
    std::ofstream csv(output);
    if (!csv)
      return uam_vehicle_models::cli::reportError("uam_trajopt_cli", "cannot write '" + output + "'");
    csv.precision(10);
    csv << "t,x,h,vx,vh,theta,thrust,power,phase\n";
    for (const auto& p : res.profile)
      csv << p.t << ',' << p.x << ',' << p.h << ',' << p.vx << ',' << p.vh << ',' << p.pitch << ',' << p.thrust << ','
          << p.power << ',' << uam_trajopt::phaseName(p.phase) << '\n';
  }
  namespace json = uam_vehicle_models::json;
  json::Object summary;
  summary["status"] = uam_trajopt::toString(res.status);
  summary["message"] = res.message;
  summary["vehicle"] = req.vehicle_type;
  summary["conop"] = req.conop;
  summary["fixed_pitch"] = req.fixed_pitch;
  summary["time_to_arrival_s"] = json::number(req.time_to_arrival_s);
  summary["energy_J"] = json::number(res.energy_J);
  summary["energy_kWh"] = json::number(res.energy_J / 3.6e6);
  summary["solve_time_s"] = json::number(res.solve_time_s);
  summary["rta_solve_time_s"] = json::number(res.rta_solve_time_s);
  summary["mesh_refinements"] = res.mesh_refinements;
  summary["iterations"] = res.iterations;
  summary["tod_x"] = json::number(res.tod_x_m);
  summary["tod_time_s"] = json::number(res.tod_time_s);
  summary["earliest_feasible_arrival_s"] = json::number(res.earliest_feasible_arrival_s);
  summary["latest_feasible_arrival_s"] = json::number(res.latest_feasible_arrival_s);
  summary["max_defect"] = json::number(res.max_defect);
  summary["max_interpolant_bound_excursion"] = json::number(res.max_interpolant_bound_excursion);
  summary["reintegration_error_distance_m"] = json::number(res.reintegration_error_distance_m);
  summary["reintegration_error_altitude_m"] = json::number(res.reintegration_error_altitude_m);
  summary["reintegrated_energy_J"] = json::number(res.reintegrated_energy_J);
  summary["distance_m"] = json::number(res.distance_m);
  summary["cruise_speed_mps"] = json::number(res.cruise_speed_mps);
  summary["range_m"] = json::number(res.profile.empty() ? 0.0 : res.profile.back().x);
  summary["route_planner"] = uam_trajopt::toString(route.planner);
  summary["route_length_m"] = json::number(route.length_m);
  summary["mesh_energy_change"] = json::number(mesh_change);
  summary["warm_resolve_status"] = warm_status;
  summary["warm_resolve_energy_J"] = json::number(warm_energy);
  summary["warm_resolve_time_s"] = json::number(warm_time);
  summary["warm_resolve_iterations"] = json::number(warm_iterations);
  json::Object phases = json::Object::array();
  for (const auto& p : res.phases)
    phases.push_back(json::Object{ { "name", uam_trajopt::phaseName(p.phase) },
                                   { "duration_s", json::number(p.duration_s) },
                                   { "energy_J", json::number(p.energy_J) } });
  summary["phases"] = std::move(phases);
  if (check.checked)
  {
    summary["state_of_charge"] = json::number(battery.request.state_of_charge);
    summary["p_success"] = json::number(check.p_success);
    summary["soc_landing_mean"] = json::number(check.soc_landing_mean);
    summary["reserve_soc"] = json::number(check.reserve_soc);
    summary["required_probability"] = json::number(check.required_probability);
    summary["latest_battery_arrival_s"] = json::number(check.latest_battery_arrival_s);
  }
  std::cout << json::line(summary) << std::endl;
  if (battery.assess)
  {
    std::printf("assessment %s: %s\n", uam_trajopt::toString(a.status), a.message.c_str());
    for (std::size_t k = 0; k < a.time_to_arrival_grid_s.size(); ++k)
      std::printf("  time to arrival %7.1f s  energy %8.3f MJ  P_success %.3f\n", a.time_to_arrival_grid_s[k],
                  a.energy_grid_J[k] * 1e-6, a.p_success_grid[k]);
    json::Object line = assessmentJson(a);
    line["answer_times_s"] = std::move(answer_times);
    line["cached_profiles"] = a.cached_profiles;
    std::cout << json::line(line) << std::endl;
    return a.status == uam_trajopt::AssessmentStatus::Ok ? 0 : 1;
  }
  return res.status == uam_trajopt::PlanStatus::Optimal ? 0 : 1;
}
}  // namespace

int main(int argc, char** argv)
{
  namespace cli = uam_vehicle_models::cli;
  uam_trajopt::TrajectoryRequest req;
  req.vehicle_type.clear();
  uam_trajopt::PlannerOptions options;
  std::string output, cruise_mode, hessian, derivative_test, coarser_mesh_start;
  std::vector<std::string> ipopt_options;
  bool mesh_check = false, optimize_speed = false, verbose = false;
  double warm_resolve_dt = 0.0;
  BatteryOptions battery;

  CLI::App app("Plans one arrival trajectory (Ipopt). OUT.csv: t,x,h,vx,vh,theta,thrust,power,phase. "
               "The last stdout line is one JSON object; exit 0 if optimal, 1 if not, 2 on bad input.",
               "uam_trajopt_cli");
  app.add_option("--vehicle", req.vehicle_type, "vehicle name (config/vehicles/NAME.yaml)")->required();
  const std::shared_ptr<const uam_trajopt::ConopRegistry> conops = uam_trajopt::builtinConops();
  app.add_option("--conop", req.conop,
                 "concept of operations (multirotor; vahana and phantom4 ignore it): " + conops->listing())
      ->required()
      ->check(CLI::IsMember(conops->numbers()));
  app.add_option("--time-to-arrival", req.time_to_arrival_s, "RTA minus start time [s]; phantom4: mission duration")
      ->required()
      ->check(cli::finiteRange(0.0, kMaxTime_s, "s"));
  app.add_option("--distance", req.distance_m, "along-track distance to the vertiport [m] (0: the vehicle's default)")
      ->check(cli::finiteRange(0.0, kMaxDistance_m, "m"));
  app.add_option("--altitude", req.initial_altitude_m, "initial (cruise) altitude [m] (0: default)")
      ->check(cli::finiteRange(0.0, kMaxAltitude_m, "m"));
  app.add_option("--final-altitude", req.final_altitude_m, "meter-fix altitude [m] (0: default)")
      ->check(cli::finiteRange(0.0, kMaxAltitude_m, "m"));
  app.add_option("--initial-speed", req.initial_speed_mps, "start ground speed [m/s] (0: nominal cruise speed)")
      ->check(cli::finiteRange(0.0, kMaxSpeed_mps, "m/s"));
  app.add_flag("--fixed-pitch", req.fixed_pitch, "fixed-pitch multirotor (no collective)");
  std::string wind_file, wind_uniform;
  auto* wind_opt = app.add_option("--wind", wind_file, "forecast wind YAML (config/wind/*.yaml; multirotor and tilt-wing arrivals)");
  app.add_option("--wind-uniform", wind_uniform,
                 "uniform wind SPEED,FROM_DEG [m/s, deg clockwise from north; 10,270 = a 10 m/s westerly]")
      ->check(cli::numberPair(360.0, "SPEED,FROM_DEG"))
      ->excludes(wind_opt);
  app.add_option("--approach-bearing", req.approach_bearing_rad,
                 "direction from the vertiport to the start [rad, ENU counter-clockwise from east]")
      ->check(cli::finiteRange(-2.0 * M_PI, 2.0 * M_PI, "rad"));
  std::string route_planner = "straight", no_fly_file;
  app.add_option("--planner", route_planner,
                 "lateral route: straight (the direct line) | mdp (decision-step planner in wind) | ocp (minimum-energy "
                 "lateral route), around the --no-fly zones")
      ->check(CLI::IsMember({ "straight", "mdp", "ocp" }))
      ->capture_default_str();
  app.add_option("--no-fly", no_fly_file, "airspace YAML with a no_fly list (config/airspace/*.yaml)");
  app.add_option("--cruise-mode", cruise_mode, "constant | free")->check(CLI::IsMember({ "constant", "free" }));
  app.add_option("--cruise-speed", req.cruise_speed_mps, "constant cruise speed [m/s] (0: nominal)")
      ->check(cli::finiteRange(0.0, kMaxSpeed_mps, "m/s"));
  app.add_option("--mesh-factor", options.mesh_factor, "mesh density multiplier [-]")
      ->check(cli::finiteRange(0.01, 100.0))
      ->capture_default_str();
  app.add_option("--hessian", hessian, "exact | limited-memory")->check(CLI::IsMember({ "exact", "limited-memory" }));
  app.add_option("--linear-solver", options.solver.linear_solver, "multifrontal | mumps")
      ->check(CLI::IsMember({ "multifrontal", "mumps" }))
      ->capture_default_str();
  app.add_option("--derivative-test", derivative_test, "Ipopt derivative test (e.g. second-order); no iterations");
  app.add_option("--mu-strategy", options.solver.mu_strategy, "Ipopt mu_strategy (monotone | adaptive)");
  app.add_option("--tol", options.solver.tolerance, "Ipopt tolerance [-]")->check(cli::finiteRange(1e-14, 1.0));
  app.add_option("--max-solve-time", options.solver.max_cpu_time_s,
                 "wall-time limit of each Ipopt solve [s] (raise it under a profiler)")
      ->check(cli::finiteRange(0.001, 3600.0, "s"))
      ->capture_default_str();
  app.add_option("--target-interval", options.target_interval_s, "mesh interval target [s]")
      ->check(cli::finiteRange(0.01, 3600.0, "s"))
      ->capture_default_str();
  app.add_option("--ipopt", ipopt_options, "NAME=VALUE Ipopt option (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--max-refinements", options.max_mesh_refinements,
                 "mesh refinements while RK4 misses the fix [count]")
      ->check(cli::integerRange(0, 20))
      ->capture_default_str();
  app.add_option("--refine-split", options.refine_split_fraction, "refine intervals with at least this fraction "
                                                                  "of the largest error [-]")
      ->check(cli::finiteRange(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--coarse-factor", options.coarse_mesh_factor, "coarse first-solve mesh multiplier [-]")
      ->check(cli::finiteRange(0.01, 100.0))
      ->capture_default_str();
  app.add_option("--coarser-mesh-start", coarser_mesh_start,
                 "start of a solve on a refined mesh: primal-dual (multipliers carried) | primal")
      ->check(CLI::IsMember({ "primal-dual", "primal" }));
  app.add_flag("--verbose", verbose, "Ipopt print level 5");
  app.add_flag("--mission", req.fixed_duration_mission, "fixed-duration mission (phantom4)");
  app.add_option("--mission-cruise-altitude", req.mission_cruise_altitude_m,
                 "cruise altitude of the --mission [m] (0: the vehicle's)")
      ->check(cli::finiteRange(0.0, kMaxAltitude_m, "m"));
  app.add_flag("--optimize-speed", optimize_speed, "NLopt search of the best cruise speed (with --mission)");
  app.add_flag("--mesh-check", mesh_check, "re-solve on a twice finer mesh and report the energy change");
  app.add_option("--warm-resolve", warm_resolve_dt, "warm re-solve with the RTA moved by this much [s]")
      ->check(cli::finiteRange(-kMaxTime_s, kMaxTime_s, "s"));
  app.add_option("--output", output, "write the trajectory CSV here");
  auto* soc = app.add_option("--state-of-charge", battery.request.state_of_charge,
                             "battery state of charge at the start [-]: check the trajectory against the pack")
                  ->check(cli::finiteRange(1e-9, 1.0));
  app.add_option("--state-of-charge-std", battery.request.state_of_charge_std, "its std [-] (0: pack default)")
      ->check(cli::finiteRange(0.0, 0.49))
      ->needs(soc);
  app.add_option("--reserve", battery.request.reserve_soc, "SoC needed at the fix [-] (0: pack default)")
      ->check(cli::finiteRange(0.0, 0.99))
      ->needs(soc);
  app.add_option("--required-probability", battery.request.required_probability,
                 "P_success needed for go [-] (0: pack default)")
      ->check(cli::finiteRange(0.0, 1.0))
      ->needs(soc);
  app.add_option("--seed", battery.request.seed, "Monte Carlo seed (0: default)")->needs(soc);
  auto* assess = app.add_flag("--assess", battery.assess,
                              "assess P_success over the feasible times to arrival (last JSON line)")
                     ->needs(soc);
  app.add_option("--assess-repeat", battery.assess_repeat,
                 "answer the assessment this many times (the first plans, the others use the cache) [count]")
      ->check(cli::integerRange(1, 100))
      ->needs(assess)
      ->capture_default_str();
  app.add_option("--assess-threads", battery.threads, "grid points planned and assessed at once [count]")
      ->check(cli::integerRange(1, 64))
      ->needs(assess)
      ->capture_default_str();
  app.add_option("--grid-step", battery.grid_step_s, "assessment grid step [s]")
      ->check(cli::finiteRange(1.0, 3600.0, "s"))
      ->needs(assess)
      ->capture_default_str();
  const int parsed = cli::parse(app, argc, argv);
  if (parsed >= 0)
    return parsed;
  if (cruise_mode == "constant")
    req.cruise_mode = 0;
  else if (cruise_mode == "free")
    req.cruise_mode = 1;
  if (hessian == "exact")
    options.solver.hessian = uam_trajopt::HessianMode::Exact;
  else if (hessian == "limited-memory")
    options.solver.hessian = uam_trajopt::HessianMode::LimitedMemory;
  if (coarser_mesh_start == "primal")
    options.solver.coarser_mesh_start = uam_trajopt::CoarserMeshStart::Primal;
  else if (coarser_mesh_start == "primal-dual")
    options.solver.coarser_mesh_start = uam_trajopt::CoarserMeshStart::PrimalDual;
  if (!derivative_test.empty())
  {
    options.solver.derivative_test = derivative_test;
    options.solver.print_level = 5;
    options.solver.max_iterations = 0;
  }
  if (verbose)
    options.solver.print_level = 5;
  for (const std::string& kv : ipopt_options)
  {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      return cli::reportError("uam_trajopt_cli", "--ipopt expects NAME=VALUE, got '" + kv + "'");
    options.solver.ipopt_options.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
  }
  try
  {
    uam_trajopt::ArrivalRouteInputs route_inputs;
    route_inputs.planner = route_planner;
    route_inputs.wind = uam_vehicle_models::windFromOptions(wind_file, wind_uniform);
    route_inputs.zones = uam_trajopt::requestNoFlyZones(no_fly_file);
    req.wind = route_inputs.wind;
    uam_trajopt::RouteArrivalResult route;
    // a mission has no route; a request the planner refuses is answered by it (BAD_REQUEST in the JSON)
    if (!req.fixed_duration_mission && uam_trajopt::validateRequest(req, options).empty())
    {
      route = uam_trajopt::routeRequest(req, route_inputs, options.config_dir);
      if (!route.ok())
      {
        uam_vehicle_models::json::Object failed;
        failed["status"] = uam_trajopt::toString(route.status);
        failed["message"] = route.message;
        failed["route_planner"] = uam_trajopt::toString(route.planner);
        std::printf("status %s: %s\n", uam_trajopt::toString(route.status), route.message.c_str());
        std::cout << uam_vehicle_models::json::line(failed) << std::endl;
        return 1;
      }
      std::printf("route %s: %zu points, %.1f m\n", uam_trajopt::toString(route.planner), route.route_m.size(),
                  route.length_m);
    }
    return run(req, options, output, mesh_check, optimize_speed, warm_resolve_dt, battery, route);
  }
  catch (const std::exception& e)
  {
    return cli::reportError("uam_trajopt_cli", e.what());
  }
}
