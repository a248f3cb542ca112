// The IDL spells bounded-string capacities as literals (fastddsgen 2.3 cannot emit named
// constants there); these checks keep each literal equal to the constant it stands for.
#include <type_traits>

#include <gtest/gtest.h>

#include "curbside/idl/curbside.h"

namespace curbside::msg {
namespace {

template <typename FixedString>
constexpr size_t capacity_of() {
  return std::decay_t<FixedString>::max_size;
}

TEST(IdlBounds, StringLiteralsMatchTheirConstants) {
  EXPECT_EQ(capacity_of<decltype(ModelId().name())>(), MAX_NAME_CHARS);
  EXPECT_EQ(capacity_of<decltype(ModelId().weights_sha256())>(), SHA256_HEX_CHARS);
  EXPECT_EQ(capacity_of<decltype(IntentFrame().status_message())>(), MAX_MESSAGE_CHARS);
  EXPECT_EQ(capacity_of<decltype(ServiceStatus().instance_id())>(), MAX_NAME_CHARS);
  EXPECT_EQ(capacity_of<decltype(ServiceStatus().message())>(), MAX_MESSAGE_CHARS);
  EXPECT_EQ(capacity_of<decltype(PedestrianDescription().text())>(), MAX_DESCRIPTION_CHARS);
}

TEST(IdlBounds, CueArraysHoldEveryCue) {
  EXPECT_EQ(PedestrianDescription().cues_stated().size(), DESCRIPTION_CUES);
  EXPECT_EQ(PedestrianDescription().cues_negated().size(), DESCRIPTION_CUES);
}

TEST(IdlBounds, AttentionMatrixIsFourByFour) {
  EXPECT_EQ(PedestrianIntent().attention().size(), 16u);
  EXPECT_EQ(ATTENTION_CELLS, 16u);
}

}  // namespace
}  // namespace curbside::msg
