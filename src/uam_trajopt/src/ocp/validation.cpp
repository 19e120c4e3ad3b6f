// Checks of a problem definition before it is transcribed (validateProblem).
#include <uam_trajopt/ocp.h>

#include <cmath>

namespace uam_trajopt
{
namespace
{
bool sized(const Eigen::VectorXd& v, int n) { return v.size() == n; }
}  // namespace

const char* toString(SolveStatus status)
{
  switch (status)
  {
    case SolveStatus::Optimal: return "OPTIMAL";
    case SolveStatus::Acceptable: return "ACCEPTABLE";
    case SolveStatus::Infeasible: return "INFEASIBLE";
    case SolveStatus::TimeLimit: return "TIME_LIMIT";
    case SolveStatus::IterationLimit: return "ITERATION_LIMIT";
    case SolveStatus::InvalidProblem: return "INVALID_PROBLEM";
    case SolveStatus::Failed:
    default: return "SOLVER_FAILED";
  }
}

std::string validateProblem(const OcpProblem& problem)
{
  if (problem.phases.empty())
    return "problem has no phases";
  for (size_t pi = 0; pi < problem.phases.size(); ++pi)
  {
    const PhaseSpec& ph = problem.phases[pi];
    const std::string where = "phase " + std::to_string(pi) + " (" + ph.name + "): ";
    const std::string named = "phase '" + ph.name + "': ";
    if (!ph.dynamics)
      return where + "no dynamics";
    if (ph.dynamics->numPointVariables() > ph.dynamics->pointVariableCapacity())
      return named + std::to_string(ph.dynamics->numPointVariables()) +
             " point variables (states + controls + algebraic) exceed the " +
             std::to_string(ph.dynamics->pointVariableCapacity()) +
             " its dynamics support (AutoDiffPhaseDynamics: kJet2MaxVariables in jet2.h)";
    if (std::isnan(ph.duration_lower) || std::isnan(ph.duration_upper))
      return named + "duration bounds not set (duration_lower and duration_upper [s]; equal values fix it)";
    if (ph.intervals < 1)
      return where + "intervals must be >= 1";
    if (!ph.interval_fractions.empty())
    {
      if (static_cast<int>(ph.interval_fractions.size()) != ph.intervals)
        return where + "interval_fractions must have one entry per interval";
      for (double f : ph.interval_fractions)
        if (!(f > 0.0) || !std::isfinite(f))
          return where + "interval_fractions must be positive and finite";
    }
    const int nx = ph.dynamics->numStates(), nu = ph.dynamics->numControls(), nz = ph.dynamics->numAlgebraic(),
              ng = ph.dynamics->numPathConstraints();
    struct Check
    {
      const Eigen::VectorXd* v;
      int n;
      const char* name;
    };
    const Check checks[] = {{&ph.state_lower, nx, "state_lower"}, {&ph.state_upper, nx, "state_upper"},
                            {&ph.initial_state_lower, nx, "initial_state_lower"},
                            {&ph.initial_state_upper, nx, "initial_state_upper"},
                            {&ph.final_state_lower, nx, "final_state_lower"},
                            {&ph.final_state_upper, nx, "final_state_upper"},
                            {&ph.control_lower, nu, "control_lower"}, {&ph.control_upper, nu, "control_upper"},
                            {&ph.algebraic_lower, nz, "algebraic_lower"}, {&ph.algebraic_upper, nz, "algebraic_upper"},
                            {&ph.path_lower, ng, "path_lower"}, {&ph.path_upper, ng, "path_upper"},
                            {&ph.state_scale, nx, "state_scale"}, {&ph.control_scale, nu, "control_scale"},
                            {&ph.algebraic_scale, nz, "algebraic_scale"}, {&ph.path_scale, ng, "path_scale"}};
    for (const auto& c : checks)
      if (!sized(*c.v, c.n))
        return where + c.name + " has size " + std::to_string(c.v->size()) + ", expected " + std::to_string(c.n);
    if (!ph.guess_function && (!sized(ph.guess_initial_state, nx) || !sized(ph.guess_final_state, nx) ||
                               !sized(ph.guess_control, nu) || !sized(ph.guess_algebraic, nz)))
      return where + "initial guess vectors have wrong sizes";
    if (!(ph.duration_lower >= 0.0) || !(ph.duration_upper >= ph.duration_lower))
      return where + "duration bounds must satisfy 0 <= lower <= upper";
    for (int i = 0; i < nx; ++i)
      if (!(ph.state_scale(i) > 0.0))
        return where + "state_scale must be positive";
  }
  for (const auto& lk : problem.linkages)
  {
    if (lk.phase < 0 || lk.phase + 1 >= static_cast<int>(problem.phases.size()))
      return "linkage refers to phase " + std::to_string(lk.phase) + " without a successor";
    const int nx0 = problem.phases[lk.phase].dynamics->numStates();
    const int nx1 = problem.phases[lk.phase + 1].dynamics->numStates();
    if (!lk.next_states.empty() && lk.next_states.size() != lk.states.size())
      return "linkage next_states sized unlike states";
    for (size_t k = 0; k < lk.states.size(); ++k)
      if (lk.states[k] < 0 || lk.states[k] >= nx0 || lk.nextIndex(k) < 0 || lk.nextIndex(k) >= nx1)
        return "linkage state index " + std::to_string(lk.states[k]) + " out of range";
    if (lk.states.empty() && nx0 != nx1)
      return "linkage of all states between phases of different state sizes";
  }
  auto checkQuantity = [&](int phase, EndpointKind kind, int index) -> std::string {
    if (phase < 0 || phase >= static_cast<int>(problem.phases.size()))
      return "endpoint term phase " + std::to_string(phase) + " out of range";
    if ((kind == EndpointKind::InitialState || kind == EndpointKind::FinalState) &&
        (index < 0 || index >= problem.phases[phase].dynamics->numStates()))
      return "endpoint term state index out of range";
    if (kind != EndpointKind::InitialState && kind != EndpointKind::FinalState && kind != EndpointKind::Duration &&
        kind != EndpointKind::StartTime && kind != EndpointKind::EndTime)
      return "endpoint term of unknown kind";
    return "";
  };
  auto checkTerm = [&](const EndpointTerm& t) { return checkQuantity(t.phase, t.kind, t.index); };
  auto checkFunction = [&](const std::string& what, const std::vector<EndpointQuantity>& inputs,
                           const std::shared_ptr<const EndpointFunction>& f) -> std::string {
    if (!f)
      return what + ": no function";
    if (f->numInputs() != static_cast<int>(inputs.size()))
      return what + ": function takes " + std::to_string(f->numInputs()) + " inputs, " +
             std::to_string(inputs.size()) + " given";
    if (f->numInputs() > f->inputCapacity())
      return what + ": " + std::to_string(f->numInputs()) + " inputs exceed the " +
             std::to_string(f->inputCapacity()) + " its function supports (kJet2MaxVariables in jet2.h)";
    for (const auto& q : inputs)
    {
      const std::string s = checkQuantity(q.phase, q.kind, q.index);
      if (!s.empty())
        return what + ": " + s;
    }
    return "";
  };
  for (size_t e = 0; e < problem.nonlinear_events.size(); ++e)
  {
    const NonlinearEventConstraint& ev = problem.nonlinear_events[e];
    const std::string what = "nonlinear event " + std::to_string(e) + " '" + ev.name + "'";
    const std::string s = checkFunction(what, ev.inputs, ev.function);
    if (!s.empty())
      return s;
    if (std::isnan(ev.lower) || std::isnan(ev.upper) || !(ev.lower <= ev.upper))
      return what + ": bounds must satisfy lower <= upper";
    if (!(ev.scale > 0.0) || !std::isfinite(ev.scale))
      return what + ": scale must be positive and finite";
  }
  for (size_t k = 0; k < problem.nonlinear_mayer.size(); ++k)
  {
    const std::string s = checkFunction("nonlinear Mayer term " + std::to_string(k), problem.nonlinear_mayer[k].inputs,
                                        problem.nonlinear_mayer[k].function);
    if (!s.empty())
      return s;
  }
  if (!(problem.reintegration_tolerance > 0.0))
    return "reintegration_tolerance must be positive (infinite: not checked)";
  for (const auto& e : problem.events)
    for (const auto& t : e.terms)
    {
      const std::string s = checkTerm(t);
      if (!s.empty())
        return s;
    }
  for (const auto& t : problem.mayer)
  {
    const std::string s = checkTerm(t);
    if (!s.empty())
      return s;
  }
  if (!(problem.objective_scale > 0.0))
    return "objective_scale must be positive";
  return "";
}

bool knownLinearSolver(const std::string& name) { return name == "multifrontal" || name == "mumps"; }

}  // namespace uam_trajopt
