// The client library in one include: a participant on the configured profile, the feature
// publisher, the intent/status subscriptions and the frame builder (PSI observations -> frame).
//   #include "clients/client.hpp"   // then see clients/examples/publish_and_listen.cpp
// Thread safety: as each header says.
#pragma once

#include "clients/client_participant.hpp"
#include "clients/feature_publisher.hpp"
#include "clients/frame_builder.hpp"
#include "clients/frame_dedup.hpp"
#include "clients/replay_plan.hpp"
#include "clients/subscription.hpp"
#include "data/psi_reader.hpp"
#include "dds/probe_frames.hpp"
