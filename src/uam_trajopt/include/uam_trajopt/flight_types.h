/// @file flight_types.h
/// @brief Types shared by every vehicle's arrival problem and the planner: flight phase kinds, output
/// samples, the flight OCP (a multiphase OcpProblem plus what each phase is), its objective and mesh.
#pragma once

#include <uam_trajopt/ocp.h>

#include <Eigen/Dense>

#include <cstdint>
#include <memory>
#include <vector>

namespace uam_trajopt
{
/// Flight phase kind; values equal uam_msgs/Trajectory4DPoint PHASE_*.
enum class FlightPhase : std::uint8_t
{
  Cruise = 1,
  Transition = 2,
  Hover = 3,
  Descent = 4
};
/// "cruise", "transition", "hover", "descent".
const char* phaseName(FlightPhase phase);

/// One output sample (SI; t from the start, x along-track from the start).
struct ProfilePoint
{
  double t = 0.0, x = 0.0, h = 0.0, vx = 0.0, vh = 0.0;
  double pitch = 0.0;   ///< rotor pitch / wing tilt control [rad]
  double thrust = 0.0;  ///< [N]
  double power = 0.0;   ///< [W]
  double energy = 0.0;  ///< since the start [J]
  FlightPhase phase = FlightPhase::Cruise;
  bool collocation = false;  ///< a collocation point (else a fixed-step sample)
};

/// Duration and energy of one phase of a solved flight.
struct PhaseSummary
{
  FlightPhase phase = FlightPhase::Cruise;
  double start_time_s = 0.0;
  double duration_s = 0.0;
  double energy_J = 0.0;
};

/// Maps a phase's collocation points to the common output quantities (every phase of a FlightOcp
/// has one: its state vector need not be [x, h, V_x, V_h, ...]).
class ProfileMapper
{
public:
  virtual ~ProfileMapper() = default;
  /// Fill pt.x, h, vx, vh, pitch, thrust, power from point w = [x; u; z] and outputs out = [f; g; L].
  virtual void toProfile(const double* w, const double* out, ProfilePoint& pt) const = 0;
  /// Along-track position of collocation point `point` of a phase solution [m].
  virtual double alongTrack(const PhaseSolution& phase, int point) const = 0;
  /// Along-track position and altitude of a (re-integrated) state of this phase [m].
  virtual void alongTrackAltitude(const Eigen::VectorXd& state, double& x_m, double& h_m) const = 0;
  /// False if the phase's states do not include the along-track position (it is a constant).
  virtual bool carriesAlongTrack() const { return true; }
  /// False if the phase's states do not include the altitude (it is a constant).
  virtual bool carriesAltitude() const { return true; }
};

enum class OcpObjective
{
  Energy,       ///< minimum energy, sum of durations = time_to_arrival
  MinimumTime   ///< earliest arrival (sum of durations minimized)
};

/// A multiphase problem plus what each phase is.
struct FlightOcp
{
  OcpProblem problem;
  std::vector<FlightPhase> kinds;                             ///< per phase
  std::vector<std::shared_ptr<const ProfileMapper>> mappers;  ///< per phase: its output quantities
  int tod_phase = -1;  ///< index of the phase starting at the top of descent

  /// Append a phase whose dynamics also map its points to the output quantities.
  template <class Dynamics>
  void addPhase(const PhaseSpec& phase, FlightPhase kind, std::shared_ptr<const Dynamics> dynamics)
  {
    problem.phases.push_back(phase);
    kinds.push_back(kind);
    mappers.push_back(std::move(dynamics));
  }
};

/// Mesh of a flight problem: each phase gets about duration / target_interval_s intervals.
struct MeshSizes
{
  double target_interval_s = 15.0;  ///< aimed-at interval length [s]
  int min_intervals = 6;
  int max_intervals = 150;
  std::vector<int> fixed;  ///< if sized like the phases: intervals per phase (warm starts)
  /// Rate regularization weights [W/(rad/s)^2] and [W/(N/s)^2] (0 = derive from hover power:
  /// a rate of 0.02 rad/s, or 1 % of the weight per second, costs 2 % of hover power).
  double pitch_rate_weight = 0.0;
  double thrust_rate_weight = 0.0;
  int intervalsFor(double duration_s, size_t phase) const;
};

}  // namespace uam_trajopt
