#include "curbside/data/psi_eval.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "curbside/data/prediction_json.hpp"

namespace curbside::data {
namespace {

using nlohmann::json;

TEST(RoundHalfEven, MatchesNumpyRound) {
  EXPECT_EQ(round_half_even(0.5), 0.0);  // np.round(0.5) == 0
  EXPECT_EQ(round_half_even(1.5), 2.0);
  EXPECT_EQ(round_half_even(2.5), 2.0);
  EXPECT_EQ(round_half_even(0.51), 1.0);
  EXPECT_EQ(round_half_even(0.49), 0.0);
  EXPECT_EQ(round_half_even(-0.5), 0.0);
}

IntentTable table_of(const json& j) {
  auto t = parse_intent_json(j, "test.json");
  EXPECT_TRUE(t.ok()) << t.status().to_string();
  return t.ok() ? *t : IntentTable{};
}

// GT 1 at frames 15,16,19,20,22 and 0 at 17,18,21.
json hand_gt() {
  return json{{"video_0001",
               {{"track_1",
                 {{"15", {{"intent", 1}, {"intent_prob", 0.5}, {"disagreement", 1.0}}},
                  {"16", {{"intent", 1}}},
                  {"17", {{"intent", 0}}},
                  {"18", {{"intent", 0}}},
                  {"19", {{"intent", 1}}},
                  {"20", {{"intent", 1}}},
                  {"21", {{"intent", 0}}},
                  {"22", {{"intent", 1}}}}}}}};
}

// 15: 0.5 rounds to 0 (half to even); 19: 0.51 rounds to 1; 22: 0.2 rounds to 0.
json hand_pred() {
  return json{{"video_0001",
               {{"track_1",
                 {{"15", {{"intent", 0.5}}},
                  {"16", {{"intent", 1}}},
                  {"17", {{"intent", 0}}},
                  {"18", {{"intent", 1}}},
                  {"19", {{"intent", 0.51}}},
                  {"20", {{"intent", 1}}},
                  {"21", {{"intent", 0}}},
                  {"22", {{"intent", 0.2}, {"intent_prob", 0.2}}},
                  {"99", {{"intent", 1}}}}}}},  // an extra prediction: ignored
              {"video_0002", {{"track_9", {{"40", {{"intent", 1}}}}}}}};
}

TEST(EvaluateIntent, HandComputedScoresWithHalfToEvenRounding) {
  auto s = evaluate_intent(table_of(hand_gt()), table_of(hand_pred()));
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  // GT 0 row: 17->0, 18->1, 21->0 = [2, 1]; GT 1 row: 15->0, 16->1, 19->1, 20->1, 22->0 = [2, 3].
  ASSERT_EQ(s->confusion.labels, (std::vector<int>{0, 1}));
  EXPECT_EQ(s->confusion.counts, (std::vector<std::vector<int64_t>>{{2, 1}, {2, 3}}));
  EXPECT_EQ(s->confusion.n, 8);
  EXPECT_DOUBLE_EQ(s->accuracy, 5.0 / 8.0);  // diagonal 2 + 3 of 8
  // F1(0) = 2*2/(2*2 + fp 2 + fn 1) = 4/7; F1(1) = 2*3/(2*3 + fp 1 + fn 2) = 6/9.
  EXPECT_DOUBLE_EQ(s->macro_f1, (4.0 / 7.0 + 6.0 / 9.0) / 2.0);  // 0.619048
  // recall(0) = 2/3, recall(1) = 3/5.
  EXPECT_DOUBLE_EQ(s->mean_class_accuracy, (2.0 / 3.0 + 3.0 / 5.0) / 2.0);  // 0.633333
  EXPECT_EQ(format_intent_score(*s),
            "samples 8\nAcc 0.625000\nmacro_F1 0.619048\nmAcc 0.633333\n"
            "confusion [[2,1],[2,3]] (rows = GT 0,1; columns = predicted)\n");
}

TEST(EvaluateIntent, MissingPredictionNamesVideoTrackFrame) {
  json pred = hand_pred();
  pred["video_0001"]["track_1"].erase("21");
  auto s = evaluate_intent(table_of(hand_gt()), table_of(pred), "pred.json");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), ErrorCode::not_found);
  EXPECT_EQ(s.status().message(), "pred.json: video_0001.track_1.21: missing prediction");
}

