#include "uam_sim/traffic.h"

#include <uam_vehicle_models/text_input.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>

namespace uam_sim {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

constexpr double kDegToRad = M_PI / 180.0;

}  // namespace

PoissonProcess arrivalProcess(const AirwayConfig& airway) {
  PoissonProcess p;
  p.start_s = airway.window_start_s;
  p.end_s = airway.window_end_s;
  p.count = airway.count;
  p.rate_per_hour = airway.count > 0 ? 0.0 : airway.rate_per_hour;
  return p;
}

std::vector<Arrival> generateTraffic(const ScenarioConfig& scenario) {
  std::vector<Arrival> all;
  for (std::size_t i = 0; i < scenario.airways.size(); ++i) {
    const AirwayConfig& w = scenario.airways[i];
    std::seed_seq seq{scenario.seed, static_cast<std::uint32_t>(i)};
    std::mt19937_64 rng(seq);
    const std::vector<double> times = poissonArrivalTimes(arrivalProcess(w), rng);
    std::uniform_real_distribution<double> unit(0.0, 1.0);  // then bearing and state of charge per arrival
    for (double t : times) {
      Arrival a;
      a.vehicle_type = w.vehicle_type;
      a.vehicle_class = w.vehicle_class;
      a.entry_time_s = t;
      a.distance_m = w.start_distance_m;
      a.bearing_rad = w.bearing_rad + (2.0 * unit(rng) - 1.0) * w.bearing_spread_rad;
      a.altitude_m = w.cruise_altitude_m;
      a.initial_soc = w.initial_soc_min + unit(rng) * (w.initial_soc_max - w.initial_soc_min);
      all.push_back(a);
    }
  }
  std::stable_sort(all.begin(), all.end(),
                   [](const Arrival& a, const Arrival& b) { return a.entry_time_s < b.entry_time_s; });
  for (std::size_t k = 0; k < all.size(); ++k) {
    std::ostringstream id;
    id << scenario.id_prefix << std::setw(3) << std::setfill('0') << k + 1;
    all[k].id = id.str();
  }
  return all;
}

void writeTrafficCsv(const std::string& path, const std::vector<Arrival>& arrivals) {
  std::ofstream out(path);
  if (!out) throw ScenarioError("cannot write traffic file '" + path + "'");
  out << "id,class,entry_time_s,distance_m,bearing_deg,altitude_m,vehicle_type,initial_soc\n";
  out << std::setprecision(17);
  for (const Arrival& a : arrivals)
    out << a.id << ',' << aircraftClassName(a.vehicle_class) << ',' << a.entry_time_s << ',' << a.distance_m << ','
        << a.bearing_rad * kRadToDeg << ',' << a.altitude_m << ',' << a.vehicle_type << ',' << a.initial_soc << '\n';
}

std::vector<Arrival> readTrafficCsv(const std::string& path, const ScenarioConfig& scenario) {
  std::ifstream in(path);
  if (!in) throw ScenarioError("cannot open traffic file '" + path + "'");
  uam_vehicle_models::CsvOptions options;
  options.skip_comment_lines = false;
  options.line_word = "row";
  options.column_word = "field";
  std::vector<Arrival> out;
  try {
    uam_vehicle_models::CsvReader csv(in, path, options);
    csv.requireColumns({"id", "class", "entry_time_s", "distance_m", "bearing_deg", "altitude_m"});
    std::set<std::string> ids;
    while (csv.next()) {
      const std::string where = csv.where();
      Arrival a;
      a.id = csv.cell("id");
      if (a.id.empty()) throw ScenarioError(where + ": field 'id' is empty");
      if (!ids.insert(a.id).second) throw ScenarioError(where + ": duplicate id '" + a.id + "'");
      for (const char* name : {"class", "entry_time_s", "distance_m", "bearing_deg", "altitude_m"})
        if (csv.cell(name).empty()) throw ScenarioError(where + ": missing field '" + std::string(name) + "'");
      a.vehicle_class = parseAircraftClass(csv.cell("class"), where + " field 'class'");
      a.entry_time_s = csv.number("entry_time_s", true);
      a.distance_m = csv.number("distance_m", true);
      a.bearing_rad = csv.number("bearing_deg", true) * kDegToRad;
      a.altitude_m = csv.number("altitude_m", true);
      if (a.entry_time_s < 0.0) throw ScenarioError(where + ": field 'entry_time_s' must be >= 0");
      if (a.entry_time_s > kMaxEntryTime_s)
        throw ScenarioError(where + ": field 'entry_time_s' must be <= " + std::to_string(kMaxEntryTime_s) + " s");
      if (a.distance_m <= scenario.vertiport.pad_zone_radius_m)
        throw ScenarioError(where + ": field 'distance_m' must exceed the pad zone radius");
      if (a.altitude_m <= scenario.vertiport.meter_fix_altitude_m)
        throw ScenarioError(where + ": field 'altitude_m' must exceed the meter fix altitude");
      a.vehicle_type = csv.cell("vehicle_type");
      if (a.vehicle_type.empty()) {
        for (const AirwayConfig& w : scenario.airways)
          if (w.vehicle_class == a.vehicle_class) { a.vehicle_type = w.vehicle_type; break; }
        if (a.vehicle_type.empty())
          throw ScenarioError(where + ": no vehicle_type column and no airway of class " +
                              aircraftClassName(a.vehicle_class));
      }
      a.initial_soc = std::numeric_limits<double>::quiet_NaN();
      const std::string soc = csv.cell("initial_soc");
      if (!soc.empty() && soc != "nan") a.initial_soc = csv.number("initial_soc", true);
      out.push_back(a);
    }
  } catch (const uam_vehicle_models::TextInputError& e) {
    throw ScenarioError(e.what());
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Arrival& a, const Arrival& b) { return a.entry_time_s < b.entry_time_s; });
  return out;
}

}  // namespace uam_sim
