// make_test_participant(): the one way an integration test gets a DDS participant — on the
// test's own domain (CURBSIDE_DDS_DOMAIN, unique per test program) with the loopback profile and
// the loopback policy enforced. Fails the test if the environment is not set up that way.
//   auto p = curbside::testing::make_test_participant("roundtrip-parent");
// Thread safety: call from the test's main thread.
#pragma once

#include <memory>
#include <string>

#include "curbside/dds/participant.hpp"

namespace curbside::testing {

std::unique_ptr<dds::Participant> make_test_participant(const std::string& name);

}  // namespace curbside::testing
