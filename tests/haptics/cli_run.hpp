// Run the built telenano binary and capture its stdout and exit code.
#pragma once

#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace telenano::haptics::testing {

struct CliResult {
  int rc = -1;
  std::string out;
};

inline CliResult run_cli(const std::string& args) {
  CliResult r;
  const std::string cmd = std::string("'") + TELENANO_BINARY + "' " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace telenano::haptics::testing
