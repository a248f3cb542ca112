#include "curbside/synth/synth_tree.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "curbside/eval/classification.hpp"
#include "curbside/synth/rng.hpp"
#include "curbside/synth/window_posterior.hpp"

namespace curbside::data::synth {
namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

namespace {

const char* kIntentNames[3] = {"cross", "not_sure", "not_cross"};
const char* kSpeedNames[3] = {"maintainSpeed", "decreaseSpeed", "increaseSpeed"};
const char* kDirectionNames[3] = {"goStraight", "turnLeft", "turnRight"};

std::string video_name(int i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "video_%04d", i);
  return buf;
}

std::string fixed2(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", x);
  return buf;
}

ojson box_json(const std::array<double, 4>& b) { return ojson::array({b[0], b[1], b[2], b[3]}); }

Status write_json(const fs::path& path, const ojson& j) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) return internal_error(path.string() + ": cannot create directory: " + ec.message());
  std::ofstream out(path, std::ios::binary);
  if (!out) return internal_error(path.string() + ": cannot open for writing");
  out << j.dump();
  out << '\n';
  if (!out) return internal_error(path.string() + ": write failed");
  return Status();
}

ojson cv_annotation_json(const SyntheticVideo& v) {
  ojson frames = ojson::object();
  const int lat0 = 39600000 + static_cast<int>(derive_seed(7, v.name, 0) % 200000);
  const int lon0 = 86150000 + static_cast<int>(derive_seed(8, v.name, 0) % 20000);
  for (int f = 0; f < v.n_frames; ++f) {
    ojson fr = ojson::object();
    if (!v.speed_missing) {
      fr["speed(km/hr)"] = fixed2(v.speed_kmh[static_cast<size_t>(f)]);
      char lat[32], lon[32], tm[16];
      std::snprintf(lat, sizeof lat, "N%.6f", (lat0 + f * 3) * 1e-6);
      std::snprintf(lon, sizeof lon, "W%.6f", (lon0 + f) * 1e-6);
      const int sec = 16 * 3600 + 57 * 60 + f / 30;
      std::snprintf(tm, sizeof tm, "%02d:%02d:%02d", sec / 3600, (sec / 60) % 60, sec % 60);
      fr["gps"] = ojson::array({lat, lon});
      fr["time"] = tm;
    }
    ojson objs = ojson::object();
    for (const auto& t : v.tracks) {
      auto it = std::lower_bound(t.frames.begin(), t.frames.end(), f);
      if (it == t.frames.end() || *it != f) continue;
      const std::string tid = "track_" + std::to_string(t.track_id);
      objs["pedestrian_" + tid] = ojson{{"object_type", "pedestrian"},
                                        {"track_id", tid},
                                        {"bbox", box_json(t.boxes[static_cast<size_t>(it - t.frames.begin())])},
                                        {"observed_frames", t.frames}};
    }
    for (const auto& o : v.others) {
      const int k = f - o.first_frame;
      if (k < 0 || k >= static_cast<int>(o.boxes.size())) continue;
      const std::string tid = "track_" + std::to_string(o.track_id);
      std::vector<int> obs(o.boxes.size());
      for (size_t i = 0; i < obs.size(); ++i) obs[i] = o.first_frame + static_cast<int>(i);
      objs[o.type + "_" + tid] = ojson{{"object_type", o.type},
                                       {"track_id", tid},
                                       {"bbox", box_json(o.boxes[static_cast<size_t>(k)])},
                                       {"observed_frames", obs}};
    }
    fr["cv_annotation"] = std::move(objs);
    frames["frame_" + std::to_string(f)] = std::move(fr);
  }
  return ojson{{"video_name", v.name}, {"frames", std::move(frames)}};
}

