// Test helper: a PhaseDynamics point Jacobian against central differences of its evaluate().
#pragma once

#include <gtest/gtest.h>
#include <uam_trajopt/ocp.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace uam_trajopt_test
{
/// Expects every analytic entry d out_r / d w_c at point w to match the central difference with
/// step 1e-6 max(1, |w_c|), within 1e-6 relative to the entry's size + 1e-6.
inline void expectJacobianMatchesCentralDifferences(const uam_trajopt::PhaseDynamics& d, const std::vector<double>& w)
{
  const int n = d.numPointVariables(), m = d.numOutputs();
  ASSERT_EQ(static_cast<int>(w.size()), n);
  std::vector<double> out(m), jac(m * n), op(m), om(m);
  d.evaluate(w.data(), out.data(), jac.data());
  for (int c = 0; c < n; ++c)
  {
    const double step = 1e-6 * std::max(1.0, std::fabs(w[c]));
    std::vector<double> wp = w, wm = w;
    wp[c] += step;
    wm[c] -= step;
    d.evaluate(wp.data(), op.data(), nullptr);
    d.evaluate(wm.data(), om.data(), nullptr);
    for (int r = 0; r < m; ++r)
    {
      const double fd = (op[r] - om[r]) / (2.0 * step);
      EXPECT_NEAR(jac[r * n + c], fd, 1e-6 * std::max(1.0, std::fabs(fd)) + 1e-6) << "row " << r << " col " << c;
    }
  }
}
}  // namespace uam_trajopt_test
