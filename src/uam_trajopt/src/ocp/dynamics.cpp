// PhaseDynamics defaults (difference Hessian) and PhaseSpec allocation.
#include <uam_trajopt/ocp.h>

#include <algorithm>
#include <cmath>

namespace uam_trajopt
{
namespace
{
Eigen::VectorXd filled(int n, double v) { return Eigen::VectorXd::Constant(n, v); }
}  // namespace

void PhaseDynamics::hessian(const double* w, const double* weights, double* H) const
{
  std::vector<int> all(numEvaluationInputs());
  for (size_t c = 0; c < all.size(); ++c)
    all[c] = static_cast<int>(c);
  differenceHessian(w, weights, H, all);
}

void PhaseDynamics::differenceHessian(const double* w, const double* weights, double* H,
                                      const std::vector<int>& columns) const
{
  const int n = numEvaluationInputs(), m = numOutputs();
  std::fill(H, H + n * n, 0.0);
  // the perturbed point, the outputs and the two Jacobians; on the stack for the usual sizes (this
  // runs at every collocation point of every Hessian evaluation)
  const size_t need = static_cast<size_t>(n) + m + 2 * static_cast<size_t>(m) * n;
  constexpr size_t kStackDoubles = 512;
  double stack[kStackDoubles];
  std::vector<double> heap(need > kStackDoubles ? need : 0);
  double* const wp = need > kStackDoubles ? heap.data() : stack;
  double *const out = wp + n, *const jp = out + m, *const jm = jp + static_cast<size_t>(m) * n;
  std::copy(w, w + n, wp);
  for (const int c : columns)
  {
    const double step = 1e-6 * std::max(1.0, std::fabs(w[c]));
    wp[c] = w[c] + step;
    evaluate(wp, out, jp);
    wp[c] = w[c] - step;
    evaluate(wp, out, jm);
    wp[c] = w[c];
    for (const int r : columns)
    {
      double s = 0.0;
      for (int o = 0; o < m; ++o)
        s += weights[o] * (jp[o * n + r] - jm[o * n + r]);
      H[r * n + c] = s / (2.0 * step);
    }
  }
  for (const int r : columns)
    for (const int c : columns)
      if (c < r)
        H[r * n + c] = H[c * n + r] = 0.5 * (H[r * n + c] + H[c * n + r]);
}

void PhaseSpec::initialize(std::shared_ptr<const PhaseDynamics> phase_dynamics, const std::string& phase_name,
                           int num_intervals)
{
  dynamics = std::move(phase_dynamics);
  name = phase_name;
  intervals = num_intervals;
  const int nx = dynamics->numStates(), nu = dynamics->numControls(), nz = dynamics->numAlgebraic(),
            ng = dynamics->numPathConstraints();
  const double inf = std::numeric_limits<double>::infinity();
  state_lower = initial_state_lower = final_state_lower = filled(nx, -inf);
  state_upper = initial_state_upper = final_state_upper = filled(nx, inf);
  control_lower = filled(nu, -inf);
  control_upper = filled(nu, inf);
  algebraic_lower = filled(nz, -inf);
  algebraic_upper = filled(nz, inf);
  path_lower = filled(ng, -inf);
  path_upper = filled(ng, inf);
  state_scale = filled(nx, 1.0);
  control_scale = filled(nu, 1.0);
  algebraic_scale = filled(nz, 1.0);
  path_scale = filled(ng, 1.0);
  guess_initial_state = guess_final_state = filled(nx, 0.0);
  guess_control = filled(nu, 0.0);
  guess_algebraic = filled(nz, 0.0);
}

}  // namespace uam_trajopt
