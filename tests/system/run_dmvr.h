// Runs the dmvr program (DMVR_BIN) as a user would, for the system tests.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace dmvr::test {

struct CommandResult {
  int status;
  std::string output;  // stdout and stderr
};

inline CommandResult run(const std::string& args) {
  const std::string cmd = std::string(DMVR_BIN) + " " + args + " 2>&1";
  CommandResult r{-1, {}};
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, pipe)) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace dmvr::test
