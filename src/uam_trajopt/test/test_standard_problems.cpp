// The OCP core on the standard problems (docs/transcription.md), with derived optimal values.
#include <gtest/gtest.h>
#include <uam_trajopt/ipopt_linear_solver.h>
#include <uam_trajopt/standard_problems.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

namespace
{
using namespace uam_trajopt;

/// Largest |a - b| over the collocated states of all phases (same mesh).
double stateDistance(const OcpSolution& a, const OcpSolution& b)
{
  EXPECT_EQ(a.phases.size(), b.phases.size());
  double d = 0.0;
  for (size_t p = 0; p < a.phases.size() && p < b.phases.size(); ++p)
  {
    EXPECT_EQ(a.phases[p].states.rows(), b.phases[p].states.rows());
    if (a.phases[p].states.rows() == b.phases[p].states.rows())
      d = std::max(d, (a.phases[p].states - b.phases[p].states).lpNorm<Eigen::Infinity>());
  }
  return d;
}

OcpSolution solveStandard(const std::string& name, int intervals, HessianMode hessian, StandardProblem* out = nullptr)
{
  StandardProblem sp;
  std::string error;
  EXPECT_TRUE(makeStandardProblem(name, intervals, sp, error)) << error;
  SolverOptions options;
  options.hessian = hessian;
  OcpSolution sol = solveOcp(sp.problem, options);
  if (out)
    *out = sp;
  return sol;
}

// min int u^2/2, x'' = u, (0,0) -> (1,0), t_f = 1: u = 6 - 12 t, J = 6. Hermite-Simpson
// represents the cubic x(t) exactly, so only the solver tolerance remains.
TEST(StandardProblems, DoubleIntegratorMinimumEnergyIsSix)
{
  for (HessianMode mode : {HessianMode::Exact, HessianMode::LimitedMemory})
  {
    const OcpSolution sol = solveStandard("double_integrator", 20, mode);
    ASSERT_EQ(sol.status, SolveStatus::Optimal) << sol.message;
    EXPECT_NEAR(sol.objective, 6.0, 1e-6);
    // control is u = 6 - 12 t at every collocation point
    const PhaseSolution& ph = sol.phases[0];
    for (int j = 0; j < ph.controls.rows(); ++j)
      EXPECT_NEAR(ph.controls(j, 0), 6.0 - 12.0 * ph.time[j], 1e-4) << "point " << j;
    // RK4 re-integration of the optimal control lands on (1, 0)
    EXPECT_LT(sol.reintegration_error.lpNorm<Eigen::Infinity>(), 1e-6);
    EXPECT_NEAR(ph.reintegrated_cost, 6.0, 1e-6);
  }
}

// Bryson-Denham, l = 1/9: J = 4 / (9 l) = 4. The 30-interval mesh has nodes at the arc
// junctions t = 3l = 1/3 and 1 - 3l = 2/3; the tolerance covers the solver tolerance.
TEST(StandardProblems, BrysonDenhamIsFour)
{
  const OcpSolution sol = solveStandard("bryson_denham", 30, HessianMode::Exact);
  ASSERT_EQ(sol.status, SolveStatus::Optimal) << sol.message;
  EXPECT_NEAR(sol.objective, 4.0, 4e-4);  // 0.01 %
  double xmax = -1.0;
  for (int j = 0; j < sol.phases[0].states.rows(); ++j)
    xmax = std::max(xmax, sol.phases[0].states(j, 0));
  EXPECT_LE(xmax, 1.0 / 9.0 + 1e-8);
}

TEST(StandardProblems, BrachistochroneMatchesCycloid)
{
  const double expected = brachistochroneCycloidTime(10.0, 5.0, 9.80665);
  StandardProblem sp;
  const OcpSolution sol = solveStandard("brachistochrone", 30, HessianMode::Exact, &sp);
  ASSERT_EQ(sol.status, SolveStatus::Optimal) << sol.message;
  EXPECT_NEAR(sp.value(sol), expected, 1e-4 * expected);  // 0.01 %
  // energy conservation v^2 / 2 = g (10 - y) at the end
  const PhaseSolution& ph = sol.phases[0];
  const int last = ph.states.rows() - 1;
  EXPECT_NEAR(ph.states(last, 2), std::sqrt(2.0 * 9.80665 * 5.0), 1e-4);
}

// COPS reports h(t_f) = 1.01283 for the normalized Goddard rocket (Dolan, More, Munson,
// "Benchmarking optimization software with COPS 3.0", ANL/MCS-TM-273, 2004).
TEST(StandardProblems, GoddardRocketReachesCopsAltitude)
{
  for (HessianMode mode : {HessianMode::Exact, HessianMode::LimitedMemory})
  {
    StandardProblem sp;
    const OcpSolution sol = solveStandard("goddard", 50, mode, &sp);
    ASSERT_TRUE(sol.ok()) << sol.message;
    EXPECT_NEAR(sp.value(sol), 1.01283, 2e-4);
    EXPECT_NEAR(sol.phases[0].states(sol.phases[0].states.rows() - 1, 2), 0.6, 1e-8);
  }
}

// The hang glider (Betts, Practical Methods for Optimal Control, 2nd ed.; COPS 3.0), unscaled (SI
// units, every scale 1), solves with the default SolverOptions (exact Hessian): x(t_f) = 1248.03 m
// (Betts: 1248.031026) within 0.1 % on 100 intervals (1248.85 m).
TEST(StandardProblems, UnscaledHangGliderSolvesWithTheDefaultOptions)
{
  ASSERT_EQ(SolverOptions().hessian, HessianMode::Exact);
  StandardProblem sp;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("hang_glider", 100, sp, error)) << error;
  const OcpSolution sol = solveOcp(sp.problem);
  ASSERT_EQ(sol.status, SolveStatus::Optimal) << sol.message;
  EXPECT_NEAR(sp.value(sol), 1248.03, 1.25);
  const PhaseSolution& ph = sol.phases[0];
  EXPECT_NEAR(ph.states(ph.states.rows() - 1, 1), 900.0, 1e-6);
}

