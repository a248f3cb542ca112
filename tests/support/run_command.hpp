// run_command: runs a shell command line (stderr folded into stdout) and returns what it printed,
// for golden tests of the command-line tools.
//   int rc = -1;
//   std::string out = curbside::testing::run_command(tool + " --help", &rc);
// Thread safety: popen() per call; no shared state.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace curbside::testing {

// *exit_code: the command's exit status, or -1 if it did not exit normally.
inline std::string run_command(const std::string& command, int* exit_code) {
  std::string out;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) {
    *exit_code = -1;
    return out;
  }
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  const int rc = pclose(p);
  *exit_code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  return out;
}

}  // namespace curbside::testing
