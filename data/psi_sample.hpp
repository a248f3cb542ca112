// In-memory PSI: what the reader (data/psi_reader.hpp) keeps of a PSI 1.0/2.0 tree after the
// official extension (FORMAT.md §5) and segmentation (§6.1), and the 16-frame sample windows.
//   PsiDataset ds = ...;                        // from read_psi_tree(root, options)
//   for (const SampleWindow& w : ds.windows) {
//     WindowView v(ds, w);                      // cheap: pointers into ds, no copies
//     const Box& b = v.box(14);                 // last observed box; v.label() is at f15
//   }
// Thread safety: plain values; immutable after reading, share const. A WindowView must not
// outlive the PsiDataset it points into.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace curbside::data {

// Observe 15 frames, label the 16th (FORMAT.md §6.1: max_track_size = 15 + 1).
inline constexpr int kObservedFrames = 15;
inline constexpr int kWindowFrames = kObservedFrames + 1;
inline constexpr float kImageWidthPx = 1280.0f;  // FORMAT.md §8
inline constexpr float kImageHeightPx = 720.0f;
inline constexpr float kImageMidlinePx = 640.0f;  // the already-crossed rule's midline (§5.1)

// One annotator's pedestrian intent. The numeric vote (§6.1) is 0, 0.5 and 1.
enum class Intent : int8_t { not_cross = 0, not_sure = 1, cross = 2 };
[[nodiscard]] const char* to_string(Intent i) noexcept;  // "not_cross", "not_sure", "cross"
[[nodiscard]] std::optional<Intent> intent_from_string(const std::string& s) noexcept;
[[nodiscard]] inline double intent_vote(Intent i) noexcept { return 0.5 * static_cast<int>(i); }

// Ego driving decision with the baseline's integer codes (FORMAT.md §4).
enum class SpeedDecision : int8_t { maintain = 0, decrease = 1, increase = 2 };
enum class DirectionDecision : int8_t { straight = 0, left = 1, right = 2 };
[[nodiscard]] const char* to_string(SpeedDecision s) noexcept;      // "maintainSpeed", ...
[[nodiscard]] const char* to_string(DirectionDecision d) noexcept;  // "goStraight", ...
[[nodiscard]] std::optional<SpeedDecision> speed_decision_from_string(const std::string& s) noexcept;
[[nodiscard]] std::optional<DirectionDecision> direction_decision_from_string(const std::string& s) noexcept;

// Road-user classes of cv_annotation.json (FORMAT.md §2); unknown type strings become `other`.
enum class ObjectType : int8_t {
  pedestrian = 0,
  rider,
  car,
  bus,
  bicycle,
  semi_truck,
  motorcycle,
  traffic_sign,
  traffic_light,
  construction_cone,
  other
};
inline constexpr int kNumObjectTypes = 11;
[[nodiscard]] const char* to_string(ObjectType t) noexcept;  // the PSI spelling, "semi-truck"
[[nodiscard]] ObjectType object_type_from_string(const std::string& s) noexcept;
[[nodiscard]] inline bool is_vehicle(ObjectType t) noexcept {
  return t == ObjectType::car || t == ObjectType::bus || t == ObjectType::semi_truck || t == ObjectType::motorcycle;
}

// [xtl, ytl, xbr, ybr] in pixels of the 1280x720 image, y downward (FORMAT.md §2).
struct Box {
  float x1 = 0, y1 = 0, x2 = 0, y2 = 0;
  float cx() const noexcept { return 0.5f * (x1 + x2); }
  float width() const noexcept { return x2 - x1; }
  float height() const noexcept { return y2 - y1; }
};

// Index into PsiVideo::texts; kNoText is the empty string (texts[0] is always "").
using TextId = uint32_t;
inline constexpr TextId kNoText = 0;

// One object box of cv_annotation.json at one frame.
struct RoadUser {
  ObjectType type = ObjectType::other;
  int track_id = -1;  // N of "track_N" (-1 if the id is not of that form)
  Box box;
};

// One annotator's extended driving decision at one frame (§5.2 fill already applied).
struct DrivingVote {
  SpeedDecision speed = SpeedDecision::maintain;
  DirectionDecision direction = DirectionDecision::straight;
  TextId explanation = kNoText;
};

// The §6.2 per-frame label: mode over annotators, ties to the first annotator in key order.
struct DrivingLabel {
  SpeedDecision speed = SpeedDecision::maintain;
  DirectionDecision direction = DirectionDecision::straight;
};

// Everything known about one video frame. Indexed by frame id in PsiVideo::frames.
struct VideoFrame {
  bool has_cv = false;                        // the frame has an entry in cv_annotation.json
  std::optional<float> speed_kmh;             // `speed(km/hr)`; absent when missing or unparseable
  std::vector<RoadUser> objects;              // every cv object at this frame, targets included
  std::vector<DrivingVote> driving;           // per driving annotator (PsiVideo::driving_annotators);
                                              // empty when the video/frame has no driving decision
  std::optional<DrivingLabel> driving_label;  // set iff `driving` is non-empty
};

// One annotator's extended labels for a segment, aligned with PedestrianSegment::frame_ids.
struct AnnotatorLabels {
  std::string annotator;            // "nlp_vid_11_uid_4760"
  std::vector<Intent> intent;       // forward-filled, starting not_sure (§5.1)
  std::vector<TextId> description;  // backward-filled (§5.1); kNoText where none follows
  std::vector<uint8_t> key_frame;   // 1 where this annotator annotated explicitly
};

