// The synthetic tree read back by the PSI reader gives exactly the sidecar's sample keys and
// labels: the reader's extension/segmentation and the generator agree.
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "curbside/data/description_cues.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/synth/description_text.hpp"
#include "curbside/synth/synth_tree.hpp"

namespace curbside::data::synth {
namespace {
namespace fs = std::filesystem;

TEST(SynthTreeReadByPsiReader, KeysAndLabelsMatchTheSidecar) {
  const fs::path root = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "synth_reader";
  fs::remove_all(root);
  SynthConfig cfg;
  cfg.preset = "tiny";
  cfg.seed = 3;
  ASSERT_TRUE(write_synthetic_tree(cfg, root.string()).ok());
  auto ds = read_psi_tree(root.string());
  ASSERT_TRUE(ds.ok()) << ds.status().to_string();
  EXPECT_TRUE(ds->skipped.empty());
  EXPECT_EQ(ds->videos.size(), 16u);

  std::ifstream in(root / "synthetic_truth.json");
  const auto truth = nlohmann::json::parse(in);
  std::map<std::tuple<std::string, std::string, std::string>, std::pair<int, double>> expected;
  for (const auto& [v, vt] : truth["videos"].items()) {
    for (const auto& [seg, frames] : vt["samples"].items()) {
      for (const auto& [f, x] : frames.items())
        expected[{v, seg, f}] = {x["label"].get<int>(), x["soft_label"].get<double>()};
    }
  }
  ASSERT_EQ(ds->windows.size(), expected.size());
  for (const auto& w : ds->windows) {
    const auto& video = ds->videos[static_cast<size_t>(w.video)];
    const auto& seg = video.segments[static_cast<size_t>(w.segment)];
    auto it = expected.find({video.name, seg.name, std::to_string(w.label_frame)});
    ASSERT_NE(it, expected.end()) << video.name << " " << seg.name << " " << w.label_frame;
    EXPECT_EQ(w.label, it->second.first);
    EXPECT_NEAR(w.soft_label, it->second.second, 1e-6);
  }
  // Missing speed is read as missing, present speed as a number.
  int with_speed = 0;
  for (const auto& v : ds->videos) with_speed += v.frames[0].speed_kmh.has_value();
  EXPECT_GT(with_speed, 8);
}

// The attention stream's cue detector reads the generator's (common) wording as intended:
// every stated phrase is detected as stated and every negated phrase as negated.
TEST(SynthWordingAndCueDetector, AgreeOnEveryPhrase) {
  const std::pair<Cue, DescriptionCue> map[] = {{Cue::gaze, kCueGaze},
                                                {Cue::head_turn, kCueHeadTurn},
                                                {Cue::hesitation, kCueHesitation},
                                                {Cue::step_back, kCueSteppingBack},
                                                {Cue::commitment, kCueCommitment},
                                                {Cue::distraction, kCueDistraction},
                                                {Cue::gesture, kCueGesture},
                                                {Cue::letting_pass, kCueLettingPass},
                                                {Cue::ego_slowing, kCueEgoSlowing},
                                                {Cue::crosswalk, kCueCrosswalk}};
  int checked = 0;
  for (const auto& [cue, detected] : map) {
    for (int value = 1; value <= 2; ++value) {
      for (const std::string& phrase : cue_phrases(cue, value, false)) {
        // A '#' phrase is a clause of its own (description_text.cpp), the others follow a subject.
        const CueFlags f = detect_cues(phrase[0] == '#' ? phrase.substr(1) : "The pedestrian " + phrase + ".");
        if (value == 1) {
          EXPECT_EQ(f.stated[static_cast<size_t>(detected)], 1) << phrase;
          EXPECT_EQ(f.negated[static_cast<size_t>(detected)], 0) << phrase;
        } else {
          EXPECT_EQ(f.negated[static_cast<size_t>(detected)], 1) << phrase;
          EXPECT_EQ(f.stated[static_cast<size_t>(detected)], 0) << phrase;
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 40);
}

}  // namespace
}  // namespace curbside::data::synth
