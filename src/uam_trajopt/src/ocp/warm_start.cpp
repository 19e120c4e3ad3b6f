// Warm starts: the structure that allows a direct (primal-dual) warm start, and the transfer of a
// coarser mesh's multipliers to a refined one.
#include <uam_trajopt/ocp_sets.h>

#include <algorithm>
#include <cmath>

namespace uam_trajopt
{
namespace ocp
{
std::vector<int> structureOf(const OcpProblem& p)
{
  std::vector<int> s;
  for (const auto& ph : p.phases)
  {
    s.push_back(ph.intervals);
    // the interval lengths (to 1e-9) are part of the structure
    long mesh_hash = 0;
    for (double dtau : intervalLengths(ph))
      mesh_hash = (mesh_hash * 31 + std::lround(dtau * 1e9)) % 2147483647L;
    s.push_back(static_cast<int>(mesh_hash));
    s.push_back(ph.dynamics->numPointVariables());
    s.push_back(ph.dynamics->numPathConstraints());
  }
  s.push_back(static_cast<int>(p.linkages.size()));
  s.push_back(static_cast<int>(p.events.size()));
  if (!p.nonlinear_events.empty())
    s.push_back(static_cast<int>(p.nonlinear_events.size()));
  return s;
}

OcpProblem onMeshOfSolution(const OcpProblem& problem, const OcpSolution& solution)
{
  OcpProblem p = problem;
  for (size_t pi = 0; pi < p.phases.size() && pi < solution.phases.size(); ++pi)
  {
    p.phases[pi].interval_fractions = solution.phases[pi].intervalLengths();
    p.phases[pi].intervals = static_cast<int>(p.phases[pi].interval_fractions.size());
  }
  return p;
}

int MeshTransfer::coarsePoint(size_t pi, int j, double& weight_ratio) const
{
  const PhaseLayout &pl = fine.phases[pi], &pc = coarse.phases[pi];
  double s = 0.0;
  const int k = coarse_solution.phases[pi].intervalAt(pl.tauOfPoint(j), s);
  const int jc = s < 0.25 ? 2 * k : (s < 0.75 ? 2 * k + 1 : 2 * k + 2);
  weight_ratio = pl.quadratureWeight(j) / std::max(1e-300, pc.quadratureWeight(jc));
  return jc;
}

int MeshTransfer::coarseInterval(size_t pi, int kn, double& length_ratio) const
{
  const PhaseLayout &pl = fine.phases[pi], &pc = coarse.phases[pi];
  double s = 0.0;
  const int k = coarse_solution.phases[pi].intervalAt(pl.tauOfPoint(2 * kn + 1), s);
  length_ratio = pl.dtau[kn] / pc.dtau[k];
  return k;
}

void ConstraintSet::refineMultipliers(const MeshTransfer&, const double* coarse, double* fine) const
{
  std::copy(coarse, coarse + rows(), fine);
}

}  // namespace ocp
}  // namespace uam_trajopt
