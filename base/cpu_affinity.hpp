// Which CPUs this process may run on, and pinning the calling thread to one of them. The service
// pins each inference worker to its own CPU: without it Linux's wake-affine placement puts a
// worker woken by the receive thread on the waker's CPU, so two workers woken for one burst
// share a core while the other idles (docs/benchmarks.md, "Workers pinned one per CPU").
//   std::vector<int> cpus = allowed_cpus();        // e.g. {0, 1}, or what taskset / a cpuset allows
//   Status s = pin_this_thread(cpus[i % cpus.size()]);
// Thread safety: both are safe from any thread.
#pragma once

#include <vector>

#include "curbside/base/status.hpp"

namespace curbside {

// The CPUs of this process's affinity mask, ascending; empty if the mask cannot be read.
std::vector<int> allowed_cpus();

// Restricts the calling thread to `cpu`. invalid_argument for a negative cpu or one beyond the
// mask's size; internal (with the OS's reason) if the kernel refuses it.
Status pin_this_thread(int cpu);

}  // namespace curbside
