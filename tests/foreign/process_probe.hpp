// process_probe: read-only looks at another process through /proc, for tests that must notice a
// child's death while it runs (ChildProcess::wait_for_exit kills on timeout, so it cannot poll).
//   if (testing::process_ended(child.pid())) { int rc = child.wait_for_exit(1s); ... }
// Thread safety: pure reads of /proc; any thread.
#pragma once

#include <sys/types.h>

#include <cstdio>
#include <string>

namespace curbside::testing {

// True once `pid` has ended (a zombie waiting to be reaped, or gone), false while it runs.
inline bool process_ended(pid_t pid) {
  FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/stat").c_str(), "r");
  if (f == nullptr) return true;
  // "pid (comm) S ...": the state follows the last ')' (comm may itself contain parentheses).
  char line[512] = {0};
  const bool read = std::fgets(line, sizeof line, f) != nullptr;
  std::fclose(f);
  if (!read) return true;
  const std::string stat(line);
  const size_t close = stat.rfind(')');
  if (close == std::string::npos || close + 2 >= stat.size()) return true;
  const char state = stat[close + 2];
  return state == 'Z' || state == 'X';
}

}  // namespace curbside::testing
