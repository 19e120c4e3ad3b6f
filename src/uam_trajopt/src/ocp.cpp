// Multiphase OCP transcription by separated Hermite-Simpson collocation and its Ipopt solve.
// Per interval k with nodes a = 2k, b = 2k + 2 and midpoint m = 2k + 1, step h = T dtau_k:
//   D1 = x_m - (x_a + x_b)/2 - h/8 (f_a - f_b) = 0       (Hermite interpolation at the midpoint)
//   D2 = x_b - x_a - h/6 (f_a + 4 f_m + f_b) = 0           (Simpson quadrature)
// and the Lagrange cost is integrated by the same Simpson rule (Betts, Practical Methods for
// Optimal Control, 2nd ed., sec. 4.6.6). Path constraints hold at nodes and midpoints.
#include <uam_trajopt/ocp.h>
#include <uam_trajopt/ipopt_linear_solver.h>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <sstream>

namespace uam_trajopt
{
namespace
{
constexpr double kInf = 1e20;  // Ipopt's default nlp_upper_bound_inf
constexpr double kLongestTimeLimitS = 1e9;  // larger max_cpu_time_s (inf included): no limit in practice

double clampInf(double v) { return std::max(-kInf, std::min(kInf, v)); }

std::string shortNumber(double v)
{
  std::ostringstream out;
  out << v;
  return out.str();
}

Eigen::VectorXd filled(int n, double v) { return Eigen::VectorXd::Constant(n, v); }

bool sized(const Eigen::VectorXd& v, int n) { return v.size() == n; }

/// Index bookkeeping of one transcribed phase.
struct PhaseLayout
{
  int nx = 0, nu = 0, nz = 0, ng = 0, nw = 0, nout = 0;
  int intervals = 0, points = 0;
  int var_offset = 0;       // first point variable
  int duration_index = 0;   // duration variable
  int defect_offset = 0;    // first defect row
  int path_offset = 0;      // first path row
  std::vector<double> dtau; // normalized interval lengths
  int pointVar(int j) const { return var_offset + j * nw; }
  double tauOfPoint(int j) const
  {
    double tau = 0.0;
    const int k = j / 2;
    for (int i = 0; i < k; ++i)
      tau += dtau[i];
    if (j % 2 == 1)
      tau += 0.5 * dtau[k];
    return j == points - 1 ? 1.0 : tau;
  }
};

struct Layout
{
  std::vector<PhaseLayout> phases;
  int num_vars = 0, num_cons = 0;
  int linkage_offset = 0, event_offset = 0;
  struct LinkageRow
  {
    int linkage, from, to;  // linkage index, state index in its phase and in the next phase
  };
  std::vector<LinkageRow> linkage_rows;
};

/// Normalized interval lengths of a phase (sum 1): its interval_fractions, or uniform.
std::vector<double> intervalLengths(const PhaseSpec& ph)
{
  if (ph.interval_fractions.empty())
    return std::vector<double>(ph.intervals, 1.0 / ph.intervals);
  double total = 0.0;
  for (double f : ph.interval_fractions)
    total += f;
  std::vector<double> dtau;
  for (double f : ph.interval_fractions)
    dtau.push_back(f / total);
  return dtau;
}

Layout buildLayout(const OcpProblem& p)
{
  Layout L;
  int v = 0, c = 0;
  for (const auto& ph : p.phases)
  {
    PhaseLayout pl;
    pl.nx = ph.dynamics->numStates();
    pl.nu = ph.dynamics->numControls();
    pl.nz = ph.dynamics->numAlgebraic();
    pl.ng = ph.dynamics->numPathConstraints();
    pl.nw = pl.nx + pl.nu + pl.nz;
    pl.nout = pl.nx + pl.ng + 1;
    pl.intervals = ph.intervals;
    pl.points = 2 * ph.intervals + 1;
    pl.dtau = intervalLengths(ph);
    pl.var_offset = v;
    v += pl.points * pl.nw;
    pl.duration_index = v++;
    pl.defect_offset = c;
    c += 2 * pl.nx * pl.intervals;
    pl.path_offset = c;
    c += pl.ng * pl.points;
    L.phases.push_back(pl);
  }
  L.linkage_offset = c;
  for (size_t li = 0; li < p.linkages.size(); ++li)
  {
    const auto& lk = p.linkages[li];
    const size_t n = lk.states.empty() ? static_cast<size_t>(L.phases[lk.phase].nx) : lk.states.size();
    for (size_t k = 0; k < n; ++k)
      L.linkage_rows.push_back({static_cast<int>(li), lk.states.empty() ? static_cast<int>(k) : lk.states[k],
                                lk.nextIndex(k)});
  }
  c += static_cast<int>(L.linkage_rows.size());
  L.event_offset = c;
  c += static_cast<int>(p.events.size());
  L.num_vars = v;
  L.num_cons = c;
  return L;
}

int endpointVariable(const Layout& L, const EndpointTerm& t)
{
  const PhaseLayout& pl = L.phases[t.phase];
  switch (t.kind)
  {
    case EndpointKind::InitialState:
      return pl.pointVar(0) + t.index;
    case EndpointKind::FinalState:
      return pl.pointVar(pl.points - 1) + t.index;
    case EndpointKind::Duration:
    default:
      return pl.duration_index;
  }
}

std::vector<int> structureOf(const OcpProblem& p)
{
  std::vector<int> s;
  for (const auto& ph : p.phases)
  {
    s.push_back(ph.intervals);
    // the interval lengths (to 1e-9) are part of the structure
    long mesh_hash = 0;
    for (double dtau : intervalLengths(ph))
      mesh_hash = (mesh_hash * 31 + std::lround(dtau * 1e9)) % 2147483647L;
    s.push_back(static_cast<int>(mesh_hash));
    s.push_back(ph.dynamics->numPointVariables());
    s.push_back(ph.dynamics->numPathConstraints());
  }
  s.push_back(static_cast<int>(p.linkages.size()));
  s.push_back(static_cast<int>(p.events.size()));
  return s;
}

/// Interval lengths of a solved phase (normalized, from its node times).
std::vector<double> intervalLengths(const PhaseSolution& ps)
{
  std::vector<double> dtau;
  for (size_t k = 0; k + 1 < ps.node_tau.size(); ++k)
    dtau.push_back(ps.node_tau[k + 1] - ps.node_tau[k]);
  return dtau;
}

/// Phase `ph` takes the mesh (intervals and their lengths) of the solved phase `ps`.
void adoptMesh(PhaseSpec& ph, const PhaseSolution& ps)
{
  ph.interval_fractions = intervalLengths(ps);
  ph.intervals = static_cast<int>(ph.interval_fractions.size());
}

/// `problem` on the mesh of `solution` (same phases, the solution's intervals and lengths).
OcpProblem onMeshOfSolution(const OcpProblem& problem, const OcpSolution& solution)
{
  OcpProblem p = problem;
  for (size_t pi = 0; pi < p.phases.size() && pi < solution.phases.size(); ++pi)
    adoptMesh(p.phases[pi], solution.phases[pi]);
  return p;
}

/// True if `solution` (with its multipliers) solved `problem` on another mesh: its vectors fit the
/// layout of the problem on the solution's mesh.
bool multipliersCarryOver(const OcpProblem& problem, const OcpSolution& solution)
{
  if (solution.phases.size() != problem.phases.size() || solution.constraint_multipliers.empty())
    return false;
  const Layout C = buildLayout(onMeshOfSolution(problem, solution));
  return C.num_vars == static_cast<int>(solution.bound_multipliers_lower.size()) &&
         C.num_vars == static_cast<int>(solution.bound_multipliers_upper.size()) &&
         C.num_cons == static_cast<int>(solution.constraint_multipliers.size());
}

/// Ipopt adapter. Point evaluations (values and Jacobians) are cached per primal iterate.
class OcpNlp : public Ipopt::TNLP
{
public:
  OcpNlp(const OcpProblem& problem, const SolverOptions& options, OcpSolution& solution)
    : p_(problem), opt_(options), sol_(solution), L_(buildLayout(problem))
  {
    for (const auto& pl : L_.phases)
    {
      out_.emplace_back(pl.points * pl.nout, 0.0);
      jac_.emplace_back(pl.points * pl.nout * pl.nw, 0.0);
    }
  }

