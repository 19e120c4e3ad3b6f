// scheduler_bench: makespan and solve time of every method on seeded Poisson traffic, and the
// landing-pad study. Prints markdown tables and writes them to OUT_DIR. The instances are traffic CSVs
// written by `rosrun uam_sim uam_traffic` (benchmarks/scheduler_bench.sh writes them first):
// INSTANCE_DIR/<case>_s<seed>.csv, ETA = entry time, earliest / latest per docs/scheduling.md.
//   scheduler_bench [OUT_DIR] --instances INSTANCE_DIR [--quick] [--pads-only]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "uam_scheduler/algorithms.h"
#include "uam_scheduler/scheduling_methods.h"
#include "uam_scheduler/io.h"

#include <uam_vehicle_models/cli_util.h>

using namespace uam_scheduler;

namespace
{
struct Scenario
{
  std::string name;
  std::string instance;  ///< INSTANCE_DIR/<instance>_s<seed>.csv
  SeparationRules rules;
  std::vector<uint32_t> seeds;
};

/// The traffic CSV of one case and seed as a problem; windows seeded with the instance's seed.
Problem loadInstance(const std::string& dir, const std::string& instance, uint32_t seed, const SeparationRules& rules)
{
  std::vector<Arrival> arrivals = readTrafficCsvFile(dir + "/" + instance + "_s" + std::to_string(seed) + ".csv");
  TimeWindowSettings windows;
  windows.seed = seed;
  computeMissingTimeWindows(arrivals, windows);
  return buildProblem(arrivals, rules);
}

struct Row
{
  std::string method;
  int k = 0;
  double makespan_mean = 0, cost_mean = 0, late_mean = 0, lateness_mean = 0;
  double time_mean_ms = 0, time_max_ms = 0, gap_max = NAN;
  int optimal = 0, runs = 0;
};

std::string fmt(double v, int precision = 2)
{
  if (std::isnan(v))
    return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", precision, v);
  return b;
}

Row run(const std::string& dir, const Scenario& sc, const SolverOptions& opt)
{
  Row r;
  r.method = toString(opt.method);
  r.k = findSchedulingMethod(opt.method.name)->uses_window_k ? opt.window_k : 0;
  for (uint32_t seed : sc.seeds)
  {
    const Problem p = loadInstance(dir, sc.instance, seed, sc.rules);
    const auto t0 = std::chrono::steady_clock::now();
    const Schedule s = solve(p, opt);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (maxViolation(p, s) > 1e-6)
      std::cerr << "VIOLATION in " << sc.name << " " << r.method << std::endl;
    r.makespan_mean += s.makespan_s;
    r.cost_mean += s.cost;
    r.late_mean += s.num_late;
    r.lateness_mean += s.total_lateness_s;
    r.time_mean_ms += ms;
    r.time_max_ms = std::max(r.time_max_ms, ms);
    if (!std::isnan(s.gap))
      r.gap_max = std::isnan(r.gap_max) ? s.gap : std::max(r.gap_max, s.gap);
    r.optimal += s.proven_optimal ? 1 : 0;
    ++r.runs;
  }
  const double n = r.runs;
  r.makespan_mean /= n;
  r.cost_mean /= n;
  r.late_mean /= n;
  r.lateness_mean /= n;
  r.time_mean_ms /= n;
  return r;
}

std::string table(const Scenario& sc, const std::vector<Row>& rows)
{
  std::ostringstream os;
  os << "### " << sc.name << "\n\n";
  os << "| method | k | makespan [s] | LATE | lateness [s] | time mean [ms] | time max [ms] | gap (exact) | proven optimal |\n";
  os << "|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows)
    os << "| " << r.method << " | " << (r.k ? std::to_string(r.k) : "-") << " | " << fmt(r.makespan_mean) << " | "
       << fmt(r.late_mean, 1) << " | " << fmt(r.lateness_mean, 1) << " | " << fmt(r.time_mean_ms, 3) << " | "
       << fmt(r.time_max_ms, 3) << " | " << (std::isnan(r.gap_max) ? "-" : fmt(100.0 * r.gap_max, 3) + " %") << " | "
       << (r.method == "exact" ? std::to_string(r.optimal) + "/" + std::to_string(r.runs) : "-") << " |\n";
  os << "\n";
  return os.str();
}
/// Mean, smallest and largest of @p v as "mean (min-max)".
std::string spread(const std::vector<double>& v, int precision = 2)
{
  if (v.empty())
    return "-";
  double sum = 0.0;
  for (double x : v)
    sum += x;
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return fmt(sum / v.size(), precision) + " (" + fmt(*lo, precision) + "-" + fmt(*hi, precision) + ")";
}

/// One method on one problem: its schedule and wall time [ms].
Schedule timedSolve(const Problem& p, const SolverOptions& o, double* ms)
{
  const auto t0 = std::chrono::steady_clock::now();
  Schedule s = solve(p, o);
  *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

/// Pradeep's dissertation (Iowa State 2019) scheduling studies on traffic drawn from the same statistics, several
/// seeds, beside the published numbers: the landing-pad study (Table 5.7) and the window-size studies (Tables 5.8,
/// 5.9). Published values are the dissertation's; ours are mean (min-max) over seeds 1..seeds.
std::string publishedStudies(const std::string& dir, int seeds)
{
  std::ostringstream os;
  os << "## The dissertation's scheduling studies beside its published numbers\n\n"
     << "Traffic drawn from the dissertation's statistics by `uam_traffic` (Poisson arrivals conditioned on their "
        "count, uniform in the window; seeds 1.." << seeds << "; ETA = entry time), our scheduler (docs/scheduling.md). "
        "Ours: mean (smallest-largest) over the seeds. The dissertation's numbers are for its own traffic draw, so "
        "single values are not expected to match; the trends are.\n\n";
  // Table 5.7: 80 arrivals in an hour, mixed fleet, early expanded ops, ILS-TA k = 5, separation max(45 s, t_v / N)
  const double published_pads[] = { 12836, 6443, 4311, 3604, 3604, 3604 };
  os << "### Landing pads (Table 5.7): 80 arrivals in 1 h (40 + 40), early expanded ops, ILS-TA k = 5, min sep 45 s\n\n"
     << "| pads N | dissertation makespan [s] | ours: makespan [s] | ours: LATE | ours: time [ms] |\n|---|---|---|---|---|\n";
  for (int n_pads = 1; n_pads <= 6; ++n_pads)
  {
    SeparationRules r;
    r.mode = OperationsMode::EarlyExpanded;
    r.num_pads = n_pads;
    r.min_separation_s = 45.0;
    SolverOptions o;
    o.method = Method::IlsTa;
    o.window_k = 5;
    std::vector<double> makespan, late, ms;
    for (int seed = 1; seed <= seeds; ++seed)
    {
      double t = 0.0;
      const Schedule s = timedSolve(loadInstance(dir, "pads_80", seed, r), o, &t);
      makespan.push_back(s.makespan_s);
      late.push_back(s.num_late);
      ms.push_back(t);
    }
    os << "| " << n_pads << " | " << fmt(published_pads[n_pads - 1], 0) << " | " << spread(makespan) << " | "
       << spread(late, 1) << " | " << spread(ms, 3) << " |\n";
  }
  // Tables 5.8 / 5.9: window size k
  struct WindowStudy
  {
    std::string title, instance;
    SeparationRules rules;
    int k_min, k_max;
    std::vector<std::pair<int, std::string>> published;  ///< k -> "makespan s / time"
  };
  WindowStudy emergent{ "Window size, emergent ops (Table 5.8): 8 arrivals (4 + 4) at one per 180 s, 1 pad",
                        "window_8",
                        {},
                        3,
                        8,
                        { { 3, "1170.44 s / 8.93 ms" }, { 8, "1170.44 s / 47.0 s" } } };
  WindowStudy expanded{ "Window size, early expanded ops (Table 5.9): 100 arrivals in 1 h (50 + 50), 4 pads, min sep 30 s",
                        "expanded_100",
                        {},
                        2,
                        7,
                        { { 2, "3203.18 s / 0.71 s" }, { 6, "3162.34 s / -" }, { 7, "3162.34 s / 1479 s" } } };
  expanded.rules.mode = OperationsMode::EarlyExpanded;
  expanded.rules.num_pads = 4;
  expanded.rules.min_separation_s = 30.0;
  for (const WindowStudy* w : { &emergent, &expanded })
  {
    os << "\n### " << w->title << "\n\n"
       << "| k | dissertation makespan / time | ours: makespan [s] | ours: LATE | ours: time [ms] |\n|---|---|---|---|---|\n";
    for (int k = w->k_min; k <= w->k_max; ++k)
    {
      SolverOptions o;
      o.method = Method::IlsTa;
      o.window_k = k;
      std::vector<double> makespan, late, ms;
      for (int seed = 1; seed <= seeds; ++seed)
      {
        double t = 0.0;
        const Schedule s = timedSolve(loadInstance(dir, w->instance, seed, w->rules), o, &t);
        makespan.push_back(s.makespan_s);
        late.push_back(s.num_late);
        ms.push_back(t);
      }
      std::string published = "-";
      for (const auto& [pk, text] : w->published)
        if (pk == k)
          published = text;
      os << "| " << k << " | " << published << " | " << spread(makespan) << " | " << spread(late, 1) << " | "
         << spread(ms, 3) << " |\n";
    }
    std::cerr << w->instance << " done" << std::endl;
  }
  os << "\n";
  return os.str();
}
}  // namespace

int main(int argc, char** argv)
{
  namespace cli = uam_vehicle_models::cli;
  std::string out_dir = ".", instance_dir;
  bool quick = false, pads_only = false;
  CLI::App app("Makespan and solve time of every method on seeded Poisson traffic, and the landing-pad study; "
               "prints Markdown tables and writes them to OUT_DIR.",
               "scheduler_bench");
  app.add_option("out_dir", out_dir, "output directory")->capture_default_str();
  app.add_option("--instances", instance_dir,
                 "directory of traffic CSVs <case>_s<seed>.csv (rosrun uam_sim uam_traffic; benchmarks/scheduler_bench.sh)")
      ->required();
  app.add_flag("--quick", quick, "5 seeds instead of 20, fewer cases");
  app.add_flag("--pads-only", pads_only, "only the landing-pad study");
  int studies_seeds = 0;
  app.add_option("--studies", studies_seeds,
                 "also the dissertation's studies beside its published numbers on this many seeds "
                 "(scheduler_studies.md; instances pads_80, window_8, expanded_100 for seeds 1..N)")
      ->check(CLI::Range(0, 20));
  const int parsed = cli::parse(app, argc, argv);
  if (parsed >= 0)
    return parsed;
  std::vector<Scenario> scenarios;
  {
    Scenario s;  // emergent: 10 arrivals in 30 min, one pad, t_v 173 / 151 s
    s.name = "Emergent ops, 10 arrivals in 30 min (5 + 5), 1 pad (20 seeds, mean / max)";
    s.instance = "emergent_10";
    for (uint32_t seed = 1; seed <= (quick ? 5u : 20u); ++seed)
      s.seeds.push_back(seed);
    scenarios.push_back(s);
  }
  {
    Scenario s;  // emergent, 100 arrivals near the single pad's capacity (t_v 151/173 s: ~22 per hour)
    s.name = "Emergent ops, 100 arrivals in 5 h (50 + 50), 1 pad (seed 1)";
    s.instance = "emergent_100";
    s.seeds = { 1 };
    scenarios.push_back(s);
  }
  {
    Scenario s;  // early expanded: 100 per hour, 50/50 mix, 4 pads
    s.name = "Early expanded ops, 100 arrivals in 1 h (50 + 50), 4 pads, min sep 45 s (seed 1)";
    s.instance = "expanded_100";
    s.rules.mode = OperationsMode::EarlyExpanded;
    s.rules.num_pads = 4;
    s.seeds = { 1 };
    scenarios.push_back(s);
  }
  {
    Scenario s;
    s.name = "Early expanded ops, 1000 arrivals in 13.3 h (75/h, 500 + 500), 4 pads, min sep 45 s (seed 1)";
    s.instance = "expanded_1000";
    s.rules.mode = OperationsMode::EarlyExpanded;
    s.rules.num_pads = 4;
    s.seeds = { 1 };
    scenarios.push_back(s);
  }
  std::string md = "## Scheduler benchmark (seeded Poisson traffic; makespan objective)\n\n";
  for (size_t si = 0; si < scenarios.size() && !pads_only; ++si)
  {
    const Scenario& sc = scenarios[si];
    std::vector<Row> rows;
    SolverOptions o;
    o.method = Method::Fcfs;
    rows.push_back(run(instance_dir, sc, o));
    for (int k = 2; k <= 8; ++k)
    {
      if (sc.instance == "expanded_1000" && k > 6)
        continue;  // 1000 arrivals: target is k = 5
      o.method = Method::IlsTa;
      o.window_k = k;
      rows.push_back(run(instance_dir, sc, o));
    }
    o.method = Method::IlsMilp;
    o.window_k = 3;
    rows.push_back(run(instance_dir, sc, o));
    o.method = Method::Exact;
    o.exact_time_limit_s = quick ? 10.0 : 60.0;
    rows.push_back(run(instance_dir, sc, o));
    const std::string t = table(sc, rows);
    std::cout << t << std::flush;
    md += t;
  }

  // Landing-pad study: 80 arrivals in an hour, N = 1..6 pads, min separation 45 s.
  std::ostringstream pads_md, pads_csv;
  pads_md << "### Landing-pad study: 80 arrivals in 1 h (40 + 40), early expanded ops, min sep 45 s (seed 1)\n\n";
  pads_md << "| pads N | FCFS makespan [s] | ILS-TA k=5 makespan [s] | exact makespan [s] | exact bound [s] | gap | "
             "LATE (FCFS / ILS / exact) | exact time [s] |\n|---|---|---|---|---|---|---|---|\n";
  pads_csv << "pads,fcfs_makespan_s,ils_makespan_s,exact_makespan_s,exact_bound_s,fcfs_late,ils_late,exact_late\n";
  for (int n_pads = 1; n_pads <= 6; ++n_pads)
  {
    SeparationRules r;
    r.mode = OperationsMode::EarlyExpanded;
    r.num_pads = n_pads;
    r.min_separation_s = 45.0;
    const Problem p = loadInstance(instance_dir, "pads_80", 1, r);
    SolverOptions o;
    o.method = Method::Fcfs;
    const Schedule f = solve(p, o);
    o.method = Method::IlsTa;
    o.window_k = 5;
    const Schedule ils = solve(p, o);
    o.method = Method::Exact;
    o.exact_time_limit_s = 10.0;
    const Schedule ex = solve(p, o);
    // With LATE arrivals the MILP bounds 1000 * lateness + makespan, not the makespan: not shown as a makespan bound.
    const bool late = ex.num_late > 0;
    pads_md << "| " << n_pads << " | " << fmt(f.makespan_s) << " | " << fmt(ils.makespan_s) << " | "
            << fmt(ex.makespan_s) << " | " << (late ? "- (LATE)" : fmt(ex.lower_bound)) << " | "
            << (std::isnan(ex.gap) ? "-" : fmt(100 * ex.gap, 3) + " %" + (late ? " (lateness-weighted)" : ""))
            << " | " << f.num_late << " / "
            << ils.num_late << " / " << ex.num_late << " | " << fmt(ex.solve_time_s, 2) << " |\n";
    pads_csv << n_pads << ',' << f.makespan_s << ',' << ils.makespan_s << ',' << ex.makespan_s << ','
             << (ex.num_late > 0 ? std::numeric_limits<double>::quiet_NaN() : ex.lower_bound) << ',' << f.num_late << ',' << ils.num_late << ',' << ex.num_late << '\n';
    std::cerr << "pads " << n_pads << " done" << std::endl;
  }
  pads_md << "\n";
  std::cout << pads_md.str();
  md += pads_md.str();
  std::ofstream(out_dir + "/scheduler_bench.md") << md;
  std::ofstream(out_dir + "/scheduler_pads.csv") << pads_csv.str();
  if (studies_seeds > 0)
  {
    const std::string studies = publishedStudies(instance_dir, studies_seeds);
    std::cout << studies;
    std::ofstream(out_dir + "/scheduler_studies.md") << studies;
  }
  return 0;
}
