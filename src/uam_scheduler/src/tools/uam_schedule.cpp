// uam_schedule: schedule arrivals from a CSV or an OR-Library airland file.
//   rosrun uam_scheduler uam_schedule INPUT.csv [--method fcfs|ils-ta|ils-milp|exact] [--k K]
//     [--ops emergent|expanded|matrix] [--pads N] [--separation CLASS=SECONDS,...] [--output OUT.csv]
//     [--orlib FILE] [--objective makespan|total-delay|weighted-deviation] [--time-limit S]
//     [--min-separation S] [--pad-clear S]
// The last line on stdout is one JSON object (or {"error": ...} with exit code 2 and one line on stderr).
// Limits: --pads 1..64, --k 1..10, separations and times in [0, 3600] s, --time-limit in [0, 86400] s.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "uam_scheduler/algorithms.h"
#include "uam_scheduler/scheduling_methods.h"
#include "uam_scheduler/io.h"

#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/json_util.h>
#include <uam_vehicle_models/text_input.h>

using namespace uam_scheduler;

namespace
{
namespace cli = uam_vehicle_models::cli;

/// Documented limits of the command line (README "uam_schedule").
constexpr double kMaxSeparation_s = 3600.0;
constexpr double kMaxTimeLimit_s = 86400.0;

double parseSeconds(const std::string& option, const std::string& text)
{
  double v = 0.0;
  if (!uam_vehicle_models::parseFiniteNumber(text, v))
    throw InputError(option + ": '" + text + "' is not a finite number");
  if (v < 0.0 || v > kMaxSeparation_s)
    throw InputError(option + ": " + text + " s is outside [0, " + std::to_string(static_cast<int>(kMaxSeparation_s)) +
                     "] s");
  return v;
}

/// Validator that accepts what @p parse accepts (the parse functions' messages on failure).
template <class Parse>
CLI::Validator parsedBy(Parse parse, const std::string& name)
{
  return CLI::Validator(
      [parse](std::string& text) -> std::string {
        try
        {
          parse(text);
          return "";
        }
        catch (const std::exception& e)
        {
          return e.what();
        }
      },
      name);
}

void printJsonError(const std::string& message)
{
  std::cout << uam_vehicle_models::json::line({ { "error", cli::oneLine(message) } }) << std::endl;
}

void applySeparation(const std::string& spec, SeparationRules& rules, bool& matrix_given)
{
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ','))
  {
    const size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw InputError("--separation: '" + item + "' is not CLASS=SECONDS");
    const std::string lhs = item.substr(0, eq);
    const double seconds = parseSeconds("--separation " + lhs, item.substr(eq + 1));
    try
    {
      const size_t gt = lhs.find('>');
      if (gt == std::string::npos)
      {
        const int c = static_cast<int>(parseVehicleClass(lhs));
        rules.descent_time_s[c] = seconds;
        for (int d = 0; d < kNumVehicleClasses; ++d)
          if (!matrix_given)
            rules.matrix_s[c][d] = seconds;
      }
      else
      {
        const int leader = static_cast<int>(parseVehicleClass(lhs.substr(0, gt)));
        const int trailer = static_cast<int>(parseVehicleClass(lhs.substr(gt + 1)));
        rules.matrix_s[leader][trailer] = seconds;
        matrix_given = true;
      }
    }
    catch (const std::invalid_argument& e)
    {
      throw InputError(std::string("--separation: ") + e.what());
    }
  }
}
}  // namespace

