/// @file conop.h
/// @brief Delay-absorption concepts of operations (CONOPs, docs/conops.md) by registration: one
/// ConopBuilder per CONOP owns its phases, events, initial guess and BAD_REQUEST rules; a
/// ConopRegistry maps the request's CONOP number to its builder. The planner, the node's
/// `~default_conop` check and the CLI's `--conop` check all read the number/name table from it.
#pragma once

#include <uam_trajopt/flight_types.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace uam_trajopt
{
class MultirotorConopKit;
struct MultirotorConopCheck;
struct MultirotorMission;

/// One CONOP of the multirotor arrival (tilt-wing and mission requests ignore the CONOP number).
class ConopBuilder
{
public:
  virtual ~ConopBuilder() = default;
  /// The request's `conop` value selecting this CONOP (uam_msgs/OptimizeTrajectory CONOP_*).
  virtual int number() const = 0;
  /// Short name, lower case with dashes ("descent-absorbs").
  virtual std::string name() const = 0;
  /// One line: where the delay is absorbed.
  virtual std::string summary() const = 0;
  /// BAD_REQUEST reason of this CONOP for a resolved mission, empty when it can be flown.
  virtual std::string badRequest(const MultirotorConopCheck& check) const;
  /// True if the problem uses MultirotorMission::vertical_descent_s, the minimum-energy vertical
  /// descent duration the planner solves (and caches) before building.
  virtual bool needsVerticalDescent() const { return false; }
  /// True if the problem uses MultirotorMission::fastest_tod_descent_s, the fastest feasible descent from the
  /// 3 deg top of descent to the fix (the nominal descent time), which the planner solves (and caches) first.
  virtual bool needsFastestTodDescent() const { return false; }
  /// True if early RTAs are typically infeasible (a fixed top of descent): the planner computes the
  /// earliest feasible arrival before the RTA solve of an RTA near or below earliestArrivalEstimate_s()
  /// (every RTA when there is no estimate) and answers INFEASIBLE_RTA at once.
  virtual bool earliestArrivalFirst() const { return false; }
  /// The earliest feasible arrival [s] from the mission's nominal times (the cruise at its nominal speed, the
  /// descent its fastest), NaN when this CONOP has no such estimate. Only earliestArrivalFirst() CONOPs use it.
  virtual double earliestArrivalEstimate_s(const MultirotorMission& mission) const;
  /// The problem: adds its phases to `kit`, calls kit.assemble() and adds its own constraints.
  virtual FlightOcp build(MultirotorConopKit& kit) const = 0;
};

/// CONOPs by number. Not thread-safe while being filled; share it as `const` once filled.
class ConopRegistry
{
public:
  /// Register a CONOP. @throws std::invalid_argument if the pointer is null or the number is taken.
  void add(std::shared_ptr<const ConopBuilder> conop);
  /// The CONOP with this number, nullptr if none.
  const ConopBuilder* find(int number) const;
  /// Registered numbers, increasing.
  std::vector<int> numbers() const;
  /// "0 free, 1 descent-absorbs, ..." (for messages and help texts).
  std::string listing() const;

private:
  std::map<int, std::shared_ptr<const ConopBuilder>> conops_;
};

/// Registers CONOPs 0-5 of docs/conops.md (src/conops/conop*.cpp, one line each).
void registerBuiltinConops(ConopRegistry& registry);
/// A registry holding the built-in CONOPs only (shared, immutable).
std::shared_ptr<const ConopRegistry> builtinConops();

}  // namespace uam_trajopt
