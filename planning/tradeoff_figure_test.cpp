#include "curbside/planning/tradeoff_figure.hpp"

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace curbside::planning {
namespace {

CurvePoint point(double fy, double recall, double delay) {
  CurvePoint p;
  p.measures.false_yield = fy;
  p.measures.recall = recall;
  p.measures.mean_delay_s = delay;
  return p;
}

TEST(TradeoffFigure, WritesAPngWithEachPolicysColour) {
  const std::string path = (std::filesystem::temp_directory_path() / "planning_tradeoff_figure_test.png").string();
  std::vector<FigureSeries> s = {
      {"pure red", {255, 0, 0}, {point(0, 0, 2), point(0.5, 0.8, 1), point(1, 1, 0)}, point(0.1, 0.4, 1.5)},
      {"pure blue", {0, 0, 255}, {point(0, 0, 3), point(1, 1, 0)}, point(0.1, 0.1, 2.7)}};
  ASSERT_TRUE(write_tradeoff_figure(s, {"test figure", 0.1}, path).ok());
  const cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, kTradeoffFigureWidth);
  EXPECT_EQ(img.rows, kTradeoffFigureHeight);
  int red = 0, blue = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);  // BGR
      if (p[2] > 200 && p[1] < 60 && p[0] < 60) ++red;
      if (p[0] > 200 && p[1] < 60 && p[2] < 60) ++blue;
    }
  }
  EXPECT_GT(red, 200);
  EXPECT_GT(blue, 200);
  std::remove(path.c_str());
}

TEST(TradeoffFigure, AnUnwritablePathIsUnavailableNamingIt) {
  const Status st = write_tradeoff_figure({}, {"x", 0.1}, "/nonexistent-dir/sub/fig.png");
  EXPECT_EQ(st.code(), ErrorCode::unavailable);
  EXPECT_NE(st.message().find("/nonexistent-dir/sub/fig.png"), std::string::npos) << st.message();
}

}  // namespace
}  // namespace curbside::planning