// A warm start from the problem's own solution stays at that optimum (the iteration budget, <= 5, is
// measured by uam_ocp_benchmark --warm-start-checks).
TEST(StandardProblems, WarmStartFromOwnSolutionStaysAtTheOptimum)
{
  StandardProblem sp;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("brachistochrone", 30, sp, error));
  SolverOptions options;
  options.hessian = HessianMode::Exact;
  const OcpSolution cold = solveOcp(sp.problem, options);
  ASSERT_EQ(cold.status, SolveStatus::Optimal);
  options.warm_start = &cold;
  const OcpSolution warm = solveOcp(sp.problem, options);
  ASSERT_EQ(warm.status, SolveStatus::Optimal);
  EXPECT_NEAR(warm.objective, cold.objective, 1e-7);
  EXPECT_EQ(warm.structure, cold.structure);
  EXPECT_LT(stateDistance(warm, cold), 1e-5);
}

TEST(StandardProblems, InterpolatedWarmStartOnFinerMesh)
{
  StandardProblem coarse, fine;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("brachistochrone", 10, coarse, error));
  ASSERT_TRUE(makeStandardProblem("brachistochrone", 40, fine, error));
  SolverOptions options;
  options.hessian = HessianMode::Exact;
  const OcpSolution c = solveOcp(coarse.problem, options);
  ASSERT_EQ(c.status, SolveStatus::Optimal);
  const OcpSolution f_cold = solveOcp(fine.problem, options);
  options.warm_start = &c;
  const OcpSolution f_warm = solveOcp(fine.problem, options);
  ASSERT_EQ(f_warm.status, SolveStatus::Optimal);
  EXPECT_NEAR(f_warm.objective, f_cold.objective, 1e-7);
  EXPECT_LT(stateDistance(f_warm, f_cold), 1e-4);
}

