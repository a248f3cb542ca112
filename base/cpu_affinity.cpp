#include "curbside/base/cpu_affinity.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <string>

namespace curbside {

std::vector<int> allowed_cpus() {
  std::vector<int> cpus;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  }
  return cpus;
}

Status pin_this_thread(int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) {
    return invalid_argument("cpu " + std::to_string(cpu) + ": must be in [0, " + std::to_string(CPU_SETSIZE) + ")");
  }
  cpu_set_t one;
  CPU_ZERO(&one);
  CPU_SET(cpu, &one);
  const int rc = pthread_setaffinity_np(pthread_self(), sizeof one, &one);
  if (rc != 0) return internal_error("pinning a thread to cpu " + std::to_string(cpu) + ": " + std::strerror(rc));
  return Status();
}

}  // namespace curbside
