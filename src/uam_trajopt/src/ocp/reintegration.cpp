// Unpacking of the NLP solution into phases, and the RK4 re-integration check of the solution.
#include <uam_trajopt/ocp_sets.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace uam_trajopt
{
namespace ocp
{
/// RK4 of every phase from the previous phase's re-integrated end, controls and algebraic
/// variables interpolated quadratically per interval (the collocation's own control model);
/// states past numIntegratedStates() follow their collocated cubic.
void reintegrate(const OcpProblem& problem, const SolverOptions& options, OcpSolution& sol)
{
  Eigen::VectorXd x;
  for (size_t pi = 0; pi < problem.phases.size(); ++pi)
  {
    PhaseSolution& ps = sol.phases[pi];
    const PhaseDynamics& dyn = *problem.phases[pi].dynamics;
    const int nx = dyn.numStates(), nu = dyn.numControls(), nz = dyn.numAlgebraic();
    const int nout = dyn.numOutputs();
    {
      // carry linked components from the previous phase's re-integrated end, the rest from the collocation
      Eigen::VectorXd start = ps.states.row(0).transpose();
      for (const auto& lk : problem.linkages)
        if (pi > 0 && lk.phase + 1 == static_cast<int>(pi))
        {
          const size_t n = lk.states.empty() ? static_cast<size_t>(x.size()) : lk.states.size();
          for (size_t k = 0; k < n; ++k)
            start(lk.nextIndex(k)) = x(lk.states.empty() ? static_cast<int>(k) : lk.states[k]);
        }
      x = start;
    }
    const int substeps = std::max(1, options.rk4_steps_per_interval);
    Eigen::VectorXd w(dyn.numEvaluationInputs()), out(nout);
    double cost = 0.0;
    const int ni = dyn.numIntegratedStates();
    auto rhs = [&](const Eigen::VectorXd& xs, double tau, Eigen::VectorXd& dx) -> double {
      w.head(nx) = xs;
      if (ni < nx)
        w.segment(ni, nx - ni) = ps.stateAt(tau).tail(nx - ni);
      w.segment(nx, nu) = ps.controlAt(tau);
      w.segment(nx + nu, nz) = ps.algebraicAt(tau);
      if (dyn.dependsOnTime())
        w(nx + nu + nz) = ps.start_time + tau * ps.duration;
      dyn.evaluate(w.data(), out.data(), nullptr);
      dx = out.head(nx);
      dx.tail(nx - ni).setZero();
      return out(nout - 1);
    };
    Eigen::VectorXd k1, k2, k3, k4;
    // RK4 over [tau0, tau0 + dtau] in `substeps` steps from y; returns the integral of L
    auto integrate = [&](Eigen::VectorXd& y, double tau0, double dtau) -> double {
      const double dt = ps.duration * dtau / substeps;
      double c = 0.0;
      for (int s = 0; s < substeps && dt > 0.0; ++s)
      {
        const double ta = tau0 + dtau * s / substeps, tb = tau0 + dtau * (s + 1) / substeps;
        const double tm = 0.5 * (ta + tb);
        const double l1 = rhs(y, ta, k1);
        const double l2 = rhs(y + 0.5 * dt * k1, tm, k2);
        const double l3 = rhs(y + 0.5 * dt * k2, tm, k3);
        const double l4 = rhs(y + dt * k3, tb, k4);
        y += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        c += dt / 6.0 * (l1 + 2.0 * l2 + 2.0 * l3 + l4);
      }
      return c;
    };
    const PhaseSpec& spec = problem.phases[pi];
    ps.interval_errors.assign(ps.node_tau.size() - 1, 0.0);
    for (size_t k = 0; k + 1 < ps.node_tau.size(); ++k)
    {
      const double tau0 = ps.node_tau[k], dtau = ps.node_tau[k + 1] - tau0;
      cost += integrate(x, tau0, dtau);
      Eigen::VectorXd local = ps.states.row(2 * k).transpose();
      integrate(local, tau0, dtau);
      const Eigen::VectorXd diff = local - ps.states.row(2 * k + 2).transpose();
      for (int i = 0; i < ni; ++i)
        ps.interval_errors[k] = std::max(ps.interval_errors[k], std::fabs(diff(i)) / spec.state_scale(i));
    }
    if (ni < nx)
    {
      const Eigen::VectorXd collocated_end = ps.states.row(ps.states.rows() - 1).transpose();
      x.tail(nx - ni) = collocated_end.tail(nx - ni);
    }
    ps.reintegrated_final_state = x;
    ps.reintegrated_cost = cost;
  }
  const PhaseSolution& last = sol.phases.back();
  sol.reintegration_error = last.reintegrated_final_state - last.states.row(last.states.rows() - 1).transpose();
  const PhaseSpec& last_spec = problem.phases.back();
  sol.scaled_reintegration_error = 0.0;
  for (int i = 0; i < last_spec.dynamics->numIntegratedStates(); ++i)
    sol.scaled_reintegration_error =
        std::max(sol.scaled_reintegration_error, std::fabs(sol.reintegration_error(i)) / last_spec.state_scale(i));
  sol.reintegration_within_tolerance =
      std::isinf(problem.reintegration_tolerance) || sol.scaled_reintegration_error <= problem.reintegration_tolerance;
  sol.accuracy_message.clear();
  if (!sol.reintegration_within_tolerance)
  {
    std::ostringstream m;
    m << "re-integration error " << sol.scaled_reintegration_error << " (scaled by state_scale) of phase '"
      << last_spec.name << "' exceeds reintegration_tolerance " << problem.reintegration_tolerance;
    sol.accuracy_message = m.str();
  }
}

void unpackSolution(const OcpProblem& problem, const VariableLayout& L, OcpSolution& sol)
{
  sol.phases.clear();
  double t0 = 0.0;
  for (size_t pi = 0; pi < problem.phases.size(); ++pi)
  {
    const PhaseLayout& pl = L.phases[pi];
    const PhaseDynamics& dyn = *problem.phases[pi].dynamics;
    PhaseSolution ps;
    ps.name = problem.phases[pi].name;
    ps.start_time = t0;
    ps.duration = sol.primal[pl.duration_index];
    ps.states.resize(pl.points, pl.nx);
    ps.controls.resize(pl.points, pl.nu);
    ps.algebraic.resize(pl.points, pl.nz);
    ps.path.resize(pl.points, pl.ng);
    ps.derivatives.resize(pl.points, pl.nx);
    ps.node_tau.assign(1, 0.0);
    for (double dt : pl.dtau)
      ps.node_tau.push_back(ps.node_tau.back() + dt);
    ps.node_tau.back() = 1.0;
    std::vector<double> out(pl.nout), inputs(pl.ne);
    double cost = 0.0;
    for (int j = 0; j < pl.points; ++j)
    {
      const double* w = &sol.primal[pl.pointVar(j)];
      std::copy(w, w + pl.nw, inputs.begin());
      if (pl.timed)
        inputs[pl.nw] = t0 + pl.tauOfPoint(j) * ps.duration;
      for (int i = 0; i < pl.nx; ++i)
        ps.states(j, i) = w[i];
      for (int i = 0; i < pl.nu; ++i)
        ps.controls(j, i) = w[pl.nx + i];
      for (int i = 0; i < pl.nz; ++i)
        ps.algebraic(j, i) = w[pl.nx + pl.nu + i];
      dyn.evaluate(inputs.data(), out.data(), nullptr);
      for (int i = 0; i < pl.nx; ++i)
        ps.derivatives(j, i) = out[i];
      for (int r = 0; r < pl.ng; ++r)
        ps.path(j, r) = out[pl.nx + r];
      cost += ps.duration * pl.quadratureWeight(j) * out[pl.nx + pl.ng];
      ps.time.push_back(t0 + pl.tauOfPoint(j) * ps.duration);
    }
    ps.lagrange_cost = cost;
    t0 += ps.duration;
    sol.phases.push_back(std::move(ps));
  }
}

}  // namespace ocp
}  // namespace uam_trajopt
