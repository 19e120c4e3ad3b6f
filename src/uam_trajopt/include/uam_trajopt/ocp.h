/// @file ocp.h
/// @brief Multiphase optimal control problem (OCP) definition and its Ipopt solve.
///
/// Each phase has states x (nx), controls u (nu), algebraic variables z (nz), a duration T
/// (fixed or free), path constraints g(x,u,z) within bounds, a Lagrange integrand L(x,u,z),
/// and dynamics dx/dt = f(x,u,z), or f(x,u,z,t) for PhaseDynamics::dependsOnTime(). Phases are joined by linkage constraints
/// (x_final of phase k = x_initial of phase k+1, per listed state), by linear event
/// constraints over the phase endpoints, durations and start/end times, and by nonlinear event
/// constraints (functions of the same endpoint quantities, differentiated exactly); the Mayer cost
/// is linear in those quantities plus nonlinear endpoint functions. Transcription: separated
/// Hermite-Simpson collocation (docs/transcription.md); the NLP is assembled from the variable,
/// constraint and cost sets of ocp_sets.h.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <uam_trajopt/jet2.h>

namespace uam_trajopt
{
/// Dynamics, path constraints and integrand of one phase, evaluated at a single collocation
/// point. The point vector is w = [x; u; z] (size nx + nu + nz), the output vector is
/// out = [f (nx); g (ng); L (1)]. Dynamics that depend on absolute time (dependsOnTime()) receive
/// w = [x; u; z; t] instead, t [s] from the start of phase 0 (numEvaluationInputs() entries).
class PhaseDynamics
{
public:
  virtual ~PhaseDynamics() = default;
  virtual int numStates() const = 0;
  virtual int numControls() const = 0;
  virtual int numAlgebraic() const { return 0; }
  virtual int numPathConstraints() const { return 0; }
  int numPointVariables() const { return numStates() + numControls() + numAlgebraic(); }
  /// True if f, g or L depend on absolute time t = phase start + tau * duration (start and
  /// duration are NLP variables, so the transcription differentiates through them). Then
  /// evaluate() and hessian() take the time as the last input.
  virtual bool dependsOnTime() const { return false; }
  /// Inputs of evaluate() and hessian(): numPointVariables(), plus 1 (the time) if dependsOnTime().
  int numEvaluationInputs() const { return numPointVariables() + (dependsOnTime() ? 1 : 0); }
  int numOutputs() const { return numStates() + numPathConstraints() + 1; }
  /// The first numIntegratedStates() states are the physical ones the re-integration check
  /// integrates; the others (e.g. actuator positions driven by rate controls, so continuous
  /// controls of the physical model) are followed from the collocated cubic during it.
  virtual int numIntegratedStates() const { return numStates(); }
  /// Largest numPointVariables() the implementation supports (AutoDiffPhaseDynamics: the Jet2
  /// capacity kJet2MaxVariables); validateProblem() rejects a phase above it.
  virtual int pointVariableCapacity() const { return std::numeric_limits<int>::max(); }

  /// Evaluate out = [f; g; L] at w. If jacobian is non-null also fill the dense
  /// numOutputs() x numEvaluationInputs() Jacobian d out / d w (row-major).
  virtual void evaluate(const double* w, double* out, double* jacobian) const = 0;

