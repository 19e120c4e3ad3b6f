// rosrun uam_trajopt uam_ocp_benchmark --problem NAME [--nodes N] [--hessian exact|limited-memory] [--verbose]
//   [--linear-solver multifrontal|mumps]
// Solves one standard problem; the last stdout line is a JSON object
// {problem, nodes, hessian, objective, value_name, value, solve_time_s, iterations, status, ...}.
#include <uam_trajopt/standard_problems.h>

#include "command_line.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace
{
void usage()
{
  std::fprintf(stderr,
               "usage: uam_ocp_benchmark --problem NAME [--nodes N] [--hessian exact|limited-memory] [--verbose]\n"
               "         [--linear-solver multifrontal|mumps]\n"
               "  NAME: double_integrator | bryson_denham | brachistochrone | goddard\n"
               "  N: number of Hermite-Simpson mesh intervals (default 50)\n");
}
}  // namespace

int main(int argc, char** argv)
{
  std::string name;
  int intervals = 50;
  uam_trajopt::SolverOptions options;
  options.hessian = uam_trajopt::HessianMode::Exact;
  uam_trajopt_tools::CommandLine args(argc, argv, usage);
  while (args.nextFlag())
  {
    const std::string& a = args.flag();
    auto next = [&] { return args.next(); };
    if (a == "--problem")
      name = next();
    else if (a == "--nodes")
      intervals = args.integer();
    else if (a == "--hessian")
    {
      const std::string h = next();
      if (h == "exact")
        options.hessian = uam_trajopt::HessianMode::Exact;
      else if (h == "limited-memory" || h == "lbfgs")
        options.hessian = uam_trajopt::HessianMode::LimitedMemory;
      else
      {
        std::fprintf(stderr, "--hessian: expected exact or limited-memory, got %s\n", h.c_str());
        return 2;
      }
    }
    else if (a == "--linear-solver")
    {
      options.linear_solver = next();
      if (!uam_trajopt::knownLinearSolver(options.linear_solver))
      {
        std::fprintf(stderr, "--linear-solver: expected multifrontal or mumps, got %s\n", options.linear_solver.c_str());
        return 2;
      }
    }
    else if (a == "--verbose")
      options.print_level = 5;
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
  if (name.empty())
  {
    usage();
    return 2;
  }
  uam_trajopt::StandardProblem sp;
  std::string error;
  if (!uam_trajopt::makeStandardProblem(name, intervals, sp, error))
  {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  const uam_trajopt::OcpSolution sol = uam_trajopt::solveOcp(sp.problem, options);
  const double value = sol.phases.empty() ? 0.0 : sp.value(sol);
  const double reint = sol.reintegration_error.size() ? sol.reintegration_error.lpNorm<Eigen::Infinity>() : 0.0;
  std::printf("problem %s: %s = %.8f (%s, %d iterations, %.3f s)\n", name.c_str(), sp.value_name.c_str(), value,
              uam_trajopt::toString(sol.status), sol.iterations, sol.solve_time_s);
  std::printf(
      "{\"problem\": \"%s\", \"nodes\": %d, \"hessian\": \"%s\", \"objective\": %.10g, \"value_name\": \"%s\", "
      "\"value\": %.10g, \"solve_time_s\": %.6f, \"iterations\": %d, \"status\": \"%s\", \"ipopt_status\": \"%s\", "
      "\"max_defect\": %.3g, \"reintegration_error\": %.3g}\n",
      name.c_str(), intervals, options.hessian == uam_trajopt::HessianMode::Exact ? "exact" : "limited-memory",
      sol.objective, sp.value_name.c_str(), value, sol.solve_time_s, sol.iterations,
      uam_trajopt::toString(sol.status), sol.message.c_str(), sol.max_defect, reint);
  return sol.ok() ? 0 : 1;
}
