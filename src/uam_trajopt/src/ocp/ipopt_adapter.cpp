// The one Ipopt adapter: iterates over the variable, constraint and cost sets of ocp_sets.h.
#include <uam_trajopt/ipopt_linear_solver.h>
#include <uam_trajopt/ocp_sets.h>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <sstream>

namespace uam_trajopt
{
namespace ocp
{
std::vector<std::unique_ptr<ConstraintSet>> makeConstraintSets(const OcpProblem& problem, const VariableLayout& vars)
{
  std::vector<std::unique_ptr<ConstraintSet>> sets;
  for (size_t pi = 0; pi < problem.phases.size(); ++pi)
  {
    sets.push_back(makeDefectSet(problem, vars, pi));
    sets.push_back(makePathConstraintSet(problem, vars, pi));
  }
  sets.push_back(makeLinkageSet(problem, vars));
  sets.push_back(makeLinearEventSet(problem, vars));
  sets.push_back(makeNonlinearEventSet(problem, vars));
  return sets;
}

std::vector<std::unique_ptr<CostTerm>> makeCostTerms(const OcpProblem& problem, const VariableLayout& vars)
{
  std::vector<std::unique_ptr<CostTerm>> terms;
  for (size_t pi = 0; pi < problem.phases.size(); ++pi)
    terms.push_back(makeLagrangeCost(problem, vars, pi));
  terms.push_back(makeLinearMayerCost(problem, vars));
  terms.push_back(makeNonlinearMayerCost(problem, vars));
  return terms;
}

}  // namespace ocp

namespace
{
using namespace ocp;

constexpr double kLongestTimeLimitS = 1e9;  // larger max_cpu_time_s (inf included): no limit in practice

std::string shortNumber(double v)
{
  std::ostringstream out;
  out << v;
  return out.str();
}

/// True if `solution` (with its multipliers) solved `problem` on another mesh: its vectors fit the
/// problem on the solution's mesh.
bool multipliersCarryOver(const OcpProblem& problem, const OcpSolution& solution)
{
  if (solution.phases.size() != problem.phases.size() || solution.constraint_multipliers.empty())
    return false;
  const OcpProblem coarse = onMeshOfSolution(problem, solution);
  const VariableLayout vars(coarse);
  int rows = 0;
  for (const auto& set : makeConstraintSets(coarse, vars))
    rows += set->rows();
  return vars.num_vars == static_cast<int>(solution.bound_multipliers_lower.size()) &&
         vars.num_vars == static_cast<int>(solution.bound_multipliers_upper.size()) &&
         rows == static_cast<int>(solution.constraint_multipliers.size());
}

/// Ipopt adapter over the sets. Point evaluations are shared by all sets and cached per iterate.
class OcpNlp : public Ipopt::TNLP
{
public:
  OcpNlp(const OcpProblem& problem, const SolverOptions& options, OcpSolution& solution)
    : p_(problem), opt_(options), sol_(solution), vars_(problem), points_(problem, vars_),
      sets_(makeConstraintSets(problem, vars_)), costs_(makeCostTerms(problem, vars_)), point_weights_(vars_),
      point_hessian_(vars_)
  {
    int row = 0, jac = 0;
    hess_nnz_ = point_hessian_.nonzeros();
    for (const auto& s : sets_)
    {
      row_offset_.push_back(row);
      jac_offset_.push_back(jac);
      hess_offset_.push_back(hess_nnz_);
      row += s->rows();
      jac += s->jacobianNonzeros();
      hess_nnz_ += s->hessianNonzeros();
    }
    for (const auto& t : costs_)
    {
      cost_hess_offset_.push_back(hess_nnz_);
      hess_nnz_ += t->hessianNonzeros();
    }
    num_rows_ = row;
    jac_nnz_ = jac;
  }

  const VariableLayout& variables() const { return vars_; }

