// orlib_bench: the OR-Library aircraft-landing instances (airland1..13) with the weighted-deviation
// objective for 1..3 pads (runways): exact solver cost, proven bound, gap and time, beside the
// published values read from a CSV (never used by the solver).
//   orlib_bench DIR [--published FILE] [--out FILE.md] [--time-limit-small S] [--time-limit-large S]
//               [--instances 1,2,..] [--pads 1,2,3]
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "uam_scheduler/algorithms.h"
#include "uam_scheduler/io.h"

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/text_input.h>

using namespace uam_scheduler;

namespace
{
std::string fmt(double v, int precision = 2)
{
  if (std::isnan(v))
    return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", precision, v);
  return b;
}

/// Published costs by "airlandN/R" from a CSV with columns instance,runways,published_cost,kind.
std::map<std::string, std::pair<double, std::string>> readPublished(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw InputError("cannot open '" + path + "'");
  uam_vehicle_models::CsvReader csv(in, path);
  csv.requireColumns({ "instance", "runways", "published_cost", "kind" });
  std::map<std::string, std::pair<double, std::string>> published;
  while (csv.next())
    published[csv.cell("instance") + "/" + std::to_string(csv.integer("runways", 0))] = {
      csv.number("published_cost", true), csv.cell("kind")
    };
  return published;
}
}  // namespace

int main(int argc, char** argv)
{
  namespace cli = uam_vehicle_models::cli;
  std::string dir, published_file, out_file;
  double limit_small = 60.0, limit_large = 10.0;
  std::vector<int> instances{ 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13 }, pads{ 1, 2, 3 };
  CLI::App app("OR-Library aircraft-landing instances (airland1..13), weighted deviation, exact solver; "
               "prints a Markdown table.",
               "orlib_bench");
  app.add_option("dir", dir, "directory with airland1.txt .. airland13.txt")->required();
  app.add_option("--published", published_file, "CSV instance,runways,published_cost,kind");
  app.add_option("--out", out_file, "also write the table to this Markdown file");
  app.add_option("--time-limit-small", limit_small, "time limit per run for n <= 50 [s]")
      ->check(cli::finiteRange(0.0, 86400.0, "s"))
      ->capture_default_str();
  app.add_option("--time-limit-large", limit_large, "time limit per run for n > 50 [s]")
      ->check(cli::finiteRange(0.0, 86400.0, "s"))
      ->capture_default_str();
  app.add_option("--instances", instances, "comma-separated instance numbers in 1..13")
      ->delimiter(',')
      ->check(cli::integerRange(1, 13));
  app.add_option("--pads", pads, "comma-separated pad (runway) counts in 1..64")
      ->delimiter(',')
      ->check(cli::integerRange(1, 64));
  const int parsed = cli::parse(app, argc, argv);
  if (parsed >= 0)
    return parsed;
  std::map<std::string, std::pair<double, std::string>> published;
  try
  {
    if (!published_file.empty())
      published = readPublished(published_file);
  }
  catch (const std::exception& e)
  {
    return cli::reportError("orlib_bench", e.what());
  }
  std::ostringstream md;
  md << "## OR-Library aircraft landing (weighted deviation), exact solver (CBC MILP warm-started from ILS-TA)\n\n"
     << "Time limit per run: " << limit_small << " s for n <= 50, " << limit_large
     << " s above; n > 300 gets the ILS-TA schedule without a MILP bound.\n\n"
     << "| instance | n | pads | cost | proven bound | gap | proven optimal | time [s] | published | published kind |\n"
     << "|---|---|---|---|---|---|---|---|---|---|\n";
  std::cout << md.str() << std::flush;
  for (int inst : instances)
  {
    const std::string name = "airland" + std::to_string(inst);
    for (int r : pads)
    {
      std::ostringstream row;
      try
      {
        const Problem p = readOrlibFile(dir + "/" + name + ".txt", r);
        SolverOptions o;
        o.method = Method::Exact;
        o.objective = Objective::WeightedDeviation;
        o.exact_time_limit_s = p.size() <= 50 ? limit_small : limit_large;
        const Schedule s = solve(p, o);
        const auto it = published.find(name + "/" + std::to_string(r));
        row << "| " << name << " | " << p.size() << " | " << r << " | " << fmt(s.cost) << " | " << fmt(s.lower_bound)
            << " | " << (std::isnan(s.gap) ? "-" : fmt(100 * s.gap, 2) + " %") << " | "
            << (s.proven_optimal ? "yes" : "no") << " | " << fmt(s.solve_time_s) << " | "
            << (it != published.end() ? fmt(it->second.first) : "-") << " | "
            << (it != published.end() ? it->second.second : "-") << " |\n";
        if (s.num_late > 0)
          std::cerr << name << " R=" << r << ": " << s.num_late << " LATE" << std::endl;
      }
      catch (const std::exception& e)
      {
        row << "| " << name << " | - | " << r << " | error: " << e.what() << " |\n";
      }
      std::cout << row.str() << std::flush;
      md << row.str();
    }
  }
  if (!out_file.empty())
    std::ofstream(out_file) << md.str();
  return 0;
}
