#include <uam_vehicle_models/text_input.h>
#include <uam_vehicle_models/wind.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace uam_vehicle_models {

namespace {

const std::array<const char*, 3> kAxisColumns = {"x_m", "y_m", "h_m"};
const std::array<const char*, 3> kWindColumns = {"w_east_mps", "w_north_mps", "w_up_mps"};
constexpr double kSpacingTolerance = 1e-9;

std::string formatPoint(double x_m, double y_m, double h_m) {
  std::ostringstream out;
  out << "(" << x_m << ", " << y_m << ", " << h_m << ") m";
  return out.str();
}

/// Sorted distinct values of one axis; throws unless evenly spaced.
std::vector<double> regularAxis(const std::set<double>& values, const std::string& source, const char* column) {
  std::vector<double> axis(values.begin(), values.end());
  if (axis.size() < 3) return axis;
  const double spacing = axis[1] - axis[0];
  for (std::size_t i = 2; i < axis.size(); ++i) {
    const double step = axis[i] - axis[i - 1];
    if (std::fabs(step - spacing) > kSpacingTolerance * (axis.back() - axis.front())) {
      std::ostringstream out;
      out << source << ": irregular spacing of " << column << ": " << axis[i - 1] << " to " << axis[i] << " is "
          << step << " m, " << axis[0] << " to " << axis[1] << " is " << spacing << " m";
      throw WindConfigError(out.str());
    }
  }
  return axis;
}

std::size_t axisIndex(const std::vector<double>& axis, double value) {
  return static_cast<std::size_t>(std::lower_bound(axis.begin(), axis.end(), value) - axis.begin());
}

/// Lower node index and weight of the upper node for @p value (already inside the axis range).
std::pair<std::size_t, double> bracket(const std::vector<double>& axis, double value) {
  if (axis.size() == 1) return {0, 0.0};
  const auto upper = std::upper_bound(axis.begin() + 1, axis.end() - 1, value);
  const std::size_t lower = static_cast<std::size_t>(upper - axis.begin()) - 1;
  return {lower, (value - axis[lower]) / (axis[lower + 1] - axis[lower])};
}

}  // namespace

OutsideGrid outsideGridFromString(const std::string& text) {
  if (text == "clamp") return OutsideGrid::Clamp;
  if (text == "error") return OutsideGrid::Error;
  throw std::invalid_argument("outside must be 'clamp' or 'error' (got '" + text + "')");
}

WindGrid parseWindGridCsv(std::istream& in, const std::string& source) {
  struct Row {
    std::array<double, 3> point;
    Eigen::Vector3d wind;
    int line;
  };
  std::vector<Row> rows;
  std::array<std::set<double>, 3> axis_values;
  const std::string expected_header = " (the header line must be x_m,y_m,h_m,w_east_mps,w_north_mps[,w_up_mps])";
  std::optional<CsvReader> csv;
  try {
    csv.emplace(in, source);
    csv->requireColumns({kAxisColumns[0], kAxisColumns[1], kAxisColumns[2], kWindColumns[0], kWindColumns[1]});
  } catch (const TextInputError& e) {
    throw WindConfigError(e.what() + expected_header);
  }
  for (const std::string& name : csv->header()) {
    const bool known = std::count(kAxisColumns.begin(), kAxisColumns.end(), name) ||
                       std::count(kWindColumns.begin(), kWindColumns.end(), name);
    if (!known) throw WindConfigError(source + ": unknown column '" + name + "'" + expected_header);
  }
  const bool has_up = csv->hasColumn(kWindColumns[2]);
  try {
    while (csv->next()) {
      Row row;
      row.line = csv->line();
      for (int a = 0; a < 3; ++a) {
        row.point[a] = csv->number(kAxisColumns[a], true);
        axis_values[a].insert(row.point[a]);
      }
      row.wind = Eigen::Vector3d(csv->number(kWindColumns[0], true), csv->number(kWindColumns[1], true),
                                 has_up ? csv->number(kWindColumns[2], true) : 0.0);
      rows.push_back(row);
    }
  } catch (const TextInputError& e) {
    throw WindConfigError(e.what());
  }
  if (rows.empty()) throw WindConfigError(source + ": no grid nodes (only a header)");

  WindGrid grid;
  grid.x_m = regularAxis(axis_values[0], source, kAxisColumns[0]);
  grid.y_m = regularAxis(axis_values[1], source, kAxisColumns[1]);
  grid.h_m = regularAxis(axis_values[2], source, kAxisColumns[2]);
  const std::size_t nodes = grid.x_m.size() * grid.y_m.size() * grid.h_m.size();
  grid.wind_mps.assign(nodes, Eigen::Vector3d::Zero());
  std::vector<int> line_of_node(nodes, 0);
  for (const Row& row : rows) {
    const std::size_t n = grid.index(axisIndex(grid.x_m, row.point[0]), axisIndex(grid.y_m, row.point[1]),
                                     axisIndex(grid.h_m, row.point[2]));
    if (line_of_node[n] != 0)
      throw WindConfigError(source + " line " + std::to_string(row.line) + ": duplicate node " +
                            formatPoint(row.point[0], row.point[1], row.point[2]) + " (first at line " +
                            std::to_string(line_of_node[n]) + ")");
    line_of_node[n] = row.line;
    grid.wind_mps[n] = row.wind;
  }
  for (std::size_t k = 0; k < grid.h_m.size(); ++k)
    for (std::size_t j = 0; j < grid.y_m.size(); ++j)
      for (std::size_t i = 0; i < grid.x_m.size(); ++i)
        if (line_of_node[grid.index(i, j, k)] == 0)
          throw WindConfigError(source + ": missing node " + formatPoint(grid.x_m[i], grid.y_m[j], grid.h_m[k]) +
                                " (the grid is " + std::to_string(grid.x_m.size()) + " x " +
                                std::to_string(grid.y_m.size()) + " x " + std::to_string(grid.h_m.size()) +
                                " nodes, the file has " + std::to_string(rows.size()) + " rows)");
  return grid;
}

