/// @file standard_problems.h
/// @brief Standard optimal-control test problems validating the OCP core (docs/transcription.md).
#pragma once

#include <uam_trajopt/ocp.h>

#include <string>
#include <vector>

namespace uam_trajopt
{
/// A standard problem plus how to read its natural result from the solution.
struct StandardProblem
{
  std::string name;
  OcpProblem problem;
  /// Natural value: J for minimum-energy problems, t_f for the brachistochrone, h(t_f) for Goddard,
  /// r(t_f) for orbit raising, x(t_f) for the hang glider.
  double (*value)(const OcpSolution&) = nullptr;
  std::string value_name;  ///< e.g. "J", "t_f", "h_f"
};

/// Names accepted by makeStandardProblem.
std::vector<std::string> standardProblemNames();

/// Build a problem by name ("double_integrator", "bryson_denham", "brachistochrone",
/// "goddard", "orbit_raising", "hang_glider") on `intervals` Hermite-Simpson intervals. Returns false and sets error for an
/// unknown name or intervals < 1.
bool makeStandardProblem(const std::string& name, int intervals, StandardProblem& out, std::string& error);

/// Brachistochrone optimum from (0, y0) to (x1, y1) with v0 = 0: the cycloid through both
/// points, x = r (phi - sin phi), y0 - y = r (1 - cos phi); t_f = phi_f sqrt(r / g).
double brachistochroneCycloidTime(double dx_m, double drop_m, double g_mps2);

}  // namespace uam_trajopt
