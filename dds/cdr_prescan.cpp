#include "curbside/dds/cdr_prescan.hpp"

#include <cstdio>
#include <cstring>

#include "curbside/idl/curbside.h"

namespace curbside::dds {
namespace {

// XCDR1 encapsulation ids (RTPS 2.3, 10.2): the only two Fast DDS 2.9 decodes for @final types.
constexpr uint16_t kCdrBigEndian = 0x0000;
constexpr uint16_t kCdrLittleEndian = 0x0001;
constexpr size_t kEncapsulationBytes = 4;

// Reads primitives from the body; alignment is relative to the body's start, as in XCDR1.
class Cursor {
 public:
  Cursor() = default;
  Cursor(const uint8_t* body, size_t size, bool little) : body_(body), size_(size), little_(little) {}

  bool u32(uint32_t& v) noexcept {
    if (!take(4, 4)) return false;
    const uint8_t* b = body_ + pos_ - 4;
    v = little_ ? (uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 | uint32_t{b[3]} << 24)
                : (uint32_t{b[3]} | uint32_t{b[2]} << 8 | uint32_t{b[1]} << 16 | uint32_t{b[0]} << 24);
    return true;
  }
  bool u64(uint64_t& v) noexcept {
    if (!take(8, 8)) return false;
    const uint8_t* b = body_ + pos_ - 8;
    v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t{b[little_ ? i : 7 - i]} << (8 * i);
    return true;
  }
  // Skips `count` elements of `size` bytes aligned to `size` (count already bounded by the caller).
  bool skip(uint64_t count, size_t size) noexcept { return take(static_cast<size_t>(count) * size, size); }

