// rosrun uam_trajopt uam_trajopt_cli --vehicle NAME --conop C --time-to-arrival S [--distance M]
//   [--altitude M] [--final-altitude M] [--fixed-pitch] [--output OUT.csv]
//   extensions: [--initial-speed V] [--cruise-mode constant|free] [--cruise-speed V]
//               [--mesh-factor F] [--hessian exact|limited-memory] [--mesh-check] [--warm-resolve DT]
//               [--linear-solver multifrontal|mumps]
// SPEC 7. OUT.csv: t,x,h,vx,vh,theta,thrust,power,phase. Last stdout line: one JSON object.
#include <uam_trajopt/trajectory_planner.h>

#include "command_line.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace
{
void usage()
{
  std::fprintf(stderr,
               "usage: uam_trajopt_cli --vehicle NAME --conop C --time-to-arrival S [--distance M] [--altitude M]\n"
               "         [--final-altitude M] [--fixed-pitch] [--output OUT.csv]\n"
               "         [--initial-speed V] [--cruise-mode constant|free] [--cruise-speed V]\n"
               "         [--mesh-factor F] [--hessian exact|limited-memory] [--mesh-check] [--warm-resolve DT]\n"
               "         [--linear-solver multifrontal|mumps]\n"
               "         [--mission] [--optimize-speed]   (SPEC 2.3 fixed-duration mission, NLopt speed search)\n"
               "         [--max-refinements N] [--refine-split F]   (mesh refinement while RK4 misses the fix)\n");
}

std::string jsonNumber(double v)
{
  if (!std::isfinite(v))
    return "null";
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::string jsonEscape(const std::string& s)
{
  std::string o;
  for (char c : s)
  {
    if (c == '"' || c == '\\')
      o += '\\';
    if (c == '\n')
    {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o;
}
}  // namespace

int main(int argc, char** argv)
{
  uam_trajopt::TrajectoryRequest req;
  req.vehicle_type.clear();
  uam_trajopt::PlannerOptions options;
  std::string output;
  bool have_conop = false, have_rta = false, mesh_check = false;
  double warm_resolve_dt = 0.0;
  bool optimize_speed = false;
  uam_trajopt_tools::CommandLine args(argc, argv, usage);
  while (args.nextFlag())
  {
    const std::string& a = args.flag();
    auto next = [&] { return args.next(); };
    if (a == "--vehicle")
      req.vehicle_type = next();
    else if (a == "--conop")
    {
      req.conop = static_cast<int>(args.number());
      have_conop = true;
    }
    else if (a == "--time-to-arrival")
    {
      req.time_to_arrival_s = args.number();
      have_rta = true;
    }
    else if (a == "--distance")
      req.distance_m = args.number();
    else if (a == "--altitude")
      req.initial_altitude_m = args.number();
    else if (a == "--final-altitude")
      req.final_altitude_m = args.number();
    else if (a == "--initial-speed")
      req.initial_speed_mps = args.number();
    else if (a == "--fixed-pitch")
      req.fixed_pitch = true;
    else if (a == "--cruise-mode")
    {
      const std::string m = next();
      if (m == "constant")
        req.cruise_mode = 0;
      else if (m == "free")
        req.cruise_mode = 1;
      else
      {
        std::fprintf(stderr, "--cruise-mode: expected constant or free, got %s\n", m.c_str());
        return 2;
      }
    }
    else if (a == "--cruise-speed")
      req.cruise_speed_mps = args.number();
    else if (a == "--mesh-factor")
      options.mesh_factor = args.number();
    else if (a == "--hessian")
    {
      const std::string h = next();
      if (h == "exact")
        options.solver.hessian = uam_trajopt::HessianMode::Exact;
      else if (h == "limited-memory")
        options.solver.hessian = uam_trajopt::HessianMode::LimitedMemory;
      else
      {
        std::fprintf(stderr, "--hessian: expected exact or limited-memory, got %s\n", h.c_str());
        return 2;
      }
    }
    else if (a == "--linear-solver")
    {
      options.solver.linear_solver = next();
      if (!uam_trajopt::knownLinearSolver(options.solver.linear_solver))
      {
        std::fprintf(stderr, "--linear-solver: expected multifrontal or mumps, got %s\n", options.solver.linear_solver.c_str());
        return 2;
      }
    }
    else if (a == "--derivative-test")
    {
      options.solver.derivative_test = next();
      options.solver.print_level = 5;
      options.solver.max_iterations = 0;
    }
    else if (a == "--mu-strategy")
      options.solver.mu_strategy = next();
    else if (a == "--tol")
      options.solver.tolerance = args.number();
    else if (a == "--target-interval")
      options.target_interval_s = args.number();
    else if (a == "--ipopt")
    {
      const std::string kv = next();
      const size_t eq = kv.find('=');
      if (eq == std::string::npos)
      {
        std::fprintf(stderr, "--ipopt expects name=value, got %s\n", kv.c_str());
        return 2;
      }
      options.solver.ipopt_options.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    }
    else if (a == "--max-refinements")
      options.max_mesh_refinements = static_cast<int>(args.number());
    else if (a == "--refine-split")
      options.refine_split_fraction = args.number();
    else if (a == "--coarse-factor")
      options.coarse_mesh_factor = args.number();
    else if (a == "--verbose")
      options.solver.print_level = 5;
    else if (a == "--mission")
      req.fixed_duration_mission = true;
    else if (a == "--optimize-speed")
      optimize_speed = true;
    else if (a == "--mesh-check")
      mesh_check = true;
    else if (a == "--warm-resolve")
      warm_resolve_dt = args.number();
    else if (a == "--output")
      output = next();
    else if (a == "-h" || a == "--help")
    {
      usage();
      return 0;
    }
    else
    {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      usage();
      return 2;
    }
  }
  if (req.vehicle_type.empty() || !have_conop || !have_rta)
  {
    std::fprintf(stderr, "--vehicle, --conop and --time-to-arrival are required\n");
    usage();
    return 2;
  }
  if (!(options.mesh_factor > 0.0))
  {
    std::fprintf(stderr, "--mesh-factor must be positive\n");
    return 2;
  }
  const uam_trajopt::TrajectoryPlanner planner(options);
  double optimal_speed = std::nan("");
  const uam_trajopt::TrajectoryResult res =
      optimize_speed ? planner.optimalMissionSpeed(req, optimal_speed) : planner.plan(req);
  if (optimize_speed)
    req.cruise_speed_mps = optimal_speed;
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
    {
      std::fprintf(stderr, "cannot write %s\n", output.c_str());
      return 2;
    }
    csv.precision(10);
    csv << "t,x,h,vx,vh,theta,thrust,power,phase\n";
    for (const auto& p : res.profile)
      csv << p.t << ',' << p.x << ',' << p.h << ',' << p.vx << ',' << p.vh << ',' << p.pitch << ',' << p.thrust << ','
          << p.power << ',' << uam_trajopt::phaseName(p.phase) << '\n';
  }
  std::ostringstream js;
  js << "{\"status\": \"" << uam_trajopt::toString(res.status) << "\", \"message\": \"" << jsonEscape(res.message)
     << "\", \"vehicle\": \"" << jsonEscape(req.vehicle_type) << "\", \"conop\": " << req.conop
     << ", \"fixed_pitch\": " << (req.fixed_pitch ? "true" : "false")
     << ", \"time_to_arrival_s\": " << jsonNumber(req.time_to_arrival_s)
     << ", \"energy_J\": " << jsonNumber(res.energy_J) << ", \"energy_kWh\": " << jsonNumber(res.energy_J / 3.6e6)
     << ", \"solve_time_s\": " << jsonNumber(res.solve_time_s)
     << ", \"rta_solve_time_s\": " << jsonNumber(res.rta_solve_time_s) << ", \"mesh_refinements\": " << res.mesh_refinements << ", \"iterations\": " << res.iterations
     << ", \"tod_x\": " << jsonNumber(res.tod_x_m) << ", \"tod_time_s\": " << jsonNumber(res.tod_time_s)
     << ", \"earliest_feasible_arrival_s\": " << jsonNumber(res.earliest_feasible_arrival_s)
     << ", \"latest_feasible_arrival_s\": " << jsonNumber(res.latest_feasible_arrival_s)
     << ", \"max_defect\": " << jsonNumber(res.max_defect)
     << ", \"reintegration_error_distance_m\": " << jsonNumber(res.reintegration_error_distance_m)
     << ", \"reintegration_error_altitude_m\": " << jsonNumber(res.reintegration_error_altitude_m)
     << ", \"reintegrated_energy_J\": " << jsonNumber(res.reintegrated_energy_J)
     << ", \"distance_m\": " << jsonNumber(res.distance_m) << ", \"cruise_speed_mps\": " << jsonNumber(res.cruise_speed_mps)
     << ", \"range_m\": " << jsonNumber(res.profile.empty() ? 0.0 : res.profile.back().x)
     << ", \"mesh_energy_change\": " << jsonNumber(mesh_change) << ", \"warm_resolve_status\": \"" << warm_status
     << "\", \"warm_resolve_energy_J\": " << jsonNumber(warm_energy) << ", \"warm_resolve_time_s\": " << jsonNumber(warm_time)
     << ", \"warm_resolve_iterations\": " << jsonNumber(warm_iterations) << ", \"phases\": [";
  for (size_t i = 0; i < res.phases.size(); ++i)
    js << (i ? ", " : "") << "{\"name\": \"" << uam_trajopt::phaseName(res.phases[i].phase)
       << "\", \"duration_s\": " << jsonNumber(res.phases[i].duration_s)
       << ", \"energy_J\": " << jsonNumber(res.phases[i].energy_J) << "}";
  js << "]}";
  std::cout << js.str() << std::endl;
  return res.status == uam_trajopt::PlanStatus::Optimal ? 0 : 1;
}