  /// True if hessian() returns exact second derivatives.
  virtual bool hasExactHessian() const { return false; }
  /// H = sum_i weights_i d^2 out_i / dw^2, dense numEvaluationInputs()^2, row-major.
  /// The default differentiates evaluate()'s analytic Jacobian by central differences.
  virtual void hessian(const double* w, const double* weights, double* H) const;

protected:
  /// hessian() by central differences of the analytic Jacobian in the point variables `columns`
  /// only; the rows and columns of the others are left 0 (for variables every output is affine in).
  void differenceHessian(const double* w, const double* weights, double* H, const std::vector<int>& columns) const;
};

/// PhaseDynamics from a functor templated on the scalar type,
/// `template <class S> void operator()(const S* w, S* out) const;`, differentiated
/// exactly (first and second order) with Jet2.
template <class Functor>
class AutoDiffPhaseDynamics;

/// Which endpoint quantity of a phase an EndpointTerm refers to.
enum class EndpointKind
{
  InitialState,
  FinalState,
  Duration,
  StartTime,  ///< [s] start of the phase from the start of phase 0 (sum of the earlier durations)
  EndTime     ///< [s] end of the phase from the start of phase 0 (start time + duration)
};

/// coefficient * (quantity of phase `phase`); for states `index` selects the component.
struct EndpointTerm
{
  int phase = 0;
  EndpointKind kind = EndpointKind::Duration;
  int index = 0;
  double coefficient = 1.0;
};

/// lower <= sum of terms <= upper (a boundary/event constraint). scale: its typical size.
struct LinearEventConstraint
{
  std::vector<EndpointTerm> terms;
  double lower = 0.0;
  double upper = 0.0;
  double scale = 1.0;
};

/// One endpoint quantity of a phase (input of an EndpointFunction); `index` selects the state
/// component for InitialState and FinalState.
struct EndpointQuantity
{
  int phase = 0;
  EndpointKind kind = EndpointKind::Duration;
  int index = 0;
};

/// A scalar function phi(q) of endpoint quantities q (nonlinear events and Mayer terms), with its
/// exact gradient and Hessian.
class EndpointFunction
{
public:
  virtual ~EndpointFunction() = default;
  virtual int numInputs() const = 0;
  /// phi(q); if gradient is non-null also d phi / dq (numInputs()).
  virtual double evaluate(const double* q, double* gradient) const = 0;
  /// d^2 phi / dq^2, dense numInputs()^2, row-major.
  virtual void hessian(const double* q, double* H) const = 0;
  /// Largest numInputs() the implementation supports (see PhaseDynamics::pointVariableCapacity).
  virtual int inputCapacity() const { return std::numeric_limits<int>::max(); }
};

/// EndpointFunction from a functor templated on the scalar type,
/// `template <class S> S operator()(const S* q) const;`, differentiated exactly with Jet2.
template <class Functor>
class AutoDiffEndpointFunction;

/// lower <= function(inputs) <= upper: a nonlinear event or boundary condition. scale: its
/// typical size.
struct NonlinearEventConstraint
{
  std::string name;  ///< for messages
  std::vector<EndpointQuantity> inputs;
  std::shared_ptr<const EndpointFunction> function;
  double lower = 0.0;
  double upper = 0.0;
  double scale = 1.0;
};

/// A nonlinear Mayer cost term: function(inputs) added to the objective.
struct NonlinearMayerTerm
{
  std::vector<EndpointQuantity> inputs;
  std::shared_ptr<const EndpointFunction> function;
};

/// x_final(phase)[states[k]] == x_initial(phase + 1)[next_states[k]] for every k; next_states
/// empty means the same indices; states empty links all states (equal state sizes).
struct Linkage
{
  int phase = 0;
  std::vector<int> states;
  std::vector<int> next_states;
  /// Index in phase + 1 of the linked state i of phase.
  int nextIndex(size_t k) const { return next_states.empty() ? (states.empty() ? static_cast<int>(k) : states[k]) : next_states[k]; }
};

/// One phase of the OCP. Vectors sized by the dynamics' dimensions; unset bounds are +-inf.
struct PhaseSpec
{
  std::string name;
  std::shared_ptr<const PhaseDynamics> dynamics;
  int intervals = 20;  ///< number of Hermite-Simpson intervals
  /// Relative interval lengths in normalized time (intervals entries, positive; normalized to sum
  /// 1). Empty: uniform. refineMesh() fills it.
  std::vector<double> interval_fractions;

