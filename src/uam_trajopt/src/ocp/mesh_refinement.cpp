// Mesh refinement by local error and mesh inheritance from a solution.
#include <uam_trajopt/ocp.h>

#include <algorithm>

namespace uam_trajopt
{
void inheritMesh(OcpProblem& problem, const OcpSolution& solution)
{
  for (size_t pi = 0; pi < problem.phases.size() && pi < solution.phases.size(); ++pi)
    if (static_cast<int>(solution.phases[pi].node_tau.size()) == problem.phases[pi].intervals + 1)
    {
      problem.phases[pi].interval_fractions = solution.phases[pi].intervalLengths();
      problem.phases[pi].intervals = static_cast<int>(problem.phases[pi].interval_fractions.size());
    }
}

OcpProblem refineMesh(const OcpProblem& problem, const OcpSolution& solution, double split_fraction, int pieces)
{
  OcpProblem refined = problem;
  double largest = 0.0;
  for (const PhaseSolution& ps : solution.phases)
    for (double e : ps.interval_errors)
      largest = std::max(largest, e);
  if (!(largest > 0.0) || solution.phases.size() != problem.phases.size() || pieces < 2)
    return refined;
  for (size_t pi = 0; pi < problem.phases.size(); ++pi)
  {
    const PhaseSolution& ps = solution.phases[pi];
    const std::vector<double> lengths = ps.intervalLengths();
    if (ps.interval_errors.size() != lengths.size())
      continue;
    std::vector<double> fractions;
    for (size_t k = 0; k < lengths.size(); ++k)
    {
      const int n = ps.interval_errors[k] >= split_fraction * largest ? pieces : 1;
      for (int i = 0; i < n; ++i)
        fractions.push_back(lengths[k] / n);
    }
    refined.phases[pi].intervals = static_cast<int>(fractions.size());
    refined.phases[pi].interval_fractions = fractions;
  }
  return refined;
}

}  // namespace uam_trajopt
