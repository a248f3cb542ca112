// What a vehicle sends and what the service featurises are the same frames: every video of a
// synthetic PSI tree, each frame through the producer's conversion to the IDL sample
// (ObservationPublisher::to_sample, restamped as a live replay does; one sample reused, as the
// publisher reuses it), its CDR encoding and the service's guarded decoding
// (GuardedObservationFrameType, one decoded sample reused, as the service's reader reuses it)
// and translation back (translate_observation, extractor_frame), gives the streaming extractor
// exactly the windows the frames themselves give it, bit for bit. It found descriptions sent
// with the tail of a longer text before them (ObservationPublisher's fixed_string terminator).
#include <cstring>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "curbside/clients/client_test_tree.hpp"
#include "curbside/clients/observation_publisher.hpp"
#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/psi_observation_stream.hpp"
#include "curbside/data/streaming_extractor.hpp"
#include "curbside/dds/guarded_types.hpp"
#include "curbside/service/observation_translation.hpp"

namespace curbside::testing {
namespace {

TEST(ObservationRoundTrip, TheServiceFeaturisesWhatTheProducerSentBitForBit) {
  const data::PsiDataset& ds = client::testing::tiny_dataset();
  auto fx = data::FeatureExtractor::fit(ds, data::Split::train, {});
  ASSERT_TRUE(fx.ok()) << fx.status().to_string();
  data::StreamingBatch direct(fx->schema()), served(fx->schema());
  auto record = std::make_unique<service::ObservationRecord>();
  service::ObservationViews views;
  msg::ObservationFrame sample, received;
  msg::ObservationFramePubSubType wire;                             // the producer's serialiser
  dds::GuardedObservationFrameType guard(16, 4, 1'000'000'000, 1);  // the service's deserialiser
  size_t windows = 0;
  for (const data::PsiVideo& video : ds.videos) {
    auto a = data::StreamingExtractor::create(*fx, {});
    auto b = data::StreamingExtractor::create(*fx, {});
    ASSERT_TRUE(a.ok() && b.ok());
    data::PsiObservationStream stream(video);
    for (int f = 0; f < stream.num_frames(); ++f) {
      data::ObservationFrame frame = stream.frame(f);
      frame.stamp_ns = 1'700'000'000'000'000'000LL + static_cast<int64_t>(f) * 33'400'000;  // a live clock
      const std::string where = video.name + " frame " + std::to_string(f);
      ASSERT_TRUE(a->push(frame, direct).ok()) << where;
      ASSERT_TRUE(client::ObservationPublisher::to_sample(5, static_cast<uint64_t>(f + 1), frame, sample).ok())
          << where;
      // Exactly the size the type says the sample needs, as a writer sizes its payload.
      eprosima::fastrtps::rtps::SerializedPayload_t payload(wire.getSerializedSizeProvider(&sample)());
      ASSERT_TRUE(wire.serialize(&sample, &payload)) << where;
      ASSERT_TRUE(guard.deserialize(&payload, &received)) << where;
      ASSERT_EQ(guard.last_refusal().problem, dds::CdrProblem::none) << where;
      const service::ObservationError e = service::translate_observation(received, *record);
      ASSERT_EQ(e.field, service::ObservationField::none) << where;
      const Status s = b->push(service::extractor_frame(*record, views), served);
      ASSERT_TRUE(s.ok()) << where << ": " << s.to_string();
      ASSERT_EQ(direct.size(), served.size()) << where;
      for (int i = 0; i < direct.size(); ++i) {
        const std::string w = where + " track " + std::to_string(direct.window(i).track_id);
        ASSERT_EQ(direct.window(i).track_id, served.window(i).track_id) << w;
        ASSERT_EQ(std::memcmp(direct.attention(i), served.attention(i),
                              sizeof(float) * static_cast<size_t>(fx->schema().dim(Stream::attention))),
                  0)
            << w << " attention";
        ASSERT_EQ(std::memcmp(direct.positional(i), served.positional(i),
                              sizeof(float) * static_cast<size_t>(fx->schema().dim(Stream::positional))),
                  0)
            << w << " positional";
        ASSERT_EQ(std::memcmp(direct.situational(i), served.situational(i),
                              sizeof(float) * static_cast<size_t>(fx->schema().dim(Stream::situational))),
                  0)
            << w << " situational";
        ++windows;
      }
    }
  }
  EXPECT_GT(windows, 1000u);
}

}  // namespace
}  // namespace curbside::testing