  Eigen::VectorXd state_lower, state_upper;                  ///< path bounds on x
  Eigen::VectorXd initial_state_lower, initial_state_upper;  ///< bounds on x(t0)
  Eigen::VectorXd final_state_lower, final_state_upper;      ///< bounds on x(tf)
  Eigen::VectorXd control_lower, control_upper;
  Eigen::VectorXd algebraic_lower, algebraic_upper;
  Eigen::VectorXd path_lower, path_upper;  ///< bounds on g
  /// [s] bounds on the duration; both must be set (NaN = unset, rejected by validateProblem());
  /// lower == upper fixes it.
  double duration_lower = std::numeric_limits<double>::quiet_NaN();
  double duration_upper = std::numeric_limits<double>::quiet_NaN();  ///< [s]

  /// Typical magnitudes (scaling; default 1).
  Eigen::VectorXd state_scale, control_scale, algebraic_scale, path_scale;
  double duration_scale = 1.0;

  /// Initial guess: linear from guess_initial_state to guess_final_state, constant u and z,
  /// unless guess_function is set (tau in [0, 1] is normalized phase time).
  Eigen::VectorXd guess_initial_state, guess_final_state, guess_control, guess_algebraic;
  double guess_duration = 1.0;
  std::function<void(double tau, Eigen::VectorXd& x, Eigen::VectorXd& u, Eigen::VectorXd& z)> guess_function;

