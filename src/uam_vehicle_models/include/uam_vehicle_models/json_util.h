/**
 * @file json_util.h
 * @brief Helpers the command-line tools share for their one-line JSON output (nlohmann-json).
 *
 * Header-only; a target that includes it links nlohmann_json::nlohmann_json.
 */
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

namespace uam_vehicle_models
{
namespace json
{
/// JSON object that keeps its keys in insertion order.
using Object = nlohmann::ordered_json;

/**
 * @brief A number rounded to @p significant_digits significant digits ("%.*g"); NaN and +-Inf become null.
 *
 * nlohmann-json prints the shortest text that reads back as the rounded double, so 1807.94 prints as 1807.94.
 */
inline Object number(double value, int significant_digits = 10)
{
  if (!std::isfinite(value))
    return nullptr;
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*g", significant_digits, value);
  return std::strtod(buffer, nullptr);
}

/// One line of JSON without a trailing newline; invalid UTF-8 in strings becomes U+FFFD instead of throwing.
inline std::string line(const Object& value)
{
  return value.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}
}  // namespace json
}  // namespace uam_vehicle_models
