// The tiny synthetic tree streamed as a 10 Hz vehicle sends it: every 3rd frame of each video
// (frame_index 0, 3, 6, ...), the grid frames between resampled by the StreamingExtractor. Its
// pedestrians get windows (every offline window whose newest frame is observed and lies 17 or
// more frames into its segment), jittered stamps change nothing, and at 30 Hz the windows are
// the offline ones (streaming_parity_test.cpp checks that bit for bit on every window).
#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <system_error>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/data/streaming_extractor.hpp"
#include "curbside/synth/synth_tree.hpp"
#include "tests/streaming/psi_video_stream.hpp"

namespace curbside::data {
namespace {

// The parity test's tree (same directory, written once, renamed into place).
std::string tiny_tree() {
  const std::string d = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/streaming_tiny_7_tree";
  if (!std::filesystem::exists(d)) {
    const std::string mine = d + ".part." + std::to_string(::getpid());
    synth::SynthConfig cfg;
    cfg.preset = "tiny";
    cfg.seed = 7;
    cfg.shared_dir = CURBSIDE_SHARED_DIR;
    auto s = synth::write_synthetic_tree(cfg, mine);
    EXPECT_TRUE(s.ok()) << s.status().to_string();
    std::error_code ec;
    std::filesystem::rename(mine, d, ec);
    std::filesystem::remove_all(mine, ec);
  }
  return d;
}

using Key = std::tuple<size_t, int32_t, int64_t>;  // video, track, newest frame

// Every window of every video at one frame in `step`, stamps moved by jitter_ns(f): key -> values.
template <typename Jitter>
std::map<Key, std::vector<float>> stream_tree(const PsiDataset& ds, const FeatureExtractor& fx, int step,
                                              Jitter jitter_ns) {
  std::map<Key, std::vector<float>> windows;
  StreamingBatch out(fx.schema());
  const int na = fx.schema().dim(Stream::attention), np = fx.schema().dim(Stream::positional),
            ns = fx.schema().dim(Stream::situational);
  for (size_t v = 0; v < ds.videos.size(); ++v) {
    auto sx = StreamingExtractor::create(fx, {});
    EXPECT_TRUE(sx.ok());
    testing::PsiVideoStream stream(ds.videos[v]);
    for (int f = 0; f < stream.num_frames(); f += step) {
      ObservationFrame frame = stream.frame(f);
      frame.stamp_ns += jitter_ns(f);
      const Status s = sx->push(frame, out);
      EXPECT_TRUE(s.ok()) << ds.videos[v].name << " frame " << f << ": " << s.to_string();
      for (int i = 0; i < out.size(); ++i) {
        std::vector<float> x(out.attention(i), out.attention(i) + na);
        x.insert(x.end(), out.positional(i), out.positional(i) + np);
        x.insert(x.end(), out.situational(i), out.situational(i) + ns);
        for (float value : x) EXPECT_TRUE(std::isfinite(value));
        windows[{v, out.window(i).track_id, out.window(i).frame_index}] = std::move(x);
      }
    }
  }
  return windows;
}

int64_t no_jitter(int) { return 0; }

TEST(StreamingRate, A10HzStreamOfASyntheticTreeGetsWindowsForItsPedestriansAndJitterChangesNothing) {
  ReaderOptions ro;
  ro.threads = 2;
  auto ds = read_psi_tree(tiny_tree(), ro);
  ASSERT_TRUE(ds.ok()) << ds.status().to_string();
  auto fx = FeatureExtractor::fit(*ds, Split::train, {});
  ASSERT_TRUE(fx.ok()) << fx.status().to_string();

  const auto at_10hz = stream_tree(*ds, *fx, 3, no_jitter);
  // Offline windows whose newest frame e is observed (e % 3 == 0) and at least 17 frames into
  // the segment: the 10 Hz track starts at most 3 frames later (its first observation, or the
  // frame after it when that one follows a gap), so each of them must be produced.
  size_t expected = 0, produced = 0;
  std::set<std::pair<size_t, int32_t>> pedestrians;
  for (const SampleWindow& sw : ds->windows) {
    const PedestrianSegment& seg = ds->videos[sw.video].segments[sw.segment];
    const int64_t e = sw.label_frame - 1;
    if (e % 3 != 0 || e - seg.frame_ids.front() < 17) continue;
    ++expected;
    pedestrians.insert({static_cast<size_t>(sw.video), seg.track_id});
    produced += at_10hz.count({static_cast<size_t>(sw.video), seg.track_id, e});
  }
  EXPECT_GT(expected, 300u);
  EXPECT_EQ(produced, expected);
  EXPECT_GT(pedestrians.size(), 20u);

  // Capture stamps jittered by up to +-15 ms: frame_index places the observation, not the stamp.
  const auto jittered = stream_tree(*ds, *fx, 3, [](int f) { return ((f * 7919) % 31 - 15) * int64_t{1'000'000}; });
  EXPECT_EQ(jittered, at_10hz);
  std::printf("tiny at 10 Hz: %zu windows, %zu of %zu offline windows 17+ frames into their segment, %zu pedestrians\n",
              at_10hz.size(), produced, expected, pedestrians.size());
}

}  // namespace
}  // namespace curbside::data