  /// Allocate every vector for the dynamics' sizes (bounds +-inf, scales 1, guesses 0).
  void initialize(std::shared_ptr<const PhaseDynamics> phase_dynamics, const std::string& phase_name,
                  int num_intervals);
};

/// The whole problem. Objective = lagrange_weight * sum of integrals of L + Mayer terms.
struct OcpProblem
{
  std::vector<PhaseSpec> phases;
  std::vector<Linkage> linkages;
  std::vector<LinearEventConstraint> events;
  std::vector<EndpointTerm> mayer;
  std::vector<NonlinearEventConstraint> nonlinear_events;
  std::vector<NonlinearMayerTerm> nonlinear_mayer;
  double lagrange_weight = 1.0;
  double objective_scale = 1.0;  ///< typical magnitude of the objective
  /// Largest accepted re-integration error of the solution: max over the integrated states of
  /// |OcpSolution::reintegration_error| / state_scale of the last phase (dimensionless). Infinite
  /// (the default): not checked. See OcpSolution::accurate().
  double reintegration_tolerance = std::numeric_limits<double>::infinity();
};

enum class HessianMode
{
  LimitedMemory,  ///< Ipopt's L-BFGS approximation
  Exact           ///< PhaseDynamics::hessian (exact when hasExactHessian())
};

/// Outcome of one Ipopt solve.
enum class SolveStatus
{
  Optimal,          ///< Ipopt Solve_Succeeded
  Acceptable,       ///< Ipopt Solved_To_Acceptable_Level
  Infeasible,       ///< Ipopt reports a (locally) infeasible problem
  TimeLimit,        ///< wall-time limit SolverOptions::max_cpu_time_s reached
  IterationLimit,   ///< iteration limit reached
  Failed,           ///< any other Ipopt failure
  InvalidProblem    ///< the problem definition is inconsistent (message says why)
};
const char* toString(SolveStatus status);

struct OcpSolution;

/// How a solution on a coarser mesh starts a solve on the refined one (SolverOptions).
enum class CoarserMeshStart
{
  /// Interpolated primal values, bound multipliers mu/slack, mu_init 1e-6, bounds pushed 1e-9.
  Primal,
  /// Primal values and multipliers carried to the refined mesh (per point scaled by quadrature
  /// weight, Hermite-defect multipliers by interval length), Ipopt warm_start_init_point.
  PrimalDual
};

struct SolverOptions
{
  /// Exact: PhaseDynamics::hessian (Jet2 second derivatives for AutoDiffPhaseDynamics, central
  /// differences of the analytic Jacobian otherwise).
  HessianMode hessian = HessianMode::Exact;
  double tolerance = 1e-7;
  double acceptable_tolerance = 1e-5;
  int max_iterations = 3000;
  /// Limit on the wall time of one solve [s] (> 0), from solveOcp's start; checked once per Ipopt
  /// iteration, so a solve ends within one iteration after it (status TimeLimit). Never hang.
  double max_cpu_time_s = 20.0;
  /// Stop (status Failed) after this many consecutive iterations in Ipopt's feasibility
  /// restoration phase; 0 = no limit. Infeasible early-RTA requests used to wander there for
  /// thousands of iterations (EHang fixed pitch, CONOP 1 at 23 min: 8 s).
  int max_restoration_iterations = 200;
  /// Stop (status Failed) after this many iterations in the restoration phase in all, in a row or
  /// not; 0 = no limit. For tentative solves of requests that may be infeasible (the planner).
  int max_total_restoration_iterations = 0;
  int print_level = 0;
  /// KKT linear solver: "multifrontal" (MultifrontalLdl through Ipopt's MA27 interface,
  /// ipopt_linear_solver.h; 2-8x faster factorizations than MUMPS here) or "mumps".
  std::string linear_solver = "multifrontal";  ///< see knownLinearSolver()
  std::string mu_strategy = "adaptive";  ///< Ipopt mu_strategy (adaptive | monotone)
  /// Previous solution used as a warm start. Same structure: primal and dual values are
  /// reused (Ipopt warm_start_init_point); otherwise it is interpolated as initial guess.
  const OcpSolution* warm_start = nullptr;
  /// warm_start solves this problem on a coarser mesh (refineMesh): it starts Ipopt near the
  /// optimum (coarser_mesh_start) rather than as a mere initial guess to re-centre; a refined
  /// re-solve then takes tens of iterations instead of hundreds.
  bool warm_start_from_coarser_mesh = false;
  CoarserMeshStart coarser_mesh_start = CoarserMeshStart::PrimalDual;
  /// Re-integration check fineness: RK4 steps per collocation interval. On the EHang grid (15 s intervals) 10
  /// steps give the arrival errors of 40 steps within 1 cm; what the check measures is the collocation's error.
  int rk4_steps_per_interval = 10;
  /// Run the RK4 re-integration check after the solve (PhaseSolution::reintegrated_final_state,
  /// reintegrated_cost, interval_errors). Off for a solve whose only use is a number (a duration, an
  /// earliest time, a warm start); it runs regardless when OcpProblem::reintegration_tolerance is finite.
  bool reintegrate = true;
  /// Ipopt derivative_test ("none", "first-order", "second-order"; output at print_level >= 4).
  std::string derivative_test = "none";
  /// Further Ipopt options as (name, value) text pairs; numbers are recognised and set as numeric
  /// / integer options (e.g. {"mumps_mem_percent", "4000"}).
  std::vector<std::pair<std::string, std::string>> ipopt_options;
};

/// Solution of one phase, sampled at all collocation points (nodes and midpoints).
struct PhaseSolution
{
  std::string name;
  double start_time = 0.0;  ///< [s] from the start of phase 0
  double duration = 0.0;    ///< [s]
  double lagrange_cost = 0.0;
  std::vector<double> time;  ///< [s] from the start of phase 0, per point
  Eigen::MatrixXd states, controls, algebraic, path;  ///< rows = points
  /// Re-integration: RK4 from the previous phase's re-integrated end with interpolated controls.
  Eigen::VectorXd reintegrated_final_state;
  double reintegrated_cost = 0.0;  ///< integral of L along the RK4 trajectory
  std::vector<double> node_tau;  ///< normalized times of the interval ends (0 ... 1; intervals + 1)
  /// RK4 of each interval alone from its collocated start with the interpolated controls, against
  /// its collocated end: max over the states of |difference| / state_scale (local error).
  std::vector<double> interval_errors;
  /// Normalized interval lengths (differences of node_tau; sum 1).
  std::vector<double> intervalLengths() const;
  /// Interval containing normalized time tau (clamped to [0, 1]); s: position in it, in [0, 1].
  int intervalAt(double tau, double& s) const;
  /// Interpolated state at normalized time tau in [0, 1] (Hermite-Simpson cubic).
  Eigen::VectorXd stateAt(double tau) const;
  /// Interpolated controls at tau (quadratic per interval).
  Eigen::VectorXd controlAt(double tau) const;
  Eigen::VectorXd algebraicAt(double tau) const;
  Eigen::MatrixXd derivatives;  ///< f at every point
};

struct OcpSolution
{
  SolveStatus status = SolveStatus::Failed;
  std::string message;  ///< Ipopt's status text or the reason for InvalidProblem
  int ipopt_status = 0;
  double objective = 0.0;
  int iterations = 0;
  double solve_time_s = 0.0;
  /// stopped by SolverOptions::max_restoration_iterations or max_total_restoration_iterations
  bool stopped_in_restoration = false;
  double max_defect = 0.0;              ///< largest scaled collocation defect
  double max_constraint_violation = 0.0;  ///< largest unscaled constraint violation
  std::vector<PhaseSolution> phases;
  /// reintegrated_final_state - collocated final state of the last phase.
  Eigen::VectorXd reintegration_error;
  /// max over the integrated states of |reintegration_error| / state_scale (dimensionless).
  double scaled_reintegration_error = 0.0;
  /// scaled_reintegration_error <= OcpProblem::reintegration_tolerance (true when not checked).
  bool reintegration_within_tolerance = true;
  /// Why the solution is not accurate (empty when it is).
  std::string accuracy_message;

