/**
 * @file algorithms.h
 * @brief Sequencing and scheduling algorithms (docs/scheduling.md): FCFS + time advance, ILS-TA,
 *        ILS-MILP (CBC/Clp timing), and an exact solver (state-space DP or warm-started MILP).
 *
 * Every algorithm first places priority arrivals (earliest slot they can reach, in order of
 * earliest time) and keeps fixed arrivals (frozen horizon) where they are; the others are
 * scheduled around them. Lateness past the latest times is minimised first, then the objective.
 */
#pragma once

#include <string>
#include <vector>

#include "uam_scheduler/problem.h"

namespace uam_scheduler
{
struct SolverOptions;

/// A scheduling method, named by its registry entry (scheduling_methods.h): built-in `fcfs`,
/// `ils-ta`, `ils-milp`, `exact`. The constants are shorthands for the built-in names.
struct Method
{
  std::string name = "ils-ta";  ///< registry name
  static const Method Fcfs;     ///< FCFS (ETA order) + time advance
  static const Method IlsTa;    ///< insertion and local search, window k, time advance (Malik & Jung 2016)
  static const Method IlsMilp;  ///< ILS windows, each candidate sequence timed by an LP (Clp via CBC's Osi)
  static const Method Exact;    ///< DP over (set, boundary state) for small single-pad instances, else CBC MILP
  bool operator==(const Method& other) const { return name == other.name; }
  bool operator!=(const Method& other) const { return name != other.name; }
};
inline const Method Method::Fcfs{ "fcfs" };
inline const Method Method::IlsTa{ "ils-ta" };
inline const Method Method::IlsMilp{ "ils-milp" };
inline const Method Method::Exact{ "exact" };
/// The registered method called `name` or one of its aliases; throws std::invalid_argument listing the
/// registered names.
Method parseMethod(const std::string& name);
std::string toString(const Method& method);

/// Solver settings.
struct SolverOptions
{
  Method method;  ///< default ils-ta
  Objective objective = Objective::Makespan;
  int window_k = 3;                   ///< ILS window size (k! orders per window)
  int exact_dp_max_arrivals = 16;     ///< exact: DP if at most this many free arrivals and 1 pad
  double exact_time_limit_s = 60.0;   ///< exact MILP: CBC wall-clock limit [s]
  int exact_warm_start_k = 6;         ///< exact: ILS-TA window for the warm start
  int exact_milp_max_arrivals = 300;  ///< exact: above this the MILP is not built; the ILS-TA schedule is
                                      ///< returned with the combinatorial makespan bound and its gap
  bool verbose = false;               ///< CBC log output
};

/// Run the selected method. Throws InputError on malformed problems (validateProblem()).
Schedule solve(const Problem& problem, const SolverOptions& options);

/// FCFS + time advance.
Schedule solveFcfs(const Problem& problem, Objective objective);
/// ILS with time advance, window k.
Schedule solveIlsTa(const Problem& problem, Objective objective, int window_k);
/// ILS with LP timing of each candidate sequence, window k.
Schedule solveIlsMilp(const Problem& problem, Objective objective, int window_k);
/// Exact solver (DP or MILP); reports lower_bound, gap and proven_optimal.
Schedule solveExact(const Problem& problem, const SolverOptions& options);

/**
 * Lower bound on the makespan of any schedule that meets the separations (ignores latest
 * times): for every threshold t = E_j, the arrivals with E >= t use MF1 after t, and
 * separations between them add up (single shared MF1 or single pad). Returns -inf if not useful.
 */
double makespanLowerBound(const Problem& problem);

}  // namespace uam_scheduler
