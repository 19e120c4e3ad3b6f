// rosrun uam_trajopt uam_ocp_benchmark --problem NAME [--nodes N] [--hessian exact|limited-memory] [--verbose]
//   [--linear-solver multifrontal|mumps]
// Solves one standard problem; the last stdout line is a JSON object
// {problem, nodes, hessian, objective, value_name, value, solve_time_s, iterations, status, ...}.
// rosrun uam_trajopt uam_ocp_benchmark --warm-start-checks [--hessian ...]
// Iteration and time budgets of warm starts, mesh refinement and the time limit as a Markdown table
// "measured vs target"; the last stdout line is a JSON object {checks: [...], passed, failed}.
#include <uam_trajopt/standard_problems.h>

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/json_util.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
/// One "measured vs target" row of --warm-start-checks.
struct Check
{
  std::string name, target;
  double measured = 0.0;
  bool pass = false;
};

uam_trajopt::StandardProblem standard(const std::string& name, int intervals)
{
  uam_trajopt::StandardProblem sp;
  std::string error;
  if (!uam_trajopt::makeStandardProblem(name, intervals, sp, error))
    throw std::runtime_error(error);
  return sp;
}

/// Iteration and time budgets of warm starts, mesh refinement and the time limit (the tests assert
/// the behaviour: same optimum, same structure, TimeLimit status).
std::vector<Check> warmStartChecks(uam_trajopt::SolverOptions options)
{
  using namespace uam_trajopt;
  std::vector<Check> checks;
  auto add = [&](const std::string& name, double measured, bool pass, const std::string& target) {
    checks.push_back({name, target, measured, pass});
  };
  {
    const StandardProblem sp = standard("brachistochrone", 30);
    SolverOptions o = options;
    const OcpSolution cold = solveOcp(sp.problem, o);
    o.warm_start = &cold;
    const OcpSolution warm = solveOcp(sp.problem, o);
    add("brachistochrone 30: warm start from its own solution [iterations]", warm.iterations,
        warm.iterations <= 5 && warm.iterations < cold.iterations,
        "<= 5 and < cold (" + std::to_string(cold.iterations) + ")");
  }
  {
    const StandardProblem coarse = standard("brachistochrone", 10), fine = standard("brachistochrone", 40);
    SolverOptions o = options;
    const OcpSolution c = solveOcp(coarse.problem, o);
    const OcpSolution f_cold = solveOcp(fine.problem, o);
    o.warm_start = &c;
    const OcpSolution f_warm = solveOcp(fine.problem, o);
    add("brachistochrone 10 -> 40: interpolated warm start [iterations]", f_warm.iterations,
        f_warm.iterations < f_cold.iterations, "< cold (" + std::to_string(f_cold.iterations) + ")");
  }
  {
    StandardProblem explicit_uniform = standard("brachistochrone", 8);
    explicit_uniform.problem.phases[0].interval_fractions.assign(8, 2.5);
    SolverOptions o = options;
    const OcpSolution a = solveOcp(standard("brachistochrone", 8).problem, o);
    o.warm_start = &a;
    const OcpSolution b = solveOcp(explicit_uniform.problem, o);
    add("brachistochrone 8, equal interval_fractions: direct warm start [iterations]", b.iterations,
        b.iterations <= 5, "<= 5");
  }
  {
    const StandardProblem sp = standard("goddard", 12);
    SolverOptions o = options;
    const OcpSolution coarse = solveOcp(sp.problem, o);
    const OcpProblem refined = refineMesh(sp.problem, coarse, 0.5);
    const OcpSolution cold = solveOcp(refined, o);
    o.warm_start = &coarse;
    o.warm_start_from_coarser_mesh = true;
    o.coarser_mesh_start = CoarserMeshStart::Primal;
    const OcpSolution primal = solveOcp(refined, o);
    const std::string cold_text = std::to_string(cold.iterations);
    add("goddard 12 refined: coarser-mesh primal start [iterations]", primal.iterations,
        2 * primal.iterations < cold.iterations, "< cold / 2 (" + cold_text + " / 2)");
    o.coarser_mesh_start = CoarserMeshStart::PrimalDual;
    const OcpSolution primal_dual = solveOcp(refined, o);
    add("goddard 12 refined: coarser-mesh primal-dual start [iterations]", primal_dual.iterations,
        primal_dual.iterations < cold.iterations, "< cold (" + cold_text + ")");
    StandardProblem again = standard("goddard", refined.phases[0].intervals);
    inheritMesh(again.problem, primal_dual);
    o.warm_start = &primal_dual;
    o.warm_start_from_coarser_mesh = false;
    const OcpSolution direct = solveOcp(again.problem, o);
    add("goddard refined: direct warm start on the inherited mesh [iterations]", direct.iterations,
        direct.iterations <= 5, "<= 5");
  }
  {
    SolverOptions o = options;
    o.max_cpu_time_s = 1e-3;
    const OcpSolution sol = solveOcp(standard("goddard", 200).problem, o);
    add("goddard 200, max_cpu_time_s = 1e-3: solve time [s]", sol.solve_time_s,
        sol.status == SolveStatus::TimeLimit && sol.solve_time_s < 2.0, "TIME_LIMIT within < 2 s");
  }
  return checks;
}
}  // namespace

int main(int argc, char** argv)
{
  namespace cli = uam_vehicle_models::cli;
  std::string name, hessian = "exact";
  int intervals = 50;
  bool verbose = false;
  uam_trajopt::SolverOptions options;
  CLI::App app("Solves one standard optimal-control problem; the last stdout line is one JSON object.",
               "uam_ocp_benchmark");
  bool warm_start_checks = false;
  app.add_option("--problem", name, "double_integrator | bryson_denham | brachistochrone | goddard | orbit_raising | hang_glider");
  app.add_flag("--warm-start-checks", warm_start_checks,
               "warm-start, mesh-refinement and time-limit budgets: measured vs target");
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
  namespace json = uam_vehicle_models::json;
  if (warm_start_checks)
  {
    const std::vector<Check> checks = warmStartChecks(options);
    json::Object rows = json::Object::array();
    int passed = 0;
    std::printf("| check | measured | target | pass |\n|---|---|---|---|\n");
    for (const Check& c : checks)
    {
      std::printf("| %s | %.4g | %s | %s |\n", c.name.c_str(), c.measured, c.target.c_str(), c.pass ? "yes" : "NO");
      passed += c.pass ? 1 : 0;
      json::Object row;
      row["check"] = c.name;
      row["measured"] = json::number(c.measured);
      row["target"] = c.target;
      row["pass"] = c.pass;
      rows.push_back(row);
    }
    json::Object summary;
    summary["checks"] = rows;
    summary["passed"] = passed;
    summary["failed"] = static_cast<int>(checks.size()) - passed;
    std::cout << json::line(summary) << std::endl;
    return passed == static_cast<int>(checks.size()) ? 0 : 1;
  }
  if (name.empty())
    return cli::reportError("uam_ocp_benchmark", "--problem is required (or --warm-start-checks)");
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
