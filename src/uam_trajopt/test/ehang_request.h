// Test helpers: an EHang 184 request with docs/conops.md default geometry; a sea-level copy of the vehicle files.
#pragma once

#include <gtest/gtest.h>

#include <uam_trajopt/trajectory_planner.h>
#include <uam_vehicle_models/multirotor.h>
#include <uam_vehicle_models/vehicle.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>

namespace uam_trajopt_test
{
/// A planner with the default PlannerOptions, built once for a test binary (its caches make later tests cheap).
inline const uam_trajopt::TrajectoryPlanner& defaultPlanner()
{
  static const uam_trajopt::TrajectoryPlanner p{ uam_trajopt::PlannerOptions() };
  return p;
}

/// EHang 184 request for `conop` with time to arrival `rta_s` [s]; every other field default.
inline uam_trajopt::TrajectoryRequest ehang(int conop, double rta_s)
{
  uam_trajopt::TrajectoryRequest r;
  r.vehicle_type = "ehang184";
  r.conop = conop;
  r.time_to_arrival_s = rta_s;
  return r;
}

/// The EHang 184 model of config/vehicles/ehang184.yaml (ISA), loaded once.
inline const uam_vehicle_models::MultirotorModel& ehangModelFromConfig()
{
  static const uam_vehicle_models::MultirotorModel model(uam_vehicle_models::loadVehicleConfig("ehang184").multirotor());
  return model;
}

/// A config directory (under the test's temp dir) holding the repository's vehicle files with the EHang's
/// density pinned to sea level (`sea_level_density: true`): the published and independently re-computed EHang
/// energies are sea-level numbers, while config/vehicles/ehang184.yaml uses the ISA.
inline std::string seaLevelConfigDir()
{
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "uam_sea_level_config";
  const fs::path vehicles = dir / "vehicles";
  fs::create_directories(vehicles);
  fs::copy(fs::path(uam_vehicle_models::defaultConfigDir()) / "vehicles", vehicles,
           fs::copy_options::overwrite_existing | fs::copy_options::recursive);
  const fs::path ehang_file = vehicles / "ehang184.yaml";
  std::ifstream in(ehang_file);
  std::stringstream text;
  text << in.rdbuf();
  const std::regex key(R"(^sea_level_density:\s*false\b)", std::regex::multiline);
  const std::string pinned = std::regex_replace(text.str(), key, "sea_level_density: true");
  if (pinned == text.str())
    throw std::runtime_error("seaLevelConfigDir: no 'sea_level_density: false' line in " + ehang_file.string());
  std::ofstream(ehang_file) << pinned;
  return dir.string();
}
}  // namespace uam_trajopt_test
