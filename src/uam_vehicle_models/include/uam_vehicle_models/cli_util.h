/**
 * @file cli_util.h
 * @brief Shared command-line conventions of the project's tools, on CLI11 (header only).
 *
 * Every tool: typed options (an integer option given "2.7" is an error), numeric ranges checked
 * (finite numbers only), `--help` on stdout with exit 0, and any error as ONE line on stderr,
 * "PROGRAM: error: MESSAGE", with exit code 2.
 */
#pragma once

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include <uam_vehicle_models/text_input.h>

namespace uam_vehicle_models {
namespace cli {

/// Exit code of every usage or input error.
constexpr int kUsageErrorExitCode = 2;

/// A finite number in [min, max] (inclusive); @p unit (e.g. "m", "s") is shown in messages and help.
inline CLI::Validator finiteRange(double min, double max, const std::string& unit = "") {
  std::ostringstream description;
  description << "[" << min << ", " << max << "]" << (unit.empty() ? "" : " " + unit);
  const std::string range = description.str();
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        double value = 0.0;
        if (!parseFiniteNumber(text, value)) return "'" + text + "' is not a finite number";
        if (value < min || value > max) return "'" + text + "' is outside " + range;
        return "";
      },
      range);
}

/// An integer in [min, max] (inclusive).
inline CLI::Validator integerRange(long long min, long long max) {
  const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [min, max, range](std::string& text) -> std::string {
        long long value = 0;
        if (!parseInteger(text, value)) return "'" + text + "' is not an integer";
        if (value < min || value > max) return "'" + text + "' is outside " + range;
        return "";
      },
      range);
}

/// "A,B" as two finite numbers; false if the text is not that.
inline bool parseNumberPair(const std::string& text, double& a, double& b) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) return false;
  return parseFiniteNumber(text.substr(0, comma), a) && parseFiniteNumber(text.substr(comma + 1), b);
}

/// An "A,B" pair of finite numbers, each within [-limit, limit]; @p what names the pair in messages (e.g. "X,Y in
/// metres").
inline CLI::Validator numberPair(double limit, const std::string& what) {
  return CLI::Validator(
      [limit, what](std::string& text) -> std::string {
        double a = 0.0, b = 0.0;
        if (!parseNumberPair(text, a, b)) return "'" + text + "' is not " + what;
        if (std::fabs(a) > limit || std::fabs(b) > limit) return "'" + text + "' is outside +-" + std::to_string(limit);
        return "";
      },
      what);
}

/// One line: newlines of a message become "; ".
inline std::string oneLine(const std::string& message) {
  std::string out;
  for (char c : message) {
    if (c == '\n') {
      if (!out.empty() && out.back() != ' ') out += "; ";
    } else if (c != '\r') {
      out += c;
    }
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
  return out;
}

/// Prints "PROGRAM: error: MESSAGE" as one line on stderr and returns kUsageErrorExitCode.
inline int reportError(const std::string& program, const std::string& message) {
  std::cerr << program << ": error: " << oneLine(message) << std::endl;
  return kUsageErrorExitCode;
}

/**
 * Parses the command line. Returns -1 to go on, or the exit code to return from main: 0 after
 * printing --help, kUsageErrorExitCode after a one-line error on stderr.
 */
inline int parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return -1;
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::cout << app.help("", CLI::AppFormatMode::All);
    return 0;
  } catch (const CLI::ParseError& e) {
    return reportError(app.get_name(), e.what());
  }
}

}  // namespace cli
}  // namespace uam_vehicle_models
