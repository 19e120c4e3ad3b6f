// Constraint sets over the phase endpoints: linkages, linear events, nonlinear events.
#include <uam_trajopt/ocp_sets.h>

#include <algorithm>

namespace uam_trajopt
{
namespace ocp
{
namespace
{
// Bounds and scaling of one constraint row per event (linear or nonlinear: both carry lower, upper, scale).
template <class Event>
void eventBounds(const std::vector<Event>& events, double* lower, double* upper)
{
  for (size_t e = 0; e < events.size(); ++e)
  {
    lower[e] = clampInf(events[e].lower);
    upper[e] = clampInf(events[e].upper);
  }
}
template <class Event>
void eventScaling(const std::vector<Event>& events, double* g_scaling)
{
  for (size_t e = 0; e < events.size(); ++e)
    g_scaling[e] = 1.0 / events[e].scale;
}

/// x_final(phase)[from] - x_initial(phase + 1)[to] = 0, one row per linked state.
class LinkageSet : public ConstraintSet
{
public:
  LinkageSet(const OcpProblem& problem, const VariableLayout& vars)
  {
    for (const auto& lk : problem.linkages)
    {
      const PhaseLayout& from = vars.phases[lk.phase];
      const PhaseLayout& to = vars.phases[lk.phase + 1];
      const size_t n = lk.states.empty() ? static_cast<size_t>(from.nx) : lk.states.size();
      for (size_t k = 0; k < n; ++k)
      {
        const int i = lk.states.empty() ? static_cast<int>(k) : lk.states[k];
        rows_.push_back({from.pointVar(from.points - 1) + i, to.pointVar(0) + lk.nextIndex(k),
                         problem.phases[lk.phase].state_scale(i)});
      }
    }
  }
  int rows() const override { return static_cast<int>(rows_.size()); }
  void bounds(double* lower, double* upper) const override
  {
    for (size_t r = 0; r < rows_.size(); ++r)
      lower[r] = upper[r] = 0.0;
  }
  void scaling(double* g_scaling) const override
  {
    for (size_t r = 0; r < rows_.size(); ++r)
      g_scaling[r] = 1.0 / rows_[r].scale;
  }
  void values(const EvalContext& c, double* g) const override
  {
    for (size_t r = 0; r < rows_.size(); ++r)
      g[r] = c.x[rows_[r].from] - c.x[rows_[r].to];
  }
  int jacobianNonzeros() const override { return 2 * rows(); }
  void jacobianStructure(int* rows, int* cols) const override
  {
    for (size_t r = 0; r < rows_.size(); ++r)
    {
      rows[2 * r] = rows[2 * r + 1] = static_cast<int>(r);
      cols[2 * r] = rows_[r].from;
      cols[2 * r + 1] = rows_[r].to;
    }
  }
  void jacobianValues(const EvalContext&, double* values) const override
  {
    for (size_t r = 0; r < rows_.size(); ++r)
    {
      values[2 * r] = 1.0;
      values[2 * r + 1] = -1.0;
    }
  }

private:
  struct Row
  {
    int from, to;  // variables
    double scale;
  };
  std::vector<Row> rows_;
};

/// lower <= sum of coefficient * endpoint quantity <= upper, one row per event.
class LinearEventSet : public ConstraintSet
{
public:
  LinearEventSet(const OcpProblem& problem, const VariableLayout& vars) : events_(problem.events)
  {
    for (const auto& e : events_)
    {
      std::vector<std::pair<int, double>> row;
      for (const auto& t : e.terms)
        for (const auto& v : vars.endpointVariables({t.phase, t.kind, t.index}))
          row.emplace_back(v.first, t.coefficient * v.second);
      terms_.push_back(row);
    }
  }
  int rows() const override { return static_cast<int>(events_.size()); }
  void bounds(double* lower, double* upper) const override { eventBounds(events_, lower, upper); }
  void scaling(double* g_scaling) const override { eventScaling(events_, g_scaling); }
  void values(const EvalContext& c, double* g) const override
  {
    for (size_t e = 0; e < terms_.size(); ++e)
    {
      double s = 0.0;
      for (const auto& t : terms_[e])
        s += t.second * c.x[t.first];
      g[e] = s;
    }
  }
  int jacobianNonzeros() const override
  {
    int n = 0;
    for (const auto& row : terms_)
      n += static_cast<int>(row.size());
    return n;
  }
  void jacobianStructure(int* rows, int* cols) const override
  {
    int n = 0;
    for (size_t e = 0; e < terms_.size(); ++e)
      for (const auto& t : terms_[e])
      {
        rows[n] = static_cast<int>(e);
        cols[n++] = t.first;
      }
  }
  void jacobianValues(const EvalContext&, double* values) const override
  {
    int n = 0;
    for (const auto& row : terms_)
      for (const auto& t : row)
        values[n++] = t.second;
  }

private:
  std::vector<LinearEventConstraint> events_;
  std::vector<std::vector<std::pair<int, double>>> terms_;  // per event: (variable, coefficient)
};

/// lower <= phi(endpoint quantities) <= upper, one row per nonlinear event; exact Hessian blocks.
class NonlinearEventSet : public ConstraintSet
{
public:
  NonlinearEventSet(const OcpProblem& problem, const VariableLayout& vars) : events_(problem.nonlinear_events)
  {
    for (const auto& e : events_)
      blocks_.emplace_back(vars, e.inputs, e.function);
  }
  int rows() const override { return static_cast<int>(events_.size()); }
  void bounds(double* lower, double* upper) const override { eventBounds(events_, lower, upper); }
  void scaling(double* g_scaling) const override { eventScaling(events_, g_scaling); }
  void values(const EvalContext& c, double* g) const override
  {
    for (size_t e = 0; e < blocks_.size(); ++e)
      g[e] = blocks_[e].evaluate(c.x, nullptr);
  }
  int jacobianNonzeros() const override
  {
    int n = 0;
    for (const auto& b : blocks_)
      n += static_cast<int>(b.variables().size());
    return n;
  }
  void jacobianStructure(int* rows, int* cols) const override
  {
    int n = 0;
    for (size_t e = 0; e < blocks_.size(); ++e)
      for (int v : blocks_[e].variables())
      {
        rows[n] = static_cast<int>(e);
        cols[n++] = v;
      }
  }
  void jacobianValues(const EvalContext& c, double* values) const override
  {
    int n = 0;
    for (const auto& b : blocks_)
    {
      b.evaluate(c.x, values + n);
      n += static_cast<int>(b.variables().size());
    }
  }
  int hessianNonzeros() const override { return ocp::hessianNonzeros(blocks_); }
  void hessianStructure(int* rows, int* cols) const override { ocp::hessianStructure(blocks_, rows, cols); }
  void hessianValues(const EvalContext& c, const double* lambda, double* values) const override
  {
    int n = 0;
    for (size_t e = 0; e < blocks_.size(); ++e)
    {
      blocks_[e].hessianValues(c.x, lambda[e], values + n);
      n += blocks_[e].hessianNonzeros();
    }
  }

private:
  std::vector<NonlinearEventConstraint> events_;
  std::vector<EndpointFunctionBlock> blocks_;
};
}  // namespace

EndpointFunctionBlock::EndpointFunctionBlock(const VariableLayout& vars, const std::vector<EndpointQuantity>& inputs,
                                             std::shared_ptr<const EndpointFunction> function)
  : function_(std::move(function))
{
  for (const auto& q : inputs)
  {
    input_terms_.push_back(vars.endpointVariables(q));
    for (const auto& t : input_terms_.back())
      variables_.push_back(t.first);
  }
  std::sort(variables_.begin(), variables_.end());
  variables_.erase(std::unique(variables_.begin(), variables_.end()), variables_.end());
  const size_t nq = inputs.size(), nv = variables_.size();
  map_.assign(nq * nv, 0.0);
  for (size_t i = 0; i < nq; ++i)
    for (const auto& t : input_terms_[i])
    {
      const size_t col = std::lower_bound(variables_.begin(), variables_.end(), t.first) - variables_.begin();
      map_[i * nv + col] += t.second;
    }
  q_.assign(nq, 0.0);
  dq_.assign(nq, 0.0);
  Hq_.assign(nq * nq, 0.0);
}

void EndpointFunctionBlock::quantities(const double* x) const
{
  for (size_t i = 0; i < input_terms_.size(); ++i)
  {
    double s = 0.0;
    for (const auto& t : input_terms_[i])
      s += t.second * x[t.first];
    q_[i] = s;
  }
}

double EndpointFunctionBlock::evaluate(const double* x, double* gradient) const
{
  quantities(x);
  const double phi = function_->evaluate(q_.data(), gradient ? dq_.data() : nullptr);
  if (gradient)
  {
    const size_t nq = q_.size(), nv = variables_.size();
    for (size_t v = 0; v < nv; ++v)
    {
      double s = 0.0;
      for (size_t i = 0; i < nq; ++i)
        s += dq_[i] * map_[i * nv + v];
      gradient[v] = s;
    }
  }
  return phi;
}

int EndpointFunctionBlock::hessianNonzeros() const
{
  const int nv = static_cast<int>(variables_.size());
  return nv * (nv + 1) / 2;
}

void EndpointFunctionBlock::hessianStructure(int* rows, int* cols) const
{
  int n = 0;
  for (size_t r = 0; r < variables_.size(); ++r)
    for (size_t c = 0; c <= r; ++c, ++n)
    {
      rows[n] = variables_[r];
      cols[n] = variables_[c];
    }
}

void EndpointFunctionBlock::hessianValues(const double* x, double weight, double* values) const
{
  const size_t nq = q_.size(), nv = variables_.size();
  int n = 0;
  if (weight == 0.0)
  {
    std::fill(values, values + hessianNonzeros(), 0.0);
    return;
  }
  quantities(x);
  function_->hessian(q_.data(), Hq_.data());
  for (size_t r = 0; r < nv; ++r)
    for (size_t c = 0; c <= r; ++c)
    {
      double s = 0.0;
      for (size_t i = 0; i < nq; ++i)
        for (size_t k = 0; k < nq; ++k)
          s += map_[i * nv + r] * Hq_[i * nq + k] * map_[k * nv + c];
      values[n++] = weight * s;
    }
}

std::unique_ptr<ConstraintSet> makeLinkageSet(const OcpProblem& problem, const VariableLayout& vars)
{
  return std::make_unique<LinkageSet>(problem, vars);
}
std::unique_ptr<ConstraintSet> makeLinearEventSet(const OcpProblem& problem, const VariableLayout& vars)
{
  return std::make_unique<LinearEventSet>(problem, vars);
}
std::unique_ptr<ConstraintSet> makeNonlinearEventSet(const OcpProblem& problem, const VariableLayout& vars)
{
  return std::make_unique<NonlinearEventSet>(problem, vars);
}

int hessianNonzeros(const std::vector<EndpointFunctionBlock>& blocks)
{
  int n = 0;
  for (const auto& b : blocks)
    n += b.hessianNonzeros();
  return n;
}

void hessianStructure(const std::vector<EndpointFunctionBlock>& blocks, int* rows, int* cols)
{
  int n = 0;
  for (const auto& b : blocks)
  {
    b.hessianStructure(rows + n, cols + n);
    n += b.hessianNonzeros();
  }
}

}  // namespace ocp
}  // namespace uam_trajopt
