// uam_battery: simulates one cell or a vehicle's pack under a current, power or profile load, optionally
// with ageing, charge cycling and a Monte Carlo feasibility assessment (docs/battery.md).
//   rosrun uam_vehicle_models uam_battery (--vehicle NAME | --cell electrochem|resistance)
//       (--current A | --power W | --profile FILE.csv) [--dt S] [--until eod|eol|end] [--duration S]
//       [--aging] [--cycle LOW,HIGH] [--initial-charge C] [--monte-carlo N] [--reserve SOC] [--seed N]
//       [--trace OUT.csv] [--config-dir DIR]
//       [--estimate --initial-soc-guess S --noise-v V --noise-i I [--noise-t T] [--initial-soc-std S] [--settle S]]
// --estimate runs the cell UKF (docs/battery_estimation.md) on seeded noisy measurements of the simulated pack.
// Human-readable lines, then (last stdout line) one JSON object. Bad input: one line on stderr, exit 2.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <string>

#include <uam_vehicle_models/battery_estimator.h>
#include <uam_vehicle_models/cli_util.h>
#include <uam_vehicle_models/feasibility.h>
#include <uam_vehicle_models/json_util.h>
#include <uam_vehicle_models/vehicle.h>

namespace uvm = uam_vehicle_models;

namespace {

constexpr const char* kProgram = "uam_battery";
/// A run without a profile end or --duration stops here at the latest [s].
constexpr double kMaxDuration_s = 1e7;
constexpr double kMaxLoad = 1e9;  // |current| [A] or |power| [W]

struct Options {
  std::string vehicle;
  std::string cell;
  std::optional<double> current_A, power_W;
  std::string profile;
  double dt_s = 1.0;
  std::string until = "eod";
  std::optional<double> duration_s;
  bool aging = false;
  std::string cycle;
  std::optional<double> initial_charge;
  std::optional<int> monte_carlo;
  std::optional<double> reserve_soc;
  long long seed = 1;
  std::string trace;
  std::string config_dir = uvm::defaultConfigDir();
  bool estimate = false;
  std::optional<double> initial_soc_guess;
  double initial_soc_std = 0.2;
  std::optional<double> noise_v_V, noise_i_A, noise_t_K;
  double settle_s = 300.0;
};

/// Usage errors found after parsing (one line, exit 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::pair<double, double> parseCycle(const std::string& text) {
  const auto comma = text.find(',');
  double low = 0.0, high = 0.0;
  if (comma == std::string::npos || !uvm::parseFiniteNumber(text.substr(0, comma), low) ||
      !uvm::parseFiniteNumber(text.substr(comma + 1), high) || !(low >= 0.0 && low < high && high <= 1.0)) {
    throw UsageError("--cycle must be LOW,HIGH with 0 <= LOW < HIGH <= 1 (got '" + text + "')");
  }
  return {low, high};
}

uvm::StopAt parseUntil(const std::string& text) {
  if (text == "eod") return uvm::StopAt::EndOfDischarge;
  if (text == "eol") return uvm::StopAt::EndOfLife;
  return uvm::StopAt::End;
}

/// The pack of --vehicle, or one cell of --cell (1s1p, efficiency 1).
uvm::PackParams packOf(const Options& options, std::string& label) {
  if (!options.vehicle.empty()) {
    const uvm::VehicleConfig config = uvm::loadVehicleConfig(options.vehicle, options.config_dir);
    if (!config.pack) throw UsageError("vehicle '" + config.name + "' has no pack_* block (" + config.source + ")");
    label = config.name;
    return *config.pack;
  }
  uvm::PackParams pack;
  pack.cell_model = options.cell.empty() ? "electrochem" : options.cell;
  label = "one " + pack.cell_model + " cell";
  return pack;
}

uvm::LoadProfile loadOf(const Options& options) {
  if (!options.profile.empty()) return uvm::readLoadProfileCsv(options.profile);
  if (options.current_A) return uvm::LoadProfile::constant(uvm::LoadKind::Current, *options.current_A);
  return uvm::LoadProfile::constant(uvm::LoadKind::Power, *options.power_W);
}