ojson pedestrian_intent_json(const SyntheticVideo& v) {
  ojson peds = ojson::object();
  for (const auto& t : v.tracks) {
    ojson bboxes = ojson::array();
    for (const auto& b : t.boxes) bboxes.push_back(box_json(b));
    ojson cog = ojson::object();
    for (size_t a = 0; a < v.annotators.size(); ++a) {
      ojson intent = ojson::array(), desc = ojson::array(), key = ojson::array(), promts = ojson::array(),
            sel = ojson::array();
      for (int f : t.frames) {
        const bool is_key = (f - t.start_frame) % kPhaseFrames == 0 && t.phase_of(f) >= t.first_annotated;
        if (is_key) {
          const int j = t.phase_of(f);
          intent.push_back(kIntentNames[t.votes[static_cast<size_t>(j)][a]]);
          desc.push_back(t.desc[static_cast<size_t>(j)][a].text);
          key.push_back(1);
          promts.push_back(ojson{
              {"pedestrian", ""}, {"goalRelated", ""}, {"roadUsersRelated", ""}, {"roadFactors", ""}, {"norms", ""}});
          sel.push_back(ojson::object());
        } else {
          intent.push_back("");
          desc.push_back("");
          key.push_back(0);
          promts.push_back("");
          sel.push_back("");
        }
      }
      cog[v.annotators[a]] = ojson{{"intent", std::move(intent)},
                                   {"description", std::move(desc)},
                                   {"key_frame", std::move(key)},
                                   {"promts", std::move(promts)},
                                   {"selectedTextBbox", std::move(sel)}};
    }
    peds["track_" + std::to_string(t.track_id)] = ojson{{"observed_frames", t.frames},
                                                        {"cv_annotations", ojson{{"bboxes", std::move(bboxes)}}},
                                                        {"cognitive_annotations", std::move(cog)}};
  }
  return ojson{{"video_name", v.name}, {"pedestrians", std::move(peds)}};
}

ojson driving_decision_json(const SyntheticVideo& v) {
  ojson frames = ojson::object();
  for (int f = 0; f < v.n_frames; ++f) {
    const size_t g = static_cast<size_t>(f / kPhaseFrames);
    ojson cog = ojson::object();
    for (size_t d = 0; d < v.drivers.size(); ++d) {
      cog[v.drivers[d]] = ojson{{"driving_decision_speed", kSpeedNames[v.decision_speed[d][g]]},
                                {"driving_decision_direction", kDirectionNames[v.decision_direction[d][g]]},
                                {"explanation", v.decision_explanation[d][g]},
                                {"key_frame", 1}};
    }
    frames["frame_" + std::to_string(f)] = ojson{{"cognitive_annotation", std::move(cog)}};
  }
  return ojson{{"video_name", v.name}, {"frames", std::move(frames)}};
}

}  // namespace

std::vector<Segment> split_segments(int track_id, const std::vector<int>& observed) {
  constexpr size_t kMinLength = 16;  // runs must be strictly longer (FORMAT.md §6.1 step 3)
  std::vector<std::vector<int>> runs;
  for (size_t i = 0; i < observed.size(); ++i) {
    if (i == 0 || observed[i] != observed[i - 1] + 1) {
      runs.emplace_back();
      // The first frame after a gap is dropped (the baseline restarts the run empty).
      if (i != 0) continue;
    }
    runs.back().push_back(observed[i]);
  }
  std::vector<std::vector<int>> kept;
  for (auto& r : runs) {
    if (r.size() > kMinLength) kept.push_back(std::move(r));
  }
  std::vector<Segment> out;
  const std::string base = "track_" + std::to_string(track_id);
  for (size_t k = 0; k < kept.size(); ++k) {
    out.push_back({kept.size() == 1 ? base : base + "-" + std::to_string(k), std::move(kept[k])});
  }
  return out;
}

