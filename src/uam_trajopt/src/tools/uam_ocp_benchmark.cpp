// rosrun uam_trajopt uam_ocp_benchmark --problem NAME [--nodes N] [--hessian exact|limited-memory] [--verbose]
//   [--linear-solver multifrontal|mumps]
// Solves one standard problem; the last stdout line is a JSON object
// {problem, nodes, hessian, objective, value_name, value, solve_time_s, iterations, status, ...}.
#include <uam_trajopt/standard_problems.h>

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/json_util.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

int main(int argc, char** argv)
{
  namespace cli = uam_vehicle_models::cli;
  std::string name, hessian = "exact";
  int intervals = 50;
  bool verbose = false;
  uam_trajopt::SolverOptions options;
  CLI::App app("Solves one standard optimal-control problem; the last stdout line is one JSON object.",
               "uam_ocp_benchmark");
  app.add_option("--problem", name, "double_integrator | bryson_denham | brachistochrone | goddard | orbit_raising")->required();
  app.add_option("--nodes", intervals, "Hermite-Simpson mesh intervals [count]")
      ->check(cli::integerRange(1, 100000))
      ->capture_default_str();
  app.add_option("--hessian", hessian, "exact | limited-memory (or lbfgs)")
      ->check(CLI::IsMember({ "exact", "limited-memory", "lbfgs" }))
      ->capture_default_str();
  app.add_option("--linear-solver", options.linear_solver, "multifrontal | mumps")
      ->check(CLI::IsMember({ "multifrontal", "mumps" }))
      ->capture_default_str();
  app.add_flag("--verbose", verbose, "Ipopt print level 5");
  const int parsed = cli::parse(app, argc, argv);
  if (parsed >= 0)
    return parsed;
  options.hessian = hessian == "exact" ? uam_trajopt::HessianMode::Exact : uam_trajopt::HessianMode::LimitedMemory;
  if (verbose)
    options.print_level = 5;
  uam_trajopt::StandardProblem sp;
  std::string error;
  if (!uam_trajopt::makeStandardProblem(name, intervals, sp, error))
  {
    return cli::reportError("uam_ocp_benchmark", error);
  }
  const uam_trajopt::OcpSolution sol = uam_trajopt::solveOcp(sp.problem, options);
  const double value = sol.phases.empty() ? 0.0 : sp.value(sol);
  const double reint = sol.reintegration_error.size() ? sol.reintegration_error.lpNorm<Eigen::Infinity>() : 0.0;
  std::printf("problem %s: %s = %.8f (%s, %d iterations, %.3f s)\n", name.c_str(), sp.value_name.c_str(), value,
              uam_trajopt::toString(sol.status), sol.iterations, sol.solve_time_s);
  namespace json = uam_vehicle_models::json;
  json::Object summary;
  summary["problem"] = name;
  summary["nodes"] = intervals;
  summary["hessian"] = options.hessian == uam_trajopt::HessianMode::Exact ? "exact" : "limited-memory";
  summary["objective"] = json::number(sol.objective);
  summary["value_name"] = sp.value_name;
  summary["value"] = json::number(value);
  summary["solve_time_s"] = json::number(sol.solve_time_s);
  summary["iterations"] = sol.iterations;
  summary["status"] = uam_trajopt::toString(sol.status);
  summary["ipopt_status"] = sol.message;
  summary["max_defect"] = json::number(sol.max_defect, 3);
  summary["reintegration_error"] = json::number(reint, 3);
  summary["scaled_reintegration_error"] = json::number(sol.scaled_reintegration_error, 3);
  summary["reintegration_within_tolerance"] = sol.reintegration_within_tolerance;
  std::cout << json::line(summary) << std::endl;
  return sol.ok() ? 0 : 1;
}
