#pragma once
// Test support only: runs a shell command and captures its exit status and its output (stdout and
// stderr together), for tests that check a program's behaviour as a user meets it.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace pgmorl {
namespace test_support {

struct CommandResult {
  int status = -1;     // exit status; -1 if the command could not be started or died by a signal
  std::string output;  // stdout + stderr
};

// `cmd` runs under /bin/sh with stderr joined to stdout and stdin from /dev/null.
inline CommandResult runCommand(const std::string& cmd) {
  CommandResult r;
  FILE* pipe = popen((cmd + " 2>&1 < /dev/null").c_str(), "r");
  if (!pipe) return r;
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int st = pclose(pipe);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace test_support
}  // namespace pgmorl