  const Layout& layout() const { return L_; }

  /// Start from the warm start's multipliers carried to this mesh (refinedMultipliers); solveOcp
  /// decides it once, with the Ipopt options that keep them.
  void carryMultipliersFromCoarserMesh() { carry_multipliers_ = true; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override
  {
    n = L_.num_vars;
    m = L_.num_cons;
    nnz_jac = static_cast<int>(jacobianStructureCount());
    nnz_h = static_cast<int>(hessianStructureCount());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m, Ipopt::Number* gl,
                       Ipopt::Number* gu) override
  {
    for (size_t pi = 0; pi < p_.phases.size(); ++pi)
    {
      const PhaseSpec& ph = p_.phases[pi];
      const PhaseLayout& pl = L_.phases[pi];
      for (int j = 0; j < pl.points; ++j)
      {
        const int o = pl.pointVar(j);
        for (int i = 0; i < pl.nx; ++i)
        {
          double lo = ph.state_lower(i), hi = ph.state_upper(i);
          if (j == 0)
          {
            lo = std::max(lo, ph.initial_state_lower(i));
            hi = std::min(hi, ph.initial_state_upper(i));
          }
          if (j == pl.points - 1)
          {
            lo = std::max(lo, ph.final_state_lower(i));
            hi = std::min(hi, ph.final_state_upper(i));
          }
          xl[o + i] = clampInf(lo);
          xu[o + i] = clampInf(hi);
        }
        for (int i = 0; i < pl.nu; ++i)
        {
          xl[o + pl.nx + i] = clampInf(ph.control_lower(i));
          xu[o + pl.nx + i] = clampInf(ph.control_upper(i));
        }
        for (int i = 0; i < pl.nz; ++i)
        {
          xl[o + pl.nx + pl.nu + i] = clampInf(ph.algebraic_lower(i));
          xu[o + pl.nx + pl.nu + i] = clampInf(ph.algebraic_upper(i));
        }
      }
      xl[pl.duration_index] = ph.duration_lower;
      xu[pl.duration_index] = ph.duration_upper;
      for (int r = 0; r < 2 * pl.nx * pl.intervals; ++r)
        gl[pl.defect_offset + r] = gu[pl.defect_offset + r] = 0.0;
      for (int j = 0; j < pl.points; ++j)
        for (int r = 0; r < pl.ng; ++r)
        {
          gl[pl.path_offset + j * pl.ng + r] = clampInf(ph.path_lower(r));
          gu[pl.path_offset + j * pl.ng + r] = clampInf(ph.path_upper(r));
        }
    }
    for (size_t r = 0; r < L_.linkage_rows.size(); ++r)
      gl[L_.linkage_offset + r] = gu[L_.linkage_offset + r] = 0.0;
    for (size_t e = 0; e < p_.events.size(); ++e)
    {
      gl[L_.event_offset + e] = clampInf(p_.events[e].lower);
      gu[L_.event_offset + e] = clampInf(p_.events[e].upper);
    }
    (void)n;
    (void)m;
    return true;
  }

  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n,
                              Ipopt::Number* x_scaling, bool& use_g_scaling, Ipopt::Index m,
                              Ipopt::Number* g_scaling) override
  {
    obj_scaling = 1.0 / p_.objective_scale;
    use_x_scaling = true;
    use_g_scaling = true;
    for (size_t pi = 0; pi < p_.phases.size(); ++pi)
    {
      const PhaseSpec& ph = p_.phases[pi];
      const PhaseLayout& pl = L_.phases[pi];
      for (int j = 0; j < pl.points; ++j)
      {
        const int o = pl.pointVar(j);
        for (int i = 0; i < pl.nx; ++i)
          x_scaling[o + i] = 1.0 / ph.state_scale(i);
        for (int i = 0; i < pl.nu; ++i)
          x_scaling[o + pl.nx + i] = 1.0 / ph.control_scale(i);
        for (int i = 0; i < pl.nz; ++i)
          x_scaling[o + pl.nx + pl.nu + i] = 1.0 / ph.algebraic_scale(i);
      }
      x_scaling[pl.duration_index] = 1.0 / ph.duration_scale;
      for (int k = 0; k < pl.intervals; ++k)
        for (int d = 0; d < 2; ++d)
          for (int i = 0; i < pl.nx; ++i)
            g_scaling[pl.defect_offset + (2 * k + d) * pl.nx + i] = 1.0 / ph.state_scale(i);
      for (int j = 0; j < pl.points; ++j)
        for (int r = 0; r < pl.ng; ++r)
          g_scaling[pl.path_offset + j * pl.ng + r] = 1.0 / ph.path_scale(r);
    }
    for (size_t r = 0; r < L_.linkage_rows.size(); ++r)
    {
      const auto& lk = p_.linkages[L_.linkage_rows[r].linkage];
      g_scaling[L_.linkage_offset + r] = 1.0 / p_.phases[lk.phase].state_scale(L_.linkage_rows[r].from);
    }
    for (size_t e = 0; e < p_.events.size(); ++e)
      g_scaling[L_.event_offset + e] = 1.0 / p_.events[e].scale;
    (void)n;
    (void)m;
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
        initialGuess(x, ws);
    }
    if (init_z)
    {
      if (direct && static_cast<int>(ws->bound_multipliers_lower.size()) == n)
      {
        std::copy(ws->bound_multipliers_lower.begin(), ws->bound_multipliers_lower.end(), z_L);
        std::copy(ws->bound_multipliers_upper.begin(), ws->bound_multipliers_upper.end(), z_U);
      }
      else
        for (int i = 0; i < n; ++i)
          z_L[i] = z_U[i] = 0.0;
    }
    if (init_lambda)
    {
      if (direct && static_cast<int>(ws->constraint_multipliers.size()) == m)
        std::copy(ws->constraint_multipliers.begin(), ws->constraint_multipliers.end(), lambda);
      else
        for (int i = 0; i < m; ++i)
          lambda[i] = 0.0;
    }
    if (!direct && (init_z || init_lambda) && carry_multipliers_)
      refinedMultipliers(*ws, z_L, z_U, lambda);
    return true;
  }