Result<std::vector<PlannedVideo>> plan_videos(const SynthConfig& cfg) {
  std::vector<std::string> train, val, test;
  if (cfg.n_videos > 0) {
    const int n = cfg.n_videos;
    if (n < 3) return invalid_argument("--videos: need at least 3 videos (one per split), got " + std::to_string(n));
    int n_train = std::max(1, static_cast<int>(std::lround(n * 108.0 / 193.0)));
    int n_val = std::max(1, static_cast<int>(std::lround(n * 35.0 / 193.0)));
    if (n_train + n_val >= n) n_train = n - n_val - 1;
    for (int i = 1; i <= n; ++i) (i <= n_train ? train : (i <= n_train + n_val ? val : test)).push_back(video_name(i));
  } else if (cfg.preset == "tiny") {
    for (int i = 1; i <= 16; ++i) (i <= 8 ? train : (i <= 12 ? val : test)).push_back(video_name(i));
  } else if (cfg.preset == "psi2") {
    const fs::path split = fs::path(cfg.shared_dir) / "psi" / "data" / "PSI2_split.json";
    std::ifstream in(split);
    if (!in) return not_found(split.string() + ": cannot open (psi2 uses the official video names)");
    nlohmann::json j;
    try {
      in >> j;
      train = j.at("train").get<std::vector<std::string>>();
      val = j.at("val").get<std::vector<std::string>>();
      test = j.at("test").get<std::vector<std::string>>();
    } catch (const std::exception& e) {
      return invalid_argument(split.string() + ": train/val/test must be lists of video names (" + e.what() + ")");
    }
  } else {
    return invalid_argument("--preset: unknown preset '" + cfg.preset + "' (expected tiny or psi2)");
  }
  std::vector<PlannedVideo> out;
  int index = 0;
  for (const auto* list : {&train, &val, &test}) {
    const std::string split = list == &train ? "train" : (list == &val ? "val" : "test");
    for (size_t i = 0; i < list->size(); ++i) {
      PlannedVideo pv;
      pv.plan.name = (*list)[i];
      pv.plan.index = index++;
      // The shifted family: every 5th test video (the last one for tiny presets); train and val
      // hold none.
      pv.plan.shifted = split == "test" && (list->size() < 5 ? i + 1 == list->size() : i % 5 == 4);
      pv.split = split;
      out.push_back(pv);
    }
  }
  return out;
}

Result<std::vector<SyntheticVideo>> sample_videos(const SynthConfig& cfg, std::vector<PlannedVideo>* plan_out) {
  auto plan = plan_videos(cfg);
  if (!plan) return plan.status();
  const FamilyParams normal = FamilyParams::normal(), shifted = FamilyParams::shifted_family();
  std::vector<SyntheticVideo> videos;
  for (const auto& pv : *plan) {
    videos.push_back(sample_video(pv.plan.shifted ? shifted : normal, pv.plan, derive_seed(cfg.seed, pv.plan.name, 0)));
  }
  if (plan_out) *plan_out = std::move(*plan);
  return videos;
}

double WindowScores::auc(TargetRole role) const {
  if (role == TargetRole::any) return eval::auc_roc(p_label, label);
  std::vector<double> p;
  std::vector<int> y;
  for (size_t i = 0; i < label.size(); ++i) {
    if ((bystander[i] != 0) != (role == TargetRole::bystander)) continue;
    p.push_back(p_label[i]);
    y.push_back(label[i]);
  }
  return eval::auc_roc(p, y);
}

std::vector<SegmentTruth> segment_truths(const FamilyParams& params, const SyntheticVideo& v,
                                         const EvidenceMask& mask) {
  std::vector<SegmentTruth> out;
  for (const auto& t : v.tracks) {
    for (auto& seg : split_segments(t.track_id, t.frames)) {
      SegmentTruth st;
      st.track = &t;
      for (size_t w = 0; w + 16 <= seg.frames.size(); ++w)
        st.windows.push_back(window_truth(params, v, t, seg.frames[w], mask));
      st.segment = std::move(seg);
      out.push_back(std::move(st));
    }
  }
  return out;
}

WindowScores bayes_scores(const std::vector<SyntheticVideo>& videos, const std::vector<PlannedVideo>& plan,
                          const std::string& split, const EvidenceMask& mask, PosteriorFamily family) {
  const FamilyParams normal = FamilyParams::normal(), shifted = FamilyParams::shifted_family();
  WindowScores out;
  for (size_t i = 0; i < videos.size(); ++i) {
    if (plan[i].split != split) continue;
    const SyntheticVideo& v = videos[i];
    const FamilyParams& params = v.shifted && family == PosteriorFamily::own ? shifted : normal;
    for (const auto& st : segment_truths(params, v, mask)) {
      for (const auto& wt : st.windows) {
        out.p_label.push_back(wt.p_label);
        out.label.push_back(wt.label);
        out.shifted.push_back(v.shifted ? 1 : 0);
        out.bystander.push_back(st.track->ego_reacts ? 0 : 1);
      }
    }
  }
  return out;
}

