// Variable sets of the transcription: per phase the point vectors w_j = [x; u; z] and the duration.
#include <uam_trajopt/ocp_sets.h>

#include <algorithm>
#include <cmath>

namespace uam_trajopt
{
namespace ocp
{
namespace
{
PhaseLayout phaseLayout(const PhaseSpec& ph, int var_offset)
{
  PhaseLayout pl;
  pl.nx = ph.dynamics->numStates();
  pl.nu = ph.dynamics->numControls();
  pl.nz = ph.dynamics->numAlgebraic();
  pl.ng = ph.dynamics->numPathConstraints();
  pl.nw = pl.nx + pl.nu + pl.nz;
  pl.nout = pl.nx + pl.ng + 1;
  pl.timed = ph.dynamics->dependsOnTime();
  pl.ne = pl.nw + (pl.timed ? 1 : 0);
  pl.intervals = ph.intervals;
  pl.points = 2 * ph.intervals + 1;
  pl.dtau = intervalLengths(ph);
  pl.var_offset = var_offset;
  pl.duration_index = var_offset + pl.points * pl.nw;
  for (int j = 0; j < pl.points; ++j)
  {
    const int k = j / 2;
    double tau = 0.0;
    for (int i = 0; i < k; ++i)
      tau += pl.dtau[i];
    if (j % 2 == 1)
      tau += 0.5 * pl.dtau[k];
    pl.point_tau.push_back(j == pl.points - 1 ? 1.0 : tau);
    double w = 0.0;
    if (j % 2 == 1)
      w = 4.0 * pl.dtau[k] / 6.0;
    else
    {
      if (k < pl.intervals)
        w += pl.dtau[k] / 6.0;
      if (k > 0)
        w += pl.dtau[k - 1] / 6.0;
    }
    pl.quadrature.push_back(w);
  }
  return pl;
}
}  // namespace

std::vector<double> intervalLengths(const PhaseSpec& ph)
{
  if (ph.interval_fractions.empty())
    return std::vector<double>(ph.intervals, 1.0 / ph.intervals);
  double total = 0.0;
  for (double f : ph.interval_fractions)
    total += f;
  std::vector<double> dtau;
  for (double f : ph.interval_fractions)
    dtau.push_back(f / total);
  return dtau;
}

VariableLayout::VariableLayout(const OcpProblem& problem)
{
  for (const auto& ph : problem.phases)
  {
    phases.push_back(phaseLayout(ph, num_vars));
    num_vars = phases.back().duration_index + 1;
    for (const auto& earlier : phases)
      phases.back().time_durations.push_back(earlier.duration_index);
  }
}

void VariableLayout::bounds(const OcpProblem& problem, double* xl, double* xu) const
{
  for (size_t pi = 0; pi < phases.size(); ++pi)
  {
    const PhaseSpec& ph = problem.phases[pi];
    const PhaseLayout& pl = phases[pi];
    for (int j = 0; j < pl.points; ++j)
    {
      const int o = pl.pointVar(j);
      for (int i = 0; i < pl.nx; ++i)
      {
        double lo = ph.state_lower(i), hi = ph.state_upper(i);
        if (j == 0)
        {
          lo = std::max(lo, ph.initial_state_lower(i));
          hi = std::min(hi, ph.initial_state_upper(i));
        }
        if (j == pl.points - 1)
        {
          lo = std::max(lo, ph.final_state_lower(i));
          hi = std::min(hi, ph.final_state_upper(i));
        }
        xl[o + i] = clampInf(lo);
        xu[o + i] = clampInf(hi);
      }
      for (int i = 0; i < pl.nu; ++i)
      {
        xl[o + pl.nx + i] = clampInf(ph.control_lower(i));
        xu[o + pl.nx + i] = clampInf(ph.control_upper(i));
      }
      for (int i = 0; i < pl.nz; ++i)
      {
        xl[o + pl.nx + pl.nu + i] = clampInf(ph.algebraic_lower(i));
        xu[o + pl.nx + pl.nu + i] = clampInf(ph.algebraic_upper(i));
      }
    }
    xl[pl.duration_index] = ph.duration_lower;
    xu[pl.duration_index] = ph.duration_upper;
  }
}

void VariableLayout::scaling(const OcpProblem& problem, double* x_scaling) const
{
  for (size_t pi = 0; pi < phases.size(); ++pi)
  {
    const PhaseSpec& ph = problem.phases[pi];
    const PhaseLayout& pl = phases[pi];
    for (int j = 0; j < pl.points; ++j)
    {
      const int o = pl.pointVar(j);
      for (int i = 0; i < pl.nx; ++i)
        x_scaling[o + i] = 1.0 / ph.state_scale(i);
      for (int i = 0; i < pl.nu; ++i)
        x_scaling[o + pl.nx + i] = 1.0 / ph.control_scale(i);
      for (int i = 0; i < pl.nz; ++i)
        x_scaling[o + pl.nx + pl.nu + i] = 1.0 / ph.algebraic_scale(i);
    }
    x_scaling[pl.duration_index] = 1.0 / ph.duration_scale;
  }
}

void VariableLayout::initialGuess(const OcpProblem& problem, const OcpSolution* ws, double* x) const
{
  const bool interpolate = ws && ws->phases.size() == problem.phases.size();
  for (size_t pi = 0; pi < problem.phases.size(); ++pi)
  {
    const PhaseSpec& ph = problem.phases[pi];
    const PhaseLayout& pl = phases[pi];
    Eigen::VectorXd xs(pl.nx), us(pl.nu), zs(pl.nz);
    for (int j = 0; j < pl.points; ++j)
    {
      const double tau = pl.tauOfPoint(j);
      if (interpolate && ws->phases[pi].states.cols() == pl.nx && ws->phases[pi].controls.cols() == pl.nu &&
          ws->phases[pi].algebraic.cols() == pl.nz)
      {
        xs = ws->phases[pi].stateAt(tau);
        us = ws->phases[pi].controlAt(tau);
        zs = ws->phases[pi].algebraicAt(tau);
      }
      else if (ph.guess_function)
        ph.guess_function(tau, xs, us, zs);
      else
      {
        xs = (1.0 - tau) * ph.guess_initial_state + tau * ph.guess_final_state;
        us = ph.guess_control;
        zs = ph.guess_algebraic;
      }
      const int o = pl.pointVar(j);
      for (int i = 0; i < pl.nx; ++i)
        x[o + i] = xs(i);
      for (int i = 0; i < pl.nu; ++i)
        x[o + pl.nx + i] = us(i);
      for (int i = 0; i < pl.nz; ++i)
        x[o + pl.nx + pl.nu + i] = zs(i);
    }
    double T = interpolate ? ws->phases[pi].duration : ph.guess_duration;
    T = std::max(ph.duration_lower, std::min(ph.duration_upper, T));
    x[pl.duration_index] = T;
  }
}

std::vector<std::pair<int, double>> VariableLayout::endpointVariables(const EndpointQuantity& q) const
{
  const PhaseLayout& pl = phases[q.phase];
  switch (q.kind)
  {
    case EndpointKind::InitialState:
      return {{pl.pointVar(0) + q.index, 1.0}};
    case EndpointKind::FinalState:
      return {{pl.pointVar(pl.points - 1) + q.index, 1.0}};
    case EndpointKind::StartTime:
    case EndpointKind::EndTime:
    {
      std::vector<std::pair<int, double>> terms;
      const int last = q.kind == EndpointKind::EndTime ? q.phase : q.phase - 1;
      for (int p = 0; p <= last; ++p)
        terms.emplace_back(phases[p].duration_index, 1.0);
      return terms;
    }
    case EndpointKind::Duration:
    default:
      return {{pl.duration_index, 1.0}};
  }
}

PointEvaluations::PointEvaluations(const OcpProblem& problem, const VariableLayout& vars)
  : problem_(problem), vars_(vars)
{
  for (const auto& pl : vars.phases)
  {
    out_.emplace_back(pl.points * pl.nout, 0.0);
    jac_.emplace_back(pl.points * pl.nout * pl.ne, 0.0);
    time_.emplace_back(pl.points, 0.0);
    inputs_.resize(std::max(inputs_.size(), static_cast<size_t>(pl.ne)));
  }
}

bool PointEvaluations::update(const double* x, bool new_x)
{
  if (!new_x && evaluated_)
    return true;
  evaluated_ = false;
  double start = 0.0;
  for (size_t pi = 0; pi < vars_.phases.size(); ++pi)
  {
    const PhaseLayout& pl = vars_.phases[pi];
    const PhaseDynamics& dyn = *problem_.phases[pi].dynamics;
    const double T = x[pl.duration_index];
    for (int j = 0; j < pl.points; ++j)
    {
      double* o = &out_[pi][j * pl.nout];
      time_[pi][j] = start + pl.point_tau[j] * T;
      const double* w = x + pl.pointVar(j);
      if (pl.timed)
      {
        std::copy(w, w + pl.nw, inputs_.begin());
        inputs_[pl.nw] = time_[pi][j];
        w = inputs_.data();
      }
      dyn.evaluate(w, o, &jac_[pi][j * pl.nout * pl.ne]);
      for (int r = 0; r < pl.nout; ++r)
        if (!std::isfinite(o[r]))
          return false;  // Ipopt backtracks
    }
    start += T;
  }
  evaluated_ = true;
  return true;
}

PointWeights::PointWeights(const VariableLayout& vars)
{
  for (const auto& pl : vars.phases)
  {
    timed.emplace_back(pl.points * pl.nout, 0.0);
    plain.emplace_back(pl.points * pl.nout, 0.0);
  }
}

void PointWeights::clear()
{
  for (auto& v : timed)
    std::fill(v.begin(), v.end(), 0.0);
  for (auto& v : plain)
    std::fill(v.begin(), v.end(), 0.0);
}

PointHessianBlock::PointHessianBlock(const VariableLayout& vars) : vars_(vars)
{
  int nout = 0, ne = 0;
  for (const auto& pl : vars.phases)
  {
    nout = std::max(nout, pl.nout);
    ne = std::max(ne, pl.ne);
  }
  weights_.assign(nout, 0.0);
  H_.assign(ne * ne, 0.0);
  inputs_.assign(ne, 0.0);
}

namespace
{
/// Entries of one point in the time section: (T_q, w) for every duration the time depends on, and
/// the lower triangle of (T_q, T_r).
int timeEntriesPerPoint(const PhaseLayout& pl)
{
  if (!pl.timed)
    return 0;
  const int nq = static_cast<int>(pl.time_durations.size());
  return nq * pl.nw + nq * (nq + 1) / 2;
}

int standardNonzeros(const std::vector<PhaseLayout>& phases)
{
  int k = 0;
  for (const auto& pl : phases)
    k += pl.points * (pl.nw * (pl.nw + 1) / 2 + pl.nw);
  return k;
}
}  // namespace

int PointHessianBlock::nonzeros() const
{
  int k = standardNonzeros(vars_.phases);
  for (const auto& pl : vars_.phases)
    k += pl.points * timeEntriesPerPoint(pl);
  return k;
}

void PointHessianBlock::structure(int* rows, int* cols) const
{
  int k = 0;
  int kt = standardNonzeros(vars_.phases);
  auto lower = [&](int a, int b) {
    rows[kt] = std::max(a, b);
    cols[kt++] = std::min(a, b);
  };
  for (const auto& pl : vars_.phases)
    for (int j = 0; j < pl.points; ++j)
    {
      const int o = pl.pointVar(j);
      for (int r = 0; r < pl.nw; ++r)
        for (int c = 0; c <= r; ++c, ++k)
        {
          rows[k] = o + r;
          cols[k] = o + c;
        }
      for (int c = 0; c < pl.nw; ++c, ++k)
      {
        rows[k] = pl.duration_index;
        cols[k] = o + c;
      }
      if (!pl.timed)
        continue;
      const size_t nq = pl.time_durations.size();
      for (size_t q = 0; q < nq; ++q)
        for (int c = 0; c < pl.nw; ++c)
          lower(pl.time_durations[q], o + c);
      for (size_t q = 0; q < nq; ++q)
        for (size_t r = 0; r <= q; ++r)
          lower(pl.time_durations[q], pl.time_durations[r]);
    }
}

void PointHessianBlock::values(const EvalContext& c, const PointWeights& weights, double* values) const
{
  int k = 0;
  int kt = standardNonzeros(vars_.phases);
  for (size_t pi = 0; pi < vars_.phases.size(); ++pi)
  {
    const PhaseLayout& pl = vars_.phases[pi];
    const PhaseDynamics& dyn = *c.problem.phases[pi].dynamics;
    const double T = c.x[pl.duration_index];
    const int ne = pl.ne;
    for (int j = 0; j < pl.points; ++j)
    {
      const double* timed = &weights.timed[pi][j * pl.nout];
      const double* plain = &weights.plain[pi][j * pl.nout];
      for (int o = 0; o < pl.nout; ++o)
        weights_[o] = T * timed[o] + plain[o];
      const double* w = c.x + pl.pointVar(j);
      if (pl.timed)
      {
        std::copy(w, w + pl.nw, inputs_.begin());
        inputs_[pl.nw] = c.points.time(pi, j);
        w = inputs_.data();
      }
      dyn.hessian(w, weights_.data(), H_.data());
      for (int r = 0; r < pl.nw; ++r)
        for (int col = 0; col <= r; ++col)
          values[k++] = H_[r * ne + col];
      // d2/dT dw of T (timed . out) = J^T timed
      const double* J = c.points.jac(pi, j);
      for (int col = 0; col < pl.nw; ++col)
      {
        double s = 0.0;
        for (int o = 0; o < pl.nout; ++o)
          if (timed[o] != 0.0)
            s += timed[o] * J[o * ne + col];
        values[k++] = s;
      }
      if (!pl.timed)
        continue;
      // t = sum of durations: d2/dT_q dw = H_tw dt/dT_q; d2/dT_q dT_r = H_tt dt/dT_q dt/dT_r plus
      // the first-order terms of T (timed . out) through t
      const size_t nq = pl.time_durations.size();
      double timed_dt = 0.0;  // timed . d out / dt
      for (int o = 0; o < pl.nout; ++o)
        timed_dt += timed[o] * J[o * ne + pl.nw];
      for (size_t q = 0; q < nq; ++q)
        for (int col = 0; col < pl.nw; ++col)
          values[kt++] = H_[pl.nw * ne + col] * pl.timeDerivative(q, j);
      for (size_t q = 0; q < nq; ++q)
        for (size_t r = 0; r <= q; ++r)
        {
          const double aq = pl.timeDerivative(q, j), ar = pl.timeDerivative(r, j);
          double v = H_[pl.nw * ne + pl.nw] * aq * ar;
          if (q + 1 == nq)
            v += timed_dt * ar;
          if (r + 1 == nq)
            v += timed_dt * aq;
          values[kt++] = v;
        }
    }
  }
}

}  // namespace ocp
}  // namespace uam_trajopt
