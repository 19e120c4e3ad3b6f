// Command-line reading shared by the uam_trajopt tools: flags with values, numbers checked.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace uam_trajopt_tools
{
/// Walks argv; next() returns the value after the current flag, number() parses it. A missing
/// value or a malformed number prints what is wrong and the usage, and exits with status 2.
class CommandLine
{
public:
  CommandLine(int argc, char** argv, void (*usage)()) : argc_(argc), argv_(argv), usage_(usage) {}
  /// Advances to the next flag; false after the last one.
  bool nextFlag()
  {
    if (++index_ >= argc_)
      return false;
    flag_ = argv_[index_];
    return true;
  }
  const std::string& flag() const { return flag_; }
  /// The value after the current flag.
  const char* next()
  {
    if (index_ + 1 >= argc_)
      fail("missing value after " + flag_);
    return argv_[++index_];
  }
  /// The value after the current flag as a number.
  double number()
  {
    const char* text = next();
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    if (end == text || *end != '\0')
      fail(flag_ + ": not a number: " + text);
    return v;
  }
  /// The value after the current flag as an integer.
  int integer()
  {
    const char* text = next();
    char* end = nullptr;
    const long v = std::strtol(text, &end, 10);
    if (end == text || *end != '\0')
      fail(flag_ + ": not an integer: " + text);
    return static_cast<int>(v);
  }
  [[noreturn]] void fail(const std::string& message) const
  {
    std::fprintf(stderr, "%s\n", message.c_str());
    usage_();
    std::exit(2);
  }

private:
  int argc_;
  char** argv_;
  void (*usage_)();
  int index_ = 0;
  std::string flag_;
};
}  // namespace uam_trajopt_tools
