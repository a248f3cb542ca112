#include "curbside/base/status.hpp"

#include <gtest/gtest.h>

namespace curbside {
namespace {

Result<int> parse_positive(int v) {
  if (v <= 0) return invalid_argument("value must be positive, got " + std::to_string(v));
  return v;
}

Status chain(int v) {
  CURBSIDE_RETURN_IF_ERROR(parse_positive(v).status());
  return Status::ok_status();
}

TEST(Status, DefaultIsOk) {
  Status s;
  EXPECT_TRUE(s.ok());
  EXPECT_EQ(s.to_string(), "ok");
}

TEST(Status, ErrorCarriesCodeAndMessage) {
  Status s = not_found("model.json");
  EXPECT_EQ(s.code(), ErrorCode::not_found);
  EXPECT_EQ(s.to_string(), "not_found: model.json");
}

TEST(Result, HoldsValueOrStatus) {
  auto good = parse_positive(3);
  ASSERT_TRUE(good.ok());
  EXPECT_EQ(*good, 3);
  auto bad = parse_positive(-1);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), ErrorCode::invalid_argument);
  EXPECT_EQ(bad.status().message(), "value must be positive, got -1");
}

TEST(Result, ReturnIfErrorPropagatesTheFirstError) {
  EXPECT_TRUE(chain(1).ok());
  EXPECT_EQ(chain(0).code(), ErrorCode::invalid_argument);
}

}  // namespace
}  // namespace curbside