WindGrid loadWindGridCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw WindConfigError(path + ": cannot read the wind grid file");
  return parseWindGridCsv(in, path);
}

GriddedWind::GriddedWind(WindGrid grid, OutsideGrid outside) : grid_(std::move(grid)), outside_(outside) {
  for (const auto* axis : {&grid_.x_m, &grid_.y_m, &grid_.h_m}) {
    if (axis->empty()) throw std::invalid_argument("wind grid: an axis has no nodes");
    for (std::size_t i = 1; i < axis->size(); ++i)
      if (!((*axis)[i] > (*axis)[i - 1])) throw std::invalid_argument("wind grid: axis nodes are not increasing");
  }
  if (grid_.wind_mps.size() != grid_.x_m.size() * grid_.y_m.size() * grid_.h_m.size())
    throw std::invalid_argument("wind grid: " + std::to_string(grid_.wind_mps.size()) + " values for " +
                          std::to_string(grid_.x_m.size() * grid_.y_m.size() * grid_.h_m.size()) + " nodes");
}

Eigen::Vector3d GriddedWind::windAt(double x_m, double y_m, double h_m, double) const {
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !std::isfinite(h_m))
    throw std::invalid_argument("wind grid: point " + formatPoint(x_m, y_m, h_m) + " is not finite");
  std::array<double, 3> p = {x_m, y_m, h_m};
  const std::array<const std::vector<double>*, 3> axes = {&grid_.x_m, &grid_.y_m, &grid_.h_m};
  for (int a = 0; a < 3; ++a) {
    const double lo = axes[a]->front(), hi = axes[a]->back();
    if (p[a] >= lo && p[a] <= hi) continue;
    if (outside_ == OutsideGrid::Error) {
      std::ostringstream out;
      out << "wind grid: point " << formatPoint(x_m, y_m, h_m) << " is outside the grid box x [" << grid_.x_m.front()
          << ", " << grid_.x_m.back() << "], y [" << grid_.y_m.front() << ", " << grid_.y_m.back() << "], h ["
          << grid_.h_m.front() << ", " << grid_.h_m.back() << "] m";
      throw std::out_of_range(out.str());
    }
    p[a] = std::clamp(p[a], lo, hi);
  }
  const auto [i, wx] = bracket(grid_.x_m, p[0]);
  const auto [j, wy] = bracket(grid_.y_m, p[1]);
  const auto [k, wh] = bracket(grid_.h_m, p[2]);
  const std::size_t di = grid_.x_m.size() > 1 ? 1 : 0, dj = grid_.y_m.size() > 1 ? 1 : 0,
                    dk = grid_.h_m.size() > 1 ? 1 : 0;
  Eigen::Vector3d result = Eigen::Vector3d::Zero();
  for (int c = 0; c < 8; ++c) {
    const bool ui = c & 1, uj = c & 2, uk = c & 4;
    const double weight = (ui ? wx : 1.0 - wx) * (uj ? wy : 1.0 - wy) * (uk ? wh : 1.0 - wh);
    if (weight == 0.0) continue;
    result += weight * grid_.value(i + (ui ? di : 0), j + (uj ? dj : 0), k + (uk ? dk : 0));
  }
  return result;
}

}  // namespace uam_vehicle_models