 private:
  bool take(size_t n, size_t align) noexcept {
    const size_t at = (pos_ + align - 1) / align * align;
    if (at > size_ || size_ - at < n) return false;
    pos_ = at + n;
    return true;
  }
  const uint8_t* body_ = nullptr;
  size_t size_ = 0;
  bool little_ = false;
  size_t pos_ = 0;
};

CdrVerdict fail(CdrProblem problem, CdrField field, uint64_t got = 0, uint64_t bound = 0) noexcept {
  CdrVerdict v;
  v.problem = problem;
  v.field = field;
  v.got = got;
  v.bound = bound;
  return v;
}

// Checks size and encapsulation; on success `cursor` reads the body.
bool open_sample(const uint8_t* data, size_t length, size_t max_length, CdrVerdict& v, Cursor& cursor) noexcept {
  if (length > max_length) {
    v = fail(CdrProblem::too_large, CdrField::sample, length, max_length);
    return false;
  }
  if (length < kEncapsulationBytes) {
    v = fail(CdrProblem::truncated, CdrField::sample, length, kEncapsulationBytes);
    return false;
  }
  const uint16_t id = static_cast<uint16_t>(data[0] << 8 | data[1]);
  if (id != kCdrBigEndian && id != kCdrLittleEndian) {
    v = fail(CdrProblem::encapsulation, CdrField::sample, id, 0);
    return false;
  }
  cursor = Cursor(data + kEncapsulationBytes, length - kEncapsulationBytes, id == kCdrLittleEndian);
  return true;
}

bool bounded_string(Cursor& c, CdrField field, uint32_t max_chars, CdrVerdict& v, size_t length) noexcept {
  uint32_t n = 0;  // characters including the terminating NUL
  if (!c.u32(n)) {
    v = fail(CdrProblem::truncated, field, length, 0);
    return false;
  }
  if (n > max_chars + 1) {
    v = fail(CdrProblem::string_length, field, n > 0 ? n - 1 : 0, max_chars);
    return false;
  }
  if (!c.skip(n, 1)) {
    v = fail(CdrProblem::truncated, field, length, 0);
    return false;
  }
  return true;
}

// A problem found after the header was read: the verdict keeps header_ok and the position
// (pedestrian, stream) already set, and says what and where.
CdrVerdict after_header(CdrVerdict& v, CdrProblem what, CdrField field, uint64_t got, uint64_t bound) noexcept {
  v.problem = what;
  v.field = field;
  v.got = got;
  v.bound = bound;
  return v;
}

}  // namespace

CdrVerdict prescan_feature_frame(const uint8_t* data, size_t length, size_t max_length,
                                 FeatureFrameHeader* header) noexcept {
  CdrVerdict v;
  Cursor c;
  if (!open_sample(data, length, max_length, v, c)) return v;
  FeatureFrameHeader h;
  if (!c.u32(h.vehicle_id)) return fail(CdrProblem::truncated, CdrField::vehicle_id, length);
  if (!c.u64(h.frame_seq)) return fail(CdrProblem::truncated, CdrField::frame_seq, length);
  if (!c.u64(h.source_stamp_ns)) return fail(CdrProblem::truncated, CdrField::source_stamp_ns, length);
  if (!c.u64(h.schema_hash)) return fail(CdrProblem::truncated, CdrField::schema_hash, length);
  if (header) *header = h;
  v.header_ok = true;

  // From here on the header is kept: the verdict says where (pedestrian, stream) it went wrong.
  auto problem = [&v](CdrProblem what, CdrField field, uint64_t got, uint64_t bound = 0) {
    return after_header(v, what, field, got, bound);
  };
  uint32_t n_peds = 0;
  if (!c.u32(n_peds)) return problem(CdrProblem::truncated, CdrField::pedestrians, length);
  if (n_peds > msg::MAX_PEDESTRIANS) {
    return problem(CdrProblem::pedestrians, CdrField::pedestrians, n_peds, msg::MAX_PEDESTRIANS);
  }
  for (uint32_t p = 0; p < n_peds; ++p) {
    v.pedestrian = static_cast<int>(p);
    uint32_t track = 0;
    if (!c.u32(track)) return problem(CdrProblem::truncated, CdrField::track_id, length);
    for (int s = 0; s < 3; ++s) {
      v.stream = s;
      uint32_t n = 0;
      if (!c.u32(n)) return problem(CdrProblem::truncated, CdrField::stream, length);
      if (n > msg::MAX_STREAM_FEATURES)
        return problem(CdrProblem::stream, CdrField::stream, n, msg::MAX_STREAM_FEATURES);
      if (!c.skip(n, 4)) return problem(CdrProblem::truncated, CdrField::stream, length);
    }
  }
  CdrVerdict ok;
  ok.header_ok = true;
  return ok;
}

CdrVerdict prescan_observation_frame(const uint8_t* data, size_t length, size_t max_length,
                                     ObservationFrameHeader* header) noexcept {
  CdrVerdict v;
  Cursor c;
  if (!open_sample(data, length, max_length, v, c)) return v;
  ObservationFrameHeader h;
  if (!c.u32(h.vehicle_id)) return fail(CdrProblem::truncated, CdrField::vehicle_id, length);
  if (!c.u64(h.frame_seq)) return fail(CdrProblem::truncated, CdrField::frame_seq, length);
  if (!c.u64(h.source_stamp_ns)) return fail(CdrProblem::truncated, CdrField::source_stamp_ns, length);
  if (header) *header = h;
  v.header_ok = true;
  auto problem = [&v](CdrProblem what, CdrField field, uint64_t got, uint64_t bound = 0) {
    return after_header(v, what, field, got, bound);
  };
  // Reads a sequence length and checks it against its bound.
  auto elements = [&](CdrField field, uint32_t bound, uint32_t& n) {
    if (!c.u32(n)) {
      problem(CdrProblem::truncated, field, length);
      return false;
    }
    if (n > bound) {
      problem(CdrProblem::elements, field, n, bound);
      return false;
    }
    return true;
  };
  uint64_t frame_index = 0;
  if (!c.u64(frame_index)) return problem(CdrProblem::truncated, CdrField::frame_index, length);
  // has_ego_speed (1 byte), then ego_speed_kmh aligned to 4.
  if (!c.skip(1, 1) || !c.skip(1, 4)) return problem(CdrProblem::truncated, CdrField::ego_speed, length);
  uint32_t n = 0;
  if (!elements(CdrField::decisions, msg::MAX_DECISION_VOTES, n)) return v;
  if (!c.skip(2 * uint64_t{n}, 4)) return problem(CdrProblem::truncated, CdrField::decisions, length);
  if (!elements(CdrField::road_users, msg::MAX_ROAD_USERS, n)) return v;
  if (!c.skip(6 * uint64_t{n}, 4)) return problem(CdrProblem::truncated, CdrField::road_users, length);
  if (!elements(CdrField::descriptions, msg::MAX_DESCRIPTIONS, n)) return v;
  for (uint32_t i = 0; i < n; ++i) {
    v.pedestrian = static_cast<int>(i);
    if (!c.skip(2, 4)) return problem(CdrProblem::truncated, CdrField::descriptions, length);
    if (!bounded_string(c, CdrField::description_text, msg::MAX_DESCRIPTION_CHARS, v, length)) {
      v.header_ok = true;  // bounded_string's verdict is a fresh one
      v.pedestrian = static_cast<int>(i);
      return v;
    }
    // has_cues, cues_stated[10], cues_negated[10]: octets.
    if (!c.skip(1 + 2 * uint64_t{msg::DESCRIPTION_CUES}, 1))
      return problem(CdrProblem::truncated, CdrField::descriptions, length);
  }
  CdrVerdict ok;
  ok.header_ok = true;
  return ok;
}

CdrVerdict prescan_control_request(const uint8_t* data, size_t length, size_t max_length) noexcept {
  CdrVerdict v;
  Cursor c;
  if (!open_sample(data, length, max_length, v, c)) return v;
  if (!bounded_string(c, CdrField::instance_id, msg::MAX_NAME_CHARS, v, length)) return v;
  uint32_t command = 0;
  if (!c.u32(command)) return fail(CdrProblem::truncated, CdrField::command, length);
  if (!bounded_string(c, CdrField::model_path, msg::MAX_MESSAGE_CHARS, v, length)) return v;
  return CdrVerdict{};
}

void describe_cdr_verdict(const CdrVerdict& v, char* out, size_t capacity) noexcept {
  if (capacity == 0) return;
  static const char* const kStreams[] = {"attention", "positional", "situational"};
  const char* field = "sample";
  switch (v.field) {
    case CdrField::sample:
      field = "sample";
      break;
    case CdrField::vehicle_id:
      field = "vehicle_id";
      break;
    case CdrField::frame_seq:
      field = "frame_seq";
      break;
    case CdrField::source_stamp_ns:
      field = "source_stamp_ns";
      break;
    case CdrField::schema_hash:
      field = "schema_hash";
      break;
    case CdrField::pedestrians:
      field = "pedestrians";
      break;
    case CdrField::track_id:
      field = "track_id";
      break;
    case CdrField::stream:
      field = v.stream >= 0 && v.stream < 3 ? kStreams[v.stream] : "stream";
      break;
    case CdrField::instance_id:
      field = "instance_id";
      break;
    case CdrField::command:
      field = "command";
      break;
    case CdrField::model_path:
      field = "model_path";
      break;
    case CdrField::frame_index:
      field = "frame_index";
      break;
    case CdrField::ego_speed:
      field = "ego_speed_kmh";
      break;
    case CdrField::decisions:
      field = "decisions";
      break;
    case CdrField::road_users:
      field = "road_users";
      break;
    case CdrField::descriptions:
      field = "descriptions";
      break;
    case CdrField::description_text:
      field = "text";
      break;
  }
  char where[64];
  if (v.pedestrian >= 0 && (v.field == CdrField::stream || v.field == CdrField::track_id)) {
    std::snprintf(where, sizeof where, "pedestrians[%d].%s", v.pedestrian, field);
  } else if (v.pedestrian >= 0 && v.field == CdrField::description_text) {
    std::snprintf(where, sizeof where, "descriptions[%d].%s", v.pedestrian, field);
  } else {
    std::snprintf(where, sizeof where, "%s", field);
  }
  const auto got = static_cast<unsigned long long>(v.got);
  const auto bound = static_cast<unsigned long long>(v.bound);
  switch (v.problem) {
    case CdrProblem::none:
      std::snprintf(out, capacity, "ok");
      return;
    case CdrProblem::too_large:
      std::snprintf(out, capacity, "sample: %llu bytes, more than the largest valid sample (%llu bytes)", got, bound);
      return;
    case CdrProblem::encapsulation:
      std::snprintf(out, capacity, "sample: encapsulation 0x%04llx, expected XCDR1 (0x0000 or 0x0001)", got);
      return;
    case CdrProblem::truncated:
      std::snprintf(out, capacity, "%s: the sample ends inside it (%llu bytes)", where, got);
      return;
    case CdrProblem::pedestrians:
      std::snprintf(out, capacity, "pedestrians: %llu entries, more than MAX_PEDESTRIANS = %llu", got, bound);
      return;
    case CdrProblem::stream:
      std::snprintf(out, capacity, "%s: %llu values, more than MAX_STREAM_FEATURES = %llu", where, got, bound);
      return;
    case CdrProblem::string_length:
      std::snprintf(out, capacity, "%s: %llu characters, more than its bound %llu", where, got, bound);
      return;
    case CdrProblem::elements:
      std::snprintf(out, capacity, "%s: %llu entries, more than its bound %llu", where, got, bound);
      return;
  }
}

}  // namespace curbside::dds
