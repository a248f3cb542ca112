#include "curbside/clients/load_step.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace curbside::client {
namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

LoadStep answered_step(uint64_t sent, uint64_t answers, uint64_t ok, double p99_us) {
  LoadStep s;
  s.rate_hz = 30;
  s.sent = sent;
  s.answers.count = answers;
  s.answers.ok = ok;
  s.answers.p99_us = p99_us;
  return s;
}

TEST(LoadStep, LostIsSentMinusAnsweredAndNeverNegative) {
  EXPECT_EQ(lost_answers(answered_step(100, 97, 97, 0)), 3u);
  EXPECT_EQ(lost_answers(answered_step(100, 100, 100, 0)), 0u);
  EXPECT_EQ(lost_answers(answered_step(100, 101, 101, 0)), 0u);
}

TEST(LoadStep, FindMaxAcceptsAStepWithinTheBoundWithEveryFrameAnsweredOk) {
  EXPECT_TRUE(find_max_accepts(answered_step(1000, 1000, 1000, 3000), 3000));
  EXPECT_FALSE(find_max_accepts(answered_step(1000, 1000, 1000, 3001), 3000));
}

TEST(LoadStep, FindMaxToleratesOneUnansweredFrameInAThousand) {
  EXPECT_TRUE(find_max_accepts(answered_step(2000, 1998, 1998, 0), 3000));
  EXPECT_FALSE(find_max_accepts(answered_step(2000, 1997, 1997, 0), 3000));
  EXPECT_FALSE(find_max_accepts(answered_step(999, 998, 998, 0), 3000));  // 999 / 1000 = 0 frames tolerated
}

TEST(LoadStep, FindMaxToleratesOneNonOkAnswerPlusOneInAThousand) {
  EXPECT_TRUE(find_max_accepts(answered_step(10, 10, 9, 0), 3000));
  EXPECT_FALSE(find_max_accepts(answered_step(10, 10, 8, 0), 3000));
  EXPECT_TRUE(find_max_accepts(answered_step(2002, 2002, 2000, 0), 3000));  // 2000 + 2 + 1 >= 2002
  EXPECT_FALSE(find_max_accepts(answered_step(2004, 2004, 2000, 0), 3000));
}

TEST(LoadStep, CountersDeltaSubtractsEachCounterAndKeepsSeen) {
  const ServiceCounters before{10, 9, 1, 2, 3, 4, 100, true};
  const ServiceCounters after{30, 27, 1, 5, 3, 6, 200, true};
  const ServiceCounters d = counters_delta(before, after);
  EXPECT_EQ(d.received, 20u);
  EXPECT_EQ(d.answered, 18u);
  EXPECT_EQ(d.invalid, 0u);
  EXPECT_EQ(d.expired, 3u);
  EXPECT_EQ(d.shed, 0u);
  EXPECT_EQ(d.skipped, 2u);
  EXPECT_EQ(d.stamp_ns, 0u);
  EXPECT_TRUE(d.seen);
  EXPECT_FALSE(counters_delta(before, ServiceCounters{}).seen);
}

TEST(LoadStep, ServiceCountersComeFromTheStatusSample) {
  msg::ServiceStatus st;
  st.received(7);
  st.answered(6);
  st.invalid(1);
  st.expired(2);
  st.shed(3);
  st.skipped(4);
  st.stamp_ns(99);
  const ServiceCounters c = service_counters(st);
  EXPECT_EQ(c.received, 7u);
  EXPECT_EQ(c.answered, 6u);
  EXPECT_EQ(c.invalid, 1u);
  EXPECT_EQ(c.expired, 2u);
  EXPECT_EQ(c.shed, 3u);
  EXPECT_EQ(c.skipped, 4u);
  EXPECT_EQ(c.stamp_ns, 99u);
  EXPECT_TRUE(c.seen);
}

// The column names bench/service-end-to-end and tests/clients/clients_load_test.cpp read.
TEST(LoadStep, CsvHeaderNamesTheColumnsInOrder) {
  std::ostringstream out;
  write_load_csv_header(out);
  EXPECT_EQ(out.str(),
            "mode,schedule,vehicles,pedestrians,rate_hz,seconds,sent,answers,lost,ok,expired,overloaded,invalid,other,"
            "p50_us,p90_us,p99_us,p999_us,max_us,client_cpu_pct,service_cpu_pct,svc_received,svc_answered,"
            "svc_expired,svc_shed,svc_skipped\n");
}

TEST(LoadStep, CsvRowHasOneCellPerColumnInTheHeadersOrder) {
  LoadStep s = answered_step(120, 118, 117, 812.5);
  s.seconds = 2.0001;
  s.answers.expired = 1;
  s.answers.p50_us = 400;
  s.answers.p90_us = 600;
  s.answers.p999_us = 900;
  s.answers.max_us = 1000;
  s.client_cpu_pct = 12.25;
  s.service = {120, 118, 0, 1, 0, 0, 0, true};
  std::ostringstream header, row;
  write_load_csv_header(header);
  write_load_csv_row(row, {false, "burst", 3, 4}, s);
  EXPECT_EQ(row.str(),
            "service,burst,3,4,30,2.0001,120,118,2,117,1,0,0,0,400,600,812.5,900,1000,12.25,-1,120,118,1,0,0\n");
  EXPECT_EQ(split_csv_line(row.str()).size(), split_csv_line(header.str()).size());
}

TEST(LoadStep, CsvRowNamesTheEchoMode) {
  std::ostringstream row;
  write_load_csv_row(row, {true, "spread", 1, 1}, LoadStep{});
  EXPECT_EQ(row.str().rfind("echo,spread,1,1,0,0,", 0), 0u) << row.str();
}

}  // namespace
}  // namespace curbside::client
