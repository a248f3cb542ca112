#include "curbside/data/dataset_report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "curbside/data/progress_bar.hpp"

namespace curbside::data {
namespace {

FeatureDataset two_feature_dataset() {
  auto schema = FeatureSchema::create(
      "t",
      {{"a", Stream::attention, "1", ""}, {"p", Stream::positional, "px", ""}, {"s", Stream::situational, "1", ""}},
      {{Stream::attention, 0, Stream::positional, 0}});
  EXPECT_TRUE(schema.ok());
  FeatureDataset ds;
  ds.schema = *schema;
  FeatureSplit s;
  s.name = "train";
  s.n = 4;
  s.attention = {0, 1, 2, 5};
  s.positional = {-1, -1, 3, 3};
  s.situational = {0, 0, 0, 0};
  s.label = {1, 1, 0, 1};
  s.soft_label = {1, 0.75f, 0.25f, 0.5f};
  s.disagreement = {0, 0.25f, 0.25f, 1};
  s.shifted = {0, 0, 1, 1};
  s.keys.resize(4);
  ds.splits = {s};
  return ds;
}

TEST(SplitStats, HandComputedMomentsAndBalance) {
  const FeatureDataset ds = two_feature_dataset();
  const SplitStats s = compute_split_stats(ds.schema, ds.splits[0]);
  EXPECT_EQ(s.positives, 3);
  EXPECT_EQ(s.shifted, 2);
  EXPECT_DOUBLE_EQ(s.soft_label_mean, (1 + 0.75 + 0.25 + 0.5) / 4);  // 0.625
  EXPECT_DOUBLE_EQ(s.disagreement_mean, 1.5 / 4);
  ASSERT_EQ(s.features.size(), 3u);
  // a = 0, 1, 2, 5: mean 2, population variance (4 + 1 + 0 + 9) / 4 = 3.5.
  EXPECT_DOUBLE_EQ(s.features[0].mean, 2.0);
  EXPECT_NEAR(s.features[0].stddev, std::sqrt(3.5), 1e-12);
  EXPECT_DOUBLE_EQ(s.features[0].zero_fraction, 0.25);
  EXPECT_DOUBLE_EQ(s.features[0].max, 5.0);
  // p = -1, -1, 3, 3: mean 1, std 2.
  EXPECT_DOUBLE_EQ(s.features[1].mean, 1.0);
  EXPECT_DOUBLE_EQ(s.features[1].stddev, 2.0);
  EXPECT_DOUBLE_EQ(s.features[1].min, -1.0);
}

TEST(SplitStats, NonFiniteValuesAreCountedNotAveraged) {
  FeatureDataset ds = two_feature_dataset();
  ds.splits[0].attention[3] = std::numeric_limits<float>::quiet_NaN();
  const SplitStats s = compute_split_stats(ds.schema, ds.splits[0]);
  EXPECT_EQ(s.features[0].non_finite, 1);
  EXPECT_DOUBLE_EQ(s.features[0].mean, 1.0);  // (0 + 1 + 2) / 3
}

TEST(DatasetReport, NamesSplitCountsAndBalance) {
  const std::string r = format_dataset_report(two_feature_dataset());
  EXPECT_NE(r.find("split train: 4 samples, 3 cross (75.0 %), 1 not cross"), std::string::npos) << r;
  EXPECT_NE(r.find("shifted 2"), std::string::npos) << r;
}

std::string capture(bool tty, size_t total, const std::vector<size_t>& steps) {
  std::FILE* f = std::tmpfile();
  {
    ProgressBar bar("reading", total, f, tty ? 1 : 0);
    for (size_t s : steps) bar.update(s, "v");
  }
  std::rewind(f);
  std::string out;
  for (int c; (c = std::fgetc(f)) != EOF;) out += static_cast<char>(c);
  std::fclose(f);
  return out;
}

TEST(ProgressBar, NonTerminalPrintsOneLinePerDecile) {
  std::vector<size_t> steps;
  for (size_t i = 1; i <= 100; ++i) steps.push_back(i);
  const std::string out = capture(false, 100, steps);
  size_t lines = 0;
  for (char c : out) lines += c == '\n' ? 1 : 0;
  EXPECT_EQ(lines, 11u);  // the first update (1 %), then 10 %, 20 %, … 100 %
  EXPECT_EQ(out.find('\r'), std::string::npos);
  EXPECT_NE(out.find("reading: 100/100 (100%)"), std::string::npos) << out;
}

TEST(ProgressBar, TerminalRedrawsOneLine) {
  const std::string out = capture(true, 4, {1, 2, 3, 4});
  EXPECT_NE(out.find('\r'), std::string::npos);
  EXPECT_NE(out.find("[##############################] 4/4"), std::string::npos) << out;
  EXPECT_EQ(out.back(), '\n');
}

}  // namespace
}  // namespace curbside::data
