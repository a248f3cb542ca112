// StreamingExtractor::push() allocates nothing per tick in steady state (every track's texts
// unchanged over its window, track churn included, at 30 Hz and at 10 Hz resampled), and allocates again only when a
// description changes: the text embedding is then recomputed, once on the change and once when
// the old text leaves the 15-frame window. Counted with tests/support/malloc_counter.hpp, so
// this program is not built under a sanitizer.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/data/streaming_extractor.hpp"
#include "tests/support/malloc_counter.hpp"

namespace curbside::data {
namespace {

FeatureExtractor fitted() {
  FeatureExtractorOptions o;
  o.text.dims = 8;
  o.text.min_df = 1;
  auto fx = FeatureExtractor::fit_texts(
      {"The pedestrian hasn't noticed the car.", "He is looking at my car and steps back.",
       "She is waiting at the crosswalk.", "He steps off the curb.", "She is talking on her phone."},
      o);
  EXPECT_TRUE(fx.ok()) << fx.status().to_string();
  return std::move(*fx);
}

const std::vector<std::string> kTexts = {"He is looking at my car and steps back.", "She is waiting at the crosswalk.",
                                         "She is talking on her phone.", "He steps off the curb."};

// A frame and the storage it points into, built before counting starts.
struct Tick {
  std::vector<RoadUser> users;
  std::vector<ObservedDecision> decisions;
  std::vector<ObservedDescription> descriptions;
  ObservationFrame view;
};

// 8 pedestrians (3 describers each, with fixed texts) and 12
// vehicles whose track ids change every 30 frames (a car leaves, another enters). From frame
// `changed_from` on, pedestrian 0's describers say what the next describer said before.
Tick scene(int64_t f, int changed_from = -1) {
  Tick t;
  for (int p = 0; p < 8; ++p) {
    const float cx = 200.0f + 110.0f * p + 0.5f * static_cast<float>(f % 40), h = 60.0f + 8.0f * p;
    t.users.push_back(RoadUser{ObjectType::pedestrian, p, Box{cx - 0.2f * h, 400 - h, cx + 0.2f * h, 400}});
    for (uint32_t d = 0; d < 3; ++d) {
      ObservedDescription o;
      o.track_id = p;
      o.describer_id = d;
      const size_t k =
          (static_cast<size_t>(p) + d + (changed_from >= 0 && f >= changed_from && p == 0 ? 1 : 0)) % kTexts.size();
      o.text = kTexts[k];
      t.descriptions.push_back(o);
    }
  }
  for (int v = 0; v < 12; ++v) {
    const int32_t id = 1000 + 100 * static_cast<int32_t>(f / 30) + v;
    t.users.push_back(RoadUser{ObjectType::car, id, Box{50.0f + 100 * v, 380, 130.0f + 100 * v, 440}});
  }
  t.decisions = {{SpeedDecision::decrease, DirectionDecision::straight}};
  t.view.stamp_ns = f * 33'333'333 + 1;
  t.view.frame_index = f;
  t.view.ego_speed_kmh = f % 7 == 0 ? std::optional<float>() : std::optional<float>(30.0f - 0.05f * f);
  return t;
}

void bind(Tick& t) {
  t.view.decisions = t.decisions.data();
  t.view.n_decisions = static_cast<int>(t.decisions.size());
  t.view.road_users = t.users.data();
  t.view.n_road_users = static_cast<int>(t.users.size());
  t.view.descriptions = t.descriptions.data();
  t.view.n_descriptions = static_cast<int>(t.descriptions.size());
}

// Frames from .. to - 1, every `step`-th (3: a 10 Hz producer on the 30 fps grid).
std::vector<Tick> ticks(int64_t from, int64_t to, int changed_from = -1, int64_t step = 1) {
  std::vector<Tick> out;
  out.reserve(static_cast<size_t>(to - from));
  for (int64_t f = from; f < to; f += step) out.push_back(scene(f, changed_from));
  for (Tick& t : out) bind(t);
  return out;
}

TEST(StreamingExtractorNoMalloc, PushAllocatesNothingInSteadyStateWithTrackChurn) {
  const FeatureExtractor fx = fitted();
  auto sx = StreamingExtractor::create(fx, {});
  ASSERT_TRUE(sx.ok());
  StreamingBatch out(fx.schema());
  // Warm-up: every pedestrian's texts are read and embedded, and enough car tracks come and go
  // that every track slot has been used once.
  std::vector<Tick> warm = ticks(0, 700);
  for (const Tick& t : warm) ASSERT_TRUE(sx->push(t.view, out).ok());
  std::vector<Tick> steady = ticks(700, 1000);
  int windows = 0;
  curbside::testing::begin_counting_allocations();
  for (const Tick& t : steady) {
    if (!sx->push(t.view, out).ok()) break;
    windows += out.size();
  }
  const long allocations = curbside::testing::end_counting_allocations();
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(windows, 8 * 300);
}

TEST(StreamingExtractorNoMalloc, A10HzStreamResampledOntoTheGridAllocatesNothingInSteadyState) {
  const FeatureExtractor fx = fitted();
  auto sx = StreamingExtractor::create(fx, {});
  ASSERT_TRUE(sx.ok());
  StreamingBatch out(fx.schema());
  std::vector<Tick> warm = ticks(0, 700, -1, /*step=*/3);
  for (const Tick& t : warm) ASSERT_TRUE(sx->push(t.view, out).ok());
  std::vector<Tick> steady = ticks(702, 1002, -1, /*step=*/3);  // 702 = 234 x 3: the same grid
  int windows = 0;
  curbside::testing::begin_counting_allocations();
  for (const Tick& t : steady) {
    if (!sx->push(t.view, out).ok()) break;
    windows += out.size();
  }
  const long allocations = curbside::testing::end_counting_allocations();
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(windows, 8 * 100);  // every pedestrian at every observed frame
}

TEST(StreamingExtractorNoMalloc, OnlyADescriptionChangeRecomputesTheEmbedding) {
  const FeatureExtractor fx = fitted();
  auto sx = StreamingExtractor::create(fx, {});
  ASSERT_TRUE(sx.ok());
  StreamingBatch out(fx.schema());
  std::vector<Tick> warm = ticks(0, 700, /*changed_from=*/730);
  for (const Tick& t : warm) ASSERT_TRUE(sx->push(t.view, out).ok());
  std::vector<Tick> rest = ticks(700, 800, /*changed_from=*/730);
  std::vector<long> per_tick;
  for (const Tick& t : rest) {
    curbside::testing::begin_counting_allocations();
    const bool ok = sx->push(t.view, out).ok();
    per_tick.push_back(curbside::testing::end_counting_allocations());
    ASSERT_TRUE(ok);
  }
  // Pedestrian 0's three describers change text at frame 730 (to texts pedestrians 1..3 use,
  // new to track 0 except the two it already holds): allocations at 730 (new text read and the
  // window's embedding recomputed) and at 744, the first window without frame 729 (the old
  // text leaves the window: the embedding is recomputed), none elsewhere.
  for (size_t i = 0; i < per_tick.size(); ++i) {
    const int64_t f = 700 + static_cast<int64_t>(i);
    if (f == 730 || f == 744) {
      EXPECT_GT(per_tick[i], 0) << "frame " << f;
    } else {
      EXPECT_EQ(per_tick[i], 0) << "frame " << f;
    }
  }
}

}  // namespace
}  // namespace curbside::data