/// Position of a state variable of the cell model (the ageing states of the electrochem cell).
std::size_t stateIndex(const uvm::CellModel& cell, const std::string& name) {
  const std::vector<std::string> names = cell.stateNames();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::logic_error(cell.kind() + " cell has no state " + name);
  return static_cast<std::size_t>(it - names.begin());
}

const std::vector<std::string> kAgeingStates = {"q_Mobile_C", "t_Diffusion_s", "R_o_ohm"};

class TraceWriter {
 public:
  TraceWriter(const std::string& path, const uvm::BatteryPack& pack, bool aging, double current_scale, bool estimate)
      : pack_(pack), aging_(aging), estimate_(estimate), current_scale_(current_scale) {
    if (path.empty()) return;
    out_.open(path);
    if (!out_) throw UsageError("cannot write the trace file '" + path + "'");
    out_ << std::setprecision(10) << "t_s,current_A,voltage_V,soc,temperature_K";
    if (aging_) {
      for (const std::string& name : kAgeingStates) {
        ageing_index_.push_back(stateIndex(pack_.cell(), name));
        out_ << ',' << name;
      }
      out_ << ",eol_state";
    }
    if (estimate_) out_ << ",soc_est,soc_std";
    out_ << "\n";
  }
  /// @p estimate: the filter's SoC at this point (with --estimate).
  void write(const uvm::SimulationPoint& point, const uvm::SocEstimate* estimate = nullptr) {
    if (!out_.is_open()) return;
    const double temperature = pack_.cell().temperature_K(*point.state);
    out_ << point.t_s << ',' << point.current_A * current_scale_ << ',' << pack_.packVoltage_V(point.voltage_V) << ','
         << point.soc << ',';
    if (std::isfinite(temperature)) out_ << temperature;
    if (aging_) {
      for (std::size_t index : ageing_index_) out_ << ',' << (*point.state)[index];
      out_ << ',' << point.eol_state;
    }
    if (estimate_ && estimate) out_ << ',' << estimate->mean << ',' << estimate->std;
    out_ << '\n';
  }
  void close() {
    if (!out_.is_open()) return;
    out_.close();
    if (!out_) throw std::runtime_error("writing the trace file failed");
  }

 private:
  std::ofstream out_;
  const uvm::BatteryPack& pack_;
  bool aging_;
  bool estimate_;
  double current_scale_;  // cell current -> pack current
  std::vector<std::size_t> ageing_index_;
};

/// The --estimate run: the filter on the pack's representative cell, pack noise converted to the cell.
uvm::EstimationRunResult runWithEstimator(const Options& options, const uvm::BatteryPack& pack,
                                          const uvm::CellState& initial, const uvm::LoadProfile& cell_load,
                                          const uvm::SimulationOptions& sim, TraceWriter& trace) {
  if (pack.params().cell_model != "electrochem") throw UsageError("--estimate needs the electrochem cell");
  uvm::EstimationRunOptions run;
  run.initial_soc_guess = *options.initial_soc_guess;
  run.initial_soc_std = options.initial_soc_std;
  run.settle_s = options.settle_s;
  run.seed = static_cast<std::uint64_t>(options.seed);
  run.noise.voltage_std_V = *options.noise_v_V / pack.params().series_cells;
  run.noise.current_std_A = pack.cellCurrent_A(*options.noise_i_A);
  run.noise.measure_temperature = options.noise_t_K.has_value();
  run.noise.temperature_std_K = options.noise_t_K.value_or(0.0);
  uvm::CellEstimatorParams params;
  params.voltage_noise_std_V = run.noise.voltage_std_V;
  params.current_noise_std_A = run.noise.current_std_A;
  if (options.noise_t_K) params.temperature_noise_std_K = *options.noise_t_K;
  uvm::CellStateEstimator filter(pack.params().electrochem, params);
  return uvm::runEstimation(filter, pack.cell(), initial, cell_load, sim, run,
                            [&](const uvm::SimulationPoint& p, const uvm::CellStateEstimator& f) {
                              const uvm::SocEstimate soc = f.stateOfCharge();
                              trace.write(p, &soc);
                            });
}

