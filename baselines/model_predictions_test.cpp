#include "curbside/baselines/model_predictions.hpp"

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace curbside::baselines {
namespace {

std::string write_csv(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

data::FeatureSplit two_windows(const std::string& name) {
  data::FeatureSplit s;
  s.name = name;
  s.n = 2;
  s.keys = {{"video_0001", "track_3", 20}, {"video_0002", "track_1", 17}};
  return s;
}

TEST(ModelPredictions, RowsAreMatchedToTheSplitsWindowsByVideoTrackAndFrame) {
  // Another split's rows and a different order: matched by window, whatever the split prefix.
  const std::string csv = write_csv("ok.csv",
                                    "row,id,status,error,p_cal\n"
                                    "1,test/video_0002/track_1/17,ok,,0.25\n"
                                    "2,train/video_0009/track_1/17,ok,,0.99\n"
                                    "3,test/video_0001/track_3/20,ok,,0.75\n");
  auto m = read_model_predictions(csv, two_windows("holdout"));
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  EXPECT_EQ(m->p_cal, (std::vector<double>{0.75, 0.25}));
  EXPECT_EQ(m->rejected, 0);
}

TEST(ModelPredictions, ARowTheEngineRefusedIsScoredOneHalfAndCounted) {
  const std::string csv = write_csv("refused.csv",
                                    "row,id,status,error,p_cal\n"
                                    "1,test/video_0001/track_3/20,invalid_argument,attention[2]: NaN,\n"
                                    "2,test/video_0002/track_1/17,ok,,0.1\n");
  auto m = read_model_predictions(csv, two_windows("test"));
  ASSERT_TRUE(m.ok()) << m.status().to_string();
  EXPECT_EQ(m->p_cal, (std::vector<double>{0.5, 0.1}));
  EXPECT_EQ(m->rejected, 1);
}

TEST(ModelPredictions, AMissingWindowAMissingColumnAndABadNumberAreNamed) {
  const std::string missing =
      write_csv("missing.csv", "row,id,status,error,p_cal\n1,test/video_0001/track_3/20,ok,,0.5\n");
  auto a = read_model_predictions(missing, two_windows("test"));
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), ErrorCode::not_found);
  EXPECT_NE(a.status().message().find("no row for test window video_0002/track_1/17"), std::string::npos)
      << a.status().message();

  const std::string no_p = write_csv("no_p.csv", "row,id,status\n1,test/video_0001/track_3/20,ok\n");
  auto b = read_model_predictions(no_p, two_windows("test"));
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("no column 'p_cal'"), std::string::npos) << b.status().message();

  const std::string bad = write_csv("bad.csv", "row,id,status,error,p_cal\n1,test/video_0001/track_3/20,ok,,1.5\n");
  auto c = read_model_predictions(bad, two_windows("test"));
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(c.status().message().find("line 2: p_cal: '1.5' is not a number in [0, 1]"), std::string::npos)
      << c.status().message();

  auto d = read_model_predictions(::testing::TempDir() + "/nothing_here.csv", two_windows("test"));
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), ErrorCode::not_found);
}

}  // namespace
}  // namespace curbside::baselines
