// Interpolation of a solved phase: Hermite cubic states, quadratic controls and algebraic variables.
#include <uam_trajopt/ocp.h>

#include <algorithm>

namespace uam_trajopt
{
namespace
{
/// Quadratic (Lagrange) interpolation through (0, a), (0.5, m), (1, b) at s in [0, 1].
Eigen::VectorXd quadratic(const Eigen::VectorXd& a, const Eigen::VectorXd& m, const Eigen::VectorXd& b, double s)
{
  return 2.0 * (s - 0.5) * (s - 1.0) * a - 4.0 * s * (s - 1.0) * m + 2.0 * s * (s - 0.5) * b;
}

/// Row-wise quadratic interpolation of Hermite-Simpson point values of phase ps (nodes and
/// midpoints, one row each) at normalized phase time tau in [0, 1] (clamped).
Eigen::VectorXd quadraticAt(const PhaseSolution& ps, const Eigen::MatrixXd& values, double tau)
{
  double s = 0.0;
  const int k = ps.intervalAt(tau, s);
  return quadratic(values.row(2 * k).transpose(), values.row(2 * k + 1).transpose(),
                   values.row(2 * k + 2).transpose(), s);
}

}  // namespace

std::vector<double> PhaseSolution::intervalLengths() const
{
  std::vector<double> dtau;
  for (size_t k = 0; k + 1 < node_tau.size(); ++k)
    dtau.push_back(node_tau[k + 1] - node_tau[k]);
  return dtau;
}

int PhaseSolution::intervalAt(double tau, double& s) const
{
  const int intervals = static_cast<int>(node_tau.size()) - 1;
  tau = std::max(0.0, std::min(1.0, tau));
  const int k = std::max(
      0, std::min(intervals - 1,
                  static_cast<int>(std::upper_bound(node_tau.begin(), node_tau.end(), tau) - node_tau.begin()) - 1));
  s = std::max(0.0, std::min(1.0, (tau - node_tau[k]) / (node_tau[k + 1] - node_tau[k])));
  return k;
}

Eigen::VectorXd PhaseSolution::stateAt(double tau) const
{
  double s = 0.0;
  const int k = intervalAt(tau, s);
  const double h = duration * (node_tau[k + 1] - node_tau[k]);
  // Cubic Hermite on the interval from the node values and slopes f (Betts eq. 4.104).
  const Eigen::VectorXd xa = states.row(2 * k).transpose(), xb = states.row(2 * k + 2).transpose();
  const Eigen::VectorXd fa = derivatives.row(2 * k).transpose() * h, fb = derivatives.row(2 * k + 2).transpose() * h;
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s, h01 = -2 * s * s * s + 3 * s * s,
               h11 = s * s * s - s * s;
  return h00 * xa + h10 * fa + h01 * xb + h11 * fb;
}

Eigen::VectorXd PhaseSolution::controlAt(double tau) const
{
  return quadraticAt(*this, controls, tau);
}

Eigen::VectorXd PhaseSolution::algebraicAt(double tau) const
{
  return quadraticAt(*this, algebraic, tau);
}

}  // namespace uam_trajopt
