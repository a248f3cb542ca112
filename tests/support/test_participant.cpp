#include "tests/support/test_participant.hpp"

#include <gtest/gtest.h>

#include "curbside/dds/dds_environment.hpp"

namespace curbside::testing {

std::unique_ptr<dds::Participant> make_test_participant(const std::string& name) {
  auto env = dds::DdsEnvironment::from_env();
  EXPECT_TRUE(env.ok()) << env.status().to_string();
  if (!env.ok()) return nullptr;
  EXPECT_TRUE(env->require_loopback) << "integration tests must run with CURBSIDE_REQUIRE_LOOPBACK=1";
  EXPECT_FALSE(env->profile_file.empty()) << "integration tests must run with CURBSIDE_DDS_PROFILE";
  auto p = dds::Participant::create(env->participant_options(name));
  EXPECT_TRUE(p.ok()) << p.status().to_string();
  return p.ok() ? std::move(*p) : nullptr;
}

}  // namespace curbside::testing
