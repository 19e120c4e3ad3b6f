// Standard OCP test problems (docs/transcription.md); each is the textbook statement.
#include <uam_trajopt/standard_problems.h>

#include <cmath>
#include <memory>

namespace uam_trajopt
{
namespace
{
constexpr double kGravity = 9.80665;

/// x' = v, v' = u, L = u^2 / 2. w = [x, v, u].
struct DoubleIntegrator
{
  template <class S>
  void operator()(const S* w, S* out) const
  {
    out[0] = w[1];
    out[1] = w[2];
    out[2] = 0.5 * w[2] * w[2];
  }
};

/// x' = v sin th, y' = -v cos th, v' = g cos th, L = 0. w = [x, y, v, th].
struct Brachistochrone
{
  template <class S>
  void operator()(const S* w, S* out) const
  {
    using std::cos;
    using std::sin;
    out[0] = w[2] * sin(w[3]);
    out[1] = -1.0 * w[2] * cos(w[3]);
    out[2] = kGravity * cos(w[3]);
    out[3] = S(0.0);
  }
};

/// COPS Goddard rocket, normalized: h' = v, v' = (T - D)/m - 1/h^2, m' = -T/c,
/// D = 310 v^2 exp(-500 (h - 1)), c = 0.5. w = [h, v, m, T].
struct Goddard
{
  template <class S>
  void operator()(const S* w, S* out) const
  {
    using std::exp;
    const S drag = 310.0 * w[1] * w[1] * exp(-500.0 * (w[0] - 1.0));
    out[0] = w[1];
    out[1] = (w[3] - drag) / w[2] - 1.0 / (w[0] * w[0]);
    out[2] = -1.0 * w[3] / 0.5;
    out[3] = S(0.0);
  }
};

/// Orbit raising (Bryson and Ho, Applied Optimal Control, 1975, sec. 2.5), normalized (mu = 1):
/// r' = v_r, v_r' = v_t^2 / r - 1 / r^2 + T w_r / m, v_t' = -v_r v_t / r + T w_t / m, m' = -mdot,
/// thrust direction (w_r, w_t) on the unit circle (path constraint w_r^2 + w_t^2 = 1).
/// w = [r, v_r, v_t, m, w_r, w_t].
struct OrbitRaising
{
  static constexpr double kThrust = 0.1405, kMassFlow = 0.0749;
  template <class S>
  void operator()(const S* w, S* out) const
  {
    const S inv_r = 1.0 / w[0];
    const S thrust_per_mass = kThrust / w[3];
    out[0] = w[1];
    out[1] = w[2] * w[2] * inv_r - inv_r * inv_r + thrust_per_mass * w[4];
    out[2] = -1.0 * w[1] * w[2] * inv_r + thrust_per_mass * w[5];
    out[3] = S(-kMassFlow);
    out[4] = w[4] * w[4] + w[5] * w[5];
    out[5] = S(0.0);
  }
};

/// Circular-orbit condition r v_t^2 = mu (q = [r, v_t] at t_f).
struct CircularOrbit
{
  template <class S>
  S operator()(const S* q) const
  {
    return q[0] * q[1] * q[1];
  }
};

/// Radial velocity at t_f (q = [v_r]); linear, stated as a nonlinear event.
struct RadialVelocity
{
  template <class S>
  S operator()(const S* q) const
  {
    return q[0];
  }
};

/// Hang glider in a thermal (Bulirsch, Nerz, Pesch, von Stryk 1993; Betts, Practical Methods for
/// Optimal Control, 2nd ed.; COPS 3.0): x' = v_x, y' = v_y,
/// v_x' = (-L sin eta - D cos eta) / m, v_y' = (L cos eta - D sin eta - m g) / m with the updraft
/// u_a = u_M (1 - X) exp(-X), X = (x / R - 2.5)^2, relative velocity (v_x, v_y - u_a), lift and drag
/// 0.5 rho S v_r^2 (C_L, C_0 + k C_L^2). w = [x, y, v_x, v_y, C_L], SI units, unscaled.
struct HangGlider
{
  template <class S>
  void operator()(const S* w, S* out) const
  {
    using std::exp;
    using std::sqrt;
    const double u_max = 2.5, radius = 100.0, c0 = 0.034, k = 0.069662, mass = 100.0, area = 14.0, rho = 1.13;
    const S xr = w[0] / radius - 2.5;
    const S big_x = xr * xr;
    const S updraft = u_max * (1.0 - big_x) * exp(-1.0 * big_x);
    const S vy_rel = w[3] - updraft;
    const S vr = sqrt(w[2] * w[2] + vy_rel * vy_rel);
    const S q = 0.5 * rho * area * vr;  // dynamic pressure times area over v_r
    const S lift = q * w[4];            // L / v_r
    const S drag = q * (c0 + k * w[4] * w[4]);  // D / v_r
    out[0] = w[2];
    out[1] = w[3];
    out[2] = (-1.0 * lift * vy_rel - drag * w[2]) / mass;
    out[3] = (lift * w[2] - drag * vy_rel) / mass - kGravity;
    out[4] = S(0.0);
  }
};

double lagrangeValue(const OcpSolution& s) { return s.objective; }
double durationValue(const OcpSolution& s) { return s.phases.empty() ? 0.0 : s.phases.back().duration; }
double finalAltitudeValue(const OcpSolution& s)
{
  return s.phases.empty() ? 0.0 : s.phases.back().states(s.phases.back().states.rows() - 1, 0);
}

void fixState(Eigen::VectorXd& lo, Eigen::VectorXd& hi, int i, double v)
{
  lo(i) = v;
  hi(i) = v;
}

StandardProblem minimumEnergy(const std::string& name, int intervals, bool bryson_denham)
{
  StandardProblem sp;
  sp.name = name;
  sp.value = &lagrangeValue;
  sp.value_name = "J";
  PhaseSpec ph;
  ph.initialize(std::make_shared<AutoDiffPhaseDynamics<DoubleIntegrator>>(DoubleIntegrator(), 2, 1, 0, 0), name,
                intervals);
  ph.duration_lower = ph.duration_upper = ph.guess_duration = 1.0;
  if (bryson_denham)
  {
    // x(0) = x(1) = 0, v(0) = 1, v(1) = -1, x <= 1/9
    fixState(ph.initial_state_lower, ph.initial_state_upper, 0, 0.0);
    fixState(ph.initial_state_lower, ph.initial_state_upper, 1, 1.0);
    fixState(ph.final_state_lower, ph.final_state_upper, 0, 0.0);
    fixState(ph.final_state_lower, ph.final_state_upper, 1, -1.0);
    ph.state_upper(0) = 1.0 / 9.0;
    ph.guess_initial_state << 0.0, 1.0;
    ph.guess_final_state << 0.0, -1.0;
  }
  else
  {
    // (x, v): (0, 0) -> (1, 0)
    fixState(ph.initial_state_lower, ph.initial_state_upper, 0, 0.0);
    fixState(ph.initial_state_lower, ph.initial_state_upper, 1, 0.0);
    fixState(ph.final_state_lower, ph.final_state_upper, 0, 1.0);
    fixState(ph.final_state_lower, ph.final_state_upper, 1, 0.0);
    ph.guess_final_state << 1.0, 0.0;
  }
  sp.problem.phases.push_back(ph);
  return sp;
}

StandardProblem brachistochrone(int intervals)
{
  StandardProblem sp;
  sp.name = "brachistochrone";
  sp.value = &durationValue;
  sp.value_name = "t_f";
  PhaseSpec ph;
  ph.initialize(std::make_shared<AutoDiffPhaseDynamics<Brachistochrone>>(Brachistochrone(), 3, 1, 0, 0),
                sp.name, intervals);
  ph.initial_state_lower << 0.0, 10.0, 0.0;
  ph.initial_state_upper = ph.initial_state_lower;
  ph.final_state_lower << 10.0, 5.0, -1e20;
  ph.final_state_upper << 10.0, 5.0, 1e20;
  ph.state_lower << 0.0, 0.0, 0.0;
  ph.state_upper << 20.0, 20.0, 50.0;
  ph.control_lower << 0.0;
  ph.control_upper << M_PI;
  ph.duration_lower = 0.1;
  ph.duration_upper = 10.0;
  ph.guess_duration = 2.0;
  ph.guess_initial_state << 0.0, 10.0, 0.0;
  ph.guess_final_state << 10.0, 5.0, 9.9;
  ph.guess_control << 1.5;
  ph.state_scale << 10.0, 10.0, 10.0;
  sp.problem.phases.push_back(ph);
  sp.problem.mayer.push_back({0, EndpointKind::Duration, 0, 1.0});
  return sp;
}

StandardProblem goddard(int intervals)
{
  StandardProblem sp;
  sp.name = "goddard";
  sp.value = &finalAltitudeValue;
  sp.value_name = "h_f";
  PhaseSpec ph;
  ph.initialize(std::make_shared<AutoDiffPhaseDynamics<Goddard>>(Goddard(), 3, 1, 0, 0), sp.name, intervals);
  ph.initial_state_lower << 1.0, 0.0, 1.0;
  ph.initial_state_upper = ph.initial_state_lower;
  ph.final_state_lower << 1.0, 0.0, 0.6;
  ph.final_state_upper << 2.0, 1.0, 0.6;
  ph.state_lower << 1.0, 0.0, 0.6;
  ph.state_upper << 2.0, 1.0, 1.0;
  ph.control_lower << 0.0;
  ph.control_upper << 3.5;
  ph.duration_lower = 0.01;
  ph.duration_upper = 1.0;
  ph.state_scale << 1.0, 0.1, 1.0;
  ph.duration_scale = 0.2;
  // COPS initial guess: h = 1, v = tau (1 - tau), m linear to m_f, T = T_max / 2, t_f = 1
  ph.guess_function = [](double tau, Eigen::VectorXd& x, Eigen::VectorXd& u, Eigen::VectorXd& z) {
    x.resize(3);
    x << 1.0, tau * (1.0 - tau), 1.0 + (0.6 - 1.0) * tau;
    u.resize(1);
    u << 1.75;
    z.resize(0);
  };
  ph.guess_duration = 1.0;
  sp.problem.phases.push_back(ph);
  sp.problem.mayer.push_back({0, EndpointKind::FinalState, 0, -1.0});  // maximize h(t_f)
  return sp;
}

StandardProblem orbitRaising(int intervals)
{
  StandardProblem sp;
  sp.name = "orbit_raising";
  sp.value = &finalAltitudeValue;
  sp.value_name = "r_f";
  PhaseSpec ph;
  ph.initialize(std::make_shared<AutoDiffPhaseDynamics<OrbitRaising>>(OrbitRaising(), 4, 2, 0, 1), sp.name,
                intervals);
  const double tf = 3.32;
  ph.initial_state_lower << 1.0, 0.0, 1.0, 1.0;  // r0 = 1, v_r0 = 0, v_t0 = sqrt(mu / r0), m0 = 1
  ph.initial_state_upper = ph.initial_state_lower;
  ph.state_lower << 0.5, -1.0, 0.1, 0.1;
  ph.state_upper << 5.0, 1.0, 2.0, 1.0;
  ph.control_lower << -1.0, -1.0;
  ph.control_upper << 1.0, 1.0;
  ph.path_lower << 1.0;
  ph.path_upper << 1.0;
  ph.duration_lower = ph.duration_upper = ph.guess_duration = tf;
  ph.guess_initial_state << 1.0, 0.0, 1.0, 1.0;
  ph.guess_final_state << 1.5, 0.0, 1.0 / std::sqrt(1.5), 1.0 - OrbitRaising::kMassFlow * tf;
  ph.guess_control << 0.0, 1.0;
  sp.problem.phases.push_back(ph);
  NonlinearEventConstraint radial;
  radial.name = "v_r(t_f) = 0";
  radial.inputs = {{0, EndpointKind::FinalState, 1}};
  radial.function = std::make_shared<AutoDiffEndpointFunction<RadialVelocity>>(RadialVelocity(), 1);
  sp.problem.nonlinear_events.push_back(radial);
  NonlinearEventConstraint circular;
  circular.name = "r v_t^2 = mu at t_f";
  circular.inputs = {{0, EndpointKind::FinalState, 0}, {0, EndpointKind::FinalState, 2}};
  circular.function = std::make_shared<AutoDiffEndpointFunction<CircularOrbit>>(CircularOrbit(), 2);
  circular.lower = circular.upper = 1.0;
  sp.problem.nonlinear_events.push_back(circular);
  sp.problem.mayer.push_back({0, EndpointKind::FinalState, 0, -1.0});  // maximize r(t_f)
  sp.problem.reintegration_tolerance = 1e-4;
  return sp;
}

StandardProblem hangGlider(int intervals)
{
  StandardProblem sp;
  sp.name = "hang_glider";
  sp.value = &finalAltitudeValue;  // x(t_f), the first state
  sp.value_name = "x_f";
  PhaseSpec ph;
  ph.initialize(std::make_shared<AutoDiffPhaseDynamics<HangGlider>>(HangGlider(), 4, 1, 0, 0), sp.name, intervals);
  ph.initial_state_lower << 0.0, 1000.0, 13.2275675, -1.28750052;
  ph.initial_state_upper = ph.initial_state_lower;
  ph.final_state_lower << 0.0, 900.0, 13.2275675, -1.28750052;
  ph.final_state_upper << 1e20, 900.0, 13.2275675, -1.28750052;
  ph.state_lower << 0.0, 0.0, 0.0, -1e20;
  ph.control_lower << 0.0;
  ph.control_upper << 1.4;
  ph.duration_lower = 10.0;
  ph.duration_upper = 200.0;
  ph.guess_duration = 100.0;
  ph.guess_initial_state << 0.0, 1000.0, 13.2275675, -1.28750052;
  ph.guess_final_state << 1250.0, 900.0, 13.2275675, -1.28750052;
  ph.guess_control << 1.0;
  sp.problem.phases.push_back(ph);
  sp.problem.mayer.push_back({0, EndpointKind::FinalState, 0, -1.0});  // maximize x(t_f)
  return sp;
}

}  // namespace

std::vector<std::string> standardProblemNames()
{
  return {"double_integrator", "bryson_denham", "brachistochrone", "goddard", "orbit_raising", "hang_glider"};
}

bool makeStandardProblem(const std::string& name, int intervals, StandardProblem& out, std::string& error)
{
  if (intervals < 1)
  {
    error = "--nodes must be >= 1 (got " + std::to_string(intervals) + ")";
    return false;
  }
  if (name == "double_integrator")
    out = minimumEnergy(name, intervals, false);
  else if (name == "bryson_denham")
    out = minimumEnergy(name, intervals, true);
  else if (name == "brachistochrone")
    out = brachistochrone(intervals);
  else if (name == "goddard")
    out = goddard(intervals);
  else if (name == "orbit_raising")
    out = orbitRaising(intervals);
  else if (name == "hang_glider")
    out = hangGlider(intervals);
  else
  {
    error = "unknown problem '" + name + "' (known: double_integrator, bryson_denham, brachistochrone, goddard, orbit_raising, hang_glider)";
    return false;
  }
  return true;
}

double brachistochroneCycloidTime(double dx_m, double drop_m, double g_mps2)
{
  // (phi - sin phi) / (1 - cos phi) = dx / drop, increasing in phi on (0, 2 pi): bisection.
  const double ratio = dx_m / drop_m;
  double lo = 1e-9, hi = 2.0 * M_PI - 1e-9;
  for (int it = 0; it < 200; ++it)
  {
    const double mid = 0.5 * (lo + hi);
    if ((mid - std::sin(mid)) / (1.0 - std::cos(mid)) < ratio)
      lo = mid;
    else
      hi = mid;
  }
  const double phi = 0.5 * (lo + hi);
  const double r = drop_m / (1.0 - std::cos(phi));
  return phi * std::sqrt(r / g_mps2);
}

}  // namespace uam_trajopt