TEST(EvaluateIntent, MissingTrackIsAlsoAMissingPrediction) {
  json pred = hand_pred();
  pred["video_0001"].erase("track_1");
  pred["video_0001"]["track_1-0"] = pred["video_0002"]["track_9"];
  auto s = evaluate_intent(table_of(hand_gt()), table_of(pred), "pred.json");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().message(), "pred.json: video_0001.track_1.15: missing prediction");
}

TEST(EvaluateIntent, OnlyOneClassPresentAveragesOverThatClass) {
  // Everything GT 1 and predicted 1: labels {1}, F1 = 1, mAcc = 1.
  json gt = {{"v", {{"t", {{"1", {{"intent", 1}}}, {"2", {{"intent", 1}}}}}}}};
  auto s = evaluate_intent(table_of(gt), table_of(gt));
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->confusion.labels, (std::vector<int>{1}));
  EXPECT_DOUBLE_EQ(s->macro_f1, 1.0);
  EXPECT_DOUBLE_EQ(s->mean_class_accuracy, 1.0);
}

TEST(PredictionJson, WrongTypeNamesTheJsonPath) {
  json pred = hand_pred();
  pred["video_0001"]["track_1"]["16"]["intent"] = "1";
  auto t = parse_intent_json(pred, "pred.json");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), ErrorCode::invalid_argument);
  EXPECT_EQ(t.status().message(), "pred.json: video_0001.track_1.16.intent: expected a number, got string");
}

TEST(PredictionJson, MissingIntentFieldIsNamed) {
  json pred = {{"video_0001", {{"track_1", {{"15", {{"intent_prob", 0.3}}}}}}}};
  auto t = parse_intent_json(pred, "pred.json");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), ErrorCode::not_found);
  EXPECT_EQ(t.status().message(), "pred.json: video_0001.track_1.15.intent: missing");
}

TEST(PredictionJson, NonObjectTrackIsNamed) {
  json pred = {{"video_0001", {{"track_1", json::array({1, 2})}}}};
  auto t = parse_intent_json(pred, "pred.json");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().message(), "pred.json: video_0001.track_1: expected an object, got array");
}

TEST(PredictionJson, IntentTableRoundTripsThroughJson) {
  IntentTable t;
  t["video_0003"]["track_2-1"]["120"] = IntentRecord{1, 0.73, std::nullopt};
  t["video_0003"]["track_2-1"]["121"] = IntentRecord{0, 0.25, 0.5};
  const json j = intent_to_json(t);
  EXPECT_TRUE(j["video_0003"]["track_2-1"]["120"]["intent"].is_number_integer());
  EXPECT_FALSE(j["video_0003"]["track_2-1"]["120"].contains("disagreement"));
  auto back = parse_intent_json(j, "x");
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->at("video_0003").at("track_2-1").at("121").intent_prob, 0.25);
  EXPECT_EQ(back->at("video_0003").at("track_2-1").at("121").disagreement, 0.5);
}