  /// Start from the warm start's multipliers carried to this mesh; solveOcp decides it once, with
  /// the Ipopt options that keep them.
  void carryMultipliersFromCoarserMesh() { carry_multipliers_ = true; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override
  {
    n = vars_.num_vars;
    m = num_rows_;
    nnz_jac = jac_nnz_;
    nnz_h = hess_nnz_;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index, Ipopt::Number* gl,
                       Ipopt::Number* gu) override
  {
    vars_.bounds(p_, xl, xu);
    for (size_t s = 0; s < sets_.size(); ++s)
      sets_[s]->bounds(gl + row_offset_[s], gu + row_offset_[s]);
    return true;
  }

  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index,
                              Ipopt::Number* x_scaling, bool& use_g_scaling, Ipopt::Index,
                              Ipopt::Number* g_scaling) override
  {
    obj_scaling = 1.0 / p_.objective_scale;
    use_x_scaling = true;
    use_g_scaling = true;
    vars_.scaling(p_, x_scaling);
    for (size_t s = 0; s < sets_.size(); ++s)
      sets_[s]->scaling(g_scaling + row_offset_[s]);
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override
  {
    const OcpSolution* ws = opt_.warm_start;
    const bool direct = ws && ws->structure == structureOf(p_) && static_cast<int>(ws->primal.size()) == n;
    if (init_x)
    {
      if (direct)
        std::copy(ws->primal.begin(), ws->primal.end(), x);
      else
        vars_.initialGuess(p_, ws, x);
    }
    if (init_z)
    {
      if (direct && static_cast<int>(ws->bound_multipliers_lower.size()) == n)
      {
        std::copy(ws->bound_multipliers_lower.begin(), ws->bound_multipliers_lower.end(), z_L);
        std::copy(ws->bound_multipliers_upper.begin(), ws->bound_multipliers_upper.end(), z_U);
      }
      else
        std::fill(z_L, z_L + n, 0.0), std::fill(z_U, z_U + n, 0.0);
    }
    if (init_lambda)
    {
      if (direct && static_cast<int>(ws->constraint_multipliers.size()) == m)
        std::copy(ws->constraint_multipliers.begin(), ws->constraint_multipliers.end(), lambda);
      else
        std::fill(lambda, lambda + m, 0.0);
    }
    if (!direct && (init_z || init_lambda) && carry_multipliers_)
      refinedMultipliers(*ws, z_L, z_U, lambda);
    return true;
  }

  /// Multipliers of a coarser-mesh solution carried to this (refined) mesh: per point the bound
  /// multipliers scale with the point's quadrature weight, durations copy, each constraint set maps
  /// its own rows (ConstraintSet::refineMultipliers).
  void refinedMultipliers(const OcpSolution& ws, double* z_L, double* z_U, double* lambda) const
  {
    const OcpProblem coarse_problem = onMeshOfSolution(p_, ws);
    const VariableLayout coarse(coarse_problem);
    const MeshTransfer transfer{vars_, coarse, ws};
    for (size_t pi = 0; pi < vars_.phases.size(); ++pi)
    {
      const PhaseLayout &pl = vars_.phases[pi], &pc = coarse.phases[pi];
      for (int j = 0; j < pl.points; ++j)
      {
        double ratio = 1.0;
        const int jc = transfer.coarsePoint(pi, j, ratio);
        for (int c = 0; c < pl.nw; ++c)
        {
          z_L[pl.pointVar(j) + c] = ratio * ws.bound_multipliers_lower[pc.pointVar(jc) + c];
          z_U[pl.pointVar(j) + c] = ratio * ws.bound_multipliers_upper[pc.pointVar(jc) + c];
        }
      }
      z_L[pl.duration_index] = ws.bound_multipliers_lower[pc.duration_index];
      z_U[pl.duration_index] = ws.bound_multipliers_upper[pc.duration_index];
    }
    const auto coarse_sets = makeConstraintSets(coarse_problem, coarse);
    int coarse_row = 0;
    for (size_t s = 0; s < sets_.size(); ++s)
    {
      sets_[s]->refineMultipliers(transfer, ws.constraint_multipliers.data() + coarse_row, lambda + row_offset_[s]);
      coarse_row += coarse_sets[s]->rows();
    }
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj) override
  {
    if (!points_.update(x, new_x))
      return false;
    const EvalContext c{p_, vars_, points_, x};
    obj = 0.0;
    for (const auto& t : costs_)
      t->addValue(c, obj);
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad) override
  {
    if (!points_.update(x, new_x))
      return false;
    const EvalContext c{p_, vars_, points_, x};
    std::fill(grad, grad + n, 0.0);
    for (const auto& t : costs_)
      t->addGradient(c, grad);
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Number* g) override
  {
    if (!points_.update(x, new_x))
      return false;
    const EvalContext c{p_, vars_, points_, x};
    for (size_t s = 0; s < sets_.size(); ++s)
      sets_[s]->values(c, g + row_offset_[s]);
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override
  {
    if (!values)
    {
      for (size_t s = 0; s < sets_.size(); ++s)
      {
        const int k = jac_offset_[s];
        sets_[s]->jacobianStructure(iRow + k, jCol + k);
        for (int i = 0; i < sets_[s]->jacobianNonzeros(); ++i)
          iRow[k + i] += row_offset_[s];
      }
      return true;
    }
    if (!points_.update(x, new_x))
      return false;
    const EvalContext c{p_, vars_, points_, x};
    for (size_t s = 0; s < sets_.size(); ++s)
      sets_[s]->jacobianValues(c, values + jac_offset_[s]);
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override
  {
    if (!values)
    {
      point_hessian_.structure(iRow, jCol);
      for (size_t s = 0; s < sets_.size(); ++s)
        sets_[s]->hessianStructure(iRow + hess_offset_[s], jCol + hess_offset_[s]);
      for (size_t t = 0; t < costs_.size(); ++t)
        costs_[t]->hessianStructure(iRow + cost_hess_offset_[t], jCol + cost_hess_offset_[t]);
      return true;
    }
    if (!points_.update(x, new_x))
      return false;
    const EvalContext c{p_, vars_, points_, x};
    point_weights_.clear();
    for (size_t s = 0; s < sets_.size(); ++s)
      sets_[s]->addPointWeights(c, lambda + row_offset_[s], point_weights_);
    for (const auto& t : costs_)
      t->addPointWeights(c, obj_factor, point_weights_);
    point_hessian_.values(c, point_weights_, values);
    for (size_t s = 0; s < sets_.size(); ++s)
      sets_[s]->hessianValues(c, lambda + row_offset_[s], values + hess_offset_[s]);
    for (size_t t = 0; t < costs_.size(); ++t)
      costs_[t]->hessianValues(c, obj_factor, values + cost_hess_offset_[t]);
    return true;
  }

  /// The solve's wall-clock deadline (SolverOptions::max_cpu_time_s after solveOcp began).
  void setDeadline(std::chrono::steady_clock::time_point deadline) { deadline_ = deadline; }
  /// True once intermediate_callback stopped the solve at the deadline.
  bool deadlineReached() const { return deadline_reached_; }

  /// Stops a solve once its wall-clock deadline has passed (checked once per iteration, restoration
  /// iterations included), and one that has stayed in Ipopt's feasibility restoration for more than
  /// SolverOptions::max_restoration_iterations iterations in a row (an infeasible request wanders
  /// there until the time limit; feasible ones leave it within tens of iterations), or for more than
  /// max_total_restoration_iterations in all.
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override
  {
    if (std::chrono::steady_clock::now() >= deadline_)
    {
      deadline_reached_ = true;
      return false;
    }
    const bool restoring = mode == Ipopt::RestorationPhaseMode;
    restoration_run_ = restoring ? restoration_run_ + 1 : 0;
    restoration_total_ += restoring ? 1 : 0;
    if ((opt_.max_restoration_iterations > 0 && restoration_run_ > opt_.max_restoration_iterations) ||
        (opt_.max_total_restoration_iterations > 0 && restoration_total_ > opt_.max_total_restoration_iterations))
    {
      sol_.stopped_in_restoration = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m, const Ipopt::Number* g,
                         const Ipopt::Number* lambda, Ipopt::Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override
  {
    sol_.ipopt_status = static_cast<int>(status);
    sol_.objective = obj;
    sol_.primal.assign(x, x + n);
    sol_.bound_multipliers_lower.assign(z_L, z_L + n);
    sol_.bound_multipliers_upper.assign(z_U, z_U + n);
    sol_.constraint_multipliers.assign(lambda, lambda + m);
    std::vector<double> gl(m), gu(m), gs(m);
    for (size_t s = 0; s < sets_.size(); ++s)
    {
      sets_[s]->bounds(gl.data() + row_offset_[s], gu.data() + row_offset_[s]);
      sets_[s]->scaling(gs.data() + row_offset_[s]);
    }
    double max_defect = 0.0, max_viol = 0.0;
    for (int r = 0; r < m; ++r)
      max_viol = std::max(max_viol, std::max({0.0, gl[r] - g[r], g[r] - gu[r]}));
    for (size_t s = 0; s < sets_.size(); ++s)
      if (sets_[s]->isDefect())
        for (int r = row_offset_[s]; r < row_offset_[s] + sets_[s]->rows(); ++r)
          max_defect = std::max(max_defect, std::fabs(g[r]) * gs[r]);
    sol_.max_defect = max_defect;
    sol_.max_constraint_violation = max_viol;
  }

private:
  const OcpProblem& p_;
  const SolverOptions& opt_;
  OcpSolution& sol_;
  VariableLayout vars_;
  PointEvaluations points_;
  std::vector<std::unique_ptr<ConstraintSet>> sets_;
  std::vector<std::unique_ptr<CostTerm>> costs_;
  PointWeights point_weights_;
  PointHessianBlock point_hessian_;
  std::vector<int> row_offset_, jac_offset_, hess_offset_, cost_hess_offset_;
  int num_rows_ = 0, jac_nnz_ = 0, hess_nnz_ = 0;
  int restoration_run_ = 0;    // consecutive iterations in the restoration phase
  int restoration_total_ = 0;  // iterations in the restoration phase in all
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
  bool deadline_reached_ = false;
  bool carry_multipliers_ = false;
};

SolveStatus mapStatus(Ipopt::ApplicationReturnStatus s)
{
  switch (s)
  {
    case Ipopt::Solve_Succeeded:
      return SolveStatus::Optimal;
    case Ipopt::Solved_To_Acceptable_Level:
      return SolveStatus::Acceptable;
    case Ipopt::Infeasible_Problem_Detected:
      return SolveStatus::Infeasible;
    case Ipopt::Maximum_CpuTime_Exceeded:
      return SolveStatus::TimeLimit;
    case Ipopt::Maximum_Iterations_Exceeded:
      return SolveStatus::IterationLimit;
    default:
      return SolveStatus::Failed;
  }
}

const char* ipoptStatusText(Ipopt::ApplicationReturnStatus s)
{
  switch (s)
  {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
    default: return "Unknown_Ipopt_Status";
  }
}

}  // namespace


OcpSolution solveOcp(const OcpProblem& problem, const SolverOptions& options)
{
  OcpSolution sol;
  const auto start = std::chrono::steady_clock::now();
  const std::string invalid =
      !knownLinearSolver(options.linear_solver)
          ? "linear_solver must be multifrontal or mumps, got '" + options.linear_solver + "'"
      : !(options.max_cpu_time_s > 0.0) ? "max_cpu_time_s must be positive, got " + shortNumber(options.max_cpu_time_s)
                                        : validateProblem(problem);
  if (!invalid.empty())
  {
    sol.status = SolveStatus::InvalidProblem;
    sol.message = invalid;
    return sol;
  }
  Ipopt::SmartPtr<OcpNlp> nlp = new OcpNlp(problem, options, sol);
  const double limit_s = std::min(options.max_cpu_time_s, kLongestTimeLimitS);
  nlp->setDeadline(start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                               std::chrono::duration<double>(limit_s)));
  // MUMPS keeps global state and is not thread-safe (coin-or/Ipopt#298, #733): one Ipopt
  // application with MUMPS exists at a time in this process; it is declared after the lock, so it
  // is destroyed (MUMPS terminated) before the lock is released. MultifrontalLdl solves run in
  // parallel (ipopt_linear_solver.h).
  static std::mutex mumps_mutex;
  std::unique_lock<std::mutex> mumps_lock(mumps_mutex, std::defer_lock);
  if (options.linear_solver == "mumps")
    mumps_lock.lock();
  // destroyed after the application: frees the factorizations its MA27 interface left behind
  struct ReleaseFactors
  {
    ~ReleaseFactors() { releaseMultifrontalLdlFactors(); }
  } release_factors;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("acceptable_tol", options.acceptable_tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  // max_cpu_time_s is enforced on the wall clock by OcpNlp::intermediate_callback. Ipopt's own
  // max_cpu_time stays at its default (1e6 s): it counts the CPU time of the whole process, which
  // parallel solves in other threads advance too, so as a limit on one solve it would stop that
  // solve early for no fault of its own.
  app->Options()->SetStringValue("nlp_scaling_method", "user-scaling");
  if (options.linear_solver == "multifrontal")
  {
    registerMultifrontalLdlWithIpopt();
    app->Options()->SetStringValue("linear_solver", "ma27");
    // its equilibrated solves are accurate enough that iterative refinement is only needed when
    // Ipopt's residual test asks for it: 6 % fewer iterations and 9 % less time over 27 CONOP 0
    // requests, 8 % fewer on the hard EHang cases (with MUMPS the hard cases took 20-40 % more)
    app->Options()->SetIntegerValue("min_refinement_steps", 0);
  }
  else
  {
    app->Options()->SetStringValue("linear_solver", "mumps");
    // QAMD ordering (MUMPS ICNTL(7) = 6; it detects the dense rows of the phase durations): 10-30 %
    // faster factorizations than the automatic choice on the EHang grid, same iterations and results
    app->Options()->SetIntegerValue("mumps_pivot_order", 6);
  }
  app->Options()->SetStringValue("hessian_approximation",
                                 options.hessian == HessianMode::Exact ? "exact" : "limited-memory");
  app->Options()->SetStringValue("mu_strategy", options.mu_strategy);
  for (const auto& kv : options.ipopt_options)
  {
    char* end = nullptr;
    const double v = std::strtod(kv.second.c_str(), &end);
    const bool numeric = end != kv.second.c_str() && *end == '\0';
    const bool integer = numeric && kv.second.find_first_of(".eE") == std::string::npos;
    bool ok = integer ? app->Options()->SetIntegerValue(kv.first, static_cast<int>(v))
                      : numeric ? app->Options()->SetNumericValue(kv.first, v)
                                : app->Options()->SetStringValue(kv.first, kv.second);
    if (!ok)
    {
      sol.status = SolveStatus::InvalidProblem;
      sol.message = "invalid Ipopt option " + kv.first + "=" + kv.second;
      return sol;
    }
  }
  if (options.derivative_test != "none")
  {
    app->Options()->SetStringValue("derivative_test", options.derivative_test);
    app->Options()->SetNumericValue("derivative_test_perturbation", 1e-7);
    app->Options()->SetStringValue("derivative_test_print_all", "no");
  }
  if (options.warm_start && options.warm_start->structure == ocp::structureOf(problem) &&
      !options.warm_start->constraint_multipliers.empty())
  {
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    app->Options()->SetNumericValue("warm_start_bound_push", 1e-9);
    app->Options()->SetNumericValue("warm_start_mult_bound_push", 1e-9);
    app->Options()->SetNumericValue("mu_init", 1e-6);
  }
  else if (options.warm_start && options.warm_start_from_coarser_mesh &&
           options.coarser_mesh_start == CoarserMeshStart::PrimalDual &&
           multipliersCarryOver(problem, *options.warm_start))
  {
    // primal and dual values carried to the finer mesh (OcpNlp::refinedMultipliers), kept as they are
    nlp->carryMultipliersFromCoarserMesh();
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    for (const char* push : {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_mult_bound_push",
                             "warm_start_slack_bound_push", "warm_start_slack_bound_frac"})
      app->Options()->SetNumericValue(push, 1e-9);
  }
  else if (options.warm_start && options.warm_start_from_coarser_mesh)
  {
    app->Options()->SetNumericValue("mu_init", 1e-6);
    app->Options()->SetNumericValue("bound_push", 1e-9);
    app->Options()->SetNumericValue("bound_frac", 1e-9);
    app->Options()->SetStringValue("bound_mult_init_method", "mu-based");
  }
  Ipopt::ApplicationReturnStatus init = app->Initialize();
  if (init != Ipopt::Solve_Succeeded)
  {
    sol.status = SolveStatus::Failed;
    sol.message = "Ipopt initialization failed";
    return sol;
  }
  takeMultifrontalLdlFailure();  // a failure of an earlier solve in this thread is not this one's
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  sol.status = mapStatus(status);
  sol.message = ipoptStatusText(status);
  const std::string linear_solver_failure = takeMultifrontalLdlFailure();
  if (!linear_solver_failure.empty())
  {
    sol.status = SolveStatus::Failed;
    sol.message = linear_solver_failure;
  }
  else if (nlp->deadlineReached())
  {
    sol.status = SolveStatus::TimeLimit;
    sol.message = "wall-time limit max_cpu_time_s = " + shortNumber(options.max_cpu_time_s) + " s reached";
  }
  else if (sol.stopped_in_restoration)
  {
    std::string limits;
    if (options.max_restoration_iterations > 0)
      limits = std::to_string(options.max_restoration_iterations) + " iterations there in a row";
    if (options.max_total_restoration_iterations > 0)
      limits += (limits.empty() ? "" : " or ") + std::to_string(options.max_total_restoration_iterations) +
                " in all";
    sol.message = "stopped in Ipopt's restoration phase (no feasible point found) after " + limits;
  }
  sol.structure = ocp::structureOf(problem);
  if (Ipopt::IsValid(app->Statistics()))
    sol.iterations = app->Statistics()->IterationCount();
  app = nullptr;
  if (mumps_lock.owns_lock())
    mumps_lock.unlock();  // unpacking and re-integration run concurrently
  if (!sol.primal.empty())
  {
    ocp::unpackSolution(problem, nlp->variables(), sol);
    if (options.reintegrate || std::isfinite(problem.reintegration_tolerance))
      ocp::reintegrate(problem, options, sol);
  }
  sol.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sol;
}

}  // namespace uam_trajopt
