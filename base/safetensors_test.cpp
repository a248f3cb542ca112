#include "curbside/base/safetensors.hpp"

#include <cstring>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace curbside {
namespace {

SafetensorsFile two_tensors() {
  SafetensorsFile f;
  f.tensors["b"] = {{2, 3}, {1, 2, 3, 4, 5, 6}};
  f.tensors["a"] = {{1}, {-0.5f}};
  f.metadata["format"] = "test";
  return f;
}

// Builds a file from a hand-written header, so malformed headers can be tested.
std::string file_with_header(const std::string& header, size_t n_data_bytes) {
  std::string out(8, '\0');
  const uint64_t n = header.size();
  std::memcpy(out.data(), &n, 8);
  return out + header + std::string(n_data_bytes, '\0');
}

TEST(Safetensors, RoundTripKeepsNamesShapesValuesAndMetadata) {
  auto bytes = serialize_safetensors(two_tensors());
  ASSERT_TRUE(bytes.ok());
  auto back = parse_safetensors(*bytes, "x.safetensors");
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back->tensors.at("b").shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(back->tensors.at("b").data, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(back->tensors.at("a").data, (std::vector<float>{-0.5f}));
  EXPECT_EQ(back->metadata.at("format"), "test");
}

TEST(Safetensors, LayoutIsLengthPrefixedPaddedJsonThenNameOrderedData) {
  auto bytes = serialize_safetensors(two_tensors());
  ASSERT_TRUE(bytes.ok());
  uint64_t n = 0;
  std::memcpy(&n, bytes->data(), 8);
  EXPECT_EQ(n % 8, 0u);
  EXPECT_EQ(bytes->size(), 8 + n + 7 * sizeof(float));
  auto header = nlohmann::json::parse(bytes->substr(8, n));
  EXPECT_EQ(header["a"]["data_offsets"], nlohmann::json::array({0, 4}));  // "a" first: name order
  EXPECT_EQ(header["b"]["data_offsets"], nlohmann::json::array({4, 28}));
  EXPECT_EQ(header["b"]["dtype"], "F32");
  float first_b = 0;
  std::memcpy(&first_b, bytes->data() + 8 + n + 4, 4);
  EXPECT_EQ(first_b, 1.0f);
}

TEST(Safetensors, RejectsNonFloat32Dtype) {
  auto f = parse_safetensors(file_with_header(R"({"w":{"dtype":"F16","shape":[2],"data_offsets":[0,4]}})", 4), "m.st");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().code(), ErrorCode::invalid_argument);
  EXPECT_EQ(f.status().message(), "m.st: tensor w has dtype F16, expected F32");
}

TEST(Safetensors, RejectsTruncatedDataNamingTheTensor) {
  auto bytes = *serialize_safetensors(two_tensors());
  bytes.resize(bytes.size() - 3);
  auto f = parse_safetensors(bytes, "m.st");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.status().message().find("m.st: tensor b.data_offsets [4,28] exceed the data buffer (25 bytes)"),
            std::string::npos)
      << f.status().message();
}

TEST(Safetensors, RejectsHeaderLongerThanFile) {
  auto bytes = *serialize_safetensors(two_tensors());
  bytes.resize(20);
  auto f = parse_safetensors(bytes, "m.st");
  ASSERT_FALSE(f.ok());
  EXPECT_NE(f.status().message().find("header length"), std::string::npos);
}

TEST(Safetensors, RejectsSizeThatDoesNotMatchShape) {
  auto f = parse_safetensors(file_with_header(R"({"w":{"dtype":"F32","shape":[3],"data_offsets":[0,8]}})", 8), "m.st");
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.status().message(), "m.st: tensor w has 8 data bytes, shape [3] needs 12");
}

TEST(Safetensors, RejectsOverlapsHolesAndTrailingBytes) {
  auto overlap = parse_safetensors(
      file_with_header(
          R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,8]},"b":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})",
          8),
      "m");
  ASSERT_FALSE(overlap.ok());
  EXPECT_NE(overlap.status().message().find("tensor b overlaps"), std::string::npos);
  auto hole = parse_safetensors(file_with_header(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[4,8]}})", 8), "m");
  ASSERT_FALSE(hole.ok());
  EXPECT_NE(hole.status().message().find("hole in the data buffer before tensor a"), std::string::npos);
  auto trailing =
      parse_safetensors(file_with_header(R"({"a":{"dtype":"F32","shape":[1],"data_offsets":[0,4]}})", 8), "m");
  ASSERT_FALSE(trailing.ok());
  EXPECT_EQ(trailing.status().message(), "m: 4 trailing bytes after the last tensor");
}

TEST(Safetensors, RejectsBadJsonAndNonStringMetadata) {
  auto bad = parse_safetensors(file_with_header("{not json", 0), "m");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("m: header is not valid JSON"), std::string::npos);
  auto meta = parse_safetensors(file_with_header(R"({"__metadata__":{"k":1}})", 0), "m");
  ASSERT_FALSE(meta.ok());
  EXPECT_EQ(meta.status().message(), "m: __metadata__.k must be a string");
}

TEST(Safetensors, SerializeRejectsDataShapeMismatch) {
  SafetensorsFile f;
  f.tensors["w"] = {{2, 2}, {1, 2, 3}};
  auto bytes = serialize_safetensors(f);
  ASSERT_FALSE(bytes.ok());
  EXPECT_EQ(bytes.status().message(), "safetensors: tensor w has 3 values, shape [2,2] needs 4");
}

TEST(Safetensors, ShapeToString) {
  EXPECT_EQ(shape_to_string({128, 12}), "[128,12]");
  EXPECT_EQ(shape_to_string({}), "[]");
}

}  // namespace
}  // namespace curbside
