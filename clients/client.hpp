// The client library in one include: a participant on the configured profile, the feature
// publisher, the intent/status subscriptions and the frame builder (PSI observations -> frame).
//   #include "curbside/clients/client.hpp"   // then see clients/examples/publish_and_listen.cpp
// Thread safety: as each header says.
#pragma once

#include "curbside/clients/client_participant.hpp"
#include "curbside/clients/feature_publisher.hpp"
#include "curbside/clients/frame_builder.hpp"
#include "curbside/clients/frame_dedup.hpp"
#include "curbside/clients/observation_publisher.hpp"
#include "curbside/clients/replay_plan.hpp"
#include "curbside/clients/subscription.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/dds/stamp_clock.hpp"
