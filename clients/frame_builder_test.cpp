#include "curbside/clients/frame_builder.hpp"

#include <gtest/gtest.h>

#include "curbside/clients/client_test_tree.hpp"
#include "curbside/clients/feature_sampler.hpp"
#include "curbside/clients/replay_plan.hpp"
#include "curbside/model/random_bundle.hpp"

namespace curbside::client {
namespace {

using testing::tiny_dataset;

// A random-weights bundle carrying the real schema and an extractor fitted on the tiny tree
// (what curbside-demo-bundle writes).
Bundle demo_bundle(const data::FeatureExtractor& fx) {
  RandomBundleOptions o;
  o.n_att = fx.schema().dim(Stream::attention);
  o.n_pos = fx.schema().dim(Stream::positional);
  o.n_sit = fx.schema().dim(Stream::situational);
  o.n_int = static_cast<int>(fx.schema().pairs().size());
  Bundle b = make_random_bundle(o);
  b.schema = fx.schema();
  b.extractor_state = fx.state();
  return b;
}

TEST(FrameBuilder, FeaturesEqualTheExtractorsAndTheFrameValidates) {
  const auto& ds = tiny_dataset();
  ASSERT_GE(ds.windows.size(), 2u);
  auto fx = data::FeatureExtractor::fit(ds, data::Split::train, {});
  ASSERT_TRUE(fx.ok()) << fx.status().to_string();
  auto fb = FrameBuilder::from_bundle(demo_bundle(*fx));
  ASSERT_TRUE(fb.ok()) << fb.status().to_string();

  const data::SampleWindow& w = ds.windows[0];
  const auto cache = fx->prepare(ds.videos[static_cast<size_t>(w.video)]);
  fb->begin(4, 17, 123);
  ASSERT_TRUE(fb->add(9, data::WindowView(ds, w), cache).ok());
  const auto& f = fb->frame();
  EXPECT_EQ(f.vehicle_id(), 4u);
  EXPECT_EQ(f.frame_seq(), 17u);
  EXPECT_EQ(f.source_stamp_ns(), 123u);
  EXPECT_EQ(f.schema_hash(), fx->schema().hash());
  ASSERT_EQ(f.pedestrians().size(), 1u);
  std::vector<float> a(static_cast<size_t>(fx->schema().dim(Stream::attention)));
  std::vector<float> p(static_cast<size_t>(fx->schema().dim(Stream::positional)));
  std::vector<float> s(static_cast<size_t>(fx->schema().dim(Stream::situational)));
  fx->extract(data::WindowView(ds, w), cache, a.data(), p.data(), s.data());
  EXPECT_EQ(f.pedestrians()[0].attention(), a);
  EXPECT_EQ(f.pedestrians()[0].positional(), p);
  EXPECT_EQ(f.pedestrians()[0].situational(), s);
  EXPECT_TRUE(fb->finish().ok());

  const Status dup = fb->add(9, data::WindowView(ds, w), cache);
  EXPECT_EQ(dup.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(dup.message(), "pedestrians[1].track_id: duplicate 9");
  fb->begin(4, 18, 124);
  EXPECT_TRUE(fb->frame().pedestrians().empty());
}

TEST(FrameBuilder, RefusesTheSixtyFifthPedestrian) {
  const auto& ds = tiny_dataset();
  auto fx = data::FeatureExtractor::fit(ds, data::Split::train, {});
  ASSERT_TRUE(fx.ok());
  auto fb = FrameBuilder::from_bundle(demo_bundle(*fx));
  ASSERT_TRUE(fb.ok());
  fb->begin(1, 0, 0);
  const auto& sc = fx->schema();
  for (uint32_t t = 0; t < 64; ++t) {
    ASSERT_TRUE(fb->add_raw(t, std::vector<float>(static_cast<size_t>(sc.dim(Stream::attention))),
                            std::vector<float>(static_cast<size_t>(sc.dim(Stream::positional))),
                            std::vector<float>(static_cast<size_t>(sc.dim(Stream::situational))))
                    .ok());
  }
  const Status full = fb->add_raw(64, {}, {}, {});
  EXPECT_EQ(full.code(), ErrorCode::invalid_argument);
  EXPECT_EQ(full.message(), "pedestrians: frame already holds MAX_PEDESTRIANS = 64");
  EXPECT_TRUE(fb->finish().ok());
}

TEST(FrameBuilder, RefusesBundlesWithoutExtractorOrWithAnotherSchema) {
  Bundle random = make_random_bundle({});  // the tiny fixture kind: no extractor state
  auto none = FrameBuilder::from_bundle(random);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(none.status().message().find("model.json: extractor_state: no fitted feature extractor"),
            std::string::npos);

  auto fx = data::FeatureExtractor::fit(tiny_dataset(), data::Split::train, {});
  ASSERT_TRUE(fx.ok());
  random.extractor_state = fx->state();
  auto other = FrameBuilder::from_bundle(random);
  ASSERT_FALSE(other.ok());
  EXPECT_NE(other.status().message().find("model.json: feature_schema: hash"), std::string::npos);
}

TEST(FeatureSampler, DrawsAroundTheBundleMedians) {
  Bundle b = make_random_bundle({});
  auto s = FeatureSampler::from_bundle(b, 3);
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  const auto& med = b.tensors.at("scaler.pos.median").data;
  const auto& iqr = b.tensors.at("scaler.pos.iqr").data;
  std::vector<double> mean(med.size(), 0.0);
  msg::PedestrianFeatures p;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    s->fill(p);
    ASSERT_EQ(p.positional().size(), med.size());
    for (size_t i = 0; i < med.size(); ++i) mean[i] += p.positional()[i] / n;
  }
  for (size_t i = 0; i < med.size(); ++i) {
    // Standard error of the mean: (iqr / 1.349) / sqrt(4000) ~ iqr / 85; allow 5 standard errors.
    EXPECT_NEAR(mean[i], med[i], 5.0 * iqr[i] / 1.349 / std::sqrt(n) + 1e-6) << "pos " << i;
  }
}

TEST(ReplayPlan, EveryWindowIsPlayedOnceAndVideosAreDealtRoundRobin) {
  const auto& ds = tiny_dataset();
  const ReplayPlan plan = make_replay_plan(ds, 2);
  ASSERT_EQ(plan.timelines.size(), 2u);
  std::vector<int> seen(ds.windows.size(), 0);
  for (size_t v = 0; v < 2; ++v) {
    for (const auto& f : plan.timelines[v]) {
      EXPECT_EQ(static_cast<size_t>(f.video) % 2, v) << "vehicle " << v << " got video " << f.video;
      for (int32_t w : f.windows) {
        ++seen[static_cast<size_t>(w)];
        const auto& win = ds.windows[static_cast<size_t>(w)];
        EXPECT_EQ(win.video, f.video);
        EXPECT_EQ(data::WindowView(ds, win).frame_id(data::kObservedFrames - 1), f.frame_id);
      }
    }
  }
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], 1) << "window " << i;

  // More vehicles than videos: every vehicle still gets a video.
  const ReplayPlan many = make_replay_plan(ds, static_cast<int>(ds.videos.size()) + 3);
  for (const auto& tl : many.timelines) EXPECT_FALSE(tl.empty());
}

}  // namespace
}  // namespace curbside::client
