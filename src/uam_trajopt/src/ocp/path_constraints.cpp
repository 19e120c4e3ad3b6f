// Path constraints g(x, u, z) of one phase at every collocation point (nodes and midpoints).
#include <uam_trajopt/ocp_sets.h>

#include <algorithm>

namespace uam_trajopt
{
namespace ocp
{
namespace
{
class PathConstraintSet : public ConstraintSet
{
public:
  PathConstraintSet(const OcpProblem& problem, const VariableLayout& vars, size_t phase)
    : spec_(problem.phases[phase]), pl_(vars.phases[phase]), phase_(phase)
  {
  }
  int rows() const override { return pl_.ng * pl_.points; }
  void bounds(double* lower, double* upper) const override
  {
    for (int j = 0; j < pl_.points; ++j)
      for (int r = 0; r < pl_.ng; ++r)
      {
        lower[j * pl_.ng + r] = clampInf(spec_.path_lower(r));
        upper[j * pl_.ng + r] = clampInf(spec_.path_upper(r));
      }
  }
  void scaling(double* g_scaling) const override
  {
    for (int j = 0; j < pl_.points; ++j)
      for (int r = 0; r < pl_.ng; ++r)
        g_scaling[j * pl_.ng + r] = 1.0 / spec_.path_scale(r);
  }
  void values(const EvalContext& c, double* g) const override
  {
    for (int j = 0; j < pl_.points; ++j)
    {
      const double* o = c.points.out(phase_, j);
      for (int r = 0; r < pl_.ng; ++r)
        g[j * pl_.ng + r] = o[pl_.nx + r];
    }
  }
  int jacobianNonzeros() const override { return pl_.points * pl_.ng * (pl_.nw + timeColumns()); }
  void jacobianStructure(int* rows, int* cols) const override
  {
    int n = 0;
    for (int j = 0; j < pl_.points; ++j)
      for (int r = 0; r < pl_.ng; ++r)
        for (int col = 0; col < pl_.nw; ++col, ++n)
        {
          rows[n] = j * pl_.ng + r;
          cols[n] = pl_.pointVar(j) + col;
        }
    for (int j = 0; j < pl_.points; ++j)
      for (int r = 0; r < pl_.ng; ++r)
        for (int q = 0; q < timeColumns(); ++q, ++n)
        {
          rows[n] = j * pl_.ng + r;
          cols[n] = pl_.time_durations[q];
        }
  }
  void jacobianValues(const EvalContext& c, double* values) const override
  {
    int n = 0;
    for (int j = 0; j < pl_.points; ++j)
    {
      const double* J = c.points.jac(phase_, j);
      for (int r = 0; r < pl_.ng; ++r)
        for (int col = 0; col < pl_.nw; ++col)
          values[n++] = J[(pl_.nx + r) * pl_.ne + col];
    }
    for (int j = 0; j < pl_.points; ++j)
    {
      const double* J = c.points.jac(phase_, j);
      for (int r = 0; r < pl_.ng; ++r)
        for (int q = 0; q < timeColumns(); ++q)
          values[n++] = J[(pl_.nx + r) * pl_.ne + pl_.nw] * pl_.timeDerivative(q, j);
    }
  }
  void addPointWeights(const EvalContext&, const double* lambda, PointWeights& w) const override
  {
    std::vector<double>& plain = w.plain[phase_];
    for (int j = 0; j < pl_.points; ++j)
      for (int r = 0; r < pl_.ng; ++r)
        plain[j * pl_.nout + pl_.nx + r] += lambda[j * pl_.ng + r];
  }
  /// Per point, the multipliers scale with the point's quadrature weight (the objective's share of
  /// the stationarity condition does).
  void refineMultipliers(const MeshTransfer& t, const double* coarse, double* fine) const override
  {
    for (int j = 0; j < pl_.points; ++j)
    {
      double ratio = 1.0;
      const int jc = t.coarsePoint(phase_, j, ratio);
      for (int r = 0; r < pl_.ng; ++r)
        fine[j * pl_.ng + r] = ratio * coarse[jc * pl_.ng + r];
    }
  }

private:
  int timeColumns() const { return pl_.timed ? static_cast<int>(pl_.time_durations.size()) : 0; }
  const PhaseSpec& spec_;
  const PhaseLayout& pl_;
  size_t phase_;
};
}  // namespace

std::unique_ptr<ConstraintSet> makePathConstraintSet(const OcpProblem& problem, const VariableLayout& vars,
                                                     size_t phase)
{
  return std::make_unique<PathConstraintSet>(problem, vars, phase);
}

}  // namespace ocp
}  // namespace uam_trajopt
