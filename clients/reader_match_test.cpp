#include "curbside/clients/reader_match.hpp"

#include <gtest/gtest.h>

namespace curbside::client {
namespace {

msg::ServiceStatus status(const std::string& instance, uint64_t stamp_ns, uint32_t writers) {
  msg::ServiceStatus s;
  s.instance_id(instance);
  s.stamp_ns(stamp_ns);
  s.features_publishers(writers);
  return s;
}

TEST(ReaderMatch, WaitsForAStatusAfterTheMatchThatCountsOneMoreWriter) {
  ReaderMatch m;
  m.before(status("a", 100, 2));  // two other writers already matched
  EXPECT_FALSE(m.done());         // nothing reported since the match
  m.after(status("a", 150, 3), 200);
  EXPECT_FALSE(m.done());  // stamped before the match: could not count us
  m.after(status("a", 250, 2), 200);
  EXPECT_FALSE(m.done());
  EXPECT_EQ(m.waiting_for(), "a");
  m.after(status("a", 300, 3), 200);
  EXPECT_TRUE(m.done());
}

TEST(ReaderMatch, EveryServiceThatReportsMustCountUs) {
  ReaderMatch m;  // no status before: baselines are 0
  m.after(status("primary", 300, 1), 200);
  m.after(status("standby", 310, 0), 200);
  EXPECT_FALSE(m.done());
  EXPECT_EQ(m.waiting_for(), "standby");
  m.after(status("standby", 1310, 1), 200);
  EXPECT_TRUE(m.done());
}

TEST(ReaderMatch, TheBaselineIsTheLargestCountSeenBefore) {
  ReaderMatch m;
  m.before(status("a", 10, 1));
  m.before(status("a", 20, 4));
  m.before(status("a", 30, 2));
  m.after(status("a", 300, 4), 200);
  EXPECT_FALSE(m.done());
  m.after(status("a", 400, 5), 200);
  EXPECT_TRUE(m.done());
}

}  // namespace
}  // namespace curbside::client

namespace curbside::client {
namespace {

TEST(ReaderMatch, AnObservationsWriterCountsObservationsPublishersOnly) {
  ReaderMatch m(ReaderMatch::Topic::observations);
  msg::ServiceStatus before = status("a", 100, 5);  // five features writers, no observations writer
  m.before(before);
  msg::ServiceStatus after = status("a", 300, 6);  // one more features writer: not ours
  m.after(after, 200);
  EXPECT_FALSE(m.done());
  after.observations_publishers(1);
  m.after(after, 200);
  EXPECT_TRUE(m.done());
}

}  // namespace
}  // namespace curbside::client
