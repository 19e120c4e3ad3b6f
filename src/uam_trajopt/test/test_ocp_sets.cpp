// The OCP core's sets and their features: nonlinear events and Mayer terms, endpoint times,
// validation of durations and point-variable capacity, the re-integration accuracy flag.
#include <gtest/gtest.h>
#include <uam_trajopt/ocp_sets.h>
#include <uam_trajopt/standard_problems.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace
{
using namespace uam_trajopt;

StandardProblem standard(const std::string& name, int intervals)
{
  StandardProblem sp;
  std::string error;
  EXPECT_TRUE(makeStandardProblem(name, intervals, sp, error)) << error;
  return sp;
}

SolverOptions exactHessian()
{
  SolverOptions options;
  options.hessian = HessianMode::Exact;
  return options;
}

struct SquaredSum
{
  template <class S>
  S operator()(const S* q) const
  {
    return q[0] * q[0] + q[1] * q[1];
  }
};

struct Square
{
  template <class S>
  S operator()(const S* q) const
  {
    return q[0] * q[0];
  }
};

/// phi = q0 q1^2 + sin(q2) q0: a bit of everything, for derivative checks.
struct Mixed
{
  template <class S>
  S operator()(const S* q) const
  {
    using std::sin;
    return q[0] * q[1] * q[1] + sin(q[2]) * q[0];
  }
};

// The double integrator with its final position free in [0, 2] and the nonlinear boundary
// condition x(1)^2 + v(1)^2 = 1 (v(1) = 0 fixed) reaches x(1) = 1: the same optimum J = 6 as with
// the linear boundary, with the exact Hessian and with L-BFGS.
TEST(NonlinearEvents, TerminalCircleGivesTheLinearBoundaryOptimum)
{
  for (HessianMode mode : {HessianMode::Exact, HessianMode::LimitedMemory})
  {
    StandardProblem sp = standard("double_integrator", 20);
    PhaseSpec& ph = sp.problem.phases[0];
    ph.final_state_lower(0) = 0.0;
    ph.final_state_upper(0) = 2.0;
    NonlinearEventConstraint circle;
    circle.name = "x^2 + v^2 = 1";
    circle.inputs = {{0, EndpointKind::FinalState, 0}, {0, EndpointKind::FinalState, 1}};
    circle.function = std::make_shared<AutoDiffEndpointFunction<SquaredSum>>(SquaredSum(), 2);
    circle.lower = circle.upper = 1.0;
    sp.problem.nonlinear_events.push_back(circle);
    SolverOptions options;
    options.hessian = mode;
    const OcpSolution sol = solveOcp(sp.problem, options);
    ASSERT_EQ(sol.status, SolveStatus::Optimal) << sol.message;
    EXPECT_NEAR(sol.objective, 6.0, 1e-6);
    EXPECT_NEAR(sol.phases[0].states(sol.phases[0].states.rows() - 1, 0), 1.0, 1e-7);
  }
}

// Minimizing t_f^2 instead of t_f (nonlinear Mayer term) has the same minimizer: the cycloid time.
TEST(NonlinearMayer, SquaredTimeKeepsTheBrachistochrone)
{
  StandardProblem sp = standard("brachistochrone", 30);
  sp.problem.mayer.clear();
  NonlinearMayerTerm squared;
  squared.inputs = {{0, EndpointKind::Duration, 0}};
  squared.function = std::make_shared<AutoDiffEndpointFunction<Square>>(Square(), 1);
  sp.problem.nonlinear_mayer.push_back(squared);
  const OcpSolution sol = solveOcp(sp.problem, exactHessian());
  ASSERT_EQ(sol.status, SolveStatus::Optimal) << sol.message;
  const double expected = brachistochroneCycloidTime(10.0, 5.0, 9.80665);
  EXPECT_NEAR(sol.phases[0].duration, expected, 1e-4 * expected);
  EXPECT_NEAR(sol.objective, sol.phases[0].duration * sol.phases[0].duration, 1e-9);
}

// Start and end times are sums of durations: the start of phase 1 is T0, its end T0 + T1, the start
// of phase 0 the constant 0 (no variables).
TEST(EndpointQuantities, StartAndEndTimesSumTheDurations)
{
  StandardProblem sp = standard("double_integrator", 4);
  OcpProblem& p = sp.problem;
  p.phases.push_back(p.phases[0]);
  const ocp::VariableLayout vars(p);
  const auto start = vars.endpointVariables({1, EndpointKind::StartTime, 0});
  ASSERT_EQ(start.size(), 1u);
  EXPECT_EQ(start[0].first, vars.phases[0].duration_index);
  const auto end = vars.endpointVariables({1, EndpointKind::EndTime, 0});
  ASSERT_EQ(end.size(), 2u);
  EXPECT_EQ(end[1].first, vars.phases[1].duration_index);
  EXPECT_TRUE(vars.endpointVariables({0, EndpointKind::StartTime, 0}).empty());
}

// EndpointFunctionBlock: value, gradient and Hessian over the NLP variables by the chain rule
// through the endpoint quantities (an end time sums two durations), against central differences of
// the value (gradient, tolerance 1e-7) and of the gradient (Hessian, 1e-6).
TEST(EndpointQuantities, FunctionBlockDerivativesMatchDifferences)
{
  StandardProblem sp = standard("double_integrator", 3);
  OcpProblem& p = sp.problem;
  p.phases.push_back(p.phases[0]);
  const ocp::VariableLayout vars(p);
  const std::vector<EndpointQuantity> inputs = {
      {1, EndpointKind::FinalState, 1}, {1, EndpointKind::EndTime, 0}, {0, EndpointKind::Duration, 0}};
  const ocp::EndpointFunctionBlock block(vars, inputs,
                                         std::make_shared<AutoDiffEndpointFunction<Mixed>>(Mixed(), 3));
  std::vector<double> x(vars.num_vars);
  for (int i = 0; i < vars.num_vars; ++i)
    x[i] = 0.3 + 0.01 * i;
  const std::vector<int>& v = block.variables();
  ASSERT_EQ(v.size(), 3u);  // v_f of phase 1, T0, T1
  std::vector<double> grad(v.size());
  const double phi = block.evaluate(x.data(), grad.data());
  const double v1 = x[vars.phases[1].pointVar(vars.phases[1].points - 1) + 1];
  const double t0 = x[vars.phases[0].duration_index], t1 = x[vars.phases[1].duration_index];
  EXPECT_NEAR(phi, v1 * (t0 + t1) * (t0 + t1) + std::sin(t0) * v1, 1e-12);
  std::vector<double> H(block.hessianNonzeros());
  block.hessianValues(x.data(), 2.0, H.data());
  std::vector<int> rows(H.size()), cols(H.size());
  block.hessianStructure(rows.data(), cols.data());
  const double step = 1e-6;
  for (size_t a = 0; a < v.size(); ++a)
  {
    std::vector<double> xp = x, xm = x;
    xp[v[a]] += step;
    xm[v[a]] -= step;
    std::vector<double> gp(v.size()), gm(v.size());
    const double fp = block.evaluate(xp.data(), gp.data()), fm = block.evaluate(xm.data(), gm.data());
    EXPECT_NEAR(grad[a], (fp - fm) / (2 * step), 1e-7) << "variable " << v[a];
    for (size_t k = 0; k < H.size(); ++k)
      if (cols[k] == v[a])
      {
        const size_t r = std::find(v.begin(), v.end(), rows[k]) - v.begin();
        EXPECT_NEAR(H[k], 2.0 * (gp[r] - gm[r]) / (2 * step), 1e-6) << rows[k] << "," << cols[k];
      }
  }
}

// A phase's duration bounds must be set: the NaN defaults are an InvalidProblem naming the phase;
// explicitly fixed bounds (0 included) are accepted by validateProblem.
TEST(Validation, UnsetDurationBoundsNameThePhase)
{
  StandardProblem sp = standard("double_integrator", 5);
  PhaseSpec fresh;
  fresh.initialize(sp.problem.phases[0].dynamics, "climb", 5);
  fresh.initial_state_lower = sp.problem.phases[0].initial_state_lower;
  fresh.initial_state_upper = sp.problem.phases[0].initial_state_upper;
  OcpProblem p = sp.problem;
  p.phases[0] = fresh;
  const OcpSolution sol = solveOcp(p);
  EXPECT_EQ(sol.status, SolveStatus::InvalidProblem);
  EXPECT_NE(sol.message.find("phase 'climb': duration bounds not set"), std::string::npos) << sol.message;
  p.phases[0].duration_lower = 1.0;
  EXPECT_NE(validateProblem(p).find("duration bounds not set"), std::string::npos) << "upper still unset";
  p.phases[0].duration_lower = p.phases[0].duration_upper = 0.0;
  EXPECT_EQ(validateProblem(p), "");
}

/// x_i' = u for 12 states, one control: 13 point variables.
struct ThirteenVariables
{
  template <class S>
  void operator()(const S* w, S* out) const
  {
    for (int i = 0; i < 12; ++i)
      out[i] = w[12];
    out[12] = 0.5 * w[12] * w[12];
  }
};

// AutoDiffPhaseDynamics holds at most kJet2MaxVariables point variables: a phase with 13 is an
// InvalidProblem naming the phase and the limit, not an abort in Jet2.
TEST(Validation, PointVariablesAboveTheJetCapacityAreRejected)
{
  ASSERT_EQ(kJet2MaxVariables, 12);
  PhaseSpec ph;
  ph.initialize(std::make_shared<AutoDiffPhaseDynamics<ThirteenVariables>>(ThirteenVariables(), 12, 1, 0, 0),
                "wide", 4);
  ph.duration_lower = ph.duration_upper = 1.0;
  OcpProblem p;
  p.phases.push_back(ph);
  const OcpSolution sol = solveOcp(p, exactHessian());
  EXPECT_EQ(sol.status, SolveStatus::InvalidProblem);
  EXPECT_NE(sol.message.find("phase 'wide': 13 point variables"), std::string::npos) << sol.message;
  EXPECT_NE(sol.message.find("12"), std::string::npos) << sol.message;
}

// Nonlinear events are checked too: input count against the function, bounds, scale.
TEST(Validation, NonlinearEventsAreChecked)
{
  StandardProblem sp = standard("double_integrator", 5);
  NonlinearEventConstraint e;
  e.name = "circle";
  e.inputs = {{0, EndpointKind::FinalState, 0}};
  e.function = std::make_shared<AutoDiffEndpointFunction<SquaredSum>>(SquaredSum(), 2);
  sp.problem.nonlinear_events.push_back(e);
  EXPECT_NE(validateProblem(sp.problem).find("'circle': function takes 2 inputs, 1 given"), std::string::npos)
      << validateProblem(sp.problem);
  sp.problem.nonlinear_events[0].inputs.push_back({0, EndpointKind::FinalState, 7});
  EXPECT_NE(validateProblem(sp.problem).find("state index out of range"), std::string::npos);
  sp.problem.nonlinear_events[0].inputs[1].index = 1;
  sp.problem.nonlinear_events[0].lower = 2.0;
  EXPECT_NE(validateProblem(sp.problem).find("lower <= upper"), std::string::npos);
}

// The re-integration flag: orbit raising (tolerance 1e-4, scaled by state_scale = 1) misses its RK4
// re-integration by 1.8e-4 on 8 intervals and by 4e-7 on 30: ok() holds for both, accurate() and
// reintegration_within_tolerance only on the fine mesh, and the coarse one's message names the
// tolerance. Without a tolerance nothing is flagged.
TEST(ReintegrationTolerance, CoarseMeshIsFlaggedFineMeshIsNot)
{
  StandardProblem coarse = standard("orbit_raising", 8), fine = standard("orbit_raising", 30);
  ASSERT_EQ(coarse.problem.reintegration_tolerance, 1e-4);
  const OcpSolution c = solveOcp(coarse.problem, exactHessian());
  const OcpSolution f = solveOcp(fine.problem, exactHessian());
  ASSERT_TRUE(c.ok()) << c.message;
  ASSERT_TRUE(f.ok()) << f.message;
  EXPECT_GT(c.scaled_reintegration_error, 1e-4);
  EXPECT_NEAR(c.scaled_reintegration_error, c.reintegration_error.lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_FALSE(c.reintegration_within_tolerance);
  EXPECT_FALSE(c.accurate());
  EXPECT_NE(c.accuracy_message.find("reintegration_tolerance"), std::string::npos) << c.accuracy_message;
  EXPECT_LT(f.scaled_reintegration_error, 1e-4);
  EXPECT_TRUE(f.reintegration_within_tolerance);
  EXPECT_TRUE(f.accurate());
  EXPECT_TRUE(f.accuracy_message.empty());
  coarse.problem.reintegration_tolerance = std::numeric_limits<double>::infinity();  // not checked
  const OcpSolution unchecked = solveOcp(coarse.problem, exactHessian());
  EXPECT_TRUE(unchecked.reintegration_within_tolerance);
  EXPECT_TRUE(unchecked.accurate());
}

// Orbit raising (Bryson and Ho, Applied Optimal Control, sec. 2.5): r(t_f) = 1.5253 for t_f = 3.32
// with the terminal conditions v_r = 0 and r v_t^2 = 1 as nonlinear events; the re-integration
// stays within the problem's tolerance 1e-4. 30 intervals give r(t_f) = 1.525276.
TEST(StandardProblems, OrbitRaisingReachesBrysonHoRadius)
{
  StandardProblem sp = standard("orbit_raising", 30);
  const OcpSolution sol = solveOcp(sp.problem, exactHessian());
  ASSERT_EQ(sol.status, SolveStatus::Optimal) << sol.message;
  EXPECT_NEAR(sp.value(sol), 1.5253, 5e-5);
  EXPECT_TRUE(sol.reintegration_within_tolerance) << sol.accuracy_message;
  const PhaseSolution& ph = sol.phases[0];
  const int last = ph.states.rows() - 1;
  EXPECT_NEAR(ph.states(last, 1), 0.0, 1e-8);
  EXPECT_NEAR(ph.states(last, 0) * ph.states(last, 2) * ph.states(last, 2), 1.0, 1e-8);
}
}  // namespace

namespace
{
/// x' = u + cos(t), L = u^2 / 2; w = [x, u, t].
struct Forced
{
  template <class S>
  void operator()(const S* w, S* out) const
  {
    using std::cos;
    out[0] = w[1] + cos(w[2]);
    out[1] = 0.5 * w[1] * w[1];
  }
};

/// x' = v, v' = u + sin(t) v, g = x t, L = u^2 / 2 + t x^2; w = [x, v, u, t].
struct TimeVarying
{
  template <class S>
  void operator()(const S* w, S* out) const
  {
    using std::sin;
    out[0] = w[1];
    out[1] = w[2] + sin(w[3]) * w[1];
    out[2] = w[0] * w[3];
    out[3] = 0.5 * w[2] * w[2] + w[3] * w[0] * w[0];
  }
};

/// Dense matrix from triplets (duplicates summed).
Eigen::MatrixXd dense(int rows, int cols, const std::vector<int>& r, const std::vector<int>& c,
                      const std::vector<double>& v)
{
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, cols);
  for (size_t k = 0; k < v.size(); ++k)
    M(r[k], c[k]) += v[k];
  return M;
}
}  // namespace

