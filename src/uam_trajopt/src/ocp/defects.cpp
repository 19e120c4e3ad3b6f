// Separated Hermite-Simpson defects of one phase. Per interval k with nodes a = 2k, b = 2k + 2 and
// midpoint m = 2k + 1, step h = T dtau_k:
//   D1 = x_m - (x_a + x_b)/2 - h/8 (f_a - f_b) = 0       (Hermite interpolation at the midpoint)
//   D2 = x_b - x_a - h/6 (f_a + 4 f_m + f_b) = 0           (Simpson quadrature)
// (Betts, Practical Methods for Optimal Control, 2nd ed., sec. 4.6.6).
#include <uam_trajopt/ocp_sets.h>

namespace uam_trajopt
{
namespace ocp
{
namespace
{
class DefectSet : public ConstraintSet
{
public:
  DefectSet(const OcpProblem& problem, const VariableLayout& vars, size_t phase)
    : spec_(problem.phases[phase]), pl_(vars.phases[phase]), phase_(phase)
  {
  }
  int rows() const override { return 2 * pl_.nx * pl_.intervals; }
  bool isDefect() const override { return true; }
  void bounds(double* lower, double* upper) const override
  {
    for (int r = 0; r < rows(); ++r)
      lower[r] = upper[r] = 0.0;
  }
  void scaling(double* g_scaling) const override
  {
    for (int k = 0; k < pl_.intervals; ++k)
      for (int d = 0; d < 2; ++d)
        for (int i = 0; i < pl_.nx; ++i)
          g_scaling[(2 * k + d) * pl_.nx + i] = 1.0 / spec_.state_scale(i);
  }
  void values(const EvalContext& c, double* g) const override
  {
    const double T = c.x[pl_.duration_index];
    const double* x = c.x;
    for (int k = 0; k < pl_.intervals; ++k)
    {
      const int a = 2 * k, mi = 2 * k + 1, b = 2 * k + 2;
      const double h = T * pl_.dtau[k];
      const double *oa = c.points.out(phase_, a), *om = c.points.out(phase_, mi), *ob = c.points.out(phase_, b);
      for (int i = 0; i < pl_.nx; ++i)
      {
        const double xa = x[pl_.pointVar(a) + i], xm = x[pl_.pointVar(mi) + i], xb = x[pl_.pointVar(b) + i];
        g[(2 * k) * pl_.nx + i] = xm - 0.5 * (xa + xb) - h / 8.0 * (oa[i] - ob[i]);
        g[(2 * k + 1) * pl_.nx + i] = xb - xa - h / 6.0 * (oa[i] + 4.0 * om[i] + ob[i]);
      }
    }
  }
  int jacobianNonzeros() const override
  {
    const int time_columns = pl_.timed ? static_cast<int>(pl_.time_durations.size()) : 0;
    return pl_.intervals * pl_.nx * ((2 * pl_.nw + 2) + (3 * pl_.nw + 1)) + rows() * time_columns;
  }
  void jacobianStructure(int* rows, int* cols) const override { visit(nullptr, rows, cols, nullptr); }
  void jacobianValues(const EvalContext& c, double* values) const override { visit(&c, nullptr, nullptr, values); }
  void addPointWeights(const EvalContext&, const double* lambda, PointWeights& w) const override
  {
    std::vector<double>& timed = w.timed[phase_];
    const int nout = pl_.nout;
    for (int k = 0; k < pl_.intervals; ++k)
    {
      const int pa = 2 * k, pm = 2 * k + 1, pb = 2 * k + 2;
      const double dt = pl_.dtau[k];
      for (int i = 0; i < pl_.nx; ++i)
      {
        const double mu1 = lambda[(2 * k) * pl_.nx + i];
        const double mu2 = lambda[(2 * k + 1) * pl_.nx + i];
        timed[pa * nout + i] += -dt / 8.0 * mu1 - dt / 6.0 * mu2;
        timed[pb * nout + i] += dt / 8.0 * mu1 - dt / 6.0 * mu2;
        timed[pm * nout + i] += -4.0 * dt / 6.0 * mu2;
      }
    }
  }
  /// Simpson-defect multipliers approximate the costate and carry over; Hermite-defect ones scale
  /// with the interval length.
  void refineMultipliers(const MeshTransfer& t, const double* coarse, double* fine) const override
  {
    for (int kn = 0; kn < pl_.intervals; ++kn)
    {
      double h_ratio = 1.0;
      const int k = t.coarseInterval(phase_, kn, h_ratio);
      for (int i = 0; i < pl_.nx; ++i)
      {
        fine[2 * kn * pl_.nx + i] = h_ratio * coarse[2 * k * pl_.nx + i];
        fine[(2 * kn + 1) * pl_.nx + i] = coarse[(2 * k + 1) * pl_.nx + i];
      }
    }
  }

private:
  /// Structure (rows/cols) or values, in the same order.
  void visit(const EvalContext* c, int* rows, int* cols, double* values) const
  {
    int n = 0;
    auto put = [&](int r, int col, double v) {
      if (values)
        values[n] = v;
      else
      {
        rows[n] = r;
        cols[n] = col;
      }
      ++n;
    };
    const double T = c ? c->x[pl_.duration_index] : 0.0;
    const int nw = pl_.nw, ne = pl_.ne;
    for (int ki = 0; ki < pl_.intervals; ++ki)
    {
      const int a = 2 * ki, mi = 2 * ki + 1, b = 2 * ki + 2;
      const double dt = pl_.dtau[ki];
      const double h = T * dt;
      const double* Ja = c ? c->points.jac(phase_, a) : nullptr;
      const double* Jm = c ? c->points.jac(phase_, mi) : nullptr;
      const double* Jb = c ? c->points.jac(phase_, b) : nullptr;
      const double* fa = c ? c->points.out(phase_, a) : nullptr;
      const double* fm = c ? c->points.out(phase_, mi) : nullptr;
      const double* fb = c ? c->points.out(phase_, b) : nullptr;
      auto jf = [&](const double* J, int i, int col) { return J ? J[i * ne + col] : 0.0; };
      for (int i = 0; i < pl_.nx; ++i)
      {
        const int r1 = (2 * ki) * pl_.nx + i;
        for (int col = 0; col < nw; ++col)
          put(r1, pl_.pointVar(a) + col, (col == i ? -0.5 : 0.0) - h / 8.0 * jf(Ja, i, col));
        put(r1, pl_.pointVar(mi) + i, 1.0);
        for (int col = 0; col < nw; ++col)
          put(r1, pl_.pointVar(b) + col, (col == i ? -0.5 : 0.0) + h / 8.0 * jf(Jb, i, col));
        put(r1, pl_.duration_index, c ? -dt / 8.0 * (fa[i] - fb[i]) : 0.0);
      }
      for (int i = 0; i < pl_.nx; ++i)
      {
        const int r2 = (2 * ki + 1) * pl_.nx + i;
        for (int col = 0; col < nw; ++col)
          put(r2, pl_.pointVar(a) + col, (col == i ? -1.0 : 0.0) - h / 6.0 * jf(Ja, i, col));
        for (int col = 0; col < nw; ++col)
          put(r2, pl_.pointVar(mi) + col, -4.0 * h / 6.0 * jf(Jm, i, col));
        for (int col = 0; col < nw; ++col)
          put(r2, pl_.pointVar(b) + col, (col == i ? 1.0 : 0.0) - h / 6.0 * jf(Jb, i, col));
        put(r2, pl_.duration_index, c ? -dt / 6.0 * (fa[i] + 4.0 * fm[i] + fb[i]) : 0.0);
      }
    }
    if (!pl_.timed)
      return;
    // f depends on t = sum of durations: d f_j / d T_q = (d f_j / dt) (d t_j / d T_q)
    for (int ki = 0; ki < pl_.intervals; ++ki)
    {
      const int a = 2 * ki, mi = 2 * ki + 1, b = 2 * ki + 2;
      const double h = T * pl_.dtau[ki];
      const double* Ja = c ? c->points.jac(phase_, a) : nullptr;
      const double* Jm = c ? c->points.jac(phase_, mi) : nullptr;
      const double* Jb = c ? c->points.jac(phase_, b) : nullptr;
      auto ft = [&](const double* J, int i, int point, size_t q) {
        return J ? J[i * ne + nw] * pl_.timeDerivative(q, point) : 0.0;
      };
      for (int d = 0; d < 2; ++d)
        for (int i = 0; i < pl_.nx; ++i)
          for (size_t q = 0; q < pl_.time_durations.size(); ++q)
            put((2 * ki + d) * pl_.nx + i, pl_.time_durations[q],
                d == 0 ? -h / 8.0 * (ft(Ja, i, a, q) - ft(Jb, i, b, q))
                       : -h / 6.0 * (ft(Ja, i, a, q) + 4.0 * ft(Jm, i, mi, q) + ft(Jb, i, b, q)));
    }
  }

  const PhaseSpec& spec_;
  const PhaseLayout& pl_;
  size_t phase_;
};
}  // namespace

std::unique_ptr<ConstraintSet> makeDefectSet(const OcpProblem& problem, const VariableLayout& vars, size_t phase)
{
  return std::make_unique<DefectSet>(problem, vars, phase);
}

}  // namespace ocp
}  // namespace uam_trajopt
