// Test helper shared by the command-line tests of several packages: runs a program through the shell
// and returns its exit code, standard output and standard error.
#pragma once

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

namespace uam_test
{
struct RunResult
{
  int exit_code = -1;  ///< the program's exit status; -1 if it could not be started or was signalled
  std::string out, err;
};

/// Runs `executable args` (args are shell words), stderr through `err_file`.
inline RunResult runCommand(const std::string& executable, const std::string& args, const std::string& err_file)
{
  const std::string command = executable + " " + args + " 2>" + err_file;
  RunResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe)
    return result;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), buffer.size(), pipe))
    result.out += buffer.data();
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream err(err_file);
  std::stringstream ss;
  ss << err.rdbuf();
  result.err = ss.str();
  return result;
}

/// The last line of `text` without its newline.
inline std::string lastLine(std::string text)
{
  while (!text.empty() && text.back() == '\n')
    text.pop_back();
  const size_t pos = text.rfind('\n');
  return pos == std::string::npos ? text : text.substr(pos + 1);
}
}  // namespace uam_test
