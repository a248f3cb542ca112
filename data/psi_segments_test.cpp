#include "curbside/data/psi_segments.hpp"

#include <gtest/gtest.h>

namespace curbside::data {
namespace {

using Runs = std::vector<std::pair<size_t, size_t>>;

TEST(SplitRuns, NoGapIsOneRun) { EXPECT_EQ(split_runs({4, 5, 6}), (Runs{{0, 3}})); }

TEST(SplitRuns, TheFrameAfterEachGapIsDropped) {
  // 0 1 2 | 5 6 7 | 9: runs [0,3), then 5 (index 3) dropped -> [4,6), then 9 dropped -> empty.
  EXPECT_EQ(split_runs({0, 1, 2, 5, 6, 7, 9}), (Runs{{0, 3}, {4, 6}, {7, 7}}));
}

TEST(WindowStride, MatchesPrepareData) {
  EXPECT_EQ(window_stride(0.9), 1);  // int(1.4999999999999996) = 1
  EXPECT_EQ(window_stride(1.0), 1);  // 0 clamped to 1
  EXPECT_EQ(window_stride(0.5), 7);  // int(7.5)
}

RawPedestrian straight_track(int first, int n) {
  RawPedestrian p;
  p.track = "track_8";
  RawAnnotator a;
  a.id = "u";
  for (int i = 0; i < n; ++i) {
    p.observed_frames.push_back(first + i);
    p.bboxes.push_back(Box{});
    p.center_x.push_back(0);
    a.intent.emplace_back(i < 10 ? Intent::not_cross : Intent::cross);
    a.description.push_back(kNoText);
    a.key_frame.push_back(0);
  }
  p.annotators = {a};
  return p;
}

TEST(BuildSegments, SeventeenFramesGiveTwoWindowsLabelledAtFirstPlusFifteen) {
  auto segs = build_segments(straight_track(40, 17), "x");
  ASSERT_TRUE(segs.ok());
  ASSERT_EQ(segs->size(), 1u);
  EXPECT_EQ((*segs)[0].name, "track_8");
  EXPECT_EQ((*segs)[0].track_id, 8);
  PsiVideo v;
  v.segments = *segs;
  const auto w = build_windows(v, 0, 1);
  ASSERT_EQ(w.size(), 2u);          // 17 - 15
  EXPECT_EQ(w[0].label_frame, 55);  // 40 + 15
  EXPECT_EQ(w[1].label_frame, 56);  // the last frame
  EXPECT_EQ(w[0].label, 1);         // position 15 >= 10: cross
}

TEST(BuildSegments, SixteenFramesAreTooShort) {
  auto segs = build_segments(straight_track(40, 16), "x");
  ASSERT_TRUE(segs.ok());
  EXPECT_TRUE(segs->empty());
}

TEST(BuildSegments, StrideSkipsStarts) {
  auto segs = build_segments(straight_track(0, 30), "x");
  ASSERT_TRUE(segs.ok());
  PsiVideo v;
  v.segments = *segs;
  const auto w = build_windows(v, 0, 7);  // starts 0, 7, 14 (14 + 16 = 30 <= 30)
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[2].start, 14);
  EXPECT_EQ(w[2].label_frame, 29);
}

TEST(BuildSegments, DescendingFramesAreRejected) {
  RawPedestrian p = straight_track(0, 20);
  p.observed_frames[5] = 2;
  auto segs = build_segments(p, "f.json: pedestrians.track_8");
  ASSERT_FALSE(segs.ok());
  EXPECT_EQ(segs.status().message(), "f.json: pedestrians.track_8.observed_frames[5]: frame 2 does not follow 4");
}

}  // namespace
}  // namespace curbside::data
