#include "curbside/base/thread_name.hpp"

#include <pthread.h>

namespace curbside {

namespace {
constexpr size_t kMaxNameChars = 15;  // the kernel's TASK_COMM_LEN (16) less the terminator
}

bool name_this_thread(const std::string& name) noexcept {
  char cut[kMaxNameChars + 1] = {};
  name.copy(cut, kMaxNameChars);
  return pthread_setname_np(pthread_self(), cut) == 0;
}

std::string this_thread_name() {
  char name[kMaxNameChars + 1] = {};
  if (pthread_getname_np(pthread_self(), name, sizeof name) != 0) return std::string();
  return std::string(name);
}

}  // namespace curbside