  // Raw NLP iterate (for warm starts).
  std::vector<int> structure;  ///< intervals and sizes per phase; equal structure => direct warm start
  std::vector<double> primal, bound_multipliers_lower, bound_multipliers_upper, constraint_multipliers;

  bool ok() const { return status == SolveStatus::Optimal || status == SolveStatus::Acceptable; }
  /// ok() and the re-integration error within OcpProblem::reintegration_tolerance.
  bool accurate() const { return ok() && reintegration_within_tolerance; }
};

/// True for a name SolverOptions::linear_solver accepts: "multifrontal" or "mumps".
bool knownLinearSolver(const std::string& name);

/// Validate, transcribe and solve. Never throws on solver failure (status says).
OcpSolution solveOcp(const OcpProblem& problem, const SolverOptions& options = SolverOptions());

/// Mesh refinement by local error (Betts, Practical Methods for Optimal Control, sec. 4.7): the
/// problem again with every interval whose interval_errors entry is at least split_fraction times
/// the largest one (over all phases) cut into `pieces` equal intervals. `solution` is a solve of
/// `problem`; the result can be solved with it as warm start (interpolated initial guess).
/// Phases of `problem` with as many intervals as the same phase of `solution` take its interval
/// lengths (a warm start on a refined mesh keeps the structure, so Ipopt's primal-dual warm
/// start applies).
void inheritMesh(OcpProblem& problem, const OcpSolution& solution);

OcpProblem refineMesh(const OcpProblem& problem, const OcpSolution& solution, double split_fraction,
                      int pieces = 2);

/// Check the problem's dimensions; returns an empty string when consistent.
std::string validateProblem(const OcpProblem& problem);

// --------------------------------------------------------------------------------------
template <class Functor>
class AutoDiffEndpointFunction : public EndpointFunction
{
public:
  AutoDiffEndpointFunction(Functor functor, int num_inputs) : functor_(std::move(functor)), n_(num_inputs) {}
  int numInputs() const override { return n_; }
  int inputCapacity() const override { return kJet2MaxVariables; }
  const Functor& functor() const { return functor_; }
  double evaluate(const double* q, double* gradient) const override;
  void hessian(const double* q, double* H) const override;

private:
  Functor functor_;
  int n_;
};

template <class Functor>
class AutoDiffPhaseDynamics : public PhaseDynamics
{
public:
  /// depends_on_time: the functor reads the time w[nx + nu + nz] (PhaseDynamics::dependsOnTime()).
  AutoDiffPhaseDynamics(Functor functor, int nx, int nu, int nz, int ng, bool depends_on_time = false)
    : functor_(std::move(functor)), nx_(nx), nu_(nu), nz_(nz), ng_(ng), depends_on_time_(depends_on_time)
  {
  }
  bool dependsOnTime() const override { return depends_on_time_; }
  int numStates() const override { return nx_; }
  int numControls() const override { return nu_; }
  int numAlgebraic() const override { return nz_; }
  int numPathConstraints() const override { return ng_; }
  bool hasExactHessian() const override { return true; }
  int pointVariableCapacity() const override { return kJet2MaxVariables - (depends_on_time_ ? 1 : 0); }
  const Functor& functor() const { return functor_; }