// A graded mesh (interval lengths growing 1:2:...:20) changes nothing that Hermite-Simpson
// represents exactly: J = 6, the cubic x(t) = 3 t^2 - 2 t^3 between the nodes, u = 6 - 12 t.
TEST(NonUniformMesh, DoubleIntegratorStaysExact)
{
  StandardProblem sp;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("double_integrator", 20, sp, error));
  for (int k = 0; k < 20; ++k)
    sp.problem.phases[0].interval_fractions.push_back(1.0 + k);
  SolverOptions options;
  options.hessian = HessianMode::Exact;
  const OcpSolution sol = solveOcp(sp.problem, options);
  ASSERT_EQ(sol.status, SolveStatus::Optimal) << sol.message;
  EXPECT_NEAR(sol.objective, 6.0, 1e-6);
  const PhaseSolution& ph = sol.phases[0];
  ASSERT_EQ(ph.node_tau.size(), 21u);
  EXPECT_NEAR(ph.node_tau[1], 1.0 / 210.0, 1e-12);  // 1 / (1 + 2 + ... + 20)
  for (double t : {0.001, 0.05, 0.33, 0.5, 0.77, 0.999})
  {
    EXPECT_NEAR(ph.stateAt(t)(0), 3 * t * t - 2 * t * t * t, 1e-6) << "t " << t;
    EXPECT_NEAR(ph.controlAt(t)(0), 6.0 - 12.0 * t, 1e-4) << "t " << t;
  }
  EXPECT_LT(sol.reintegration_error.lpNorm<Eigen::Infinity>(), 1e-6);
  for (double e : ph.interval_errors)
    EXPECT_LT(e, 1e-8);
}

// Equal interval_fractions are the uniform mesh: same structure, so a solution of one warm-starts
// the other directly (primal and dual values).
TEST(NonUniformMesh, EqualFractionsAreTheUniformMesh)
{
  StandardProblem explicit_uniform;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("brachistochrone", 8, explicit_uniform, error));
  explicit_uniform.problem.phases[0].interval_fractions.assign(8, 2.5);
  const OcpSolution a = solveStandard("brachistochrone", 8, HessianMode::Exact);
  ASSERT_EQ(a.status, SolveStatus::Optimal) << a.message;
  SolverOptions options;
  options.hessian = HessianMode::Exact;
  options.warm_start = &a;
  const OcpSolution b = solveOcp(explicit_uniform.problem, options);
  ASSERT_EQ(b.status, SolveStatus::Optimal) << b.message;
  EXPECT_EQ(a.structure, b.structure);
  EXPECT_NEAR(b.objective, a.objective, 1e-9);
  EXPECT_LT(stateDistance(a, b), 1e-6);
}

// The double integrator with |u| <= 1 cannot cover x = 1 in 1 s from rest to rest (at most 0.25):
// Ipopt goes into feasibility restoration, and max_restoration_iterations (in a row) or
// max_total_restoration_iterations (in all) stops it there.
TEST(StandardProblems, RestorationLimitStopsAnInfeasibleSolve)
{
  StandardProblem sp;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("double_integrator", 10, sp, error));
  sp.problem.phases[0].control_lower.setConstant(-1.0);
  sp.problem.phases[0].control_upper.setConstant(1.0);
  SolverOptions options;
  options.hessian = HessianMode::Exact;
  options.max_restoration_iterations = 3;
  const OcpSolution sol = solveOcp(sp.problem, options);
  EXPECT_FALSE(sol.ok());
  EXPECT_TRUE(sol.stopped_in_restoration) << sol.message;
  EXPECT_NE(sol.message.find("restoration"), std::string::npos) << sol.message;
  // the budget in all (the planner's tentative solves) stops it too, without the one in a row
  options.max_restoration_iterations = 0;
  options.max_total_restoration_iterations = 3;
  const OcpSolution total = solveOcp(sp.problem, options);
  EXPECT_FALSE(total.ok());
  EXPECT_TRUE(total.stopped_in_restoration) << total.message;
  EXPECT_NE(total.message.find("3 in all"), std::string::npos) << total.message;
}

