// allowed_cpus() reads this process's mask; pin_this_thread() moves the calling thread onto the
// CPU asked for and refuses CPUs it cannot have.
#include "curbside/base/cpu_affinity.hpp"

#include <sched.h>

#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace curbside {
namespace {

TEST(CpuAffinity, AllowedCpusAreThisProcesssMask) {
  const std::vector<int> cpus = allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  cpu_set_t set;
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  EXPECT_EQ(static_cast<int>(cpus.size()), CPU_COUNT(&set));
  for (size_t i = 1; i < cpus.size(); ++i) EXPECT_LT(cpus[i - 1], cpus[i]);
}

TEST(CpuAffinity, APinnedThreadRunsOnlyOnItsCpu) {
  const std::vector<int> cpus = allowed_cpus();
  ASSERT_FALSE(cpus.empty());
  const int want = cpus.back();
  std::thread t([&] {
    ASSERT_TRUE(pin_this_thread(want).ok());
    for (int i = 0; i < 100; ++i) {
      EXPECT_EQ(sched_getcpu(), want);
      std::this_thread::yield();
    }
    cpu_set_t set;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof set, &set), 0);
    EXPECT_EQ(CPU_COUNT(&set), 1);
    EXPECT_TRUE(CPU_ISSET(want, &set));
  });
  t.join();
}

TEST(CpuAffinity, ImpossibleCpusAreRefusedByName) {
  const Status negative = pin_this_thread(-1);
  EXPECT_EQ(negative.code(), ErrorCode::invalid_argument);
  EXPECT_NE(negative.message().find("cpu -1"), std::string::npos) << negative.message();
  EXPECT_EQ(pin_this_thread(CPU_SETSIZE).code(), ErrorCode::invalid_argument);
  // A CPU outside the mask (this machine has fewer than CPU_SETSIZE - 1 CPUs): the kernel says no.
  std::thread t([] {
    const Status s = pin_this_thread(CPU_SETSIZE - 1);
    EXPECT_EQ(s.code(), ErrorCode::internal);
    EXPECT_NE(s.message().find("cpu " + std::to_string(CPU_SETSIZE - 1)), std::string::npos) << s.message();
  });
  t.join();
}

}  // namespace
}  // namespace curbside