  void evaluate(const double* w, double* out, double* jacobian) const override;
  void hessian(const double* w, const double* weights, double* H) const override;

private:
  Functor functor_;
  int nx_, nu_, nz_, ng_;
  bool depends_on_time_;
};

}  // namespace uam_trajopt

namespace uam_trajopt
{
template <class Functor>
void AutoDiffPhaseDynamics<Functor>::evaluate(const double* w, double* out, double* jacobian) const
{
  if (!jacobian)
  {
    functor_(w, out);
    return;
  }
  const int n = numEvaluationInputs();
  const int m = numOutputs();
  std::vector<Jet2> wj(n), oj(m);
  for (int i = 0; i < n; ++i)
    wj[i] = Jet2::variable(w[i], i, n);
  functor_(wj.data(), oj.data());
  for (int r = 0; r < m; ++r)
  {
    out[r] = oj[r].v;
    for (int c = 0; c < n; ++c)
      jacobian[r * n + c] = oj[r].g.size() ? oj[r].g(c) : 0.0;
  }
}

template <class Functor>
void AutoDiffPhaseDynamics<Functor>::hessian(const double* w, const double* weights, double* H) const
{
  const int n = numEvaluationInputs();
  const int m = numOutputs();
  std::vector<Jet2> wj(n), oj(m);
  for (int i = 0; i < n; ++i)
    wj[i] = Jet2::variable(w[i], i, n);
  functor_(wj.data(), oj.data());
  for (int k = 0; k < n * n; ++k)
    H[k] = 0.0;
  for (int r = 0; r < m; ++r)
  {
    if (weights[r] == 0.0 || oj[r].H.size() == 0)
      continue;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        H[i * n + j] += weights[r] * oj[r].H(i, j);
  }
}

template <class Functor>
double AutoDiffEndpointFunction<Functor>::evaluate(const double* q, double* gradient) const
{
  if (!gradient)
    return jet2Value(functor_(q));
  Jet2 qj[kJet2MaxVariables];
  for (int i = 0; i < n_; ++i)
    qj[i] = Jet2::variable(q[i], i, n_);
  const Jet2 phi = functor_(static_cast<const Jet2*>(qj));
  for (int i = 0; i < n_; ++i)
    gradient[i] = phi.g.size() ? phi.g(i) : 0.0;
  return phi.v;
}

template <class Functor>
void AutoDiffEndpointFunction<Functor>::hessian(const double* q, double* H) const
{
  Jet2 qj[kJet2MaxVariables];
  for (int i = 0; i < n_; ++i)
    qj[i] = Jet2::variable(q[i], i, n_);
  const Jet2 phi = functor_(static_cast<const Jet2*>(qj));
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j)
      H[i * n_ + j] = phi.H.size() ? phi.H(i, j) : 0.0;
}

}  // namespace uam_trajopt
