// Cost terms: Lagrange quadrature per phase, linear Mayer terms, nonlinear Mayer terms.
#include <uam_trajopt/ocp_sets.h>

#include <algorithm>

namespace uam_trajopt
{
namespace ocp
{
namespace
{
/// lagrange_weight * T * sum_j w_j L_j (Simpson's rule in normalized time).
class LagrangeCost : public CostTerm
{
public:
  LagrangeCost(const OcpProblem& problem, const VariableLayout& vars, size_t phase)
    : weight_(problem.lagrange_weight), pl_(vars.phases[phase]), phase_(phase)
  {
  }
  void addValue(const EvalContext& c, double& objective) const override
  {
    const double T = c.x[pl_.duration_index];
    const int row = pl_.nx + pl_.ng;
    for (int j = 0; j < pl_.points; ++j)
      objective += weight_ * T * pl_.quadratureWeight(j) * c.points.out(phase_, j)[row];
  }
  void addGradient(const EvalContext& c, double* grad) const override
  {
    const double T = c.x[pl_.duration_index];
    const int row = pl_.nx + pl_.ng;
    for (int j = 0; j < pl_.points; ++j)
    {
      const double wq = weight_ * pl_.quadratureWeight(j);
      grad[pl_.duration_index] += wq * c.points.out(phase_, j)[row];
      const double* J = c.points.jac(phase_, j) + row * pl_.ne;
      for (int col = 0; col < pl_.nw; ++col)
        grad[pl_.pointVar(j) + col] += wq * T * J[col];
      if (pl_.timed)  // L depends on t = sum of durations
        for (size_t q = 0; q < pl_.time_durations.size(); ++q)
          grad[pl_.time_durations[q]] += wq * T * J[pl_.nw] * pl_.timeDerivative(q, j);
    }
  }
  void addPointWeights(const EvalContext&, double obj_factor, PointWeights& w) const override
  {
    std::vector<double>& timed = w.timed[phase_];
    for (int j = 0; j < pl_.points; ++j)
      timed[j * pl_.nout + pl_.nx + pl_.ng] += obj_factor * weight_ * pl_.quadratureWeight(j);
  }

private:
  double weight_;
  const PhaseLayout& pl_;
  size_t phase_;
};

/// sum of coefficient * endpoint quantity.
class LinearMayerCost : public CostTerm
{
public:
  LinearMayerCost(const OcpProblem& problem, const VariableLayout& vars)
  {
    for (const auto& t : problem.mayer)
      for (const auto& v : vars.endpointVariables({t.phase, t.kind, t.index}))
        terms_.emplace_back(v.first, t.coefficient * v.second);
  }
  void addValue(const EvalContext& c, double& objective) const override
  {
    for (const auto& t : terms_)
      objective += t.second * c.x[t.first];
  }
  void addGradient(const EvalContext&, double* grad) const override
  {
    for (const auto& t : terms_)
      grad[t.first] += t.second;
  }

private:
  std::vector<std::pair<int, double>> terms_;
};

/// sum of phi_k(endpoint quantities), exact Hessian blocks.
class NonlinearMayerCost : public CostTerm
{
public:
  NonlinearMayerCost(const OcpProblem& problem, const VariableLayout& vars)
  {
    for (const auto& t : problem.nonlinear_mayer)
    {
      blocks_.emplace_back(vars, t.inputs, t.function);
      gradient_.resize(std::max(gradient_.size(), blocks_.back().variables().size()));
    }
  }
  void addValue(const EvalContext& c, double& objective) const override
  {
    for (const auto& b : blocks_)
      objective += b.evaluate(c.x, nullptr);
  }
  void addGradient(const EvalContext& c, double* grad) const override
  {
    for (const auto& b : blocks_)
    {
      b.evaluate(c.x, gradient_.data());
      for (size_t v = 0; v < b.variables().size(); ++v)
        grad[b.variables()[v]] += gradient_[v];
    }
  }
  int hessianNonzeros() const override { return ocp::hessianNonzeros(blocks_); }
  void hessianStructure(int* rows, int* cols) const override { ocp::hessianStructure(blocks_, rows, cols); }
  void hessianValues(const EvalContext& c, double obj_factor, double* values) const override
  {
    int n = 0;
    for (const auto& b : blocks_)
    {
      b.hessianValues(c.x, obj_factor, values + n);
      n += b.hessianNonzeros();
    }
  }

private:
  std::vector<EndpointFunctionBlock> blocks_;
  mutable std::vector<double> gradient_;
};
}  // namespace

std::unique_ptr<CostTerm> makeLagrangeCost(const OcpProblem& problem, const VariableLayout& vars, size_t phase)
{
  return std::make_unique<LagrangeCost>(problem, vars, phase);
}
std::unique_ptr<CostTerm> makeLinearMayerCost(const OcpProblem& problem, const VariableLayout& vars)
{
  return std::make_unique<LinearMayerCost>(problem, vars);
}
std::unique_ptr<CostTerm> makeNonlinearMayerCost(const OcpProblem& problem, const VariableLayout& vars)
{
  return std::make_unique<NonlinearMayerCost>(problem, vars);
}

}  // namespace ocp
}  // namespace uam_trajopt