  /// Multipliers of a coarser-mesh solution carried to this (refined) mesh. Per point, the bound and
  /// path multipliers scale with the point's quadrature weight (the objective's share of the
  /// stationarity condition does); Simpson-defect multipliers approximate the costate and carry over;
  /// Hermite-defect multipliers scale with the interval length; durations, linkages, events copy.
  void refinedMultipliers(const OcpSolution& ws, double* z_L, double* z_U, double* lambda) const
  {
    const Layout C = buildLayout(onMeshOfSolution(p_, ws));
    for (size_t pi = 0; pi < p_.phases.size(); ++pi)
    {
      const PhaseLayout &pl = L_.phases[pi], &pc = C.phases[pi];
      const PhaseSolution& old = ws.phases[pi];
      for (int j = 0; j < pl.points; ++j)
      {
        double s = 0.0;
        const int k = old.intervalAt(pl.tauOfPoint(j), s);
        const int jc = s < 0.25 ? 2 * k : (s < 0.75 ? 2 * k + 1 : 2 * k + 2);
        const double ratio = quadratureWeight(pl, j) / std::max(1e-300, quadratureWeight(pc, jc));
        for (int c = 0; c < pl.nw; ++c)
        {
          z_L[pl.pointVar(j) + c] = ratio * ws.bound_multipliers_lower[pc.pointVar(jc) + c];
          z_U[pl.pointVar(j) + c] = ratio * ws.bound_multipliers_upper[pc.pointVar(jc) + c];
        }
        for (int r = 0; r < pl.ng; ++r)
          lambda[pl.path_offset + j * pl.ng + r] = ratio * ws.constraint_multipliers[pc.path_offset + jc * pl.ng + r];
      }
      z_L[pl.duration_index] = ws.bound_multipliers_lower[pc.duration_index];
      z_U[pl.duration_index] = ws.bound_multipliers_upper[pc.duration_index];
      for (int kn = 0; kn < pl.intervals; ++kn)
      {
        double s = 0.0;
        const int k = old.intervalAt(pl.tauOfPoint(2 * kn + 1), s);
        const double h_ratio = pl.dtau[kn] / pc.dtau[k];
        for (int i = 0; i < pl.nx; ++i)
        {
          lambda[pl.defect_offset + 2 * kn * pl.nx + i] = h_ratio * ws.constraint_multipliers[pc.defect_offset + 2 * k * pl.nx + i];
          lambda[pl.defect_offset + (2 * kn + 1) * pl.nx + i] =
              ws.constraint_multipliers[pc.defect_offset + (2 * k + 1) * pl.nx + i];
        }
      }
    }
    for (size_t r = 0; r < L_.linkage_rows.size(); ++r)
      lambda[L_.linkage_offset + r] = ws.constraint_multipliers[C.linkage_offset + r];
    for (size_t e = 0; e < p_.events.size(); ++e)
      lambda[L_.event_offset + e] = ws.constraint_multipliers[C.event_offset + e];
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj) override
  {
    if (!update(x, new_x))
      return false;
    obj = 0.0;
    for (size_t pi = 0; pi < p_.phases.size(); ++pi)
    {
      const PhaseLayout& pl = L_.phases[pi];
      const double T = x[pl.duration_index];
      for (int j = 0; j < pl.points; ++j)
        obj += p_.lagrange_weight * T * quadratureWeight(pl, j) * out_[pi][j * pl.nout + pl.nx + pl.ng];
    }
    for (const auto& t : p_.mayer)
      obj += t.coefficient * x[endpointVariable(L_, t)];
    return true;
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad) override
  {
    if (!update(x, new_x))
      return false;
    std::fill(grad, grad + n, 0.0);
    for (size_t pi = 0; pi < p_.phases.size(); ++pi)
    {
      const PhaseLayout& pl = L_.phases[pi];
      const double T = x[pl.duration_index];
      for (int j = 0; j < pl.points; ++j)
      {
        const double wq = p_.lagrange_weight * quadratureWeight(pl, j);
        const int row = pl.nx + pl.ng;
        grad[pl.duration_index] += wq * out_[pi][j * pl.nout + row];
        const double* J = &jac_[pi][(j * pl.nout + row) * pl.nw];
        for (int c = 0; c < pl.nw; ++c)
          grad[pl.pointVar(j) + c] += wq * T * J[c];
      }
    }
    for (const auto& t : p_.mayer)
      grad[endpointVariable(L_, t)] += t.coefficient;
    return true;
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Number* g) override
  {
    if (!update(x, new_x))
      return false;
    for (size_t pi = 0; pi < p_.phases.size(); ++pi)
    {
      const PhaseLayout& pl = L_.phases[pi];
      const double T = x[pl.duration_index];
      const std::vector<double>& o = out_[pi];
      for (int k = 0; k < pl.intervals; ++k)
      {
        const int a = 2 * k, mi = 2 * k + 1, b = 2 * k + 2;
        const double h = T * pl.dtau[k];
        for (int i = 0; i < pl.nx; ++i)
        {
          const double xa = x[pl.pointVar(a) + i], xm = x[pl.pointVar(mi) + i], xb = x[pl.pointVar(b) + i];
          const double fa = o[a * pl.nout + i], fm = o[mi * pl.nout + i], fb = o[b * pl.nout + i];
          g[pl.defect_offset + (2 * k) * pl.nx + i] = xm - 0.5 * (xa + xb) - h / 8.0 * (fa - fb);
          g[pl.defect_offset + (2 * k + 1) * pl.nx + i] = xb - xa - h / 6.0 * (fa + 4.0 * fm + fb);
        }
      }
      for (int j = 0; j < pl.points; ++j)
        for (int r = 0; r < pl.ng; ++r)
          g[pl.path_offset + j * pl.ng + r] = o[j * pl.nout + pl.nx + r];
    }
    for (size_t r = 0; r < L_.linkage_rows.size(); ++r)
    {
      const auto& row = L_.linkage_rows[r];
      const auto& lk = p_.linkages[row.linkage];
      const PhaseLayout& from = L_.phases[lk.phase];
      const PhaseLayout& to = L_.phases[lk.phase + 1];
      g[L_.linkage_offset + r] = x[from.pointVar(from.points - 1) + row.from] - x[to.pointVar(0) + row.to];
    }
    for (size_t e = 0; e < p_.events.size(); ++e)
    {
      double s = 0.0;
      for (const auto& t : p_.events[e].terms)
        s += t.coefficient * x[endpointVariable(L_, t)];
      g[L_.event_offset + e] = s;
    }
    return true;
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override
  {
    if (values && !update(x, new_x))
      return false;
    size_t k = 0;
    auto put = [&](int r, int c, double v) {
      if (values)
        values[k] = v;
      else
      {
        iRow[k] = r;
        jCol[k] = c;
      }
      ++k;
    };
    for (size_t pi = 0; pi < p_.phases.size(); ++pi)
    {
      const PhaseLayout& pl = L_.phases[pi];
      const double T = values ? x[pl.duration_index] : 0.0;
      const std::vector<double>& o = out_[pi];
      const std::vector<double>& J = jac_[pi];
      auto jf = [&](int point, int i, int c) { return values ? J[(point * pl.nout + i) * pl.nw + c] : 0.0; };
      auto fv = [&](int point, int i) { return values ? o[point * pl.nout + i] : 0.0; };
      for (int ki = 0; ki < pl.intervals; ++ki)
      {
        const int a = 2 * ki, mi = 2 * ki + 1, b = 2 * ki + 2;
        const double dt = pl.dtau[ki];
        const double h = T * dt;
        for (int i = 0; i < pl.nx; ++i)
        {
          const int r1 = pl.defect_offset + (2 * ki) * pl.nx + i;
          for (int c = 0; c < pl.nw; ++c)
            put(r1, pl.pointVar(a) + c, (c == i ? -0.5 : 0.0) - h / 8.0 * jf(a, i, c));
          put(r1, pl.pointVar(mi) + i, 1.0);
          for (int c = 0; c < pl.nw; ++c)
            put(r1, pl.pointVar(b) + c, (c == i ? -0.5 : 0.0) + h / 8.0 * jf(b, i, c));
          put(r1, pl.duration_index, -dt / 8.0 * (fv(a, i) - fv(b, i)));
        }
        for (int i = 0; i < pl.nx; ++i)
        {
          const int r2 = pl.defect_offset + (2 * ki + 1) * pl.nx + i;
          for (int c = 0; c < pl.nw; ++c)
            put(r2, pl.pointVar(a) + c, (c == i ? -1.0 : 0.0) - h / 6.0 * jf(a, i, c));
          for (int c = 0; c < pl.nw; ++c)
            put(r2, pl.pointVar(mi) + c, -4.0 * h / 6.0 * jf(mi, i, c));
          for (int c = 0; c < pl.nw; ++c)
            put(r2, pl.pointVar(b) + c, (c == i ? 1.0 : 0.0) - h / 6.0 * jf(b, i, c));
          put(r2, pl.duration_index, -dt / 6.0 * (fv(a, i) + 4.0 * fv(mi, i) + fv(b, i)));
        }
      }
      for (int j = 0; j < pl.points; ++j)
        for (int r = 0; r < pl.ng; ++r)
          for (int c = 0; c < pl.nw; ++c)
            put(pl.path_offset + j * pl.ng + r, pl.pointVar(j) + c, jf(j, pl.nx + r, c));
    }
    for (size_t r = 0; r < L_.linkage_rows.size(); ++r)
    {
      const auto& row = L_.linkage_rows[r];
      const auto& lk = p_.linkages[row.linkage];
      const PhaseLayout& from = L_.phases[lk.phase];
      const PhaseLayout& to = L_.phases[lk.phase + 1];
      put(L_.linkage_offset + r, from.pointVar(from.points - 1) + row.from, 1.0);
      put(L_.linkage_offset + r, to.pointVar(0) + row.to, -1.0);
    }
    for (size_t e = 0; e < p_.events.size(); ++e)
      for (const auto& t : p_.events[e].terms)
        put(L_.event_offset + e, endpointVariable(L_, t), t.coefficient);
    return true;
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override
  {
    if (values && !update(x, new_x))
      return false;
    size_t k = 0;
    std::vector<double> weights, H, gradw;
    for (size_t pi = 0; pi < p_.phases.size(); ++pi)
    {
      const PhaseLayout& pl = L_.phases[pi];
      const PhaseDynamics& dyn = *p_.phases[pi].dynamics;
      const double T = values ? x[pl.duration_index] : 0.0;
      // Lagrangian = sum_j [ T (a_j . f_j + b_j L_j) + lambda_g,j . g_j ] + terms linear in x.
      std::vector<double> a(values ? pl.points * pl.nx : 0, 0.0), bL(values ? pl.points : 0, 0.0);
      if (values)
      {
        for (int ki = 0; ki < pl.intervals; ++ki)
        {
          const int pa = 2 * ki, pm = 2 * ki + 1, pb = 2 * ki + 2;
          const double dt = pl.dtau[ki];
          for (int i = 0; i < pl.nx; ++i)
          {
            const double mu1 = lambda[pl.defect_offset + (2 * ki) * pl.nx + i];
            const double mu2 = lambda[pl.defect_offset + (2 * ki + 1) * pl.nx + i];
            a[pa * pl.nx + i] += -dt / 8.0 * mu1 - dt / 6.0 * mu2;
            a[pb * pl.nx + i] += dt / 8.0 * mu1 - dt / 6.0 * mu2;
            a[pm * pl.nx + i] += -4.0 * dt / 6.0 * mu2;
          }
        }
        for (int j = 0; j < pl.points; ++j)
          bL[j] = obj_factor * p_.lagrange_weight * quadratureWeight(pl, j);
      }
      weights.assign(pl.nout, 0.0);
      H.assign(pl.nw * pl.nw, 0.0);
      gradw.assign(pl.nw, 0.0);
      for (int j = 0; j < pl.points; ++j)
      {
        const int o = pl.pointVar(j);
        if (values)
        {
          for (int i = 0; i < pl.nx; ++i)
            weights[i] = T * a[j * pl.nx + i];
          for (int r = 0; r < pl.ng; ++r)
            weights[pl.nx + r] = lambda[pl.path_offset + j * pl.ng + r];
          weights[pl.nx + pl.ng] = T * bL[j];
          dyn.hessian(x + o, weights.data(), H.data());
          // d2/dT dw of T (a.f + b L) = J^T [a; 0; b]
          std::fill(gradw.begin(), gradw.end(), 0.0);
          const double* J = &jac_[pi][j * pl.nout * pl.nw];
          for (int c = 0; c < pl.nw; ++c)
          {
            double s = 0.0;
            for (int i = 0; i < pl.nx; ++i)
              s += a[j * pl.nx + i] * J[i * pl.nw + c];
            s += bL[j] * J[(pl.nx + pl.ng) * pl.nw + c];
            gradw[c] = s;
          }
        }
        for (int r = 0; r < pl.nw; ++r)
          for (int c = 0; c <= r; ++c)
          {
            if (values)
              values[k] = H[r * pl.nw + c];
            else
            {
              iRow[k] = o + r;
              jCol[k] = o + c;
            }
            ++k;
          }
        for (int c = 0; c < pl.nw; ++c)
        {
          if (values)
            values[k] = gradw[c];
          else
          {
            iRow[k] = pl.duration_index;
            jCol[k] = o + c;
          }
          ++k;
        }
      }
    }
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
    std::vector<double> gl(m), gu(m), xl(n), xu(n);
    get_bounds_info(n, xl.data(), xu.data(), m, gl.data(), gu.data());
    std::vector<double> gs(m);
    bool use_x = false, use_g = false;
    double objs = 1.0;
    std::vector<double> xs(n);
    get_scaling_parameters(objs, use_x, n, xs.data(), use_g, m, gs.data());
    double max_defect = 0.0, max_viol = 0.0;
    for (int r = 0; r < m; ++r)
    {
      const double viol = std::max({0.0, gl[r] - g[r], g[r] - gu[r]});
      max_viol = std::max(max_viol, viol);
    }
    for (const auto& pl : L_.phases)
      for (int r = 0; r < 2 * pl.nx * pl.intervals; ++r)
        max_defect = std::max(max_defect, std::fabs(g[pl.defect_offset + r]) * gs[pl.defect_offset + r]);
    sol_.max_defect = max_defect;
    sol_.max_constraint_violation = max_viol;
  }

  /// Fill x with the problem's initial guess (or the interpolated warm-start solution).
  void initialGuess(double* x, const OcpSolution* ws) const
  {
    const bool interpolate = ws && ws->phases.size() == p_.phases.size();
    for (size_t pi = 0; pi < p_.phases.size(); ++pi)
    {
      const PhaseSpec& ph = p_.phases[pi];
      const PhaseLayout& pl = L_.phases[pi];
      Eigen::VectorXd xs(pl.nx), us(pl.nu), zs(pl.nz);
      for (int j = 0; j < pl.points; ++j)
      {
        const double tau = pl.tauOfPoint(j);
        if (interpolate && ws->phases[pi].states.cols() == pl.nx && ws->phases[pi].controls.cols() == pl.nu &&
            ws->phases[pi].algebraic.cols() == pl.nz)
        {
          xs = ws->phases[pi].stateAt(tau);
          us = ws->phases[pi].controlAt(tau);
          zs = ws->phases[pi].algebraicAt(tau);
        }
        else if (ph.guess_function)
          ph.guess_function(tau, xs, us, zs);
        else
        {
          xs = (1.0 - tau) * ph.guess_initial_state + tau * ph.guess_final_state;
          us = ph.guess_control;
          zs = ph.guess_algebraic;
        }
        const int o = pl.pointVar(j);
        for (int i = 0; i < pl.nx; ++i)
          x[o + i] = xs(i);
        for (int i = 0; i < pl.nu; ++i)
          x[o + pl.nx + i] = us(i);
        for (int i = 0; i < pl.nz; ++i)
          x[o + pl.nx + pl.nu + i] = zs(i);
      }
      double T = interpolate ? ws->phases[pi].duration : ph.guess_duration;
      T = std::max(ph.duration_lower, std::min(ph.duration_upper, T));
      x[pl.duration_index] = T;
    }
  }

  /// Simpson weight of point j in normalized time (sum over the intervals it belongs to).
  static double quadratureWeight(const PhaseLayout& pl, int j)
  {
    const int k = j / 2;
    if (j % 2 == 1)
      return 4.0 * pl.dtau[k] / 6.0;
    double w = 0.0;
    if (k < pl.intervals)
      w += pl.dtau[k] / 6.0;
    if (k > 0)
      w += pl.dtau[k - 1] / 6.0;
    return w;
  }

private:
  bool update(const double* x, bool new_x)
  {
    if (!new_x && evaluated_)
      return true;
    for (size_t pi = 0; pi < p_.phases.size(); ++pi)
    {
      const PhaseLayout& pl = L_.phases[pi];
      const PhaseDynamics& dyn = *p_.phases[pi].dynamics;
      for (int j = 0; j < pl.points; ++j)
      {
        double* o = &out_[pi][j * pl.nout];
        dyn.evaluate(x + pl.pointVar(j), o, &jac_[pi][j * pl.nout * pl.nw]);
        for (int r = 0; r < pl.nout; ++r)
          if (!std::isfinite(o[r]))
            return false;  // Ipopt backtracks
      }
    }
    evaluated_ = true;
    return true;
  }

  size_t jacobianStructureCount() const
  {
    size_t k = 0;
    for (const auto& pl : L_.phases)
      k += static_cast<size_t>(pl.intervals) * pl.nx * ((2 * pl.nw + 2) + (3 * pl.nw + 1)) +
           static_cast<size_t>(pl.points) * pl.ng * pl.nw;
    k += 2 * L_.linkage_rows.size();
    for (const auto& e : p_.events)
      k += e.terms.size();
    return k;
  }
  size_t hessianStructureCount() const
  {
    size_t k = 0;
    for (const auto& pl : L_.phases)
      k += static_cast<size_t>(pl.points) * (pl.nw * (pl.nw + 1) / 2 + pl.nw);
    return k;
  }

  const OcpProblem& p_;
  const SolverOptions& opt_;
  OcpSolution& sol_;
  Layout L_;
  std::vector<std::vector<double>> out_, jac_;
  bool evaluated_ = false;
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

void PhaseDynamics::hessian(const double* w, const double* weights, double* H) const
{
  std::vector<int> all(numPointVariables());
  for (size_t c = 0; c < all.size(); ++c)
    all[c] = static_cast<int>(c);
  differenceHessian(w, weights, H, all);
}

void PhaseDynamics::differenceHessian(const double* w, const double* weights, double* H,
                                      const std::vector<int>& columns) const
{
  const int n = numPointVariables(), m = numOutputs();
  std::fill(H, H + n * n, 0.0);
  std::vector<double> wp(w, w + n), out(m), jp(m * n), jm(m * n);
  for (const int c : columns)
  {
    const double step = 1e-6 * std::max(1.0, std::fabs(w[c]));
    wp[c] = w[c] + step;
    evaluate(wp.data(), out.data(), jp.data());
    wp[c] = w[c] - step;
    evaluate(wp.data(), out.data(), jm.data());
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

std::string validateProblem(const OcpProblem& problem)
{
  std::ostringstream err;
  if (problem.phases.empty())
    return "problem has no phases";
  for (size_t pi = 0; pi < problem.phases.size(); ++pi)
  {
    const PhaseSpec& ph = problem.phases[pi];
    const std::string where = "phase " + std::to_string(pi) + " (" + ph.name + "): ";
    if (!ph.dynamics)
      return where + "no dynamics";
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
  auto checkTerm = [&](const EndpointTerm& t) -> std::string {
    if (t.phase < 0 || t.phase >= static_cast<int>(problem.phases.size()))
      return "endpoint term phase " + std::to_string(t.phase) + " out of range";
    if (t.kind != EndpointKind::Duration &&
        (t.index < 0 || t.index >= problem.phases[t.phase].dynamics->numStates()))
      return "endpoint term state index out of range";
    return "";
  };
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

namespace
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
    Eigen::VectorXd w(nx + nu + nz), out(nout);
    double cost = 0.0;
    const int ni = dyn.numIntegratedStates();
    auto rhs = [&](const Eigen::VectorXd& xs, double tau, Eigen::VectorXd& dx) -> double {
      w.head(nx) = xs;
      if (ni < nx)
        w.segment(ni, nx - ni) = ps.stateAt(tau).tail(nx - ni);
      w.segment(nx, nu) = ps.controlAt(tau);
      w.tail(nz) = ps.algebraicAt(tau);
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
}

void unpack(const OcpProblem& problem, const Layout& L, OcpSolution& sol)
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
    std::vector<double> out(pl.nout);
    double cost = 0.0;
    for (int j = 0; j < pl.points; ++j)
    {
      const double* w = &sol.primal[pl.pointVar(j)];
      for (int i = 0; i < pl.nx; ++i)
        ps.states(j, i) = w[i];
      for (int i = 0; i < pl.nu; ++i)
        ps.controls(j, i) = w[pl.nx + i];
      for (int i = 0; i < pl.nz; ++i)
        ps.algebraic(j, i) = w[pl.nx + pl.nu + i];
      dyn.evaluate(w, out.data(), nullptr);
      for (int i = 0; i < pl.nx; ++i)
        ps.derivatives(j, i) = out[i];
      for (int r = 0; r < pl.ng; ++r)
        ps.path(j, r) = out[pl.nx + r];
      cost += ps.duration * OcpNlp::quadratureWeight(pl, j) * out[pl.nx + pl.ng];
      ps.time.push_back(t0 + pl.tauOfPoint(j) * ps.duration);
    }
    ps.lagrange_cost = cost;
    t0 += ps.duration;
    sol.phases.push_back(std::move(ps));
  }
}

}  // namespace

bool knownLinearSolver(const std::string& name) { return name == "multifrontal" || name == "mumps"; }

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
  if (options.warm_start && options.warm_start->structure == structureOf(problem) &&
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
  sol.structure = structureOf(problem);
  if (Ipopt::IsValid(app->Statistics()))
    sol.iterations = app->Statistics()->IterationCount();
  app = nullptr;
  if (mumps_lock.owns_lock())
    mumps_lock.unlock();  // unpacking and re-integration run concurrently
  if (!sol.primal.empty())
  {
    unpack(problem, nlp->layout(), sol);
    reintegrate(problem, options, sol);
  }
  sol.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sol;
}

void inheritMesh(OcpProblem& problem, const OcpSolution& solution)
{
  for (size_t pi = 0; pi < problem.phases.size() && pi < solution.phases.size(); ++pi)
    if (static_cast<int>(solution.phases[pi].node_tau.size()) == problem.phases[pi].intervals + 1)
      adoptMesh(problem.phases[pi], solution.phases[pi]);
}

OcpProblem refineMesh(const OcpProblem& problem, const OcpSolution& solution, double split_fraction, int pieces)
{
  OcpProblem refined = problem;
  double largest = 0.0;
  for (const PhaseSolution& ps : solution.phases)
    for (double e : ps.interval_errors)
      largest = std::max(largest, e);
  if (!(largest > 0.0) || solution.phases.size() != problem.phases.size() || pieces < 2)
    return refined;
  for (size_t pi = 0; pi < problem.phases.size(); ++pi)
  {
    const PhaseSolution& ps = solution.phases[pi];
    const std::vector<double> lengths = intervalLengths(ps);
    if (ps.interval_errors.size() != lengths.size())
      continue;
    std::vector<double> fractions;
    for (size_t k = 0; k < lengths.size(); ++k)
    {
      const int n = ps.interval_errors[k] >= split_fraction * largest ? pieces : 1;
      for (int i = 0; i < n; ++i)
        fractions.push_back(lengths[k] / n);
    }
    refined.phases[pi].intervals = static_cast<int>(fractions.size());
    refined.phases[pi].interval_fractions = fractions;
  }
  return refined;
}

}  // namespace uam_trajopt
