// Runs a shell command and captures what it printed, for tests of the dpn tool.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace depth_polygon_nav::tools {

struct CommandOutput {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr together
};

inline CommandOutput runCommand(const std::string& command) {
  CommandOutput r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace depth_polygon_nav::tools
