/**
 * @file io.h
 * @brief Reading arrivals (CSV, OR-Library airland) and writing schedules (CSV, JSON summary).
 */
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "uam_scheduler/algorithms.h"
#include "uam_scheduler/problem.h"

namespace uam_scheduler
{
/**
 * Read arrivals from CSV with a header row. Required columns: id, type (winged|wingless), eta.
 * Optional: earliest, latest (empty or absent = NaN, to be computed), priority (integer >= 0),
 * target, penalty_early, penalty_late. Times are seconds. A UTF-8 byte order mark and CRLF line
 * ends are accepted; lines starting with '#' are comments; numbers must be finite and fill their
 * cell. At most kMaxArrivals rows. Throws InputError naming the file, line and column.
 */
std::vector<Arrival> readArrivalsCsv(std::istream& in, const std::string& source_name = "input");
std::vector<Arrival> readArrivalsCsvFile(const std::string& path);

/**
 * Read a traffic CSV as written by `rosrun uam_sim uam_traffic` (columns id, class, entry_time_s; the
 * others are ignored) as a scheduling instance: ETA = entry_time_s, class = class, earliest / latest
 * NaN (to be computed, computeMissingTimeWindows()). Throws InputError naming the file, line and column.
 */
std::vector<Arrival> readTrafficCsv(std::istream& in, const std::string& source_name = "traffic");
std::vector<Arrival> readTrafficCsvFile(const std::string& path);

/**
 * Read an OR-Library airland file (Beasley et al. 2000, "Scheduling aircraft landings -
 * the static case", Transportation Science 34(2); format as published with the OR-Library):
 * same-pad separations S_ij from the file, zero separation between different pads (runways).
 * Arrivals get id "p<k>" (1-based), ETA = target, class wingless (unused). At most
 * kMaxPairwiseArrivals planes.
 */
Problem readOrlib(std::istream& in, int num_pads, const std::string& source_name = "orlib");
Problem readOrlibFile(const std::string& path, int num_pads);

/// Write id,position,rta,pad,status (status SCHEDULED|LATE).
void writeScheduleCsv(std::ostream& out, const Problem& problem, const Schedule& schedule);

/// One-line JSON summary: makespan, solve_time_s, method, n, late, cost, objective, lower_bound,
/// gap, proven_optimal, total_lateness_s, late_ids.
std::string scheduleSummaryJson(const Problem& problem, const Schedule& schedule);

/// "SCHEDULED" or "LATE".
std::string toString(Status status);

}  // namespace uam_scheduler
