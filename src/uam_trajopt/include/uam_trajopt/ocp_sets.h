/// @file ocp_sets.h
/// @brief The transcribed OCP as composable sets (the ifopt / towr composition): variable sets,
/// constraint sets and cost terms, each owning its bounds, scaling, Jacobian block and Hessian
/// contribution. OcpNlp (src/ocp/ipopt_adapter.cpp) iterates over them; users include ocp.h only.
///
/// Variables (VariableLayout): per phase the point vectors w_j = [x; u; z] at the 2 N + 1
/// collocation points (nodes and midpoints) and the duration T. Constraint sets, in row order: per
/// phase the Hermite-Simpson defects and the path constraints; then the linkages, the linear events
/// and the nonlinear events. Cost terms: per phase the Lagrange quadrature; the linear Mayer terms;
/// the nonlinear Mayer terms.
///
/// Hessian of the Lagrangian: sets that depend on the point outputs [f; g; L] add output weights to
/// one shared PointHessianBlock (one PhaseDynamics::hessian call per point, whatever the number of
/// sets), sets of endpoint functions own a dense block over their variables.
#pragma once

#include <uam_trajopt/ocp.h>

#include <algorithm>
#include <memory>
#include <utility>
#include <vector>

namespace uam_trajopt
{
namespace ocp
{
/// An infinite bound as Ipopt takes it: |v| clamped to 1e20, Ipopt's default nlp_{lower,upper}_bound_inf.
inline double clampInf(double v)
{
  constexpr double kIpoptInf = 1e20;
  return std::max(-kIpoptInf, std::min(kIpoptInf, v));
}

/// Index bookkeeping of one transcribed phase.
struct PhaseLayout
{
  int nx = 0, nu = 0, nz = 0, ng = 0, nw = 0, nout = 0;
  int ne = 0;            ///< evaluation inputs per point: nw, plus the time if the dynamics depend on it
  bool timed = false;    ///< PhaseDynamics::dependsOnTime()
  /// Duration variables the time of this phase's points depends on (phases 0 ... this one):
  /// t_j = sum of the earlier durations + tau_j T.
  std::vector<int> time_durations;
  /// d t_j / d time_durations[q]: 1 for earlier phases, tau_j for this one.
  double timeDerivative(size_t q, int j) const { return q + 1 < time_durations.size() ? 1.0 : point_tau[j]; }
  int intervals = 0, points = 0;
  int var_offset = 0;               ///< first point variable
  int duration_index = 0;           ///< duration variable
  std::vector<double> dtau;         ///< normalized interval lengths (sum 1)
  std::vector<double> point_tau;    ///< normalized time of every point
  std::vector<double> quadrature;   ///< Simpson weight of every point in normalized time
  int pointVar(int j) const { return var_offset + j * nw; }
  double tauOfPoint(int j) const { return point_tau[j]; }
  double quadratureWeight(int j) const { return quadrature[j]; }
};

/// Normalized interval lengths of a phase (sum 1): its interval_fractions, or uniform.
std::vector<double> intervalLengths(const PhaseSpec& phase);

/// The variable sets of a problem: every phase's point vectors and duration.
struct VariableLayout
{
  std::vector<PhaseLayout> phases;
  int num_vars = 0;
  explicit VariableLayout(const OcpProblem& problem);
  /// Bounds (path, initial and final state bounds, control, algebraic, duration), clamped to +-1e20.
  void bounds(const OcpProblem& problem, double* lower, double* upper) const;
  /// 1 / typical magnitude of every variable.
  void scaling(const OcpProblem& problem, double* x_scaling) const;
  /// The problem's initial guess, or the warm start `ws` interpolated (when it has the phases).
  void initialGuess(const OcpProblem& problem, const OcpSolution* ws, double* x) const;
  /// Variables and coefficients of an endpoint quantity (start/end times sum durations).
  std::vector<std::pair<int, double>> endpointVariables(const EndpointQuantity& q) const;
};

/// Values and Jacobians of every phase's dynamics at every point, for one primal iterate. Shared
/// by all sets; evaluated once per new x.
class PointEvaluations
{
public:
  PointEvaluations(const OcpProblem& problem, const VariableLayout& vars);
  /// Evaluates at x unless x is the last iterate (new_x false). False for a non-finite output.
  bool update(const double* x, bool new_x);
  /// [f; g; L] at point j of phase pi.
  const double* out(size_t pi, int j) const { return &out_[pi][j * vars_.phases[pi].nout]; }
  /// Row-major d out / d w at point j of phase pi (numEvaluationInputs() = ne columns; the last is
  /// d out / dt for a phase whose dynamics depend on time).
  const double* jac(size_t pi, int j) const
  {
    const PhaseLayout& pl = vars_.phases[pi];
    return &jac_[pi][j * pl.nout * pl.ne];
  }
  /// Time of point j of phase pi at the last iterate [s].
  double time(size_t pi, int j) const { return time_[pi][j]; }

private:
  const OcpProblem& problem_;
  const VariableLayout& vars_;
  std::vector<std::vector<double>> out_, jac_, time_;
  std::vector<double> inputs_;  // [w; t] of one point
  bool evaluated_ = false;
};

/// Weights of the point outputs in the Lagrangian, per phase and point: the Lagrangian holds
/// T * timed . out + plain . out at every point (T the phase duration).
struct PointWeights
{
  std::vector<std::vector<double>> timed, plain;  ///< [phase][point * nout + output]
  explicit PointWeights(const VariableLayout& vars);
  void clear();
};

/// What a constraint set or cost term evaluates against.
struct EvalContext
{
  const OcpProblem& problem;
  const VariableLayout& vars;
  const PointEvaluations& points;
  const double* x;
};

/// Maps a coarser mesh's multipliers to this one (warm start from a coarser mesh).
struct MeshTransfer
{
  const VariableLayout& fine;
  const VariableLayout& coarse;
  const OcpSolution& coarse_solution;
  /// Coarse point nearest to fine point j of phase pi, and the ratio of their quadrature weights.
  int coarsePoint(size_t pi, int j, double& weight_ratio) const;
  /// Coarse interval containing fine interval k of phase pi, and the ratio of their lengths.
  int coarseInterval(size_t pi, int k, double& length_ratio) const;
};

/// A block of constraint rows with bounds, scaling, Jacobian and Hessian contributions. Row and
/// column indices are the set's own rows and the NLP's variables.
class ConstraintSet
{
public:
  virtual ~ConstraintSet() = default;
  virtual int rows() const = 0;
  virtual void bounds(double* lower, double* upper) const = 0;
  /// 1 / typical magnitude of every row.
  virtual void scaling(double* g_scaling) const = 0;
  virtual void values(const EvalContext& c, double* g) const = 0;
  virtual int jacobianNonzeros() const = 0;
  virtual void jacobianStructure(int* rows, int* cols) const = 0;
  virtual void jacobianValues(const EvalContext& c, double* values) const = 0;
  /// Adds this set's multipliers times its second-order dependence on the point outputs.
  virtual void addPointWeights(const EvalContext&, const double* /*lambda*/, PointWeights&) const {}
  /// Own Hessian entries (lower triangle, may repeat entries of other sets: Ipopt sums them).
  virtual int hessianNonzeros() const { return 0; }
  virtual void hessianStructure(int* /*rows*/, int* /*cols*/) const {}
  virtual void hessianValues(const EvalContext&, const double* /*lambda*/, double* /*values*/) const {}
  /// This set's multipliers from the same set on a coarser mesh (default: copied row by row).
  virtual void refineMultipliers(const MeshTransfer&, const double* coarse, double* fine) const;
  /// True for Hermite-Simpson defect rows (OcpSolution::max_defect).
  virtual bool isDefect() const { return false; }
};

/// A term of the objective with gradient and Hessian contributions.
class CostTerm
{
public:
  virtual ~CostTerm() = default;
  /// Adds the term's value to objective.
  virtual void addValue(const EvalContext& c, double& objective) const = 0;
  /// Adds the gradient to grad (num_vars entries).
  virtual void addGradient(const EvalContext& c, double* grad) const = 0;
  virtual void addPointWeights(const EvalContext&, double /*obj_factor*/, PointWeights&) const {}
  virtual int hessianNonzeros() const { return 0; }
  virtual void hessianStructure(int* /*rows*/, int* /*cols*/) const {}
  virtual void hessianValues(const EvalContext&, double /*obj_factor*/, double* /*values*/) const {}
};

/// The Hessian of the point outputs: per point the lower triangle of the w-w block
/// (PhaseDynamics::hessian with weights T timed + plain) and the T-w row (J^T timed); for dynamics
/// that depend on time, a second section with the terms through t = start + tau T (rows and
/// columns of every duration the time depends on).
class PointHessianBlock
{
public:
  explicit PointHessianBlock(const VariableLayout& vars);
  int nonzeros() const;
  void structure(int* rows, int* cols) const;
  void values(const EvalContext& c, const PointWeights& weights, double* values) const;

private:
  const VariableLayout& vars_;
  mutable std::vector<double> weights_, H_, inputs_;  // per-point scratch, sized once
};

/// Constraint sets of a problem, in row order (see the file comment).
std::vector<std::unique_ptr<ConstraintSet>> makeConstraintSets(const OcpProblem& problem, const VariableLayout& vars);
/// Cost terms of a problem.
std::vector<std::unique_ptr<CostTerm>> makeCostTerms(const OcpProblem& problem, const VariableLayout& vars);

// Factories of the individual sets (one source file each).
std::unique_ptr<ConstraintSet> makeDefectSet(const OcpProblem& problem, const VariableLayout& vars, size_t phase);
std::unique_ptr<ConstraintSet> makePathConstraintSet(const OcpProblem& problem, const VariableLayout& vars,
                                                     size_t phase);
std::unique_ptr<ConstraintSet> makeLinkageSet(const OcpProblem& problem, const VariableLayout& vars);
std::unique_ptr<ConstraintSet> makeLinearEventSet(const OcpProblem& problem, const VariableLayout& vars);
std::unique_ptr<ConstraintSet> makeNonlinearEventSet(const OcpProblem& problem, const VariableLayout& vars);
std::unique_ptr<CostTerm> makeLagrangeCost(const OcpProblem& problem, const VariableLayout& vars, size_t phase);
std::unique_ptr<CostTerm> makeLinearMayerCost(const OcpProblem& problem, const VariableLayout& vars);
std::unique_ptr<CostTerm> makeNonlinearMayerCost(const OcpProblem& problem, const VariableLayout& vars);

/// An endpoint function over the NLP variables: phi(q(x)) with q linear in x
/// (VariableLayout::endpointVariables), its gradient over its distinct variables and the lower
/// triangle of its Hessian there. Shared by nonlinear events and nonlinear Mayer terms.
class EndpointFunctionBlock
{
public:
  EndpointFunctionBlock(const VariableLayout& vars, const std::vector<EndpointQuantity>& inputs,
                        std::shared_ptr<const EndpointFunction> function);
  const std::vector<int>& variables() const { return variables_; }
  /// phi; if gradient is non-null, d phi / d variables() (variables().size() entries).
  double evaluate(const double* x, double* gradient) const;
  int hessianNonzeros() const;
  void hessianStructure(int* rows, int* cols) const;
  /// weight * lower triangle of d^2 phi / d variables()^2.
  void hessianValues(const double* x, double weight, double* values) const;

private:
  void quantities(const double* x) const;
  std::shared_ptr<const EndpointFunction> function_;
  std::vector<int> variables_;          // distinct NLP variables, sorted
  std::vector<double> map_;             // d q / d variables, row-major (inputs x variables)
  std::vector<std::vector<std::pair<int, double>>> input_terms_;  // per input: (variable, coefficient)
  mutable std::vector<double> q_, dq_, Hq_;
};

/// Hessian nonzeros and structure of a list of endpoint function blocks, one after the other (the
/// nonlinear events and the nonlinear Mayer terms).
int hessianNonzeros(const std::vector<EndpointFunctionBlock>& blocks);
void hessianStructure(const std::vector<EndpointFunctionBlock>& blocks, int* rows, int* cols);

/// Structure vector of a problem (intervals, mesh hash, sizes per phase; counts of linkages and
/// events): equal structure => direct warm start.
std::vector<int> structureOf(const OcpProblem& problem);

/// Fills sol.phases from sol.primal (states, controls, path values, derivatives, times).
void unpackSolution(const OcpProblem& problem, const VariableLayout& vars, OcpSolution& sol);
/// RK4 re-integration check (PhaseSolution::reintegrated_final_state, interval_errors, and the
/// solution's reintegration_error, scaled error and tolerance flag).
void reintegrate(const OcpProblem& problem, const SolverOptions& options, OcpSolution& sol);
/// `problem` on the mesh of `solution` (same phases, the solution's intervals and lengths).
OcpProblem onMeshOfSolution(const OcpProblem& problem, const OcpSolution& solution);

}  // namespace ocp
}  // namespace uam_trajopt
