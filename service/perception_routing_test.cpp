// The perception-only companion: the registry loads it only beside a bundle of the same schema
// and extractor state; answering_model() routes exactly the observation frames whose windows all
// say "no description, no driving decision"; a worker answers such a vehicle with the companion
// (its ModelId, its numbers) and an annotated vehicle in the same batch with the served bundle.
#include "curbside/service/perception_routing.hpp"

#include <chrono>
#include <memory>

#include <gtest/gtest.h>

#include "curbside/service/frame_translation.hpp"
#include "curbside/service/service_test_util.hpp"
#include "curbside/service/worker.hpp"

namespace curbside::service {
namespace {

using namespace std::chrono_literals;

std::string bundle(const char* name) { return std::string(CURBSIDE_SOURCE_DIR) + "/model/" + name; }

TEST(PerceptionModel, LoadsBesideABundleOfTheSameSchemaAndExtractor) {
  auto r = ModelRegistry::create(bundle("default"), bundle("perception-only"));
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const auto g = (*r)->current();
  ASSERT_NE(g->perception, nullptr);
  EXPECT_EQ(g->name, "default");
  EXPECT_EQ(g->perception->name, "perception-only");
  EXPECT_EQ(g->perception->generation, g->generation);
  EXPECT_NE(g->perception->weights_sha256, g->weights_sha256);
  EXPECT_GE(g->no_description_index, 0);
  EXPECT_GE(g->decision_missing_index, 0);
  // A reload reloads the companion too.
  ASSERT_TRUE((*r)->reload("").ok());
  const auto g2 = (*r)->current();
  EXPECT_EQ(g2->generation, 2u);
  ASSERT_NE(g2->perception, nullptr);
  EXPECT_EQ(g2->perception->generation, 2u);
}

TEST(PerceptionModel, IsRefusedNamingTheKeyWhenItCannotAnswerTheSameWindows) {
  // The golden fixture has another schema and no extractor.
  auto other_schema = ModelRegistry::create(bundle("default"), testing::golden_bundle());
  ASSERT_FALSE(other_schema.ok());
  EXPECT_EQ(other_schema.status().message().rfind("perception_model: ", 0), 0u) << other_schema.status().message();
  EXPECT_NE(other_schema.status().message().find("extractor"), std::string::npos) << other_schema.status().message();
  // A served bundle without an extractor has no observations path to route.
  auto no_extractor = ModelRegistry::create(testing::golden_bundle(), bundle("perception-only"));
  ASSERT_FALSE(no_extractor.ok());
  EXPECT_NE(no_extractor.status().message().find("has no extractor"), std::string::npos)
      << no_extractor.status().message();
  auto missing = ModelRegistry::create(bundle("default"), bundle("no-such-bundle"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message().rfind("perception_model: ", 0), 0u) << missing.status().message();
}

class Routing : public ::testing::Test {
 protected:
  void SetUp() override {
    auto r = ModelRegistry::create(bundle("default"), bundle("perception-only"));
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    g_ = (*r)->current();
    slot_ = std::make_unique<FrameSlot>();
    slot_->is_observation = true;
    slot_->n_rows = 3;
    for (int row = 0; row < 3; ++row) set_row(row, 1.0f, 1.0f);
  }
  void set_row(int row, float no_description, float decision_missing) {
    slot_->stream(row, 0)[g_->no_description_index] = no_description;
    slot_->stream(row, 2)[g_->decision_missing_index] = decision_missing;
  }
  std::shared_ptr<const ModelGeneration> g_;
  std::unique_ptr<FrameSlot> slot_;
};

TEST_F(Routing, EveryWindowWithoutAnnotatorInputGoesToTheCompanion) {
  EXPECT_EQ(&answering_model(*g_, *slot_), g_->perception.get());
}

TEST_F(Routing, OneWindowWithADescriptionOrADecisionKeepsTheFrameOnTheServedBundle) {
  set_row(2, 0.0f, 1.0f);
  EXPECT_EQ(&answering_model(*g_, *slot_), g_.get());
  set_row(2, 1.0f, 0.0f);
  EXPECT_EQ(&answering_model(*g_, *slot_), g_.get());
}

TEST_F(Routing, FeatureFramesFramesWithoutWindowsAndServicesWithoutACompanionAreNotRerouted) {
  slot_->is_observation = false;
  EXPECT_EQ(&answering_model(*g_, *slot_), g_.get());
  slot_->is_observation = true;
  slot_->n_rows = 0;
  EXPECT_EQ(&answering_model(*g_, *slot_), g_.get());
  slot_->n_rows = 3;
  ModelGeneration alone = *g_;
  alone.perception = nullptr;
  EXPECT_EQ(&answering_model(alone, *slot_), &alone);
}

// One pedestrian walking toward the path, 20 frames; `annotated` adds a driving-decision vote to
// every frame and a description from frame 5.
msg::ObservationFrame walking(uint32_t vehicle, int f, uint64_t t0, bool annotated) {
  msg::ObservationFrame o;
  o.vehicle_id(vehicle);
  o.frame_seq(static_cast<uint64_t>(f + 1));
  o.frame_index(static_cast<uint64_t>(f));
  o.source_stamp_ns(t0 + static_cast<uint64_t>(f) * 33'333'333);
  o.has_ego_speed(true);
  o.ego_speed_kmh(25.0f - 0.3f * static_cast<float>(f));
  msg::ObservedRoadUser u;
  u.track_id(3);
  u.object_class(msg::OBJECT_PEDESTRIAN);
  u.box().x1(480.0f + 4.0f * static_cast<float>(f));
  u.box().y1(300);
  u.box().x2(520.0f + 4.0f * static_cast<float>(f));
  u.box().y2(410);
  o.road_users().push_back(u);
  if (annotated) {
    msg::DecisionVote vote;
    vote.speed(msg::SPEED_DECREASE);
    vote.direction(msg::DIRECTION_STRAIGHT);
    o.decisions().push_back(vote);
    if (f >= 5) {
      msg::PedestrianDescription d;
      d.track_id(3);
      d.describer_id(1);
      d.text("The pedestrian looks at the car and steps toward the road.");
      o.descriptions().push_back(d);
    }
  }
  return o;
}

TEST(PerceptionWorker, AVehicleWithoutAnnotatorInputIsAnsweredByTheCompanionInTheSameBatch) {
  auto registry = ModelRegistry::create(bundle("default"), bundle("perception-only"));
  ASSERT_TRUE(registry.ok()) << registry.status().to_string();
  const auto g = (*registry)->current();
  testing::MemorySink sink;
  WorkerOptions o;
  o.queue_capacity = 4;
  o.deadline_ms = 0;
  Worker w(o, **registry, sink);
  VehicleState annotated_vehicle, bare_vehicle;

  // The reference: one extractor per vehicle and each bundle's engine on its windows.
  auto ref_annotated = data::StreamingExtractor::create(*g->extractor, {});
  auto ref_bare = data::StreamingExtractor::create(*g->extractor, {});
  ASSERT_TRUE(ref_annotated.ok() && ref_bare.ok());
  data::StreamingBatch out_annotated(g->extractor->schema()), out_bare(g->extractor->schema());
  auto ws = Workspace::create(*g->model, 1);
  auto perception_ws = Workspace::create(*g->perception->model, 1);
  ASSERT_TRUE(ws.ok() && perception_ws.ok());
  auto record = std::make_unique<ObservationRecord>();
  ObservationViews views;
  auto reference_p = [&](const Model& model, Workspace& workspace, const data::StreamingBatch& out) {
    const RawSample sample{out.attention(0), g->dims[0], out.positional(0), g->dims[1], out.situational(0), g->dims[2]};
    PedestrianOutput po;
    EXPECT_EQ(model.infer(&sample, 1, workspace, &po), ErrorCode::ok);
    return po.p_cal;
  };

  const uint64_t t0 = realtime_ns();
  int windows = 0;
  for (int f = 0; f < 20; ++f) {
    const msg::ObservationFrame a = walking(1, f, t0, true), b = walking(2, f, t0, false);
    for (auto [ob, v] : {std::pair{&a, &annotated_vehicle}, std::pair{&b, &bare_vehicle}}) {
      FrameSlot* s = w.acquire();
      ASSERT_NE(s, nullptr);
      translate_observation_frame(*ob, *g, realtime_ns(), *s);
      s->vehicle = v;
      w.submit(s);
    }
    ASSERT_EQ(w.step(100ms), 2);  // both frames in one batch: two engine calls
    const auto got = sink.got();
    ASSERT_EQ(got.size(), static_cast<size_t>(2 * (f + 1)));
    const msg::IntentFrame& ans_a = got[got.size() - 2];
    const msg::IntentFrame& ans_b = got.back();
    ASSERT_EQ(ans_a.status(), msg::STATUS_OK) << ans_a.status_message();
    ASSERT_EQ(ans_b.status(), msg::STATUS_OK) << ans_b.status_message();

    ASSERT_EQ(translate_observation(a, *record).field, ObservationField::none);
    ASSERT_TRUE(ref_annotated->push(extractor_frame(*record, views), out_annotated).ok());
    ASSERT_EQ(translate_observation(b, *record).field, ObservationField::none);
    ASSERT_TRUE(ref_bare->push(extractor_frame(*record, views), out_bare).ok());
    if (out_bare.size() == 0) {
      // No window yet: nothing inferred, and the served bundle names the answer.
      EXPECT_EQ(ans_b.model().name().to_string(), "default") << "frame " << f;
      continue;
    }
    ++windows;
    ASSERT_EQ(out_annotated.size(), 1);
    EXPECT_EQ(ans_a.model().name().to_string(), "default") << "frame " << f;
    EXPECT_EQ(ans_b.model().name().to_string(), "perception-only") << "frame " << f;
    EXPECT_EQ(ans_b.model().weights_sha256().to_string(), g->perception->weights_sha256);
    ASSERT_EQ(ans_a.pedestrians().size(), 1u);
    ASSERT_EQ(ans_b.pedestrians().size(), 1u);
    EXPECT_NEAR(ans_a.pedestrians()[0].p_cal(), reference_p(*g->model, *ws, out_annotated), 1e-6f) << "frame " << f;
    EXPECT_NEAR(ans_b.pedestrians()[0].p_cal(), reference_p(*g->perception->model, *perception_ws, out_bare), 1e-6f)
        << "frame " << f;
  }
  EXPECT_EQ(windows, 6);  // frames 14..19
}

}  // namespace
}  // namespace curbside::service
