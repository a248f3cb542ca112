// curbside-infer end to end on a feature dataset directory: the golden bundle's schema, a
// dataset written with data/feature_dataset.hpp, outputs compared to the engine called directly.
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "curbside/base/safetensors.hpp"
#include "curbside/data/feature_dataset.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/sample_csv.hpp"

namespace curbside {
namespace {

const std::string kGolden = std::string(CURBSIDE_TEST_DATA_DIR) + "/model/golden";
const std::string kInfer = std::string(CURBSIDE_BINARY_DIR) + "/bin/curbside-infer";

std::vector<std::string> lines(const std::string& path) {
  auto text = read_file_bytes(path);
  std::vector<std::string> out;
  std::istringstream in(text.ok() ? *text : "");
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

TEST(InferCli, RunsOverAFeatureDatasetSplitWithPerRowErrors) {
  auto model = Model::load(kGolden + "/bundle");
  ASSERT_TRUE(model.ok());
  data::FeatureDataset ds;
  ds.schema = (*model)->schema();
  data::FeatureSplit val;
  val.name = "val";
  val.n = 2;
  val.attention = {0.5f, -1.0f, 2.0f, 0.0f, 1.0f, 1.0f, 1.0f, 1.0f};
  val.positional = {3.0f, 1.0f, -2.0f, 0.25f, 0.5f, 0.75f};
  val.situational = {1, 2, 3, 4, 5, 6, 0, 0, 0, 0, 0, 0};
  val.situational[6 + 4] = std::numeric_limits<float>::infinity();  // row 2: sit_4
  val.label = {1, 0};
  val.soft_label = {1, 0};
  val.disagreement = {0, 0};
  val.keys = {{"video_0001", "track_1", 15}, {"video_0002", "track_7", 40}};
  data::FeatureSplit train = val;
  train.name = "train";
  ds.splits = {train, val};
  const std::string dir = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/infer_cli/features";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(data::save_feature_dataset(ds, dir).ok());
  const std::string out = dir + "/../out.csv";
  const std::string cmd = kInfer + " --model " + kGolden + "/bundle --input " + dir + " --split val --output " + out +
                          " 2>" + dir + "/../stderr.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto rows = lines(out);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].rfind("1,val/video_0001/track_1/15,ok,,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("2,val/video_0002/track_7/40,invalid_argument,row 2: sit_4 (situational[4]) is infinite,", 0),
            0u)
      << rows[2];
  // Row 1 equals the engine called directly.
  auto ws = Workspace::create(**model, 1);
  RawSample s{val.attention.data(), 4, val.positional.data(), 3, val.situational.data(), 6};
  PedestrianOutput o;
  ASSERT_EQ((*model)->infer(&s, 1, *ws, &o), ErrorCode::ok);
  char logit[32];
  std::snprintf(logit, sizeof(logit), "%.9g", static_cast<double>(o.logit));
  EXPECT_NE(rows[1].find(std::string(",ok,,") + logit + ","), std::string::npos) << rows[1] << " vs " << logit;

  // An unknown split is a usage error (exit 2).
  const std::string bad =
      kInfer + " --model " + kGolden + "/bundle --input " + dir + " --split nope --output " + out + " 2>/dev/null";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
}

TEST(InferCli, AHugeFiniteValueIsReportedOutOfRangeNamingTheFeature) {
  // Issue 23: pos_0 = 1e25 used to be written "ok" with NaN outputs.
  auto model = Model::load(kGolden + "/bundle");
  ASSERT_TRUE(model.ok());
  const std::string dir = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/infer_cli_range";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string csv = dir + "/in.csv";
  std::string text = "id,att_0,att_1,att_2,att_3,pos_0,pos_1,pos_2,sit_0,sit_1,sit_2,sit_3,sit_4,sit_5\n";
  text += "ped_a,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5\n";
  text += "ped_b,0.5,0.5,0.5,0.5,1e25,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5\n";
  ASSERT_TRUE(write_file_bytes(csv, text).ok());
  const std::string cmd = kInfer + " --model " + kGolden + "/bundle --input " + csv + " --output " + dir +
                          "/out.csv 2>" + dir + "/stderr.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0);

  // The message is the engine's, with the feature's name.
  std::vector<float> att(4, 0.5f), pos = {1e25f, 0.5f, 0.5f}, sit(6, 0.5f);
  RawSample s{att.data(), 4, pos.data(), 3, sit.data(), 6};
  auto ws = Workspace::create(**model, 1);
  PedestrianOutput o;
  ASSERT_EQ((*model)->infer(&s, 1, *ws, &o), ErrorCode::ok);
  ASSERT_EQ(o.error.problem, InputProblem::out_of_range);
  const std::string message = describe(o.error, (*model)->schema());
  ASSERT_EQ(message.rfind("pos_0 (positional[0]) = 1e+25 is out of range: |x - median| / iqr = ", 0), 0u) << message;

  const auto rows = lines(dir + "/out.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[1].rfind("1,ped_a,ok,,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2], "2,ped_b,invalid_argument,row 2: " + message + std::string(16 + 14, ',')) << rows[2];
  const auto err = lines(dir + "/stderr.txt");
  ASSERT_EQ(err.size(), 2u);
  EXPECT_EQ(err[0], "curbside-infer: " + csv + ": row 2: " + message);
  EXPECT_EQ(err[1].rfind("curbside-infer: 2 rows, 1 rejected", 0), 0u) << err[1];
}

}  // namespace
}  // namespace curbside
