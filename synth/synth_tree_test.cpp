#include "curbside/synth/synth_tree.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "curbside/eval/classification.hpp"
#include "curbside/synth/window_posterior.hpp"

namespace curbside::data::synth {
namespace {
namespace fs = std::filesystem;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(SplitSegments, DropsTheFirstFrameAfterAGapAndNamesTheRuns) {
  std::vector<int> frames;
  for (int f = 0; f < 20; ++f) frames.push_back(f);   // run 0: 20 frames
  for (int f = 25; f < 43; ++f) frames.push_back(f);  // run 1: 18 frames, 25 dropped -> 17
  for (int f = 50; f < 60; ++f) frames.push_back(f);  // too short
  const auto segs = split_segments(7, frames);
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_EQ(segs[0].name, "track_7-0");
  EXPECT_EQ(segs[0].frames.size(), 20u);
  EXPECT_EQ(segs[1].name, "track_7-1");
  EXPECT_EQ(segs[1].frames.front(), 26);
  EXPECT_EQ(segs[1].frames.size(), 17u);
}

TEST(SplitSegments, KeepsTheUnsplitNameForOneSurvivingRun) {
  std::vector<int> frames;
  for (int f = 0; f < 17; ++f) frames.push_back(f);
  frames.push_back(30);  // a lone frame after a gap: dropped
  const auto segs = split_segments(3, frames);
  ASSERT_EQ(segs.size(), 1u);
  EXPECT_EQ(segs[0].name, "track_3");
  EXPECT_TRUE(
      split_segments(3, std::vector<int>(frames.begin(), frames.begin() + 16)).empty());  // length 16 is not > 16
}

TEST(PlanVideos, PresetsAndCounts) {
  SynthConfig cfg;
  cfg.preset = "tiny";
  auto tiny = plan_videos(cfg);
  ASSERT_TRUE(tiny.ok());
  EXPECT_EQ(tiny->size(), 16u);
  cfg.preset = "psi2";
  cfg.shared_dir = CURBSIDE_SHARED_DIR;
  auto psi2 = plan_videos(cfg);
  ASSERT_TRUE(psi2.ok()) << psi2.status().to_string();
  EXPECT_EQ(psi2->size(), 193u);
  EXPECT_EQ(psi2->front().plan.name, "video_0001");
  int n_shifted = 0, n_val = 0;
  for (const auto& v : *psi2) {
    n_shifted += v.plan.shifted;
    n_val += v.split == "val";
    if (v.plan.shifted) {
      EXPECT_EQ(v.split, "test");
    }
  }
  EXPECT_EQ(n_val, 35);
  EXPECT_EQ(n_shifted, 10);
  cfg.preset = "nope";
  auto bad = plan_videos(cfg);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(bad.status().message().find("--preset"), std::string::npos);
  cfg.n_videos = 20;
  auto custom = plan_videos(cfg);
  ASSERT_TRUE(custom.ok());
  EXPECT_EQ(custom->size(), 20u);
}

// The videos of an n-video configuration with the given seed (nothing written).
Result<std::vector<SyntheticVideo>> sample(int n_videos, uint64_t seed, std::vector<PlannedVideo>* plan) {
  SynthConfig cfg;
  cfg.n_videos = n_videos;
  cfg.seed = seed;
  return sample_videos(cfg, plan);
}

// The ego's speed and decisions follow the ego-relevant track only, so for bystanders they add
// nothing to the posterior: withholding everything else, their AUC is the same with or without
// those sources, while the ego-relevant targets' AUC rises with each.
TEST(BayesAuc, EgoEvidenceSaysNothingAboutBystanders) {
  std::vector<PlannedVideo> plan;
  const auto videos = sample(120, 3, &plan);
  ASSERT_TRUE(videos.ok()) << videos.status().to_string();
  const EvidenceMask none{false, false, false, false, false}, speed{false, false, true, false, false},
      decisions{false, false, false, true, false};
  const double bystander_none = bayes_auc(*videos, plan, "train", none, TargetRole::bystander);
  EXPECT_EQ(bayes_auc(*videos, plan, "train", speed, TargetRole::bystander), bystander_none);
  EXPECT_EQ(bayes_auc(*videos, plan, "train", decisions, TargetRole::bystander), bystander_none);
  const double ego_none = bayes_auc(*videos, plan, "train", none, TargetRole::ego_relevant);
  EXPECT_GT(bayes_auc(*videos, plan, "train", speed, TargetRole::ego_relevant), ego_none + 0.03);
  EXPECT_GT(bayes_auc(*videos, plan, "train", decisions, TargetRole::ego_relevant), ego_none + 0.03);
  // Every target's windows: neither role's value.
  const double all = bayes_auc(*videos, plan, "train", speed);
  EXPECT_NE(all, bystander_none);
  EXPECT_NE(all, bayes_auc(*videos, plan, "train", speed, TargetRole::ego_relevant));
}

// Scoring every video as the normal family changes the shifted windows only: the reference a
// learner that has seen only normal scenes is measured against.
TEST(BayesScores, NormalFamilyPosteriorDiffersOnShiftedWindowsOnly) {
  std::vector<PlannedVideo> plan;
  const auto videos = sample(20, 5, &plan);
  ASSERT_TRUE(videos.ok()) << videos.status().to_string();
  const WindowScores own = bayes_scores(*videos, plan, "test", {}, PosteriorFamily::own);
  const WindowScores normal = bayes_scores(*videos, plan, "test", {}, PosteriorFamily::normal);
  ASSERT_EQ(own.label, normal.label);
  ASSERT_EQ(own.shifted, normal.shifted);
  int shifted = 0, changed = 0;
  for (size_t i = 0; i < own.label.size(); ++i) {
    if (!own.shifted[i]) {
      EXPECT_EQ(own.p_label[i], normal.p_label[i]) << "window " << i;
      continue;
    }
    ++shifted;
    changed += own.p_label[i] != normal.p_label[i];
  }
  ASSERT_GT(shifted, 100);
  EXPECT_GT(changed, shifted * 9 / 10);
  EXPECT_EQ(eval::auc_roc(own.p_label, own.label), bayes_auc(*videos, plan, "test", {}));
}

TEST(SegmentTruths, OneWindowPerLabelFrameOfEverySegment) {
  std::vector<PlannedVideo> plan;
  const auto videos = sample(8, 3, &plan);
  ASSERT_TRUE(videos.ok()) << videos.status().to_string();
  const FamilyParams params = FamilyParams::normal();
  size_t windows = 0;
  for (const auto& v : *videos) {
    const auto truths = segment_truths(params, v);
    size_t expected_segments = 0;
    for (const auto& t : v.tracks) expected_segments += split_segments(t.track_id, t.frames).size();
    ASSERT_EQ(truths.size(), expected_segments) << v.name;
    for (const auto& st : truths) {
      ASSERT_NE(st.track, nullptr);
      ASSERT_EQ(st.windows.size(), st.segment.frames.size() - 15) << st.segment.name;
      // Each window is the posterior of its own frames, the first and the last checked directly.
      for (size_t w : {size_t{0}, st.windows.size() - 1}) {
        const WindowTruth direct = window_truth(params, v, *st.track, st.segment.frames[w]);
        EXPECT_EQ(st.windows[w].p_label, direct.p_label) << st.segment.name << " window " << w;
        EXPECT_EQ(st.windows[w].label, direct.label);
      }
      windows += st.windows.size();
    }
  }
  EXPECT_EQ(windows, bayes_scores(*videos, plan, "train", {}).label.size() +
                         bayes_scores(*videos, plan, "val", {}).label.size() +
                         bayes_scores(*videos, plan, "test", {}).label.size());
}

TEST(WriteSyntheticTree, SameSeedGivesByteIdenticalTrees) {
  SynthConfig cfg;
  cfg.n_videos = 5;  // 3 train / 1 val / 1 test (shifted): every kind of file, kept small
  cfg.seed = 42;
  const fs::path a = temp_dir("synth_a"), b = temp_dir("synth_b"), c = temp_dir("synth_c");
  ASSERT_TRUE(write_synthetic_tree(cfg, a.string()).ok());
  ASSERT_TRUE(write_synthetic_tree(cfg, b.string()).ok());
  cfg.seed = 43;
  ASSERT_TRUE(write_synthetic_tree(cfg, c.string()).ok());
  int n_files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    EXPECT_EQ(read_all(e.path()), read_all(b / rel)) << rel;
    ++n_files;
  }
  EXPECT_EQ(n_files, 5 * 3 + 2);  // 3 files per video, the split, the sidecar
  EXPECT_NE(read_all(a / "synthetic_truth.json"), read_all(c / "synthetic_truth.json"));
}

TEST(WriteSyntheticTree, WritesThePsiLayoutAndSchema) {
  SynthConfig cfg;
  cfg.preset = "tiny";
  const fs::path root = temp_dir("synth_layout");
  auto s = write_synthetic_tree(cfg, root.string());
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  const fs::path ann = root / "PSI2.0_TrainVal" / "annotations";
  const auto split = nlohmann::json::parse(read_all(root / "PSI2.0_TrainVal" / "splits" / "PSI2_split.json"));
  EXPECT_EQ(split["train"].size(), 8u);
  const auto cv = nlohmann::json::parse(read_all(ann / "cv_annotation" / "video_0001" / "cv_annotation.json"));
  EXPECT_EQ(cv["video_name"], "video_0001");
  ASSERT_TRUE(cv["frames"].contains("frame_0"));
  const auto pi =
      nlohmann::json::parse(read_all(ann / "cognitive_annotation_key_frame" / "video_0001" / "pedestrian_intent.json"));
  const auto& peds = pi["pedestrians"];
  ASSERT_FALSE(peds.empty());
  const auto& track = peds.begin().value();
  const size_t n = track["observed_frames"].size();
  EXPECT_EQ(track["cv_annotations"]["bboxes"].size(), n);
  const std::string tid = peds.begin().key();
  int annotators = 0;
  for (const auto& [name, a] : track["cognitive_annotations"].items()) {
    EXPECT_EQ(name.rfind("nlp_vid_", 0), 0u);
    EXPECT_NE(name.find("_uid_"), std::string::npos);
    EXPECT_EQ(a["intent"].size(), n);
    EXPECT_EQ(a["description"].size(), n);
    EXPECT_EQ(a["key_frame"].size(), n);
    for (size_t i = 0; i < n; ++i) {
      const std::string intent = a["intent"][i];
      EXPECT_TRUE(intent.empty() || intent == "cross" || intent == "not_cross" || intent == "not_sure");
      EXPECT_EQ(intent.empty(), a["key_frame"][i] == 0);
    }
    ++annotators;
  }
  EXPECT_GE(annotators, 9);
  // The pedestrian appears in cv_annotation under pedestrian_<track id> with the same box.
  const int f = track["observed_frames"][3];
  const auto& obj = cv["frames"]["frame_" + std::to_string(f)]["cv_annotation"]["pedestrian_" + tid];
  EXPECT_EQ(obj["bbox"], track["cv_annotations"]["bboxes"][3]);
  const auto dd =
      nlohmann::json::parse(read_all(ann / "cognitive_annotation_key_frame" / "video_0001" / "driving_decision.json"));
  EXPECT_EQ(dd["frames"].size(), cv["frames"].size());
  // Sidecar: every sample has a probability in [0, 1]; shifted videos only in test.
  const auto truth = nlohmann::json::parse(read_all(root / "synthetic_truth.json"));
  EXPECT_EQ(truth["format"], kTruthFormat);
  int samples = 0;
  for (const auto& [vname, vt] : truth["videos"].items()) {
    if (vt["shifted"].get<bool>()) {
      EXPECT_EQ(vt["split"], "test");
    }
    for (const auto& [seg, frames] : vt["samples"].items()) {
      for (const auto& [fr, x] : frames.items()) {
        EXPECT_GE(x["p_label"].get<double>(), 0.0);
        EXPECT_LE(x["p_label"].get<double>(), 1.0);
        ++samples;
      }
    }
  }
  EXPECT_GT(samples, 1000);
}

// The sidecar names each video's bystander segments, and they are the far pedestrians: below
// 50 px at every frame, while every other target is never below it (docs/data.md).
TEST(WriteSyntheticTree, SidecarListsTheBystanderSegments) {
  SynthConfig cfg;
  cfg.preset = "tiny";
  const fs::path root = temp_dir("synth_roles");
  auto s = write_synthetic_tree(cfg, root.string());
  ASSERT_TRUE(s.ok()) << s.status().to_string();
  const auto truth = nlohmann::json::parse(read_all(root / "synthetic_truth.json"));
  int bystanders = 0, ego_relevant = 0;
  for (const auto& [vname, vt] : truth["videos"].items()) {
    ASSERT_TRUE(vt.contains("bystander_segments")) << vname;
    std::set<std::string> listed;
    for (const auto& seg : vt["bystander_segments"]) {
      EXPECT_TRUE(vt["samples"].contains(seg.get<std::string>())) << vname << " " << seg;
      listed.insert(seg.get<std::string>());
    }
    const auto pi =
        nlohmann::json::parse(read_all(root / "PSI2.0_TrainVal" / "annotations" / "cognitive_annotation_key_frame" /
                                       vname / "pedestrian_intent.json"));
    for (const auto& [seg, frames] : vt["samples"].items()) {
      const std::string track = seg.substr(0, seg.find('-'));
      ASSERT_TRUE(pi["pedestrians"].contains(track)) << vname << " " << seg;
      const bool bystander = listed.count(seg) > 0;
      (bystander ? bystanders : ego_relevant) += 1;
      for (const auto& box : pi["pedestrians"][track]["cv_annotations"]["bboxes"]) {
        const double h = box[3].get<double>() - box[1].get<double>();
        if (bystander) {
          EXPECT_LT(h, 50.0) << vname << " " << seg;
        } else {
          EXPECT_GE(h, 50.0) << vname << " " << seg;
        }
      }
    }
  }
  EXPECT_GT(bystanders, 0);
  EXPECT_GT(ego_relevant, 0);
}

}  // namespace
}  // namespace curbside::data::synth

namespace curbside::data::synth {
namespace {

int run_cli(const std::string& args) {
  const std::string cmd = std::string(CURBSIDE_BINARY_DIR) + "/bin/curbside-synth " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(SynthCli, BadArgumentsExitWithTwoAndUnwritableOutputWithOne) {
  EXPECT_EQ(run_cli("--help"), 0);
  EXPECT_EQ(run_cli(""), 2);                                            // --out missing
  EXPECT_EQ(run_cli("--out x --preset huge"), 2);                       // unknown preset
  EXPECT_EQ(run_cli("--out x --videos two"), 2);                        // not a number
  EXPECT_EQ(run_cli("--out x --seed"), 2);                              // missing value
  EXPECT_EQ(run_cli("--out /proc/curbside_synth_test --videos 3"), 1);  // cannot create the tree
  EXPECT_EQ(run_cli("--videos 5 --reference"), 0);                      // prints, writes nothing
}

}  // namespace
}  // namespace curbside::data::synth