TEST(PredictionJson, TableFromProbabilitiesRoundsHalfToEvenAndScores) {
  // p = 0.5 -> intent 0 (half to even), 0.7 -> 1, 0.2 -> 0.
  auto pred = intent_table_from_probabilities({"v", "v", "v"}, {"t", "t", "t-1"}, {15, 16, 30}, {0.5f, 0.7f, 0.2f});
  ASSERT_TRUE(pred.ok()) << pred.status().to_string();
  EXPECT_EQ(pred->at("v").at("t").at("15").intent, 0.0);
  EXPECT_EQ(*pred->at("v").at("t").at("15").intent_prob, 0.5);
  EXPECT_EQ(pred->at("v").at("t").at("16").intent, 1.0);
  EXPECT_EQ(pred->at("v").at("t-1").at("30").intent, 0.0);
  // Against GT 1, 1, 0: confusion [[1,0],[1,1]] -> Acc 2/3.
  json gt = {{"v", {{"t", {{"15", {{"intent", 1}}}, {"16", {{"intent", 1}}}}}, {"t-1", {{"30", {{"intent", 0}}}}}}}};
  auto s = evaluate_intent(table_of(gt), *pred);
  ASSERT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s->accuracy, 2.0 / 3.0);
  auto dup = intent_table_from_probabilities({"v", "v"}, {"t", "t"}, {15, 15}, {0.1f, 0.2f});
  ASSERT_FALSE(dup.ok());
  EXPECT_EQ(dup.status().message(), "predictions[1]: v.t.15 repeats");
}

TEST(EvaluateDriving, LoopsOverPredictionKeysAndPenalisesClassesAbsentFromGt) {
  auto gt = parse_driving_json(json{{"v",
                                     {{"10", {{"speed", 1}, {"direction", 0}}},
                                      {"11", {{"speed", 0}, {"direction", 0}}},
                                      {"12", {{"speed", 2}, {"direction", 1}}}}}},
                               "gt.json");
  // Frame 12 is not predicted, so it is not scored.
  auto pred = parse_driving_json(
      json{{"v", {{"10", {{"speed", 1}, {"direction", 0}}}, {"11", {{"speed", 1}, {"direction", 2}}}}}}, "pred.json");
  ASSERT_TRUE(gt.ok() && pred.ok());
  auto s = evaluate_driving(*gt, *pred, "gt.json");
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  // speed: GT [1, 0], pred [1, 1]; rows GT0 [0,1], GT1 [0,1]: Acc 1/2, mAcc (0/1 + 1/1)/2.
  EXPECT_DOUBLE_EQ(s->speed_accuracy, 0.5);
  EXPECT_DOUBLE_EQ(s->speed_mean_class_accuracy, 0.5);
  // direction: GT [0, 0], pred [0, 2]; labels {0, 2}; rows GT0 [1,1], GT2 [0,0]:
  // Acc 1/2, mAcc (1/2 + 0/max(1,0))/2 = 0.25.
  EXPECT_EQ(s->direction.labels, (std::vector<int>{0, 2}));
  EXPECT_DOUBLE_EQ(s->direction_accuracy, 0.5);
  EXPECT_DOUBLE_EQ(s->direction_mean_class_accuracy, 0.25);
  EXPECT_DOUBLE_EQ(s->score, (0.5 + 0.25) / 2);
}

TEST(EvaluateDriving, PredictionOutsideGtIsNamed) {
  auto gt = parse_driving_json(json{{"v", {{"10", {{"speed", 1}, {"direction", 0}}}}}}, "gt.json");
  auto pred = parse_driving_json(json{{"v", {{"13", {{"speed", 1}, {"direction", 0}}}}}}, "p.json");
  ASSERT_TRUE(gt.ok() && pred.ok());
  auto s = evaluate_driving(*gt, *pred, "gt.json");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), ErrorCode::not_found);
  EXPECT_EQ(s.status().message(), "gt.json: v.13: not in the ground truth");
}

TEST(EvaluateDriving, NonIntegerClassCodeIsRejected) {
  auto pred = parse_driving_json(json{{"v", {{"13", {{"speed", 1.5}, {"direction", 0}}}}}}, "p.json");
  ASSERT_FALSE(pred.ok());
  EXPECT_EQ(pred.status().message(), "p.json: v.13.speed: expected an integer class code");
}

}  // namespace
}  // namespace curbside::data