TEST(NonUniformMesh, BadIntervalFractionsAreRejected)
{
  StandardProblem sp;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("double_integrator", 4, sp, error));
  sp.problem.phases[0].interval_fractions = {1.0, 1.0, 1.0};
  OcpSolution sol = solveOcp(sp.problem);
  EXPECT_EQ(sol.status, SolveStatus::InvalidProblem);
  EXPECT_NE(sol.message.find("interval_fractions"), std::string::npos) << sol.message;
  sp.problem.phases[0].interval_fractions = {1.0, 0.0, 1.0, 1.0};
  sol = solveOcp(sp.problem);
  EXPECT_EQ(sol.status, SolveStatus::InvalidProblem);
}

// Goddard's rocket on 12 intervals: its local errors sit at the switches of the singular arc.
// refineMesh halves the intervals with at least half the largest local error (and only those);
// the refined problem, started from the coarse solution (primal values alone, or with the
// multipliers carried over, the default), reaches the optimum of a cold solve of it and has a
// smaller largest local error. The iterations this saves are measured by
// `uam_ocp_benchmark --warm-start-checks` (benchmarks/trajopt_standard.sh).
TEST(NonUniformMesh, RefineMeshHalvesTheWorstIntervalsAndResolvesWarm)
{
  StandardProblem sp;
  const OcpSolution coarse = solveStandard("goddard", 12, HessianMode::Exact, &sp);
  ASSERT_TRUE(coarse.ok()) << coarse.message;
  SolverOptions options;
  options.hessian = HessianMode::Exact;
  const std::vector<double>& errors = coarse.phases[0].interval_errors;
  ASSERT_EQ(errors.size(), 12u);
  const double largest = *std::max_element(errors.begin(), errors.end());
  const int split = static_cast<int>(std::count_if(errors.begin(), errors.end(), [&](double e) { return e >= 0.5 * largest; }));
  ASSERT_GT(split, 0);
  ASSERT_LT(split, 12);
  const OcpProblem refined = refineMesh(sp.problem, coarse, 0.5);
  ASSERT_EQ(refined.phases[0].intervals, 12 + split);
  double total = 0.0;
  for (double f : refined.phases[0].interval_fractions)
    total += f;
  EXPECT_NEAR(total, 1.0, 1e-12);

  const OcpSolution refined_cold = solveOcp(refined, options);
  ASSERT_TRUE(refined_cold.ok()) << refined_cold.message;
  options.warm_start = &coarse;
  options.warm_start_from_coarser_mesh = true;
  options.coarser_mesh_start = CoarserMeshStart::Primal;
  const OcpSolution primal_start = solveOcp(refined, options);
  ASSERT_TRUE(primal_start.ok()) << primal_start.message;
  EXPECT_NEAR(primal_start.objective, refined_cold.objective, 1e-6);
  options.coarser_mesh_start = CoarserMeshStart::PrimalDual;  // the default
  const OcpSolution refined_warm = solveOcp(refined, options);
  ASSERT_TRUE(refined_warm.ok()) << refined_warm.message;
  EXPECT_NEAR(refined_warm.objective, refined_cold.objective, 1e-6);
  const std::vector<double>& e2 = refined_warm.phases[0].interval_errors;
  EXPECT_LT(*std::max_element(e2.begin(), e2.end()), largest);

  // the refined solution warm-starts the refined problem directly (inheritMesh keeps the lengths)
  StandardProblem again;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("goddard", 12 + split, again, error));
  inheritMesh(again.problem, refined_warm);
  options.warm_start = &refined_warm;
  options.warm_start_from_coarser_mesh = false;
  const OcpSolution direct = solveOcp(again.problem, options);
  ASSERT_TRUE(direct.ok()) << direct.message;
  EXPECT_EQ(direct.structure, refined_warm.structure);
  EXPECT_NEAR(direct.objective, refined_warm.objective, 1e-7);
}