// Time available to the dynamics: x' = u + cos(t), x(0) = 0, x(1) = 1, min int u^2 / 2, split into
// phases [0, 0.25] and [0.25, 1] (the second sees t from its start time): u = 1 - sin(1) throughout,
// J = (1 - sin 1)^2 / 2; the RK4 re-integration, given the time too, lands on x(1) = 1.
TEST(TimeDependence, ForcedIntegratorHasTheAnalyticOptimum)
{
  auto dyn = std::make_shared<AutoDiffPhaseDynamics<Forced>>(Forced(), 1, 1, 0, 0, true);
  ASSERT_TRUE(dyn->dependsOnTime());
  OcpProblem p;
  for (int k = 0; k < 2; ++k)
  {
    PhaseSpec ph;
    ph.initialize(dyn, k == 0 ? "first" : "second", 10);
    ph.duration_lower = ph.duration_upper = ph.guess_duration = k == 0 ? 0.25 : 0.75;
    p.phases.push_back(ph);
  }
  p.phases[0].initial_state_lower << 0.0;
  p.phases[0].initial_state_upper << 0.0;
  p.phases[1].final_state_lower << 1.0;
  p.phases[1].final_state_upper << 1.0;
  p.linkages.push_back(Linkage{0, {}, {}});
  const OcpSolution sol = solveOcp(p);
  ASSERT_EQ(sol.status, SolveStatus::Optimal) << sol.message;
  const double u = 1.0 - std::sin(1.0);
  EXPECT_NEAR(sol.objective, 0.5 * u * u, 1e-8);
  for (const PhaseSolution& ph : sol.phases)
    for (int j = 0; j < ph.controls.rows(); ++j)
      EXPECT_NEAR(ph.controls(j, 0), u, 1e-6) << ph.name << " point " << j;
  EXPECT_NEAR(sol.phases[1].start_time, 0.25, 1e-12);
  EXPECT_LT(sol.reintegration_error.lpNorm<Eigen::Infinity>(), 1e-8);
}