double bayes_auc(const std::vector<SyntheticVideo>& videos, const std::vector<PlannedVideo>& plan,
                 const std::string& split, const EvidenceMask& mask, TargetRole role) {
  return bayes_scores(videos, plan, split, mask).auc(role);
}

Result<SynthSummary> write_synthetic_tree(const SynthConfig& cfg, const std::string& root_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<PlannedVideo> plan;
  auto videos = sample_videos(cfg, &plan);
  if (!videos) return videos.status();
  const fs::path root(root_dir);
  const fs::path ann = root / "PSI2.0_TrainVal" / "annotations";
  const FamilyParams normal = FamilyParams::normal(), shifted = FamilyParams::shifted_family();

  SynthSummary summary;
  summary.split_names = {"train", "val", "test"};
  summary.splits.resize(3);
  std::vector<std::vector<double>> scores(3);
  std::vector<std::vector<int>> labels(3);
  ojson split_json{{"train", ojson::array()}, {"val", ojson::array()}, {"test", ojson::array()}};
  ojson truth_videos = ojson::object();
  for (size_t i = 0; i < videos->size(); ++i) {
    const SyntheticVideo& v = (*videos)[i];
    const std::string& split = plan[i].split;
    const size_t si = split == "train" ? 0 : (split == "val" ? 1 : 2);
    split_json[split].push_back(v.name);
    CURBSIDE_RETURN_IF_ERROR(write_json(ann / "cv_annotation" / v.name / "cv_annotation.json", cv_annotation_json(v)));
    CURBSIDE_RETURN_IF_ERROR(write_json(ann / "cognitive_annotation_key_frame" / v.name / "pedestrian_intent.json",
                                        pedestrian_intent_json(v)));
    CURBSIDE_RETURN_IF_ERROR(write_json(ann / "cognitive_annotation_key_frame" / v.name / "driving_decision.json",
                                        driving_decision_json(v)));

    const FamilyParams& params = v.shifted ? shifted : normal;
    ojson samples = ojson::object();
    ojson bystanders = ojson::array();
    auto& ss = summary.splits[si];
    ss.videos += 1;
    for (const auto& st : segment_truths(params, v)) {
      ss.segments += 1;
      ojson per_frame = ojson::object();
      for (size_t w = 0; w < st.windows.size(); ++w) {
        const WindowTruth& wt = st.windows[w];
        per_frame[std::to_string(st.segment.frames[w + 15])] = ojson{
            {"p_label", wt.p_label}, {"p_latent", wt.p_latent}, {"label", wt.label}, {"soft_label", wt.soft_label}};
        ss.samples += 1;
        ss.positives += wt.label;
        ss.shifted_samples += v.shifted ? 1 : 0;
        scores[si].push_back(wt.p_label);
        labels[si].push_back(wt.label);
      }
      if (!st.track->ego_reacts) bystanders.push_back(st.segment.name);
      samples[st.segment.name] = std::move(per_frame);
    }
    truth_videos[v.name] = ojson{{"split", split},
                                 {"shifted", v.shifted},
                                 {"bystander_segments", std::move(bystanders)},
                                 {"samples", std::move(samples)}};
  }
  CURBSIDE_RETURN_IF_ERROR(write_json(root / "PSI2.0_TrainVal" / "splits" / "PSI2_split.json", split_json));
  for (size_t s = 0; s < 3; ++s) summary.splits[s].bayes_auc = eval::auc_roc(scores[s], labels[s]);
  ojson truth{
      {"format", kTruthFormat},
      {"preset", cfg.n_videos > 0 ? std::string("videos:") + std::to_string(cfg.n_videos) : cfg.preset},
      {"seed", cfg.seed},
      {"description",
       "Per sample window (video -> segment -> label frame): p_label = P(PSI label at the 16th frame = 1 | the 15 "
       "observed "
       "frames), p_latent = P(latent intent = 1 at the 16th frame | the 15 observed frames), label/soft_label = the "
       "sampled PSI label (mean vote, not_sure = 0.5); bystander_segments = the video's segments whose "
       "pedestrian the ego does not react to. See docs/data.md."},
      {"videos", std::move(truth_videos)}};
  CURBSIDE_RETURN_IF_ERROR(write_json(root / "synthetic_truth.json", truth));
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace curbside::data::synth
