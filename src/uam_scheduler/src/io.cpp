#include "uam_scheduler/io.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <istream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include <uam_vehicle_models/json_util.h>
#include <uam_vehicle_models/text_input.h>

namespace uam_scheduler
{
std::string toString(Status status)
{
  return status == Status::Late ? "LATE" : "SCHEDULED";
}

namespace
{
/// The next row's id and vehicle class (column `class_column`); throws InputError naming the row when the
/// id is empty, the class unknown, or the problem would exceed kMaxArrivals.
Arrival nextArrival(const uam_vehicle_models::CsvReader& csv, size_t rows_so_far, const std::string& class_column)
{
  if (rows_so_far >= static_cast<size_t>(kMaxArrivals))
    throw InputError(csv.where() + ": more than " + std::to_string(kMaxArrivals) +
                     " arrivals (the limit of one problem)");
  Arrival a;
  a.id = csv.cell("id");
  if (a.id.empty())
    throw InputError(csv.where() + ": empty id");
  try
  {
    a.vehicle_class = parseVehicleClass(csv.cell(class_column));
  }
  catch (const std::invalid_argument& e)
  {
    throw InputError(csv.where() + " (id '" + a.id + "'): " + e.what());
  }
  return a;
}
}  // namespace

std::vector<Arrival> readArrivalsCsv(std::istream& in, const std::string& source)
{
  try
  {
    uam_vehicle_models::CsvOptions csv_options;
    csv_options.lower_case_header = true;
    const auto csv = std::make_unique<uam_vehicle_models::CsvReader>(in, source, csv_options);
    csv->requireColumns({ "id", "type", "eta" });
    std::vector<Arrival> arrivals;
    while (csv->next())
    {
      Arrival a = nextArrival(*csv, arrivals.size(), "type");
      a.eta_s = csv->number("eta", true);
      a.earliest_s = csv->number("earliest", false);
      a.latest_s = csv->number("latest", false);
      const double target = csv->number("target", false);
      if (std::isfinite(target))
        a.target_s = target;
      const double pe = csv->number("penalty_early", false), pl = csv->number("penalty_late", false);
      if (std::isfinite(pe))
        a.penalty_early_per_s = pe;
      if (std::isfinite(pl))
        a.penalty_late_per_s = pl;
      const long long priority = csv->integer("priority", 0);
      if (priority < 0 || priority > 1000000)
        throw InputError(csv->where() + ": column 'priority' must be in 0..1000000 (got " +
                         std::to_string(priority) + ")");
      a.priority = static_cast<int>(priority);
      arrivals.push_back(std::move(a));
    }
    return arrivals;
  }
  catch (const uam_vehicle_models::TextInputError& e)
  {
    throw InputError(e.what());
  }
  catch (const std::bad_alloc&)
  {
    throw InputError(source + ": out of memory while reading the arrivals");
  }
}

std::vector<Arrival> readArrivalsCsvFile(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw InputError("cannot open '" + path + "'");
  return readArrivalsCsv(in, path);
}

std::vector<Arrival> readTrafficCsv(std::istream& in, const std::string& source)
{
  try
  {
    const auto csv = std::make_unique<uam_vehicle_models::CsvReader>(in, source, uam_vehicle_models::CsvOptions());
    csv->requireColumns({ "id", "class", "entry_time_s" });
    std::vector<Arrival> arrivals;
    while (csv->next())
    {
      Arrival a = nextArrival(*csv, arrivals.size(), "class");
      a.eta_s = csv->number("entry_time_s", true);
      a.earliest_s = std::numeric_limits<double>::quiet_NaN();
      a.latest_s = std::numeric_limits<double>::quiet_NaN();
      arrivals.push_back(std::move(a));
    }
    return arrivals;
  }
  catch (const uam_vehicle_models::TextInputError& e)
  {
    throw InputError(e.what());
  }
}

std::vector<Arrival> readTrafficCsvFile(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw InputError("cannot open '" + path + "'");
  return readTrafficCsv(in, path);
}

Problem readOrlib(std::istream& in, int num_pads, const std::string& source)
{
  std::vector<double> v;
  std::string token;
  while (in >> token)
  {
    if (v.empty())
      uam_vehicle_models::stripUtf8Bom(token);
    double x = 0.0;
    if (!uam_vehicle_models::parseFiniteNumber(token, x))
      throw InputError(source + ": number " + std::to_string(v.size() + 1) + " is not a finite number ('" + token + "')");
    v.push_back(x);
  }
  if (v.size() < 2)
    throw InputError(source + ": expected 'p freeze_time' at the start");
  const int n = static_cast<int>(v[0]);
  if (n < 1 || v[0] != n)
    throw InputError(source + ": plane count must be a positive integer");
  const size_t expected = 2 + static_cast<size_t>(n) * (6 + n);
  if (v.size() < expected)
    throw InputError(source + ": file ended after " + std::to_string(v.size()) + " numbers, expected " +
                     std::to_string(expected) + " for " + std::to_string(n) + " planes");
  if (n > kMaxPairwiseArrivals)
    throw InputError(source + ": " + std::to_string(n) + " planes, more than the " +
                     std::to_string(kMaxPairwiseArrivals) + " a pairwise separation matrix allows");
  Problem p;
  p.num_pads = num_pads;
  p.arrivals.resize(n);
  p.setPairwiseSeparations();
  p.descent_time_s.assign(n, 0.0);
  size_t k = 2;
  for (int i = 0; i < n; ++i)
  {
    Arrival& a = p.arrivals[i];
    a.id = "p" + std::to_string(i + 1);
    ++k;  // appearance time (not used by the static problem)
    a.earliest_s = v[k++];
    a.target_s = v[k++];
    a.latest_s = v[k++];
    a.eta_s = a.target_s;
    a.penalty_early_per_s = v[k++];
    a.penalty_late_per_s = v[k++];
    for (int j = 0; j < n; ++j, ++k)
      if (j != i)
        p.setPairwise(i, j, 0.0, v[k]);
  }
  // Different runways need no separation (as in the published multi-runway optima); on one
  // runway every pair is on the same pad.
  p.max_separation_s = *std::max_element(p.group_sep_same_pad_s.begin(), p.group_sep_same_pad_s.end());
  validateProblem(p);
  computeSeparationClasses(p);
  return p;
}

Problem readOrlibFile(const std::string& path, int num_pads)
{
  std::ifstream in(path);
  if (!in)
    throw InputError("cannot open '" + path + "'");
  return readOrlib(in, num_pads, path);
}

void writeScheduleCsv(std::ostream& out, const Problem& problem, const Schedule& schedule)
{
  out << "id,position,rta,pad,status\n";
  out << std::fixed << std::setprecision(3);
  for (const Assignment& a : schedule.assignments)
    out << problem.arrivals[a.arrival_index].id << ',' << a.position << ',' << a.rta_s << ',' << a.pad << ','
        << toString(a.status) << '\n';
}

std::string scheduleSummaryJson(const Problem& problem, const Schedule& s)
{
  namespace json = uam_vehicle_models::json;
  json::Object late_ids = json::Object::array(), sequence = json::Object::array();
  for (const Assignment& a : s.assignments)
  {
    const std::string& id = problem.arrivals[a.arrival_index].id;
    if (a.status == Status::Late)
      late_ids.push_back(id);
    sequence.push_back(id);
  }
  json::Object out;
  out["method"] = s.method;
  out["objective"] = toString(s.objective);
  out["n"] = problem.size();
  out["pads"] = problem.num_pads;
  out["makespan"] = json::number(s.makespan_s);
  out["cost"] = json::number(s.cost);
  out["late"] = s.num_late;
  out["total_lateness_s"] = json::number(s.total_lateness_s);
  out["lower_bound"] = json::number(s.lower_bound);
  out["gap"] = json::number(s.gap);
  out["proven_optimal"] = s.proven_optimal;
  out["solve_time_s"] = json::number(s.solve_time_s);
  out["late_ids"] = std::move(late_ids);
  out["sequence"] = std::move(sequence);
  return json::line(out);
}

}  // namespace uam_scheduler