// The chain rule through t = start + tau T reaches every duration: for two time-dependent phases
// with free durations, the constraint Jacobian of all sets matches central differences of their
// values (1e-6), and the Hessian of the Lagrangian (objective factor 0.7, fixed multipliers)
// matches central differences of its gradient (1e-5), at a fixed pseudo-random point.
TEST(TimeDependence, JacobianAndHessianThroughTheDurationsMatchDifferences)
{
  auto dyn = std::make_shared<AutoDiffPhaseDynamics<TimeVarying>>(TimeVarying(), 2, 1, 0, 1, true);
  OcpProblem p;
  for (int k = 0; k < 2; ++k)
  {
    PhaseSpec ph;
    ph.initialize(dyn, "phase" + std::to_string(k), 3);
    ph.duration_lower = 0.1;
    ph.duration_upper = 5.0;
    p.phases.push_back(ph);
  }
  p.linkages.push_back(Linkage{0, {}, {}});
  const ocp::VariableLayout vars(p);
  ocp::PointEvaluations points(p, vars);
  const auto sets = ocp::makeConstraintSets(p, vars);
  const auto costs = ocp::makeCostTerms(p, vars);
  const ocp::PointHessianBlock point_hessian(vars);
  int m = 0, nnz = 0, hnnz = point_hessian.nonzeros();
  for (const auto& s : sets)
  {
    m += s->rows();
    nnz += s->jacobianNonzeros();
    hnnz += s->hessianNonzeros();
  }
  const int n = vars.num_vars;
  std::vector<double> x(n), lambda(m);
  for (int i = 0; i < n; ++i)
    x[i] = 0.5 + 0.37 * std::fmod(13.0 * i, 7.0) / 7.0;
  for (int r = 0; r < m; ++r)
    lambda[r] = -1.0 + 2.0 * std::fmod(11.0 * r, 5.0) / 5.0;
  const double obj_factor = 0.7;
  auto constraints = [&](const std::vector<double>& at, std::vector<double>& g, Eigen::MatrixXd* J) {
    EXPECT_TRUE(points.update(at.data(), true));
    const ocp::EvalContext c{p, vars, points, at.data()};
    g.assign(m, 0.0);
    std::vector<int> rows(nnz), cols(nnz);
    std::vector<double> values(nnz);
    int row = 0, k = 0;
    for (const auto& s : sets)
    {
      s->values(c, g.data() + row);
      s->jacobianStructure(rows.data() + k, cols.data() + k);
      s->jacobianValues(c, values.data() + k);
      for (int i = 0; i < s->jacobianNonzeros(); ++i)
        rows[k + i] += row;
      row += s->rows();
      k += s->jacobianNonzeros();
    }
    if (J)
      *J = dense(m, n, rows, cols, values);
  };
  auto lagrangianGradient = [&](const std::vector<double>& at) {
    std::vector<double> g;
    Eigen::MatrixXd J;
    constraints(at, g, &J);
    const ocp::EvalContext c{p, vars, points, at.data()};
    std::vector<double> grad(n, 0.0);
    for (const auto& t : costs)
      t->addGradient(c, grad.data());
    Eigen::VectorXd result = obj_factor * Eigen::Map<Eigen::VectorXd>(grad.data(), n);
    result += J.transpose() * Eigen::Map<Eigen::VectorXd>(lambda.data(), m);
    return result;
  };
  std::vector<double> g0;
  Eigen::MatrixXd J0;
  constraints(x, g0, &J0);
  const double step = 1e-6;
  for (int i = 0; i < n; ++i)
  {
    std::vector<double> xp = x, xm = x, gp, gm;
    xp[i] += step;
    xm[i] -= step;
    constraints(xp, gp, nullptr);
    constraints(xm, gm, nullptr);
    for (int r = 0; r < m; ++r)
      EXPECT_NEAR(J0(r, i), (gp[r] - gm[r]) / (2 * step), 1e-6) << "row " << r << " variable " << i;
  }
  // Hessian of the Lagrangian from the sets, as the adapter assembles it
  EXPECT_TRUE(points.update(x.data(), true));
  const ocp::EvalContext c{p, vars, points, x.data()};
  ocp::PointWeights weights(vars);
  int row = 0;
  for (const auto& s : sets)
  {
    s->addPointWeights(c, lambda.data() + row, weights);
    row += s->rows();
  }
  for (const auto& t : costs)
    t->addPointWeights(c, obj_factor, weights);
  std::vector<int> hr(hnnz), hc(hnnz);
  std::vector<double> hv(hnnz);
  point_hessian.structure(hr.data(), hc.data());
  point_hessian.values(c, weights, hv.data());
  for (int k = 0; k < hnnz; ++k)
    ASSERT_GE(hr[k], hc[k]) << "entry " << k << " is not in the lower triangle";
  Eigen::MatrixXd H = dense(n, n, hr, hc, hv);
  const Eigen::MatrixXd diagonal = H.diagonal().asDiagonal();
  H = H + H.transpose() - diagonal;
  for (int i = 0; i < n; ++i)
  {
    std::vector<double> xp = x, xm = x;
    xp[i] += step;
    xm[i] -= step;
    const Eigen::VectorXd column = (lagrangianGradient(xp) - lagrangianGradient(xm)) / (2 * step);
    for (int r = 0; r < n; ++r)
      EXPECT_NEAR(H(r, i), column(r), 1e-5) << "entry " << r << "," << i;
  }
}