TEST(StandardProblems, InvalidProblemIsReportedNotCrashed)
{
  StandardProblem sp;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("double_integrator", 5, sp, error));
  sp.problem.phases[0].state_scale.resize(1);
  const OcpSolution sol = solveOcp(sp.problem);
  EXPECT_EQ(sol.status, SolveStatus::InvalidProblem);
  EXPECT_NE(sol.message.find("state_scale"), std::string::npos) << sol.message;
  EXPECT_FALSE(makeStandardProblem("no_such_problem", 5, sp, error));
  EXPECT_FALSE(makeStandardProblem("goddard", 0, sp, error));
}

TEST(StandardProblems, CpuTimeLimitStopsTheSolve)
{
  StandardProblem sp;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("goddard", 200, sp, error));
  SolverOptions options;
  options.max_cpu_time_s = 1e-3;
  const OcpSolution sol = solveOcp(sp.problem, options);
  EXPECT_EQ(sol.status, SolveStatus::TimeLimit) << sol.message;
  EXPECT_NE(sol.message.find("max_cpu_time_s"), std::string::npos) << sol.message;
}

/// The dynamics of another phase, with an action run before every evaluation (the solve's
/// surroundings as a test needs them).
class DecoratedDynamics : public PhaseDynamics
{
public:
  DecoratedDynamics(std::shared_ptr<const PhaseDynamics> inner, std::function<void()> before_evaluation)
    : inner_(std::move(inner)), before_evaluation_(std::move(before_evaluation))
  {
  }
  int numStates() const override { return inner_->numStates(); }
  int numControls() const override { return inner_->numControls(); }
  int numAlgebraic() const override { return inner_->numAlgebraic(); }
  int numPathConstraints() const override { return inner_->numPathConstraints(); }
  int numIntegratedStates() const override { return inner_->numIntegratedStates(); }
  void evaluate(const double* w, double* out, double* jacobian) const override
  {
    before_evaluation_();
    inner_->evaluate(w, out, jacobian);
  }
  bool hasExactHessian() const override { return inner_->hasExactHessian(); }
  void hessian(const double* w, const double* weights, double* H) const override { inner_->hessian(w, weights, H); }

private:
  std::shared_ptr<const PhaseDynamics> inner_;
  std::function<void()> before_evaluation_;
};

StandardProblem decoratedStandard(const std::string& name, int intervals, std::function<void()> before_evaluation)
{
  StandardProblem sp;
  std::string error;
  EXPECT_TRUE(makeStandardProblem(name, intervals, sp, error)) << error;
  for (PhaseSpec& phase : sp.problem.phases)
    phase.dynamics = std::make_shared<DecoratedDynamics>(phase.dynamics, before_evaluation);
  return sp;
}

// max_cpu_time_s limits the wall time of a solve. Dynamics that wait 2 ms in each of their first 41
// point evaluations (the initial point: 82 ms) use almost no CPU time, yet the 50 ms limit has
// passed before Ipopt's first iteration ends: the solve stops there with TIME_LIMIT. Without the
// waits the same problem is solved in one iteration (DoubleIntegratorMinimumEnergyIsSix).
TEST(StandardProblems, TimeLimitIsTheWallTimeOfTheSolve)
{
  auto evaluations = std::make_shared<int>(0);
  const StandardProblem sp = decoratedStandard("double_integrator", 20, [evaluations] {
    if ((*evaluations)++ < 41)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
  });
  SolverOptions options;
  options.hessian = HessianMode::Exact;
  options.max_cpu_time_s = 0.05;
  const OcpSolution sol = solveOcp(sp.problem, options);
  EXPECT_EQ(sol.status, SolveStatus::TimeLimit) << sol.message;
  EXPECT_NE(sol.message.find("max_cpu_time_s"), std::string::npos) << sol.message;
}

