// Internal helpers shared by the algorithm sources (not installed).
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "uam_scheduler/algorithms.h"
#include "uam_scheduler/time_advance.h"

namespace uam_scheduler
{
namespace detail
{
/// a (+) b: sums add; makespan objective takes the max.
Cost combine(Cost a, const Cost& b, Objective objective);
/// True if no completion of `partial` can beat `best` (lateness and objective only grow).
bool cannotImprove(const Cost& partial, const Cost& best);
/// Append the boundary state (aircraft that can still constrain a later one) to a memo key.
/// Placements are in landing order; pads_symmetric: pads interchangeable (no fixed arrivals).
void appendBoundaryKey(std::string& key, const Problem& problem, const Placement* placed, int count,
                       bool pads_symmetric);
/// ILS-TA over the free arrivals of `ta`; returns their placements in landing order.
std::vector<Placement> ilsSequence(const TimeAdvance& ta, int window_k, std::vector<int>* sequence_out);
/// Seconds since t0.
double secondsSince(std::chrono::steady_clock::time_point t0);
/// `v` with 12 significant digits, for messages.
std::string formatNumber(double v);
/// Throws std::invalid_argument "<name> must be a finite number >= 0 (got v)" unless v is finite and >= 0.
void requireFiniteNonNegative(double v, const char* name);
}  // namespace detail
}  // namespace uam_scheduler
