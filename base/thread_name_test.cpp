// name_this_thread() names only the calling thread, and cuts a name to Linux's 15 characters
// instead of failing.
#include "curbside/base/thread_name.hpp"

#include <thread>

#include <gtest/gtest.h>

namespace curbside {
namespace {

TEST(ThreadName, ANamedThreadReadsItsNameBackAndOthersKeepTheirs) {
  const std::string before = this_thread_name();
  std::string seen;
  std::thread t([&] {
    ASSERT_TRUE(name_this_thread("curbside-w1"));
    seen = this_thread_name();
  });
  t.join();
  EXPECT_EQ(seen, "curbside-w1");
  EXPECT_EQ(this_thread_name(), before);
}

TEST(ThreadName, ALongNameIsCutToFifteenCharacters) {
  std::string seen;
  std::thread t([&] {
    ASSERT_TRUE(name_this_thread("curbside-receive-thread"));
    seen = this_thread_name();
  });
  t.join();
  EXPECT_EQ(seen, "curbside-receiv");
}

}  // namespace
}  // namespace curbside