// One baseline pedestrian segment (§6.1): a contiguous run of frames of one target pedestrian.
struct PedestrianSegment {
  std::string name;                         // the evaluation id: "track_13" or "track_13-0"
  std::string source_track;                 // the pedestrian_intent.json key: "track_13"
  int track_id = -1;                        // 13; matches RoadUser::track_id of the pedestrian in cv objects
  std::vector<int> frame_ids;               // consecutive ascending frame ids
  std::vector<Box> boxes;                   // aligned with frame_ids
  std::vector<AnnotatorLabels> annotators;  // sorted by annotator key (process_sequence.py)
  // Aggregates per position over all annotators (§6.1 mean rule), aligned with frame_ids.
  std::vector<float> soft_label;    // mean vote, not_sure = 0.5
  std::vector<uint8_t> label;       // soft_label >= 0.5
  std::vector<float> disagreement;  // fraction of annotators whose vote != label
};

enum class Split : int8_t { train = 0, val = 1, test = 2, none = 3 };
[[nodiscard]] const char* to_string(Split s) noexcept;  // "train", "val", "test", "none"

struct PsiVideo {
  std::string name;  // "video_0112"
  Split split = Split::none;
  std::vector<VideoFrame> frames;  // index = frame id, 0 … max id seen in any file
  std::vector<PedestrianSegment> segments;
  std::vector<std::string> driving_annotators;  // key order of the first driving frame (§5.2)
  std::vector<std::string> texts;               // deduplicated descriptions/explanations; texts[0] = ""

  const std::string& text(TextId id) const { return texts[id]; }
  // nullptr when the frame id is out of range.
  const VideoFrame* frame(int frame_id) const {
    return frame_id >= 0 && static_cast<size_t>(frame_id) < frames.size() ? &frames[frame_id] : nullptr;
  }
};

// One sample: positions start … start+14 of a segment are observed, start+15 is labelled.
struct SampleWindow {
  int32_t video = 0;    // index into PsiDataset::videos
  int32_t segment = 0;  // index into PsiVideo::segments
  int32_t start = 0;    // first observed position within the segment
  Split split = Split::none;
  // Copies of the segment's aggregates at position start+15 (the evaluation's GT, §9.1).
  int32_t label_frame = 0;  // frame id of f15: the evaluation key
  uint8_t label = 0;
  float soft_label = 0;
  float disagreement = 0;
};

// A video the reader could not use, with the reason (only with ReaderOptions::skip_bad).
struct SkippedVideo {
  std::string video;
  std::string reason;  // Status::to_string() of the first error
};

struct PsiDataset {
  std::vector<PsiVideo> videos;       // sorted by name
  std::vector<SampleWindow> windows;  // by video, segment, start
  std::vector<SkippedVideo> skipped;  // never silently empty when something was dropped
};

// Aggregates one frame's votes exactly as process_sequence.py (§6.1, intent_type='mean').
struct VoteAggregate {
  float soft_label = 0;
  uint8_t label = 0;
  float disagreement = 0;
};
[[nodiscard]] VoteAggregate aggregate_votes(const std::vector<Intent>& votes) noexcept;

// Read-only view of one window's inputs. Observed index t runs 0 … 14; label() is at t = 15.
// Do not read the annotators' intents over the observed frames as features: they are the labels.
class WindowView {
 public:
  WindowView(const PsiDataset& ds, const SampleWindow& w)
      : video_(&ds.videos[w.video]), segment_(&video_->segments[w.segment]), window_(&w) {}

  const PsiVideo& video() const noexcept { return *video_; }
  const PedestrianSegment& segment() const noexcept { return *segment_; }
  const SampleWindow& window() const noexcept { return *window_; }

  int frame_id(int t) const { return segment_->frame_ids[window_->start + t]; }
  const Box& box(int t) const { return segment_->boxes[window_->start + t]; }
  // The 15 observed boxes, contiguous in memory.
  const Box* boxes() const { return segment_->boxes.data() + window_->start; }
  const int* frame_ids() const { return segment_->frame_ids.data() + window_->start; }
  // The frame record at observed index t (always present: frames cover every segment frame).
  const VideoFrame& frame(int t) const { return video_->frames[frame_id(t)]; }
  std::optional<float> speed_kmh(int t) const { return frame(t).speed_kmh; }
  const std::vector<DrivingVote>& driving(int t) const { return frame(t).driving; }
  const std::optional<DrivingLabel>& driving_label(int t) const { return frame(t).driving_label; }

  // Annotator a's extended description at observed index t.
  TextId description(int a, int t) const { return segment_->annotators[a].description[window_->start + t]; }
  int num_annotators() const { return static_cast<int>(segment_->annotators.size()); }
  // The distinct non-empty descriptions any annotator holds at any of the 15 observed frames,
  // in order of first appearance (t outer, annotator inner). Appends to `out` after clearing it.
  void descriptions(std::vector<TextId>& out) const;
  // The cv objects at observed index t other than this window's target pedestrian.
  void other_road_users(int t, std::vector<const RoadUser*>& out) const;

 private:
  const PsiVideo* video_;
  const PedestrianSegment* segment_;
  const SampleWindow* window_;
};

}  // namespace curbside::data
