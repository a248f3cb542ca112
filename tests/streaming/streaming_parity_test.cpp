// Every window of a synthetic PSI tree, featurised by FeatureExtractor from the tree and by
// StreamingExtractor from the video replayed frame by frame, has exactly the same attention,
// positional and situational values (bit for bit: both run FeatureExtractor's one arithmetic
// on the same inputs). The streaming side also emits windows the tree has none of (a
// segment's last frame has no label frame; runs of 15 or 16 frames and pedestrians nobody
// annotated are no segment offline): those are counted, not compared.
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <system_error>
#include <tuple>

#include <gtest/gtest.h>

#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/data/streaming_extractor.hpp"
#include "curbside/synth/synth_tree.hpp"
#include "tests/streaming/psi_video_stream.hpp"

namespace curbside::data {
namespace {

// Written once under the build tree; a process writes into a directory of its own and renames
// it into place, so no process reads a half-written tree.
std::string tree(const std::string& preset, uint64_t seed) {
  std::string d =
      std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/streaming_" + preset + "_" + std::to_string(seed) + "_tree";
  if (!std::filesystem::exists(d)) {
    const std::string mine = d + ".part." + std::to_string(::getpid());
    synth::SynthConfig cfg;
    cfg.preset = preset;
    cfg.seed = seed;
    cfg.shared_dir = CURBSIDE_SHARED_DIR;
    auto s = synth::write_synthetic_tree(cfg, mine);
    EXPECT_TRUE(s.ok()) << s.status().to_string();
    std::error_code ec;
    std::filesystem::rename(mine, d, ec);  // fails if another process got there first: use theirs
    std::filesystem::remove_all(mine, ec);
  }
  return d;
}

struct Counts {
  size_t offline = 0, matched = 0, extra = 0, values = 0;
};

void expect_streaming_equals_offline(const std::string& preset, uint64_t seed, Counts& n) {
  ReaderOptions ro;
  ro.threads = 2;
  auto ds = read_psi_tree(tree(preset, seed), ro);
  ASSERT_TRUE(ds.ok()) << ds.status().to_string();
  auto fx = FeatureExtractor::fit(*ds, Split::train, {});
  ASSERT_TRUE(fx.ok()) << fx.status().to_string();
  const int na = fx->schema().dim(Stream::attention), np = fx->schema().dim(Stream::positional),
            ns = fx->schema().dim(Stream::situational);
  std::vector<float> att(static_cast<size_t>(na)), pos(static_cast<size_t>(np)), sit(static_cast<size_t>(ns));
  n.offline = ds->windows.size();
  // (video, track id, newest observed frame) -> offline window.
  std::map<std::tuple<int, int, int>, size_t> offline;
  for (size_t w = 0; w < ds->windows.size(); ++w) {
    const SampleWindow& sw = ds->windows[w];
    const PedestrianSegment& seg = ds->videos[static_cast<size_t>(sw.video)].segments[static_cast<size_t>(sw.segment)];
    offline[{sw.video, seg.track_id, sw.label_frame - 1}] = w;
  }
  StreamingBatch out(fx->schema());
  for (size_t v = 0; v < ds->videos.size(); ++v) {
    const PsiVideo& video = ds->videos[v];
    const FeatureExtractor::VideoCache cache = fx->prepare(video);
    auto sx = StreamingExtractor::create(*fx, {});
    ASSERT_TRUE(sx.ok()) << sx.status().to_string();
    testing::PsiVideoStream stream(video);
    for (int f = 0; f < stream.num_frames(); ++f) {
      const Status s = sx->push(stream.frame(f), out);
      ASSERT_TRUE(s.ok()) << video.name << " frame " << f << ": " << s.to_string();
      for (int i = 0; i < out.size(); ++i) {
        const StreamingWindow& sw = out.window(i);
        auto it = offline.find({static_cast<int>(v), sw.track_id, static_cast<int>(sw.frame_index)});
        if (it == offline.end()) {
          ++n.extra;
          continue;
        }
        fx->extract(WindowView(*ds, ds->windows[it->second]), cache, att.data(), pos.data(), sit.data());
        const std::string where = video.name + " track " + std::to_string(sw.track_id) + " frame " + std::to_string(f);
        ASSERT_EQ(std::memcmp(out.attention(i), att.data(), att.size() * sizeof(float)), 0) << where << " attention";
        ASSERT_EQ(std::memcmp(out.positional(i), pos.data(), pos.size() * sizeof(float)), 0) << where << " positional";
        ASSERT_EQ(std::memcmp(out.situational(i), sit.data(), sit.size() * sizeof(float)), 0)
            << where << " situational";
        ++n.matched;
        n.values += att.size() + pos.size() + sit.size();
        offline.erase(it);
      }
    }
  }
  EXPECT_TRUE(offline.empty()) << offline.size() << " offline windows the stream never produced";
  EXPECT_EQ(n.matched, n.offline);
}

TEST(StreamingParity, EveryWindowOfTheTinyTreeIsBitIdentical) {
  Counts n;
  expect_streaming_equals_offline("tiny", 7, n);
  EXPECT_GT(n.matched, 1000u);
  std::printf("tiny: %zu offline windows, %zu matched bit for bit (%zu values), %zu streaming-only\n", n.offline,
              n.matched, n.values, n.extra);
}

TEST(StreamingParity, EveryWindowOfThePsi2TreeIsBitIdentical) {
  Counts n;
  expect_streaming_equals_offline("psi2", 1, n);
  EXPECT_GT(n.matched, 80000u);
  std::printf("psi2: %zu offline windows, %zu matched bit for bit (%zu values), %zu streaming-only\n", n.offline,
              n.matched, n.values, n.extra);
}

}  // namespace
}  // namespace curbside::data