int main(int argc, char** argv)
{
  SolverOptions options;
  std::string input, output, orlib, ops = "emergent", method = toString(options.method),
                                    objective = toString(options.objective);
  std::vector<std::string> separations;
  SeparationRules rules;
  CLI::App app("Schedule arrivals at MF1 from a CSV (id,type,eta[,earliest,latest,...]; times in s) or an\n"
               "OR-Library airland file. The last stdout line is one JSON object ({\"error\": ...} with exit 2).",
               "uam_schedule");
  app.add_option("input", input, "arrivals CSV");
  app.add_option("--method", method, "one of " + schedulingMethodNames())
      ->check(parsedBy(parseMethod, "METHOD"))
      ->capture_default_str();
  app.add_option("--k", options.window_k, "ILS window size [arrivals]")
      ->check(cli::integerRange(1, 10))
      ->capture_default_str();
  const CLI::Option* ops_option = app.add_option("--ops", ops, "operations concept: emergent | expanded | matrix")
                                      ->check(parsedBy(parseOperationsMode, "OPS"))
                                      ->capture_default_str();
  app.add_option("--pads", rules.num_pads, "landing pads [count]")
      ->check(cli::integerRange(1, 64))
      ->capture_default_str();
  app.add_option("--separation", separations,
                 "CLASS=SECONDS,...: leader descent time / emergent separation per class [s], e.g. "
                 "winged=151,wingless=173; LEADER>TRAILER=SECONDS sets a matrix entry (implies --ops matrix); "
                 "each in [0, 3600] s")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--output", output, "write id,position,rta,pad,status CSV here");
  app.add_option("--orlib", orlib, "OR-Library airland file instead of INPUT");
  app.add_option("--objective", objective, "makespan | total-delay | weighted-deviation")
      ->check(parsedBy(parseObjective, "OBJECTIVE"))
      ->capture_default_str();
  app.add_option("--time-limit", options.exact_time_limit_s, "exact method's time limit [s]")
      ->check(cli::finiteRange(0.0, kMaxTimeLimit_s, "s"))
      ->capture_default_str();
  app.add_option("--min-separation", rules.min_separation_s, "expanded ops: minimum MF1 separation [s]")
      ->check(cli::finiteRange(0.0, kMaxSeparation_s, "s"))
      ->capture_default_str();
  app.add_option("--pad-clear", rules.pad_clear_time_s, "pad stays busy this long after landing [s]")
      ->check(cli::finiteRange(0.0, kMaxSeparation_s, "s"))
      ->capture_default_str();
  try
  {
    app.parse(argc, argv);
  }
  catch (const CLI::CallForHelp&)
  {
    std::cout << app.help();
    return 0;
  }
  catch (const CLI::ParseError& e)
  {
    printJsonError(e.what());
    return cli::reportError("uam_schedule", e.what());
  }
  try
  {
    options.method = parseMethod(method);
    options.objective = parseObjective(objective);
    bool matrix_given = false;
    for (const std::string& spec : separations)
      applySeparation(spec, rules, matrix_given);
    if (input.empty() && orlib.empty())
      throw InputError("no input file (give INPUT.csv or --orlib FILE; --help lists the options)");
    if (!input.empty() && !orlib.empty())
      throw InputError("give either INPUT.csv or --orlib FILE, not both");
    rules.mode = parseOperationsMode(ops);
    if (matrix_given && ops_option->count() == 0)
      rules.mode = OperationsMode::Matrix;

    Problem problem;
    if (!orlib.empty())
      problem = readOrlibFile(orlib, rules.num_pads);
    else
    {
      std::vector<Arrival> arrivals = readArrivalsCsvFile(input);
      computeMissingTimeWindows(arrivals, TimeWindowSettings{});
      problem = buildProblem(arrivals, rules);
    }
    const Schedule s = solve(problem, options);

    std::cout << "pos  id           pad       rta [s]     delay [s]  status\n";
    for (const Assignment& as : s.assignments)
    {
      std::cout << std::setw(3) << as.position << "  " << std::left << std::setw(12)
                << problem.arrivals[as.arrival_index].id << std::right << std::setw(4) << as.pad << std::fixed
                << std::setprecision(2) << std::setw(14) << as.rta_s << std::setw(14) << as.delay_s << "  "
                << toString(as.status);
      if (as.status == Status::Late)
        std::cout << " (" << as.lateness_s << " s past latest)";
      std::cout << '\n';
    }
    if (!output.empty())
    {
      std::ofstream out(output);
      if (!out)
        throw InputError("cannot write '" + output + "'");
      writeScheduleCsv(out, problem, s);
    }
    std::cout << scheduleSummaryJson(problem, s) << std::endl;
    return 0;
  }
  catch (const std::bad_alloc&)
  {
    const std::string message = "out of memory (the input is too large for this machine)";
    printJsonError(message);
    return cli::reportError("uam_schedule", message);
  }
  catch (const std::exception& e)
  {
    printJsonError(e.what());
    return cli::reportError("uam_schedule", e.what());
  }
}