TEST(StandardProblems, NonPositiveTimeLimitIsInvalid)
{
  StandardProblem sp;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("double_integrator", 5, sp, error)) << error;
  for (double limit : {0.0, -1.0, std::nan("")})
  {
    SolverOptions options;
    options.max_cpu_time_s = limit;
    const OcpSolution sol = solveOcp(sp.problem, options);
    EXPECT_EQ(sol.status, SolveStatus::InvalidProblem) << limit;
    EXPECT_NE(sol.message.find("max_cpu_time_s"), std::string::npos) << sol.message;
  }
}

// The MA27 interface keeps its factorizations in a per-thread registry and finds them again by
// the handle it wrote into Ipopt's work arrays. Releasing the registry while the solve runs (before
// every point evaluation, so before every factorization after the first; Goddard's problem takes
// tens of iterations) loses the handle: the solve ends with status Failed and the interface's
// message, never with a skipped KKT solve.
TEST(MultifrontalLdlInterface, LostFactorizationHandleEndsTheSolveWithAMessage)
{
  const StandardProblem sp = decoratedStandard("goddard", 50, [] { releaseMultifrontalLdlFactors(); });
  SolverOptions options;
  options.hessian = HessianMode::Exact;
  options.linear_solver = "multifrontal";
  const OcpSolution sol = solveOcp(sp.problem, options);
  EXPECT_EQ(sol.status, SolveStatus::Failed) << sol.message;
  EXPECT_NE(sol.message.find("MultifrontalLdl MA27 interface"), std::string::npos) << sol.message;
  EXPECT_NE(sol.message.find("not registered in this thread"), std::string::npos) << sol.message;
  EXPECT_EQ(takeMultifrontalLdlFailure(), "") << "the failure belongs to that solve only";

  // the next solve in this thread is not affected
  const OcpSolution next = solveStandard("double_integrator", 20, HessianMode::Exact);
  ASSERT_EQ(next.status, SolveStatus::Optimal) << next.message;
  EXPECT_NEAR(next.objective, 6.0, 1e-6);
}
}  // namespace

// SolverOptions::reintegrate = false skips the RK4 check (no interval errors, no re-integrated cost) and
// changes nothing of the solve; a finite OcpProblem::reintegration_tolerance runs the check regardless.
TEST(StandardProblems, ReintegrationCheckCanBeSkippedUnlessAToleranceAsksForIt)
{
  StandardProblem sp;
  std::string error;
  ASSERT_TRUE(makeStandardProblem("brachistochrone", 20, sp, error)) << error;
  ASSERT_FALSE(std::isfinite(sp.problem.reintegration_tolerance));
  const OcpSolution checked = solveOcp(sp.problem, SolverOptions());
  SolverOptions skip;
  skip.reintegrate = false;
  const OcpSolution skipped = solveOcp(sp.problem, skip);
  ASSERT_TRUE(checked.ok()) << checked.message;
  ASSERT_TRUE(skipped.ok()) << skipped.message;
  EXPECT_EQ(skipped.iterations, checked.iterations);
  EXPECT_DOUBLE_EQ(skipped.objective, checked.objective);
  EXPECT_EQ(stateDistance(skipped, checked), 0.0);
  EXPECT_FALSE(checked.phases[0].interval_errors.empty());
  EXPECT_TRUE(skipped.phases[0].interval_errors.empty());
  EXPECT_EQ(skipped.phases[0].reintegrated_cost, 0.0);

  sp.problem.reintegration_tolerance = 1e-3;
  const OcpSolution toleranced = solveOcp(sp.problem, skip);
  ASSERT_TRUE(toleranced.ok()) << toleranced.message;
  EXPECT_EQ(toleranced.phases[0].interval_errors.size(), checked.phases[0].interval_errors.size());
  EXPECT_EQ(toleranced.accurate(), toleranced.scaled_reintegration_error <= 1e-3);
}