int run(const Options& options) {
  std::string label;
  uvm::PackParams pack_params = packOf(options, label);
  if (options.aging) {
    if (pack_params.cell_model != "electrochem") throw UsageError("--aging needs the electrochem cell");
    pack_params.electrochem.aging = true;
  }
  if (options.reserve_soc) pack_params.feasibility.reserve_soc = *options.reserve_soc;
  if (options.monte_carlo) pack_params.feasibility.monte_carlo_samples = *options.monte_carlo;
  const uvm::BatteryPack pack(pack_params);
  const uvm::LoadProfile pack_load = loadOf(options);
  const uvm::StopAt until = parseUntil(options.until);
  if (until == uvm::StopAt::EndOfLife && !options.aging) throw UsageError("--until eol needs --aging");

  uvm::SimulationOptions sim;
  sim.dt_s = options.dt_s;
  sim.until = until;
  const bool has_profile_end = !options.profile.empty();
  sim.end_time_s = options.duration_s ? *options.duration_s : has_profile_end ? pack_load.end_s() : kMaxDuration_s;
  if (until == uvm::StopAt::End && !options.duration_s && !has_profile_end) {
    throw UsageError("--until end needs --duration or --profile");
  }
  if (!options.cycle.empty()) {
    const auto [low, high] = parseCycle(options.cycle);
    sim.cycle_low = low;
    sim.cycle_high = high;
  }
  if (options.monte_carlo) {
    if (pack_load.kind != uvm::LoadKind::Power) throw UsageError("--monte-carlo needs --power or a power_W profile");
    if (!options.duration_s && !has_profile_end) throw UsageError("--monte-carlo needs --duration or --profile");
  }
  const double initial_charge = options.initial_charge.value_or(
      options.vehicle.empty() ? 1.0 : pack_params.feasibility.initial_charge_mean);

  const bool aging = pack.cell().agingEnabled();
  TraceWriter trace(options.trace, pack, aging, pack.equivalentParallelCells(), options.estimate);
  const uvm::CellState initial = pack.cell().restState(initial_charge);
  std::optional<uvm::EstimationRunResult> estimation;
  if (options.estimate) estimation = runWithEstimator(options, pack, initial, pack.cellLoad(pack_load), sim, trace);
  const uvm::SimulationResult r = estimation ? estimation->truth
                                             : simulateCell(pack.cell(), initial, pack.cellLoad(pack_load), sim,
                                                            [&](const uvm::SimulationPoint& p) {
                                                              trace.write(p);
                                                              return true;
                                                            });
  trace.close();
  const double temperature = pack.cell().temperature_K(r.final_state);

  std::cout << label << ": " << pack_params.series_cells << "s" << pack_params.parallel_cells << "p "
            << pack_params.cell_model << " cells, " << pack.nominalEnergy_J() / 3.6e6 << " kWh nominal\n"
            << "end at t = " << r.t_end_s << " s (" << uvm::stopReasonName(r.reason) << "): v " << pack.packVoltage_V(r.v0_V)
            << " -> " << pack.packVoltage_V(r.v_end_V) << " V, SoC " << r.soc_end << "\n";

  uvm::json::Object json;
  json["source"] = options.vehicle.empty() ? "cell" : options.vehicle;
  json["cell_model"] = pack_params.cell_model;
  json["series_cells"] = pack_params.series_cells;
  json["parallel_cells"] = pack_params.parallel_cells;
  json["nominal_energy_J"] = uvm::json::number(pack.nominalEnergy_J());
  json["t_end_s"] = uvm::json::number(r.t_end_s);
  json["reason"] = uvm::stopReasonName(r.reason);
  json["v0_V"] = uvm::json::number(pack.packVoltage_V(r.v0_V));
  json["v_end_V"] = uvm::json::number(pack.packVoltage_V(r.v_end_V));
  json["soc_end"] = uvm::json::number(r.soc_end);
  json["temperature_end_K"] = uvm::json::number(temperature);
  if (aging) {
    json["q_Mobile_end_C"] = uvm::json::number(r.final_state[stateIndex(pack.cell(), "q_Mobile_C")]);
    json["eol_state_end"] = uvm::json::number(r.eol_end);
  }
  if (estimation) {
    const uvm::EstimationRunResult& e = *estimation;
    std::cout << "UKF from SoC guess " << *options.initial_soc_guess << " (seed " << options.seed << "): SoC at the end "
              << e.soc_est_end << " +- " << e.soc_std_end << " (true " << e.soc_true_end << "); max |error| after "
              << options.settle_s << " s " << e.max_abs_error_after_settle << ", mean NEES " << e.nees_mean << " over "
              << e.nees_points << " points\n";
    json["seed"] = options.seed;
    json["initial_soc_guess"] = uvm::json::number(*options.initial_soc_guess);
    json["soc_true_end"] = uvm::json::number(e.soc_true_end);
    json["soc_est_end"] = uvm::json::number(e.soc_est_end);
    json["soc_std_end"] = uvm::json::number(e.soc_std_end);
    json["settle_s"] = uvm::json::number(options.settle_s);
    json["max_abs_error_after_s"] = uvm::json::number(e.max_abs_error_after_settle);
    json["nees_mean"] = uvm::json::number(e.nees_mean);
    json["nees_points"] = e.nees_points;
    json["covariance_repairs"] = e.health.covariance_repairs;
    json["clamped_sigma_points"] = e.health.clamped_sigma_points;
  }

  if (options.monte_carlo) {
    uvm::LoadProfile flight = pack_load;
    if (!has_profile_end || options.duration_s) {
      const double last_value = flight.at(sim.end_time_s);
      flight.time_s.push_back(sim.end_time_s);
      flight.value.push_back(last_value);
      while (flight.time_s.size() > 1 && flight.time_s[flight.time_s.size() - 2] >= sim.end_time_s) {
        flight.time_s.erase(flight.time_s.end() - 2);
        flight.value.erase(flight.value.end() - 2);
      }
    }
    uvm::FeasibilityOptions mc;
    mc.dt_s = options.dt_s;
    const uvm::FeasibilityParams& fp = pack_params.feasibility;
    const uvm::FeasibilityResult f = assessFeasibility(pack, flight, fp, static_cast<std::uint64_t>(options.seed), mc);
    std::cout << "Monte Carlo (" << f.samples << " samples, seed " << options.seed << "): P_success " << f.p_success
              << " -> " << (f.go ? "go" : "hold") << " (required " << fp.required_probability << ", reserve "
              << fp.reserve_soc << "); SoC at landing mean " << f.soc_mean << ", 5th percentile " << f.soc_p05
              << "; margin " << f.margin_s << " s\n";
    json["samples"] = f.samples;
    json["seed"] = options.seed;
    json["reserve_soc"] = uvm::json::number(fp.reserve_soc);
    json["required_probability"] = uvm::json::number(fp.required_probability);
    json["p_success"] = uvm::json::number(f.p_success);
    json["decision"] = f.go ? "go" : "hold";
    json["soc_mean"] = uvm::json::number(f.soc_mean);
    json["soc_p05"] = uvm::json::number(f.soc_p05);
    json["margin_s"] = uvm::json::number(f.margin_s);
  }
  std::cout << uvm::json::line(json) << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app("Simulates a Li-ion cell or a vehicle's pack (docs/battery.md); the last stdout line is one JSON object.",
               kProgram);
  auto* vehicle = app.add_option("--vehicle", options.vehicle, "vehicle name: the pack of config/vehicles/NAME.yaml");
  app.add_option("--cell", options.cell, "one cell at the default parameters")
      ->check(CLI::IsMember({"electrochem", "resistance"}))
      ->excludes(vehicle);
  auto* current = app.add_option("--current", options.current_A, "constant pack current [A] (> 0 discharging)")
                      ->check(uvm::cli::finiteRange(-kMaxLoad, kMaxLoad, "A"));
  auto* power = app.add_option("--power", options.power_W, "constant profile power [W] (pack load: / efficiency)")
                    ->check(uvm::cli::finiteRange(-kMaxLoad, kMaxLoad, "W"));
  auto* profile = app.add_option("--profile", options.profile,
                                 "CSV load profile, columns t_s,current_A or t_s,power_W (piecewise constant)");
  current->excludes(power)->excludes(profile);
  power->excludes(profile);
  app.add_option("--dt", options.dt_s, "Euler step [s]")->check(uvm::cli::finiteRange(1e-3, 1.0, "s"))->capture_default_str();
  app.add_option("--until", options.until, "stop at end of discharge, end of life, or the end")
      ->check(CLI::IsMember({"eod", "eol", "end"}))
      ->capture_default_str();
  app.add_option("--duration", options.duration_s, "end time [s] (default: the profile's last time)")
      ->check(uvm::cli::finiteRange(0.0, kMaxDuration_s, "s"));
  app.add_flag("--aging", options.aging, "ageing states q_Mobile, t_Diffusion, R_o (electrochem)");
  app.add_option("--cycle", options.cycle, "LOW,HIGH: discharge below LOW, charge above HIGH, repeat");
  app.add_option("--initial-charge", options.initial_charge,
                 "initial charge fraction (default: 1, or the vehicle's pack_initial_charge_mean)")
      ->check(uvm::cli::finiteRange(0.0, 1.0));
  app.add_option("--monte-carlo", options.monte_carlo, "Monte Carlo feasibility with N samples")
      ->check(uvm::cli::integerRange(1, 1000000));
  app.add_option("--reserve", options.reserve_soc, "reserve SoC at landing")->check(uvm::cli::finiteRange(0.0, 0.999));
  app.add_option("--seed", options.seed, "Monte Carlo and measurement-noise seed")->check(uvm::cli::integerRange(0, 4294967295LL))
      ->capture_default_str();
  app.add_option("--trace", options.trace,
                 "write t_s,current_A,voltage_V,soc,temperature_K[,ageing states][,soc_est,soc_std] here");
  auto* estimate = app.add_flag("--estimate", options.estimate,
                                "run the cell UKF on noisy measurements (docs/battery_estimation.md)");
  app.add_option("--initial-soc-guess", options.initial_soc_guess, "--estimate: the filter's initial SoC")
      ->check(uvm::cli::finiteRange(0.0, 1.0))
      ->needs(estimate);
  app.add_option("--initial-soc-std", options.initial_soc_std, "--estimate: std of the initial SoC guess")
      ->check(uvm::cli::finiteRange(0.0, 1.0))
      ->needs(estimate)
      ->capture_default_str();
  app.add_option("--noise-v", options.noise_v_V, "--estimate: std of the measured pack voltage [V]")
      ->check(uvm::cli::finiteRange(1e-9, 100.0, "V"))
      ->needs(estimate);
  app.add_option("--noise-i", options.noise_i_A, "--estimate: std of the measured pack current [A]")
      ->check(uvm::cli::finiteRange(0.0, kMaxLoad, "A"))
      ->needs(estimate);
  app.add_option("--noise-t", options.noise_t_K, "--estimate: std of the measured temperature [K] (absent: not measured)")
      ->check(uvm::cli::finiteRange(1e-9, 100.0, "K"))
      ->needs(estimate);
  app.add_option("--settle", options.settle_s, "--estimate: errors and NEES count from this time on [s]")
      ->check(uvm::cli::finiteRange(0.0, kMaxDuration_s, "s"))
      ->needs(estimate)
      ->capture_default_str();
  app.add_option("--config-dir", options.config_dir, "configuration directory (holds vehicles/)")
      ->capture_default_str();
  const int parsed = uvm::cli::parse(app, argc, argv);
  if (parsed >= 0) return parsed;
  if (!options.current_A && !options.power_W && options.profile.empty()) {
    return uvm::cli::reportError(kProgram, "one of --current, --power, --profile is required");
  }
  if (options.estimate && (!options.initial_soc_guess || !options.noise_v_V || !options.noise_i_A)) {
    return uvm::cli::reportError(kProgram, "--estimate needs --initial-soc-guess, --noise-v and --noise-i");
  }
  try {
    return run(options);
  } catch (const std::exception& e) {
    return uvm::cli::reportError(kProgram, e.what());
  }
}
